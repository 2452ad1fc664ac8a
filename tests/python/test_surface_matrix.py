"""Acceptance matrix (issue 14, part 5): every surface type in two poses × {stabilize only,
ellipse path, raster path}, the PA10 with the ODE plant and the dynamic controller
(tests/python/surface_matrix.py builds the scenarios from paper.toml). Every applicable
claim of the Python summary holds, and the key numbers stay near their measured values
(REGRESSION). `python bench/surface_matrix.py` prints the table and the cost."""
import math

import pytest

import surfctl
from surfctl.scenario.loading import scenario_from_dict

from surface_matrix import CASES, case_id, scenario_dict

# Measured (bench/surface_matrix.py) with the soft touch-down (task.touchdown = "above") and the paper's one ODE sub-step per period
# (docs/plant.md §9) and the midpoint computed torque: per case the max joint-rate ratio at the
# physics rate, the stabilization force error |mean − F_d| (N) and position error (m), the
# tracking error (max over the second half, m; 2–5× the five-sub-step values, all ≤ 6e-5 m).
# The start-point torque had ellipsoid-paper-raster at 1.0027 u_max with five sub-steps (the
# saturated set toggling in the approach, docs/navigation.md §3 "The held torque"). The bounds
# below are these with a margin; the claims' own bounds (ratio ≤ 1, 5 % of F_d, 2 mm, 1 cm) are
# checked separately.
REGRESSION = {
    "ellipsoid-paper-stabilize": (0.9803, 9.6e-09, 8.01e-14, None),
    "ellipsoid-paper-ellipse": (0.9803, 9.6e-09, 8.01e-14, 1.62e-05),
    "ellipsoid-paper-raster": (0.9814, None, None, None),  # KNOWN_FAILURES: the approach stalls
    "ellipsoid-turned-stabilize": (0.9801, 2.72e-09, 1.20e-13, None),
    "ellipsoid-turned-ellipse": (0.9801, 2.72e-09, 1.20e-13, 4.63e-06),
    "ellipsoid-turned-raster": (0.9801, 2.72e-09, 1.20e-13, 5.83e-05),
    "sphere-centre-stabilize": (0.9802, 3.82e-09, 5.48e-14, None),
    "sphere-centre-ellipse": (0.9802, 3.82e-09, 5.48e-14, 5.57e-07),
    "sphere-centre-raster": (0.9802, 3.82e-09, 5.48e-14, 1.22e-05),
    "sphere-offset-stabilize": (0.9804, 5.66e-09, 9.85e-14, None),
    "sphere-offset-ellipse": (0.9804, 5.66e-09, 9.85e-14, 3.24e-06),
    "sphere-offset-raster": (0.9804, 5.66e-09, 9.85e-14, 8.59e-06),
    "plane-wall-stabilize": (0.9899, 2.56e-10, 1.14e-13, None),
    "plane-wall-ellipse": (0.9899, 2.56e-10, 1.14e-13, 1.83e-05),
    "plane-wall-raster": (0.9899, 2.56e-10, 1.14e-13, 4.46e-05),
    "plane-tilted-stabilize": (0.9805, 8.01e-09, 1.18e-13, None),
    "plane-tilted-ellipse": (0.9805, 8.01e-09, 1.18e-13, 1.79e-05),
    "plane-tilted-raster": (0.9805, 8.01e-09, 1.18e-13, 5.28e-05),
    "cylinder-column-stabilize": (0.9802, 3.01e-10, 1.02e-13, None),
    "cylinder-column-ellipse": (0.9802, 3.01e-10, 1.02e-13, 1.58e-06),
    "cylinder-column-raster": (0.9802, 3.01e-10, 1.02e-13, 3.13e-05),
    "cylinder-pipe-stabilize": (0.9801, 2.41e-09, 1.29e-13, None),
    "cylinder-pipe-ellipse": (0.9801, 2.41e-09, 1.29e-13, 4.91e-06),
    "cylinder-pipe-raster": (0.9801, 2.41e-09, 1.29e-13, 2.87e-05),
}


def _bound(measured: float, rel: float, floor: float) -> float:
    return measured * (1.0 + rel) + floor


@pytest.fixture(scope="module")
def runs(paper_dict):
    cache = {}

    def run(case):
        if case not in cache:
            scenario = scenario_from_dict(scenario_dict(paper_dict, *case), source=f"{case_id(case)}.toml")
            sim = surfctl.Simulation(scenario)
            sim.run(progress=False)
            cache[case] = (scenario, surfctl.summarize(sim.log, scenario))
        return cache[case]

    return run


