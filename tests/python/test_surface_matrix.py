"""Acceptance matrix (issue 14, part 5): every surface type in two poses × {stabilize only,
ellipse path, raster path}, the PA10 with the ODE plant and the dynamic controller
(tests/python/surface_matrix.py builds the scenarios from paper.toml). Every applicable
claim of the Python summary holds, and the key numbers stay near their measured values
(REGRESSION). `python bench/surface_matrix.py` prints the table and the cost."""
import math

import pytest

import surfctl
from surfctl.loading import scenario_from_dict

from surface_matrix import CASES, case_id, scenario_dict

# Measured 2026-12-15 (bench/surface_matrix.py): per case the max joint-rate ratio, the
# stabilization force error |mean − F_d| (N) and position error (m), the tracking error
# (max over the second half, m). The bounds below are these with a margin; the claims'
# own bounds (ratio ≤ 1, 5 % of F_d, 2 mm, 1 cm) are checked separately.
REGRESSION = {}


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


@pytest.mark.parametrize("case", CASES, ids=[case_id(c) for c in CASES])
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
    assert summary["max_joint_velocity_ratio"] <= _bound(ratio, 0.0, 0.01)
    assert abs(summary["stabilize_force_mean"] - F_d) <= _bound(force_err, 0.5, 1e-4 * F_d)
    assert summary["stabilize_final_position_error"] <= _bound(pos_err, 1.0, 1e-6)
    if has_path:
        assert summary["track_error_max_second_half"] <= _bound(track_err, 0.5, 1e-5)
    else:
        assert track_err is None and summary["track_error_max_second_half"] is None
