"""Agent families that do not run Algorithm 4: their own compute function, and whether the
paper's quirks (:mod:`gdir.fidelity`) apply to them.

A family registers its protocol beside its registry records (PPO: :mod:`gdir.agents.ppo_family`).
This lives outside :mod:`gdir.registry` on purpose: the registry is part of every Algorithm 4
cell's code hash, and how another protocol is dispatched cannot change what those cells compute.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class Protocol:
    """How the cells of one agent family are computed when they do not run Algorithm 4."""

    family: str
    """The agent family's registry name."""
    compute: Callable[[Any], dict] | str
    """``cell -> result document`` (or a ``"module:attr"`` string imported on first use)."""
    quirks: bool = False
    """Whether the fidelity applies; a protocol without quirks records fidelity ``paper``."""


_PROTOCOLS: dict[str, Protocol] = {}


def register_protocol(protocol: Protocol) -> None:
    _PROTOCOLS[protocol.family] = protocol


def protocol(family: str) -> Protocol | None:
    """The protocol of an agent family (None: Algorithm 4).  Asks the registry first, so that the
    module declaring the family (and its protocol) is imported."""
    from gdir import registry

    registry.agent_family(family)
    return _PROTOCOLS.get(family)


def has_quirks(family: str) -> bool:
    p = protocol(family)
    return True if p is None else p.quirks
