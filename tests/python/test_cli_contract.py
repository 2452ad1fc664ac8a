"""The command line's contract (docs/cli.md), case by case in a subprocess: each easy mistake exits 2
with one line naming the argument, no traceback, and nothing written; an internal error exits 3 with
its traceback in a file; a run's folder is a valid `replay` input; `--out` is never written over
without `--force`.

Every mistake is refused before any simulation, so those cases cost an interpreter start each; the
few real runs are 0.2 s of simulated time without figures or replay."""
import json
import os
import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest

import surfctl
from surfctl.cli import main as cli_main

PYTHONPATH = str(Path(surfctl.__file__).resolve().parents[1])
QUICK = ("--max-duration", "0.2", "--no-plots", "--no-replay", "--no-progress")


def _surfctl(*args, cwd):
    env = dict(os.environ, PYTHONPATH=PYTHONPATH, MPLBACKEND="Agg")
    return subprocess.run([sys.executable, "-m", "surfctl", *args], cwd=cwd, env=env, capture_output=True,
                          text=True, timeout=600)


def _tree(root: Path):
    """Every path below root with its size and modification time: what "nothing written" compares."""
    return {str(p.relative_to(root)): (p.stat().st_size, p.stat().st_mtime_ns) for p in sorted(root.rglob("*"))}


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    """A finished short run (its claims fail: exit 1), the folder `surfctl replay` takes."""
    out = tmp_path_factory.mktemp("run") / "paper-run"
    r = _surfctl("run", "paper", "--out", str(out), *QUICK, cwd=out.parent)
    assert r.returncode == 1 and (out / "log.npz").is_file(), r.stdout + r.stderr
    return out


def _paper_with(key: str, value: str) -> str:
    text = surfctl.data_path("paper.toml").read_text(encoding="utf-8")
    lines = [f"{key} = {value}" if line.split("=")[0].strip() == key else line for line in text.splitlines()]
    assert lines != text.splitlines(), key
    return "\n".join(lines) + "\n"


# Set-ups of the working directory, by name: each writes the files a case needs into `d`.
def _setup(name: str, d: Path, run: Path) -> None:
    if name == "afile":
        (d / "afile").write_text("not a directory\n")
    elif name == "paper_folder":
        (d / "paper").mkdir()
    elif name == "csv":
        (d / "log.csv").write_text("t,q_1\n0,0\n")
    elif name == "toml":
        (d / "mine.toml").write_text(surfctl.data_path("paper.toml").read_text(encoding="utf-8"))
    elif name == "fake_npz":
        (d / "log.npz").write_text("these are not arrays\n")
    elif name == "foreign_npz":
        np.savez(d / "other.npz", x=np.arange(3))
    elif name == "empty_folder":
        (d / "empty").mkdir()
    elif name == "binary":
        (d / "bin.toml").write_bytes(bytes(range(256)))
    elif name == "bad_toml":
        (d / "bad.toml").write_text("not = [valid\n")
    elif name == "ur10":
        (d / "ur10.toml").write_text(_paper_with("urdf", '"ur10"'))
    elif name == "old_run":
        (d / "old").mkdir()
        (d / "old" / "summary.json").write_text(json.dumps({"passed": True}))
    elif name == "run_copy":
        (d / "r").mkdir()
        for f in ("log.npz", "scenario.json"):
            (d / "r" / f).write_bytes((run / f).read_bytes())


