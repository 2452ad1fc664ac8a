"""Sweeps (docs/sweeps.md): a 2 x 2 x 2 grid with one value the set-up refuses gives
the same rows on the local engine and on a 2-worker Dask LocalCluster; a second run into the
same directory resumes; a row equals `surfctl run ... --set ...` of its variant bit for bit;
a worker killed mid-run becomes a crashed row and the sweep finishes.

The runs are the paper scenario cut to 7 s of simulated time (approach, contact at about 2.4 s,
and the 4 s stabilization; not the path), so that the varied force and stiffness matter and the
whole file costs about 15 runs of 2 s."""
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

pd = pytest.importorskip("pandas")  # the `test` extra installs it; see test_sweep_dependencies.py without
pytest.importorskip("distributed")

import surfctl  # noqa: E402
from surfctl.sweeps.results import WALL_CLOCK_COLUMNS, read_csv  # noqa: E402
from surfctl.sweeps.variants import make_variants  # noqa: E402

SHORT = {"simulation.max_duration": 7.0}
# A stiffness scale of 1e6 reads (a number > 0) but the set-up refuses it: the ODE sub-step cannot resolve
# that contact. (A value the reader refuses, such as controller.k1 = 0, refuses the whole sweep up front.)
SCALE = "faults.plant.stiffness_scale"
GRID = {"task.desired_force": [2, 3], "surface.stiffness": [100.0, 150.0], SCALE: [1.0, 1e6]}
REFUSED = "omega*h"
WALL_SUMMARY_KEYS = ("wall_time", "realtime_factor", "controller_step_us_median")


def _deterministic(df):
    return df.drop(columns=list(WALL_CLOCK_COLUMNS))


def _sweep(out, **kw):
    args = dict(vary=GRID, overrides=SHORT, workers=2, out=out, progress=False, report=False, plot=False)
    args.update(kw)
    return surfctl.sweep("paper", **args)


@pytest.fixture(scope="module")
def local_sweep(tmp_path_factory):
    out = tmp_path_factory.mktemp("local")
    return out, _sweep(out, engine="local", plot=True, report=True)


@pytest.fixture(scope="module")
def dask_sweep(tmp_path_factory):
    out = tmp_path_factory.mktemp("dask")
    return out, _sweep(out, engine="dask")


def test_the_grid_has_a_row_per_variant_with_the_refusals_named(local_sweep):
    out, df = local_sweep
    assert len(df) == 8 and list(df.columns[:4]) == ["id", "task.desired_force", "surface.stiffness", SCALE]
    refused = df[df[SCALE] == 1e6]
    assert (refused["status"] == "refused").all() and len(refused) == 4
    assert refused["error"].str.contains("surface.stiffness: got", regex=False).all()
    assert refused["error"].str.contains(REFUSED, regex=False).all()
    ran = df[df[SCALE] == 1.0]
    assert (ran["status"] == "ran").all() and ran["error"].isna().all()
    # 7 s: contact and the stabilization at each variant's F_d; the path is not reached (its claims fail)
    assert (ran["claim.contact_step"] == "pass").all() and (ran["claim.stabilize_force_mean"] == "pass").all()
    assert (ran["claim.track_force_mean"] == "fail").all() and (~ran["passed"].astype(bool)).all()
    assert ran["stabilize_force_mean"].to_numpy() == pytest.approx(ran["task.desired_force"].to_numpy(), rel=0.05)
    assert ran["sim_time"].to_numpy() == pytest.approx([7.0] * 4)
    assert ran["stabilize_force_mean"].nunique() == 4  # force and stiffness both change the run
    assert (out / "sweep.png").stat().st_size > 10_000 and (out / "results.csv").exists()
    for vid in df["id"]:
        assert (out / "runs" / vid / "row.json").exists()
        assert (out / "runs" / vid / "summary.json").exists() == (vid in set(ran["id"]))


