"""The LaTeX tables compile: one document inputs every rendered ``.tex`` under ``paper_tables/``
and ``pdflatex -halt-on-error`` must succeed without an overfull box.

Under ``CI=true`` a missing ``pdflatex`` fails the test (CI installs TeX Live from Debian's
packages, ``.ci/run``); elsewhere the test is skipped, saying why.
"""

from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

import pytest
from conftest import require

from gdir.tables import spec_table
from gdir.tables.spec import LOOKS_LIKE_MATH, TEX_MATH

ROOT = Path(__file__).resolve().parents[1]
TABLES = ROOT / "paper_tables"
#: What a paper needs to \input the tables (README, "The tables").
PACKAGES = r"\usepackage{booktabs,array,tabularx,graphicx,longtable}"


def tex_files() -> list[Path]:
    return sorted(TABLES.glob("*.tex"))


def document(files: list[Path]) -> str:
    body = "\n".join(f"\\input{{{f.as_posix()}}}\n\\clearpage" for f in files)
    return f"\\documentclass{{article}}\n{PACKAGES}\n\\begin{{document}}\n{body}\n\\end{{document}}\n"


def pdflatex(tmp_path: Path, files: list[Path]) -> tuple[subprocess.CompletedProcess, str]:
    exe = shutil.which("pdflatex")
    require(exe is not None, "pdflatex (Debian: texlive-latex-recommended texlive-latex-extra)")
    (tmp_path / "tables.tex").write_text(document(files))
    proc = subprocess.run(
        [exe, "-interaction=nonstopmode", "-halt-on-error", "tables.tex"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=300,
        check=False,
    )
    log = (tmp_path / "tables.log").read_text(errors="replace") if (tmp_path / "tables.log").exists() else ""
    return proc, log


def test_every_rendered_table_compiles(tmp_path):
    files = tex_files()
    assert len([f for f in files if f.name.startswith("table_")]) == 39
    proc, log = pdflatex(tmp_path, files)
    errors = [ln for ln in log.splitlines() if ln.startswith("!")]
    assert proc.returncode == 0 and not errors, "\n".join(errors) or proc.stdout[-3000:]
    pages = re.search(r"Output written on tables\.pdf \((\d+) pages?", log)
    assert pages and int(pages.group(1)) >= 39, log[-2000:]
    overfull = [ln for ln in log.splitlines() if ln.startswith("Overfull \\hbox")]
    assert not overfull, overfull  # every table fits an article's text width


def test_the_compile_check_catches_a_broken_table(tmp_path):
    """The old Table 4 (8 columns declared, a header spanning 9) must fail the build."""
    broken = tmp_path / "broken.tex"
    broken.write_text(
        "\\begin{tabular}{lrr}\n\\toprule\n&  & \\multicolumn{2}{c}{x} \\\\\nA & 1 & 2 \\\\\n\\bottomrule\n\\end{tabular}\n"
    )
    proc, log = pdflatex(tmp_path, [broken])
    assert proc.returncode != 0
    assert "Extra alignment tab" in log


def test_spec_formulas_are_set_as_math():
    for number in (6, 7):
        data = spec_table(number)
        for label, values in data.rows:
            for v in values:
                if LOOKS_LIKE_MATH.search(v):
                    assert v in TEX_MATH, f"Table {number} {label}: {v!r} looks like a formula; add it to TEX_MATH"
                    assert "$" in TEX_MATH[v]
    assert TEX_MATH["2^(N+2)"] == "$2^{N+2}$"
    assert "$-0.5|x_c|/2.4" in TEX_MATH["-0.5|x_c|/2.4 - 0.5|p_theta|/0.2095"]
    assert all(k.count("$") == 0 and v.count("$") % 2 == 0 for k, v in TEX_MATH.items())


@pytest.mark.parametrize("name", ["table_04.tex", "table_06.tex", "table_07.tex"])
def test_fixed_tables_compile_alone(tmp_path, name):
    proc, log = pdflatex(tmp_path, [TABLES / name])
    assert proc.returncode == 0, [ln for ln in log.splitlines() if ln.startswith("!")]
