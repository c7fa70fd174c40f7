"""A result's provenance names the machine its numbers may depend on (issue 16, item 7).

PPO's first solves change with torch's CPU kernel set (the same set gave 19 runs under
``ATEN_CPU_CAPABILITY=default`` and 45 under ``avx2``), so every result records the processor
and, when torch is loaded, the capability torch dispatches to.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

from gdir import provenance as prov


def test_machine_names_the_processor():
    machine = prov.provenance(1.0, 1.0)["machine"]
    with open("/proc/cpuinfo", encoding="utf-8") as fh:
        models = {line.split(":", 1)[1].strip() for line in fh if line.startswith("model name")}
    assert machine["cpu"] in models


@pytest.mark.integration
def test_torch_capability_only_when_torch_is_loaded_and_as_torch_reports_it():
    code = (
        "import json, sys\n"
        "from gdir.provenance import provenance\n"
        "before = provenance(0, 0)['machine']\n"
        "import torch\n"
        "after = provenance(0, 0)['machine']\n"
        "print(json.dumps([before, after, torch.backends.cpu.get_cpu_capability()]))\n"
    )
    env = {**os.environ, "ATEN_CPU_CAPABILITY": "default"}
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, env=env)
    before, after, capability = json.loads(out.stdout)
    assert "torch_cpu_capability" not in before
    assert after["torch_cpu_capability"] == capability == "DEFAULT"


def test_cpu_model_falls_back_without_proc(monkeypatch):
    import builtins

    real_open = builtins.open

    def no_proc(path, *a, **k):
        if str(path) == "/proc/cpuinfo":
            raise FileNotFoundError(path)
        return real_open(path, *a, **k)

    monkeypatch.setattr(builtins, "open", no_proc)
    monkeypatch.setattr(prov.platform, "processor", lambda: "")
    assert prov._cpu_model() is None
    monkeypatch.setattr(prov.platform, "processor", lambda: "x86_64")
    assert prov._cpu_model() == "x86_64"