# (id, set-up, arguments, words the one-line message must hold)
MISTAKES = [
    ("run-out-is-a-file", "afile", ["run", "paper", "--out", "afile", *QUICK], ["--out 'afile'", "existing file"]),
    ("run-out-below-a-file", "afile", ["run", "paper", "--out", "afile/sub", *QUICK], ["--out 'afile/sub'", "is a file"]),
    ("run-out-holds-a-run", "old_run", ["run", "paper", "--out", "old", *QUICK], ["--out 'old'", "summary.json", "--force"]),
    ("run-a-directory", "paper_folder", ["run", "./paper", *QUICK], ["scenario: got './paper'", "directory"]),
    ("check-a-directory", "empty_folder", ["check", "empty"], ["scenario: got 'empty'", "directory"]),
    ("run-missing-file", None, ["run", "mine.toml", *QUICK], ["scenario: got 'mine.toml': no such file"]),
    ("run-unknown-name", None, ["run", "papr", *QUICK], ["scenario: got 'papr'", "no shipped scenario", "paper"]),
    ("run-binary-file", "binary", ["run", "bin.toml", *QUICK], ["scenario: got 'bin.toml'", "not a text file"]),
    ("run-invalid-toml", "bad_toml", ["run", "bad.toml", *QUICK], ["(toml)", "not valid TOML"]),
    ("run-a-csv-as-scenario", "csv", ["run", "log.csv", *QUICK], ["(toml)"]),
    ("run-unknown-set-key", None, ["run", "paper", "--set", "task.desired_forc=3", *QUICK],
     ["task.desired_forc", "unknown key"]),
    ("run-set-wrong-type", None, ["run", "paper", "--set", "task.delta=x", *QUICK], ["task.delta", "expected a number"]),
    ("run-set-out-of-range", None, ["run", "paper", "--set", "task.desired_force=-1", *QUICK],
     ["task.desired_force: got -1"]),
    ("run-set-malformed", None, ["run", "paper", "--set", "task.desired_force", *QUICK], ["--set", "KEY=VALUE"]),
    ("run-set-bad-toml-value", None, ["run", "paper", "--set", "task.target=[1,", *QUICK], ["task.target", "not a TOML value"]),
    ("run-negative-duration", None, ["run", "paper", "--max-duration", "-1"], ["--max-duration", "> 0"]),
    ("run-duration-not-a-number", None, ["run", "paper", "--max-duration", "soon"], ["--max-duration", "'soon'"]),
    ("run-bad-plant", None, ["run", "paper", "--plant", "rigid"], ["--plant", "invalid choice"]),
    ("run-missing-urdf", "ur10", ["run", "ur10.toml", *QUICK], ["robot.urdf", "does not exist", "'pa10'"]),
    ("replay-a-csv", "csv", ["replay", "log.csv"], ["replay 'log.csv'", "CSV", "not a log.npz"]),
    ("replay-a-scenario", "toml", ["replay", "mine.toml"], ["replay 'mine.toml'", "scenario file"]),
    ("replay-not-an-npz", "fake_npz", ["replay", "log.npz"], ["replay 'log.npz'", "not an .npz archive"]),
    ("replay-another-npz", "foreign_npz", ["replay", "other.npz"], ["replay 'other.npz'", "not a surfctl log"]),
    ("replay-missing", None, ["replay", "gone.npz"], ["replay 'gone.npz'", "no such file"]),
    ("replay-folder-without-log", "empty_folder", ["replay", "empty"], ["replay 'empty'", "without a log.npz"]),
    ("replay-out-not-html", "run_copy", ["replay", "r", "--out", "r/replay.txt"], ["--out 'r/replay.txt'", ".html"]),
    ("replay-zero-rate", "run_copy", ["replay", "r", "--rate", "0"], ["--rate", "> 0"]),
    ("sweep-unknown-key", None, ["sweep", "paper", "--vary", "task.desired_forc=2,3", "--out", "sw"],
     ["vary task.desired_forc=2", "unknown key", "before any run"]),
    ("sweep-not-numbers", None, ["sweep", "paper", "--vary", "task.delta=x,y", "--out", "sw"],
     ['vary task.delta="x"', "expected a number"]),
    ("sweep-out-of-range", None, ["sweep", "paper", "--vary", "controller.k1=20,0", "--out", "sw"],
     ["vary controller.k1=0", "controller.k1: got 0"]),
    ("sweep-unknown-set-key", None, ["sweep", "paper", "--vary", "task.desired_force=2", "--set",
                                     "task.desired_forc=3", "--out", "sw"], ["task.desired_forc", "unknown key"]),
    ("sweep-empty-grid", None, ["sweep", "paper", "--vary", "task.desired_force=", "--out", "sw"],
     ["--vary", "KEY=V1,V2"]),
    ("sweep-too-many-integer-draws", None, ["sweep", "paper", "--sample", "plant.substeps=1:8", "--samples", "9",
                                            "--out", "sw"], ["--samples 9", "only 8 distinct"]),
    ("sweep-samples-without-sample", None, ["sweep", "paper", "--samples", "3", "--out", "sw"], ["--sample KEY=LO:HI"]),
    ("sweep-zero-workers", None, ["sweep", "paper", "--vary", "task.desired_force=2", "--workers", "0"],
     ["--workers", "integer >= 1"]),
    ("sweep-negative-samples", None, ["sweep", "paper", "--samples", "-1"], ["--samples", "integer >= 0"]),
    ("sweep-out-is-a-file", "afile", ["sweep", "paper", "--vary", "task.desired_force=2", "--out", "afile"],
     ["'afile'", "existing file"]),
    ("sweep-out-holds-a-run", "old_run", ["sweep", "paper", "--vary", "task.desired_force=2", "--out", "old"],
     ["--out 'old'", "results of a run"]),
    ("sweep-no-scheduler-there", None, ["sweep", "paper", "--vary", "task.desired_force=2", "--scheduler",
                                        "tcp://127.0.0.1:9", "--out", "sw"], ["--scheduler 'tcp://127.0.0.1:9'", "cannot connect"]),
    ("sweep-malformed-scheduler", None, ["sweep", "paper", "--vary", "task.desired_force=2", "--scheduler",
                                         "somewhere", "--out", "sw"], ["--scheduler 'somewhere'", "tcp://HOST:PORT"]),
    ("model-unknown-name", None, ["model", "ur10"], ["model: got 'ur10'", "pa10", "ur10_robot.urdf"]),
    ("model-missing-urdf", None, ["model", "arm.urdf", "base", "tool"], ["model 'arm.urdf'", "does not exist"]),
    ("unknown-command", None, ["frobnicate"], ["invalid choice", "frobnicate"]),
    ("no-command", None, [], ["required", "command"]),
]


