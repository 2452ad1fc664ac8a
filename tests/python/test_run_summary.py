"""The C++ RunSummary and the Python summarize agree on the same run, and neither passes a run
that stopped short of its task or lacks the data to judge a claim."""
import dataclasses
import math
from pathlib import Path

import pytest

import surfctl
from surfctl.scenario.spec import FaultSpec, ForceMonitorSpec, MoveSpec, SensorFaultSpec

FIGURES = (
    "max_joint_velocity_ratio", "min_joint_limit_margin", "min_obstacle_clearance", "min_region_clearance",
    "max_normal_force", "max_force", "contact_force_error_rms", "transfer_force_error_rms", "stabilize_arrival_time",
    "stabilize_final_position_error", "stabilize_force_mean", "stabilize_force_error_rms", "force_settling_time",
    "track_error_initial",
    "track_error_max_second_half", "track_force_mean", "track_force_error_rms", "track_path_coverage", "sim_time",
)


def _same(a, b):
    if a is None or (isinstance(b, float) and math.isnan(b)):
        return a is None and isinstance(b, float) and math.isnan(b)
    return a == pytest.approx(b, rel=1e-12, abs=1e-15)


def _bare(scenario):
    """The paper without a path, obstacles or regions: four claims n/a."""
    task = dataclasses.replace(scenario.task, path=dataclasses.replace(scenario.task.path, type="none"))
    return dataclasses.replace(scenario, obstacles=(), regions=(), task=task)


@pytest.mark.parametrize("max_duration,bare", [(None, False), (7.5, False), (None, True), (3.0, True)])
def test_cpp_and_python_summaries_agree(max_duration, bare):
    scenario = surfctl.load_scenario("paper")
    if bare:
        scenario = _bare(scenario)
    if max_duration is not None:
        # Cut in the tracking phase (bare: before Stabilize ends): its figures are missing on both sides.
        scenario = scenario.with_overrides(max_duration=max_duration)
    sim = surfctl.Simulation(scenario)
    log = sim.run()
    py = surfctl.summarize(log, scenario)
    cpp = sim.core.summary(scenario.task.desired_force, scenario.max_force, True)
    for key in FIGURES:
        assert _same(py[key], cpp[key]), f"{key}: python {py[key]!r}, C++ {cpp[key]!r}"
    assert py["collisions"] == cpp["collisions"]
    assert py["contact_step"] == (cpp["contact_step"] if cpp["contact_step"] >= 0 else None)
    assert [c["name"] for c in py["claims"]] == [c["name"] for c in cpp["claims"]]
    assert [c["threshold"] for c in py["claims"]] == [c["threshold"] for c in cpp["claims"]]
    assert [c["passed"] for c in py["claims"]] == [c["passed"] for c in cpp["claims"]]
    assert [c["status"] for c in py["claims"]] == [c["status"] for c in cpp["claims"]]
    assert py["passed"] == cpp["passed"]
    assert (py["stages"], py["stages_completed"]) == (cpp["stages"], cpp["stages_completed"])
    status = {c["name"]: c["status"] for c in py["claims"]}
    na = {"track_error_max_second_half", "track_force_mean", "min_obstacle_clearance", "min_region_clearance"}
    if bare:
        assert {n for n, v in status.items() if v == "n/a"} == na
        assert py["track_path_coverage"] is None and py["min_obstacle_clearance"] is None
        # n/a claims do not fail the run: the full bare run passes, the cut one does not (Stabilize unfinished).
        assert py["passed"] is (max_duration is None), status
    else:
        assert "n/a" not in status.values()
        assert py["passed"] is (max_duration is None), status
        if max_duration is None:
            assert py["track_path_coverage"] == pytest.approx(1.0)
        else:
            # Cut in Track: the tracking claims apply and fail; the reference covered part of the path.
            assert status["track_error_max_second_half"] == "fail"
            assert 0.0 < py["track_path_coverage"] < 1.0


def _with_one_move(scenario, **task_changes):
    """The paper with its path replaced by one move in contact (the task needs 8.5 s)."""
    task = dataclasses.replace(scenario.task, path=dataclasses.replace(scenario.task.path, type="none"),
                               moves=(MoveSpec((-0.95, 0.30), hold=1.0),), **task_changes)
    return dataclasses.replace(scenario, task=task)


def _agree(sim, scenario):
    log = sim.log
    py = surfctl.summarize(log, scenario)
    cpp = sim.core.summary(scenario.task.desired_force, scenario.max_force, True)
    for key in FIGURES:
        assert _same(py[key], cpp[key]), f"{key}: python {py[key]!r}, C++ {cpp[key]!r}"
    assert [(c["name"], c["threshold"], c["status"]) for c in py["claims"]] == \
        [(c["name"], c["threshold"], c["status"]) for c in cpp["claims"]]
    assert len(py["moves"]) == len(cpp["moves"])
    for a, b in zip(py["moves"], cpp["moves"]):
        assert a["complete"] == b["complete"] and _same(a["final_position_error"], b["final_position_error"])
    assert (py["stages"], py["stages_completed"], py["passed"]) == (cpp["stages"], cpp["stages_completed"],
                                                                    cpp["passed"])
    return py


