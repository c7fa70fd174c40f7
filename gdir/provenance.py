"""Provenance of a result: versions, commit, platform, time."""

from __future__ import annotations

import datetime
import platform
import subprocess
import sys
from pathlib import Path

import gdir


def _git(*args: str) -> str | None:
    try:
        out = subprocess.run(
            ["git", *args],
            check=False,
            cwd=Path(gdir.__file__).resolve().parent,
            capture_output=True,
            text=True,
            timeout=5,
        )
    except (OSError, subprocess.SubprocessError):
        return None
    return out.stdout.strip() if out.returncode == 0 else None


def _cpu_model() -> str | None:
    """The processor's model name (Linux), else what :mod:`platform` says."""
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as fh:
            for line in fh:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or None


def _machine() -> dict:
    """What a result's numbers may depend on beyond the code: the processor, and (when torch is
    loaded) the CPU kernel set torch dispatches to.  PPO's runs change with the latter
    (``ATEN_CPU_CAPABILITY``): the same set gives other first solves under ``default`` and ``avx2``."""
    machine = {"cpu": _cpu_model()}
    torch = sys.modules.get("torch")
    if torch is not None:
        try:
            machine["torch_cpu_capability"] = torch.backends.cpu.get_cpu_capability()
        except (AttributeError, RuntimeError):
            machine["torch_cpu_capability"] = None
    return machine


def provenance(wall_seconds: float, cpu_seconds: float) -> dict:
    versions = {"python": platform.python_version()}
    for name in ("numpy", "gymnasium", "stable_baselines3", "torch"):
        mod = sys.modules.get(name)
        if mod is not None:
            versions[name] = getattr(mod, "__version__", "?")
    status = _git("status", "--porcelain", "--", ".")
    return {
        "gdir_version": gdir.__version__,
        "git_commit": _git("rev-parse", "HEAD"),
        "git_dirty": bool(status) if status is not None else None,
        "versions": versions,
        "platform": platform.platform(),
        "machine": _machine(),
        "wall_seconds": round(wall_seconds, 3),
        "cpu_seconds": round(cpu_seconds, 3),
        "finished": datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds"),
    }