@pytest.mark.parametrize("setup,args,words", [m[1:] for m in MISTAKES], ids=[m[0] for m in MISTAKES])
def test_a_mistake_exits_2_naming_the_argument_and_writes_nothing(tmp_path, run_dir, setup, args, words):
    if setup:
        _setup(setup, tmp_path, run_dir)
    before = _tree(tmp_path)
    r = _surfctl(*args, cwd=tmp_path)
    assert r.returncode == 2, r.stdout + r.stderr
    assert "Traceback" not in r.stderr and "Traceback" not in r.stdout
    message = [line for line in r.stderr.splitlines() if line.startswith(("surfctl: error:", "surfctl ", "usage:"))]
    assert message, r.stderr
    for w in words:
        assert w in r.stderr, (w, r.stderr)
    assert "(file):" not in r.stderr
    assert _tree(tmp_path) == before  # nothing written: no output folder, no sweep.json, no replay


def test_a_shipped_name_wins_over_a_folder_of_the_same_name(tmp_path):
    (tmp_path / "paper").mkdir()
    r = _surfctl("check", "paper", cwd=tmp_path)
    assert r.returncode == 0 and "scenario OK" in r.stdout, r.stderr


def test_replay_takes_a_runs_folder(run_dir):
    r = _surfctl("replay", str(run_dir), "--rate", "10", cwd=run_dir.parent)
    assert r.returncode == 0, r.stdout + r.stderr
    assert (run_dir / "replay.html").stat().st_size > 1000 and "replay: " in r.stdout
    r = _surfctl("replay", str(run_dir / "log.npz"), "--rate", "10", "--out", "pages/new/paper.html", cwd=run_dir.parent)
    assert r.returncode == 0 and (run_dir.parent / "pages" / "new" / "paper.html").is_file(), r.stdout + r.stderr


def test_a_second_run_into_the_same_out_is_refused_unless_forced(run_dir):
    before = _tree(run_dir)
    r = _surfctl("run", "paper", "--out", str(run_dir), *QUICK, cwd=run_dir.parent)
    assert r.returncode == 2 and "--force" in r.stderr and "Traceback" not in r.stderr
    assert "set-up" not in r.stdout  # refused before the simulation was built
    assert {k: v for k, v in _tree(run_dir).items() if k != "replay.html"} == {
        k: v for k, v in before.items() if k != "replay.html"}
    r = _surfctl("run", "paper", "--out", str(run_dir), *QUICK, "--force", "--no-fail", cwd=run_dir.parent)
    assert r.returncode == 0, r.stdout + r.stderr
    assert json.loads((run_dir / "summary.json").read_text())["sim_time"] == pytest.approx(0.2)


def test_a_sweep_whose_variants_are_refused_at_set_up_exits_1_and_names_only_what_it_wrote(tmp_path):
    r = _surfctl("sweep", "paper", "--vary", "faults.plant.stiffness_scale=1e6", "--set",
                 "simulation.max_duration=0.2", "--out", "sw", "--no-plots", "--no-progress", cwd=tmp_path)
    assert r.returncode == 1, r.stdout + r.stderr
    assert "1 variants: 0 ran, 1 refused" in r.stdout and "omega*h" in r.stdout
    assert r.stdout.rstrip().splitlines()[-1] == f"wrote {Path('sw') / 'results.csv'}"
    assert not list((tmp_path / "sw" / "runs").glob("*/summary.json"))
    r = _surfctl("sweep", "paper", "--vary", "faults.plant.stiffness_scale=1e6", "--set",
                 "simulation.max_duration=0.2", "--out", "sw", "--no-plots", "--no-fail", cwd=tmp_path)
    assert r.returncode == 0 and "0 to run" in r.stderr, r.stderr


