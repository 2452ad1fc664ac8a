"""Without the `sweep` extra (pandas, dask, distributed) single scenarios still run, and a sweep
says what to install. The missing packages are simulated: ``sys.modules[name] = None`` makes
``import name`` raise ImportError, as on an install without them."""
import os
import subprocess
import sys
from pathlib import Path

import pytest

import surfctl
from surfctl.cli.main import main
from surfctl.sweeps.run_sweep import SweepDependencyError, require_dependencies

_BLOCK = "import sys\nfor name in ('pandas', 'dask', 'distributed'):\n    sys.modules[name] = None\n"


@pytest.mark.parametrize("blocked,engine,named", [
    (("pandas",), "local", "needs pandas, which is not installed"),
    (("dask", "distributed"), "dask", "needs dask, distributed, which are not installed"),
])
def test_a_sweep_names_what_to_install(monkeypatch, blocked, engine, named):
    for name in blocked:
        monkeypatch.setitem(sys.modules, name, None)
    with pytest.raises(SweepDependencyError, match=named) as err:
        require_dependencies(engine)
    assert 'pip install "surfctl[sweep]"' in str(err.value)


def test_the_check_passes_when_the_packages_are_there():
    pytest.importorskip("pandas")
    pytest.importorskip("distributed")
    require_dependencies("dask")  # no exception: the test above can only fail for the missing ones


def test_the_cli_without_the_extra_runs_a_scenario_and_refuses_a_sweep(tmp_path):
    env = dict(os.environ, PYTHONPATH=str(Path(surfctl.__file__).resolve().parents[1]))
    run = _BLOCK + ("from surfctl.cli.main import main\n"
                    f"sys.exit(main(['run', 'paper', '--set', 'simulation.max_duration=1', '--out', {str(tmp_path)!r},"
                    " '--no-plots', '--no-progress', '--no-fail']))\n")
    r = subprocess.run([sys.executable, "-c", run], env=env, capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stdout + r.stderr
    assert (tmp_path / "summary.json").exists() and "pandas" not in r.stderr
    sweep = _BLOCK + "from surfctl.cli.main import main\nsys.exit(main(['sweep', 'paper', '--vary', 'task.delta=0.03']))\n"
    r = subprocess.run([sys.executable, "-c", sweep], env=env, capture_output=True, text=True, timeout=600,
                       cwd=tmp_path)
    assert r.returncode == 2, r.stdout + r.stderr
    assert "needs pandas" in r.stderr and 'pip install "surfctl[sweep]"' in r.stderr
    assert "Traceback" not in r.stderr


def test_in_process_the_cli_reports_the_missing_package(monkeypatch, capsys, tmp_path):
    monkeypatch.setitem(sys.modules, "distributed", None)
    code = main(["sweep", "paper", "--engine", "dask", "--vary", "task.delta=0.03", "--out", str(tmp_path)])
    assert code == 2 and "needs distributed" in capsys.readouterr().err
