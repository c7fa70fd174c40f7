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
        "wall_seconds": round(wall_seconds, 3),
        "cpu_seconds": round(cpu_seconds, 3),
        "finished": datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds"),
    }