def test_an_internal_error_exits_3_with_the_traceback_in_a_file(tmp_path, monkeypatch, capsys):
    def broken(*_args, **_kwargs):
        raise RuntimeError("a bug for the test")

    monkeypatch.setattr(cli_main, "_model_summary", broken)
    assert cli_main.main(["model"]) == 3
    err = capsys.readouterr().err
    assert "Traceback" not in err and "internal error: RuntimeError: a bug for the test" in err
    path = Path(err.split("the traceback is in ")[1].split(" (exit 3)")[0])
    assert path.read_text().startswith("surfctl model\n") and "Traceback" in path.read_text()
    assert "a bug for the test" in path.read_text()
    path.unlink()


def test_an_internal_error_of_a_run_leaves_its_traceback_in_the_output_folder(tmp_path, monkeypatch, capsys):
    from surfctl.run import simulation

    def broken(self, *args, **kwargs):
        raise RuntimeError("the loop broke")

    monkeypatch.setattr(simulation.Simulation, "run", broken)
    out = tmp_path / "out"
    assert cli_main.main(["run", "paper", "--out", str(out), *QUICK]) == 3
    err = capsys.readouterr().err
    assert "Traceback" not in err and str(out / "surfctl-error.txt") in err
    assert "the loop broke" in (out / "surfctl-error.txt").read_text()


def test_the_api_takes_overrides_as_a_mapping_or_pairs(tmp_path):
    by_map = surfctl.load_scenario("paper", overrides={"task.desired_force": 2.5, "surface.stiffness": 120.0})
    by_pairs = surfctl.load_scenario("paper", overrides=[("task.desired_force", 2.5), ("surface.stiffness", 120.0)])
    assert by_map == by_pairs and by_map.task.desired_force == 2.5
    text = surfctl.data_path("paper.toml").read_text(encoding="utf-8")
    assert surfctl.parse_scenario(text, overrides={"task.desired_force": 2.5}).task.desired_force == 2.5
    with pytest.raises(TypeError, match="overrides: got the string"):
        surfctl.load_scenario("paper", overrides="task.desired_force=2.5")
    with pytest.raises(TypeError, match="expected a .dotted key, value. pair"):
        surfctl.load_scenario("paper", overrides=[("task.desired_force", 2.5, 3)])


def test_a_sweep_refuses_a_bad_grid_through_the_api_before_writing(tmp_path):
    pytest.importorskip("pandas")
    with pytest.raises(ValueError, match=r"vary task.desired_forc=2.*unknown key"):
        surfctl.sweep("paper", vary={"task.desired_forc": [2, 3]}, out=tmp_path / "sw", progress=False)
    assert not (tmp_path / "sw").exists()


def test_the_model_table_keeps_long_joint_names_apart(tmp_path):
    from surfctl.native.models import example_robot_urdfs

    panda = [p for p in example_robot_urdfs("panda.urdf") if p.name == "panda.urdf"]
    if not panda:
        pytest.skip("example-robot-data (the test extra) is not installed")
    r = _surfctl("model", str(panda[0]), "panda_link0", "panda_hand", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    rows = [line for line in r.stdout.splitlines() if line.startswith("panda_joint")]
    assert len(rows) == 7 and all(line.split()[1] == "revolute" for line in rows)


def test_a_log_npz_is_recognized_by_its_content(run_dir, tmp_path):
    from surfctl.run.log import log_file

    assert log_file(run_dir) == run_dir / "log.npz"
    renamed = tmp_path / "saved.bin"
    renamed.write_bytes((run_dir / "log.npz").read_bytes())
    assert log_file(renamed) == renamed
    assert zipfile.is_zipfile(renamed)


def test_summary_judges_a_saved_run_again(run_dir, tmp_path):
    """`surfctl summary RUN` prints the claims table the run printed, with the same exit code."""
    r = _surfctl("summary", str(run_dir), cwd=tmp_path)
    assert r.returncode == 1, r.stdout + r.stderr  # the short run's claims fail, as the run's did
    assert "Traceback" not in r.stderr
    saved = json.loads((run_dir / "summary.json").read_text())
    for claim in saved["claims"]:
        assert any(line.startswith(claim["name"]) and claim["status"].upper().replace("N/A", "n/a") in line
                   for line in r.stdout.splitlines()), claim["name"]
    assert "NOT PASSED" in r.stdout and "note: summary.json" not in r.stdout
    assert _surfctl("summary", str(run_dir), "--no-fail", cwd=tmp_path).returncode == 0
    empty = tmp_path / "empty"
    empty.mkdir()
    bad = _surfctl("summary", str(empty), cwd=tmp_path)
    assert bad.returncode == 2 and "without a log.npz" in bad.stderr and "Traceback" not in bad.stderr
