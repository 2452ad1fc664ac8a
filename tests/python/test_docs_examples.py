"""Every runnable example in README.md and docs/*.md runs (docs/cli.md, "Examples in the docs run").

A fenced block whose info string is ``python run`` or ``bash run`` is runnable; plain
``python`` / ``bash`` blocks (long runs, set-up scripts, a Dask cluster) are not run. Words
after ``run`` are options: ``exit=N`` (the exit code the block ends with, default 0) and
``timeout=S`` (seconds, default 120). Each block runs in its own temporary directory: Python
with this interpreter, bash with ``bash -e -o pipefail`` and ``surfctl`` / ``python`` on PATH
resolving to this interpreter (``python -m surfctl``), both importing the surfctl this test
imports. A block passes when it exits as declared, and its output is not mostly NaN, and a
claims table in it (PASS / FAIL) has a PASS, and a sweep's report has a run that passed.
"""
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

import surfctl

ROOT = Path(__file__).resolve().parents[2]
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
_FENCE = re.compile(r"^(`{3,})\s*(\S*)\s*(.*)$")
_NUMBER = re.compile(r"(?<![\w.])[-+]?(?:\d+\.\d*|\.\d+|\d+)(?:[eE][-+]?\d+)?(?![\w.])")
_NAN = re.compile(r"\bnan\b", re.I)


def runnable_blocks(page: Path):
    """(page, line, language, options, code) of each fenced block with the info string 'LANG run ...'."""
    lines = page.read_text(encoding="utf-8").splitlines()
    i = 0
    while i < len(lines):
        m = _FENCE.match(lines[i])
        if not m or not m.group(2):
            i += 1
            continue
        fence, lang, rest = m.groups()
        end = next(j for j in range(i + 1, len(lines)) if lines[j].strip() == fence)  # an unclosed fence: an error
        words = rest.split()
        if words[:1] == ["run"]:
            options = dict(w.split("=", 1) for w in words[1:])
            yield page, i + 1, lang, options, "\n".join(lines[i + 1:end]) + "\n"
        i = end + 1


BLOCKS = [b for page in PAGES for b in runnable_blocks(page)]


def test_the_docs_have_runnable_examples_in_the_languages_the_runner_knows():
    assert len(BLOCKS) >= 6
    assert {b[2] for b in BLOCKS} <= {"python", "bash"}
    assert {b[0].name for b in BLOCKS} >= {"README.md", "sweeps.md", "scenario-format.md"}
    for page, line, _lang, options, _code in BLOCKS:
        assert set(options) <= {"exit", "timeout"}, f"{page.name}:{line}: unknown option in {options}"


def _environment(tmp_path: Path) -> dict:
    bin_dir = tmp_path / ".bin"
    bin_dir.mkdir()
    for name, command in (("surfctl", f'exec "{sys.executable}" -m surfctl "$@"'),
                          ("python", f'exec "{sys.executable}" "$@"')):
        (bin_dir / name).write_text(f"#!/bin/sh\n{command}\n")
        (bin_dir / name).chmod(0o755)
    return dict(os.environ, PYTHONPATH=str(Path(surfctl.__file__).resolve().parents[1]), MPLBACKEND="Agg",
                PATH=f"{bin_dir}{os.pathsep}{os.environ.get('PATH', '')}")


def check_output(text: str) -> None:
    """What a block prints is not mostly NaN, and a claims table in it has a claim that passes."""
    nans = len(_NAN.findall(text))
    numbers = len(_NUMBER.findall(text))
    assert nans * 2 <= numbers, f"{nans} NaN among {numbers} numbers:\n{text}"
    if re.search(r"\b(PASS|FAIL)\b", text):
        assert re.search(r"\bPASS\b", text), f"every claim fails:\n{text}"
    assert not re.search(r"\b0/\d+ runs passed", text), f"no run of the sweep passes:\n{text}"
    assert "Empty DataFrame" not in text, f"an empty table:\n{text}"


@pytest.mark.parametrize("page,line,lang,options,code", BLOCKS,
                         ids=[f"{b[0].name}:{b[1]}" for b in BLOCKS])
def test_the_example_runs(tmp_path, page, line, lang, options, code):
    script = tmp_path / ("example.py" if lang == "python" else "example.sh")
    script.write_text(code, encoding="utf-8")
    command = [sys.executable, str(script)] if lang == "python" else ["bash", "-e", "-o", "pipefail", str(script)]
    r = subprocess.run(command, cwd=tmp_path, env=_environment(tmp_path), capture_output=True, text=True,
                       timeout=float(options.get("timeout", 120)))
    where = f"{page.name}:{line}\n--- stdout\n{r.stdout}\n--- stderr\n{r.stderr}"
    assert r.returncode == int(options.get("exit", 0)), where
    check_output(r.stdout)


def test_the_output_check_refuses_nan_tables_and_all_failing_claims():
    with pytest.raises(AssertionError):
        check_output("task.desired_force  count mean std\n2.0  0.0  NaN  NaN\n3.0  0.0  NaN  NaN\n")
    with pytest.raises(AssertionError):
        check_output("task_complete  FAIL\nmax_normal_force  3.0  FAIL\n")
    check_output("task.desired_force  count mean std\n2.0  1.0  2.001  NaN\n3.0  1.0  2.999  NaN\n")
    with pytest.raises(AssertionError):
        check_output("6 variants: 6 ran, 0 refused, 0 crashed; 0/6 runs passed (0 %)\n")
    with pytest.raises(AssertionError):
        check_output("4 variants: 0 ran, 0 refused, 4 crashed; 0/0 runs passed\n")
    with pytest.raises(AssertionError):
        check_output("Empty DataFrame\nColumns: [count, unique, top, freq]\nIndex: []\n")
    check_output("max_normal_force  <= 3  2.18  PASS\ntask_complete  FAIL\n")
    check_output("2 variants: 2 ran, 0 refused, 0 crashed; 2/2 runs passed (100 %)\n")
