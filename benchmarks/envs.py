"""Benchmark: the environments the paper never tried (gdir/envs/gym_graph.py and the modules that use it).

    python benchmarks/envs.py                 # every figure below, as a table
    python benchmarks/envs.py --json out.json # the same, also as JSON
    python benchmarks/envs.py --no-cells      # the micro figures only

Per environment:
- ``step_us``: one bare ``env.unwrapped.step`` of the package (the adapter's actions in turn from
  the start, the environment reset, untimed, when an episode ends);
- ``deepcopy_us``: one ``copy.deepcopy`` of the environment (what a lookahead by copying would pay);
- ``pair_us``: the adapter's cost per new state-action pair: the whole reachable graph explored
  breadth first from a fresh build (write the state, the real step, read it back, the bookkeeping),
  divided by the pairs; ``states`` and ``pairs`` are its size;
- ``cached_lookahead_us``: a lookahead of a state already seen (the graph's per-state cache).

Then whole cells (100 runs) through ``gdir run`` in a process each: CPU and wall seconds, import
and the environment's build included.  gdir's own entry points (pyproject.toml) are put on the
path of those processes when the installed package does not carry them yet.
"""

from __future__ import annotations

import argparse
import copy
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
import tomllib
import warnings
from importlib.metadata import EntryPoint, entry_points
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
ENVS = ("minigrid-doorkey-8x8", "minigrid-fourrooms", "minigrid-multiroom-n4-s5", "frozenlake-8x8")
CELLS = (
    "minigrid-doorkey-8x8/random/no-replay/trial-0",
    "minigrid-doorkey-8x8/explore-count-gdir/replay/trial-0",
    "minigrid-doorkey-8x8/go-explore/replay/trial-0",
    "minigrid-multiroom-n4-s5/explore-count-gdir/replay/trial-0",
)


def _declared() -> dict[str, str]:
    doc = tomllib.loads((ROOT / "pyproject.toml").read_text())
    return doc["project"]["entry-points"]["gdir.envs"]


def load_entry_points() -> None:
    """Register gdir's own entry points in this process, as the registry loads installed ones."""
    from gdir import registry

    for name, value in _declared().items():
        registry._load_plugin(EntryPoint(name, value, registry.ENTRY_POINT_GROUP))


def per_call_us(fn, n: int) -> float:
    t0 = time.perf_counter()
    for _ in range(n):
        fn()
    return (time.perf_counter() - t0) / n * 1e6


def micro(env_id: str, steps: int = 2000, copies: int = 100) -> dict:
    from gdir.envs import build_env

    env = build_env(env_id)
    u = env.gym.unwrapped
    bare = copy.deepcopy(u)
    actions = env.actions
    spent = 0.0
    for i in range(steps):  # the clock runs over the step only, not over a reset
        t0 = time.perf_counter()
        _, _, term, trunc, _ = bare.step(actions[i % len(actions)])
        spent += time.perf_counter() - t0
        if term or trunc:
            bare.reset(seed=1)
    step_us = spent / steps * 1e6
    deepcopy_us = per_call_us(lambda: copy.deepcopy(u), copies)
    fresh = build_env(env_id)
    t0 = time.perf_counter()
    pairs = fresh.pairs()
    explore = time.perf_counter() - t0
    assert fresh.env_steps == pairs
    ep = fresh.reset()
    look_us = per_call_us(lambda: fresh.outcomes(ep.node), 20000)
    return {
        "env": env_id,
        "step_us": round(step_us, 1),
        "deepcopy_us": round(deepcopy_us, 1),
        "pair_us": round(explore / pairs * 1e6, 1),
        "states": len(fresh._succ),
        "pairs": pairs,
        "explore_s": round(explore, 3),
        "cached_lookahead_us": round(look_us, 3),
    }


def _site() -> str | None:
    """A folder with a ``gdir`` distribution record carrying the entry points, if the installed one lacks them."""
    if {ep.name for ep in entry_points(group="gdir.envs")} >= set(_declared()):
        return None
    site = Path(tempfile.mkdtemp(prefix="gdir-entry-points-"))
    info = site / "gdir-0.1.0.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: gdir\nVersion: 0.1.0\n")
    lines = "".join(f"{k} = {v}\n" for k, v in _declared().items())
    (info / "entry_points.txt").write_text("[gdir.envs]\n" + lines)
    return str(site)


def cell_times(cell_id: str, site: str | None) -> dict:
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(p for p in (str(ROOT), site, env.get("PYTHONPATH")) if p)
    cmd = [sys.executable, "-m", "gdir.cli", "run", cell_id, "--out", "-"]
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    out = subprocess.run(cmd, check=True, capture_output=True, text=True, env=env)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    summary = json.loads(out.stdout.strip().splitlines()[-1])
    return {"cell": cell_id, "cpu_s": round(cpu, 2), "wall_s": round(wall, 2), "solve_count": summary["solve_count"]}


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--json", help="also write the figures to this file")
    p.add_argument("--no-cells", action="store_true", help="skip the whole cells")
    args = p.parse_args(argv)
    warnings.simplefilter("ignore")
    sys.path.insert(0, str(ROOT))
    load_entry_points()
    out = {"load_average": os.getloadavg(), "envs": [micro(e) for e in ENVS], "cells": []}
    print("env                          step_us  deepcopy_us  pair_us  states  pairs  cached_lookahead_us")
    for r in out["envs"]:
        print(
            f"{r['env']:28} {r['step_us']:7} {r['deepcopy_us']:12} {r['pair_us']:8} {r['states']:7} {r['pairs']:6}"
            f"  {r['cached_lookahead_us']}"
        )
    if not args.no_cells:
        site = _site()
        print("\ncell                                                        cpu_s  wall_s  solved")
        for c in CELLS:
            r = cell_times(c, site)
            out["cells"].append(r)
            print(f"{c:59} {r['cpu_s']:6} {r['wall_s']:7} {r['solve_count']:6}")
    print(f"\nload average {out['load_average']}")
    if args.json:
        Path(args.json).write_text(json.dumps(out, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
