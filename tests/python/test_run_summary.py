"""The C++ RunSummary and the Python summarize agree on the same run."""
import dataclasses
import math

import pytest

import surfctl

FIGURES = (
    "max_joint_velocity_ratio", "min_joint_limit_margin", "min_obstacle_clearance", "min_region_clearance",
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
    cpp = sim.core.summary(scenario.task.desired_force)
    for key in FIGURES:
        assert _same(py[key], cpp[key]), f"{key}: python {py[key]!r}, C++ {cpp[key]!r}"
    assert py["collisions"] == cpp["collisions"]
    assert py["contact_step"] == (cpp["contact_step"] if cpp["contact_step"] >= 0 else None)
    assert [c["name"] for c in py["claims"]] == [c["name"] for c in cpp["claims"]]
    assert [c["threshold"] for c in py["claims"]] == [c["threshold"] for c in cpp["claims"]]
    assert [c["passed"] for c in py["claims"]] == [c["passed"] for c in cpp["claims"]]
    assert [c["status"] for c in py["claims"]] == [c["status"] for c in cpp["claims"]]
    assert py["passed"] == cpp["passed"]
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