def test_results_csv_reads_back_exactly(local_sweep):
    out, df = local_sweep
    back = read_csv(out / "results.csv")
    assert list(back.columns) == list(df.columns) and len(back) == len(df)
    for col in df.columns:  # exactly the same values; an empty cell is NaN on one side, None on the other
        for a, b in zip(back[col], df[col]):
            assert (pd.isna(a) and pd.isna(b)) or a == b, (col, a, b)


def test_both_engines_give_identical_rows(local_sweep, dask_sweep):
    a, b = _deterministic(local_sweep[1]), _deterministic(dask_sweep[1])
    pd.testing.assert_frame_equal(a, b, check_exact=True)
    summaries = [json.loads((out / "runs" / vid / "summary.json").read_text())
                 for out in (local_sweep[0], dask_sweep[0]) for vid in local_sweep[1]["id"][:1]]
    for s in summaries:
        for k in WALL_SUMMARY_KEYS:
            s.pop(k)
    assert summaries[0] == summaries[1]


def test_a_row_equals_a_single_run_of_its_variant(local_sweep, tmp_path):
    out, df = local_sweep
    variant = next(v for v in make_variants(fixed=list(SHORT.items()), vary=list(GRID.items()))
                   if dict(v.varied) == {"task.desired_force": 3, "surface.stiffness": 150.0, SCALE: 1.0})
    env = dict(os.environ, PYTHONPATH=str(Path(surfctl.__file__).resolve().parents[1]))
    r = subprocess.run([sys.executable, "-m", "surfctl", "run", "paper", *variant.set_arguments(), "--out",
                        str(tmp_path / "single"), "--no-plots", "--no-progress", "--no-fail"],
                       env=env, capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stdout + r.stderr
    single = json.loads((tmp_path / "single" / "summary.json").read_text())
    swept = json.loads((out / "runs" / variant.id / "summary.json").read_text())
    for k in WALL_SUMMARY_KEYS:
        assert single.pop(k) is not None and k in swept
        swept.pop(k)
    assert single == swept
    row = df.set_index("id").loc[variant.id]
    for key, value in single.items():
        if key == "claims":
            assert {c["name"]: c["status"] for c in value} == {c["name"]: row[f"claim.{c['name']}"] for c in value}
        elif key in ("body_model", "moves"):  # summary.json only; each move's claim has its column
            continue
        elif value is None:
            assert pd.isna(row[key]), key
        else:
            assert row[key] == value, key  # exact: the same floats


def test_a_second_run_resumes_and_leaves_done_rows_unchanged(local_sweep, tmp_path):
    src, df = local_sweep
    out = tmp_path / "resumed"
    # The first sweep's directory, less two variants' rows: as if it had been stopped before them.
    subprocess.run(["cp", "-r", str(src), str(out)], check=True)
    ran_id, refused_id = df[df.status == "ran"]["id"].iloc[1], df[df.status == "refused"]["id"].iloc[0]
    for vid in (ran_id, refused_id):
        (out / "runs" / vid / "row.json").unlink()
    before = {vid: (out / "runs" / vid / "row.json").stat().st_mtime_ns for vid in df["id"] if vid not in
              (ran_id, refused_id)}
    again = _sweep(out, engine="local", workers=1)
    pd.testing.assert_frame_equal(_deterministic(again), _deterministic(df), check_exact=True)
    kept = again[~again["id"].isin([ran_id, refused_id])].reset_index(drop=True)
    pd.testing.assert_frame_equal(kept, df[~df["id"].isin([ran_id, refused_id])].reset_index(drop=True))
    assert {vid: (out / "runs" / vid / "row.json").stat().st_mtime_ns for vid in before} == before
    # A grown grid runs only the new variants; the old rows come back as they were.
    grown = _sweep(out, engine="local", vary=dict(GRID, **{"task.desired_force": [2, 3, 4]}))
    assert len(grown) == 12 and {vid: (out / "runs" / vid / "row.json").stat().st_mtime_ns for vid in before} == before
    pd.testing.assert_frame_equal(grown[grown["id"].isin(df["id"])].reset_index(drop=True), again)


def test_another_scenario_in_the_same_directory_is_refused(local_sweep, tmp_path, paper_toml_with):
    out = tmp_path / "other"
    subprocess.run(["cp", "-r", str(local_sweep[0]), str(out)], check=True)
    other = tmp_path / "stiffer.toml"
    other.write_text(paper_toml_with("stiffness", "120.0"))
    with pytest.raises(ValueError, match="holds a sweep of another scenario"):
        surfctl.sweep(str(other), vary={"task.desired_force": [2]}, out=out, progress=False, report=False)


@pytest.mark.parametrize("engine", ["local", "dask"])
def test_a_worker_killed_mid_run_is_a_crashed_row_and_the_sweep_finishes(tmp_path, engine, local_sweep):
    vary = {SCALE: [1.0, 1e6]}
    victim = make_variants(fixed=list(SHORT.items()), vary=list(vary.items()))[0]
    df = surfctl.sweep("paper", vary=vary, overrides=SHORT, workers=2, engine=engine, out=tmp_path / "k",
                       progress=False, report=False, plot=False, _kill=(victim.id, 200))
    assert df["status"].tolist() == ["crashed", "refused"]
    assert "died while running this variant" in df["error"][0]
    assert ("SIGKILL" if engine == "local" else "KilledWorker") in df["error"][0]
    assert pd.isna(df["sim_time"][0]) and not df["passed"][0]
    # A crash is not done: the same sweep again runs it (now without the kill) and it completes.
    again = surfctl.sweep("paper", vary=vary, overrides=SHORT, workers=2, engine="local", out=tmp_path / "k",
                          progress=False, report=False, plot=False)
    assert again["status"].tolist() == ["ran", "refused"]
    assert again["min_joint_limit_margin"][0] == local_sweep[1].set_index("id").loc[
        make_variants(fixed=list(SHORT.items()), vary=list(GRID.items()))[0].id, "min_joint_limit_margin"]


def test_the_cli_sweep_writes_the_table_and_the_report(tmp_path, capsys):
    from surfctl.cli.main import main

    code = main(["sweep", "paper", "--vary", f"{SCALE}=1.0,1e6", "--set", "simulation.max_duration=7",
                 "--workers", "2", "--out", str(tmp_path / "cli"), "--no-plots", "--keep-logs"])
    captured = capsys.readouterr()
    assert code == 1, captured.err  # a variant failed its claims, another was refused
    assert "2 of 2 variant(s) did not run and pass" in captured.err
    table = read_csv(tmp_path / "cli" / "results.csv")
    ran_id = table[table.status == "ran"]["id"].iloc[0]
    log = surfctl.Log.from_npz(tmp_path / "cli" / "runs" / ran_id / "log.npz")
    assert len(log) == 2800 and log.meta["scenario"] == "paper"
    assert "2 variants: 1 ran, 1 refused, 0 crashed; 0/1 runs passed" in captured.out
    assert "stabilize_force_mean" in captured.out and REFUSED in captured.out
    assert captured.out.rstrip().splitlines()[-1] == (
        f"wrote {tmp_path / 'cli' / 'results.csv'}, runs/<id>/summary.json (1 of 2 variants), runs/<id>/log.npz (1)")
    assert "\r" not in captured.err and "run 1/2" in captured.err  # not a terminal: plain lines
    assert main(["sweep", "paper", "--vary", f"{SCALE}=1.0,1e6", "--set", "simulation.max_duration=7",
                 "--out", str(tmp_path / "cli"), "--no-plots", "--no-fail"]) == 0  # resumed: nothing ran
    assert "0 to run" in capsys.readouterr().err


def test_the_header_counts_the_workers_of_a_running_cluster(tmp_path, capsys):
    import logging

    from distributed import LocalCluster

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=None,
                      silence_logs=logging.ERROR) as cluster:
        df = surfctl.sweep("paper", vary={"task.desired_force": [2]}, overrides={"simulation.max_duration": 0.1},
                           scheduler=cluster.scheduler_address, engine="dask", out=tmp_path / "d", plot=False,
                           report=False)
    assert df["status"].tolist() == ["ran"]
    assert f"on dask with 2 worker(s) at {cluster.scheduler_address}" in capsys.readouterr().err  # not --workers' 1