#: Cases whose approach a spurious minimum of the navigation function holds (docs/force.md §7,
#: "Limits"): the paper ellipsoid's raster target, whose hover point the approach does not reach
#: (then neither the target), and the tilted wall, whose hover point is given up and whose direct
#: touch-down 0.27 m from the target then slides at up to 2 F_d. Strict: a fix makes them pass.
KNOWN_FAILURES = {
    "ellipsoid-paper-raster": "the approach to the hover point stalls 0.93 m away (spurious minimum)",
    "plane-tilted-stabilize": "hover point given up; the direct touch-down slides at 2 F_d",
    "plane-tilted-ellipse": "hover point given up; the direct touch-down slides at 2 F_d",
    "plane-tilted-raster": "hover point given up; the direct touch-down slides at 2 F_d",
}


def _marked(case):
    reason = KNOWN_FAILURES.get(case_id(case))
    marks = [pytest.mark.xfail(reason=reason, strict=True)] if reason else []
    return pytest.param(case, id=case_id(case), marks=marks)


@pytest.mark.parametrize("case", [_marked(c) for c in CASES])
def test_every_applicable_claim_holds(runs, case):
    scenario, summary = runs(case)
    table = {c["name"]: c for c in summary["claims"]}
    for c in summary["claims"]:
        print(f"{c['name']:<32} {c['threshold']:<14} {c['value']!s:<24} {c['status']}")
    failed = {name: c["value"] for name, c in table.items() if c["status"] == "fail"}
    assert not failed, f"{case_id(case)}: claims failed: {failed}"
    assert summary["passed"]
    has_path = case[1] != "stabilize"
    assert (table["track_error_max_second_half"]["status"] == "pass") == has_path
    if has_path:
        assert summary["track_path_coverage"] == pytest.approx(1.0, abs=1e-9)
    F_d = scenario.task.desired_force
    measured = REGRESSION.get(case_id(case))
    if measured is None:
        pytest.fail(f"{case_id(case)} has no regression entry: ratio {summary['max_joint_velocity_ratio']:.4f}, "
                    f"force error {abs(summary['stabilize_force_mean'] - F_d):.3g} N, position error "
                    f"{summary['stabilize_final_position_error']:.3g} m, tracking error "
                    f"{summary.get('track_error_max_second_half')}")
    ratio, force_err, pos_err, track_err = measured
    assert summary["max_joint_velocity_ratio"] <= _bound(ratio, 0.0, 0.005)
    assert abs(summary["stabilize_force_mean"] - F_d) <= _bound(force_err, 0.5, 1e-4 * F_d)
    assert summary["stabilize_final_position_error"] <= _bound(pos_err, 1.0, 1e-6)
    if has_path:
        assert summary["track_error_max_second_half"] <= _bound(track_err, 0.5, 1e-5)
    else:
        assert track_err is None and summary["track_error_max_second_half"] is None


def test_the_start_point_torque_breaks_the_limit_the_midpoint_torque_keeps(paper_dict, monkeypatch):
    """ellipsoid-paper-raster's approach (mode A, no contact): where the saturated set toggles, the
    guard lets T y span most of the rate range in one period. The torque held over that period,
    evaluated at its start, misses q̇ + T y by ~2.7 % of u_max and j1 reaches 1.0027 u_max
    (measured; the guard's change term off too, since it alone also covers this case: 0.9804);
    evaluated at the period's midpoint (the default) the run stays below 0.99
    (docs/navigation.md §3, "The held torque"). The claim can fail: here it does, on purpose.

    Both runs take five ODE sub-steps per period, not the paper's one: one explicit step over the
    period integrates exactly the held-torque model the guard assumes, so the plant cannot show
    what the torque does inside the period (measured with one sub-step: 0.984, no excess)."""
    import surfctl.run.simulation as simulation_module

    build_params = simulation_module.build_params

    def start_point(s):
        p = build_params(s)
        p.midpoint_torque = False
        p.rate_guard_change_margin = 0.0
        return p

    def run(name):
        d = scenario_dict(paper_dict, "ellipsoid-paper", "raster")
        d["plant"]["substeps"] = 5
        d["task"]["touchdown"] = "direct"  # the paper's approach, where the saturated set toggles
        scenario = scenario_from_dict(d, source=f"{name}.toml")
        sim = surfctl.Simulation(scenario)
        sim.run(progress=False)
        return surfctl.summarize(sim.log, scenario)

    midpoint = run("midpoint")
    monkeypatch.setattr(simulation_module, "build_params", start_point)
    held = run("start-point")
    assert held["max_joint_velocity_ratio"] > 1.0  # measured 1.0027
    assert not held["passed"]
    assert midpoint["max_joint_velocity_ratio"] <= 0.99  # measured 0.9857