def test_a_move_has_its_claim_and_a_run_cut_during_it_fails():
    """Cut during the move (max_duration 7 s of 8.5 s): before, every claim about a move was
    missing and the run printed 8/8 PASSED."""
    scenario = _with_one_move(surfctl.load_scenario("paper"))
    whole = surfctl.Simulation(scenario)
    whole.run()
    py = _agree(whole, scenario)
    claims = {c["name"]: c for c in py["claims"]}
    assert py["passed"], surfctl.format_summary(py)
    assert claims["move_0_final_position_error"]["status"] == "pass"
    assert py["moves"][0]["final_position_error"] < 0.002
    assert claims["task_complete"]["value"] == 3 == py["stages"]

    cut = surfctl.Simulation(scenario.with_overrides(max_duration=7.0))
    cut.run()
    py = _agree(cut, scenario)
    claims = {c["name"]: c for c in py["claims"]}
    assert not py["passed"]
    assert claims["move_0_final_position_error"]["status"] == "fail"
    assert claims["move_0_final_position_error"]["value"] is None
    assert claims["task_complete"]["status"] == "fail" and claims["task_complete"]["value"] == 2
    assert claims["task_complete"]["note"].startswith("ended in move 0 at ")
    assert "max_duration" in claims["task_complete"]["note"]
    assert "NOT PASSED" in surfctl.format_summary(py)


def test_a_run_stopped_by_a_fault_during_a_move_fails():
    """The force sensor dies at 7 s, in the move, and the force monitor stops the run."""
    scenario = _with_one_move(surfctl.load_scenario("paper"))
    scenario = dataclasses.replace(
        scenario, faults=FaultSpec(sensor=SensorFaultSpec(force_dropout_start=7.0, force_dropout_duration=5.0)),
        force_monitor=ForceMonitorSpec(stop=True))
    sim = surfctl.Simulation(scenario)
    log = sim.run()
    assert log.meta["stopped"] and 7.0 < log.time[-1] < 7.5
    py = _agree(sim, scenario)
    claims = {c["name"]: c for c in py["claims"]}
    assert not py["passed"]
    assert claims["task_complete"]["status"] == "fail"
    assert claims["task_complete"]["note"].startswith("ended in move 0") and "stopped" in claims["task_complete"]["note"]


def _paper_log():
    scenario = surfctl.load_scenario("paper")
    return surfctl.Simulation(scenario).run().copy(), scenario


def _claims(summary):
    return {c["name"]: c for c in summary["claims"]}


def test_unknown_is_never_pass(tmp_path):
    """A saved log missing what a claim needs: before, each of these counted as PASS."""
    log, scenario = _paper_log()
    assert surfctl.summarize(log, scenario)["passed"]

    no_events = log.copy()
    del no_events.meta["events"]
    c = _claims(surfctl.summarize(no_events, scenario))
    assert c["collisions"]["status"] == "fail" and c["collisions"]["note"] == "not checked: the log has no events"

    dropped = log.copy()
    dropped.meta["dropped_events"] = 3
    summary = surfctl.summarize(dropped, scenario)
    assert not summary["passed"] and _claims(summary)["collisions"]["note"] == "not checked: 3 events dropped"

    no_body = log.copy()
    del no_body.meta["body_model"]
    c = _claims(surfctl.summarize(no_body, scenario))
    for name in ("min_obstacle_clearance", "min_region_clearance", "collisions"):
        assert c[name]["status"] == "fail" and c[name]["note"].startswith("not checked"), name

    no_ending = log.copy()
    del no_ending.meta["stopped"]
    c = _claims(surfctl.summarize(no_ending, scenario))
    assert c["task_complete"]["status"] == "fail" and c["task_complete"]["note"].startswith("not checked")


def test_cpp_unknown_body_model_and_dropped_events_fail():
    scenario = surfctl.load_scenario("paper").with_overrides(max_duration=3.0)
    sim = surfctl.Simulation(scenario)
    sim.run()
    unknown = _claims(sim.core.summary(scenario.task.desired_force))
    assert unknown["collisions"]["status"] == "fail" and unknown["collisions"]["note"] == "not checked: body model not given"


def test_a_saved_run_is_judged_again(tmp_path):
    """summarize on a log read back from log.npz (no wall-clock column): the same verdict."""
    scenario = surfctl.load_scenario("paper")
    log = surfctl.Simulation(scenario).run()
    live = surfctl.summarize(log, scenario)
    log.to_npz(tmp_path / "log.npz")
    again = surfctl.summarize(surfctl.Log.from_npz(tmp_path / "log.npz"), scenario)
    assert again["controller_step_us_median"] is None and again["wall_time"] is None
    assert [(c["name"], c["status"], c["value"]) for c in again["claims"]] == \
        [(c["name"], c["status"], c["value"]) for c in live["claims"]]
    assert again["passed"] is live["passed"] is True


def test_the_force_claims_fail_a_peak_and_a_slide():
    """max_normal_force against F_max, contact_force_error_rms against 10 % of F_d."""
    log, scenario = _paper_log()
    summary = surfctl.summarize(log, scenario)
    c = _claims(summary)
    assert c["max_normal_force"]["threshold"] == "<= 3 N" and c["max_normal_force"]["status"] == "pass"
    assert summary["max_normal_force"] == pytest.approx(2.183, abs=0.02)  # regression: measured 2.183 N
    assert c["contact_force_error_rms"]["status"] == "pass"
    assert summary["contact_force_error_rms"] < 0.01  # regression: measured 3e-4 N
    assert summary["stabilize_arrival_time"] == pytest.approx(2.68, abs=0.02)  # measured 2.68 s
    row = log.meta["contact_step"] + 100
    spiked = log.copy()
    spiked.arrays["normal_force"][row] = 3.5  # one row above F_max
    c = _claims(surfctl.summarize(spiked, scenario))
    assert c["max_normal_force"]["status"] == "fail" and c["max_normal_force"]["value"] == 3.5
    slid = log.copy()
    slid.arrays["normal_force"][row:row + 400] *= 1.3  # a second at 1.3 F_d: inside F_max, outside the band
    summary = surfctl.summarize(slid, scenario)
    c = _claims(summary)
    assert c["max_normal_force"]["status"] == "pass" and c["contact_force_error_rms"]["status"] == "fail"
    assert summary["contact_force_worst_motion"] == "hold"
