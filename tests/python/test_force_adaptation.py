"""The outer force loop (controller.force_adaptation, docs/force.md): the acceptance cases of
issue 16 as whole runs on the ODE plant — a surface 5x stiffer or 0.2x as stiff as told, or
moved 1 cm along its normal either way, on the paper's ellipsoid, a sphere, a cylinder wall
and a stiffer ellipsoid (K_e 500 N/m, F_d 5 N). With the loop on the stabilization force is
within 5 % of F_d and the tracking force within 10 %, every other claim kept; with it off the
runs give today's numbers (docs/robustness.md)."""
import copy

import pytest

from surfctl import ScenarioError, load_scenario
from surfctl.loading import scenario_from_dict
from surfctl.robustness import CASES, FORCE_CASES, SURFACES, run_case, with_force_adaptation

PAPER = load_scenario("paper")

# (surface, case) -> (stabilize F, track F) measured with the loop on, N: the regression bound
# is within 1 % of F_d of these (the spec's bounds are 5 % and 10 %).
MEASURED = {
    ("ellipsoid", "stiffness_x5"): (2.0012, 2.0000), ("ellipsoid", "surface_in_1cm"): (2.0003, 2.0027),
    ("ellipsoid", "surface_out_1cm"): (2.0000, 1.9979),
    ("sphere", "stiffness_x5"): (2.0011, 2.0000), ("sphere", "surface_in_1cm"): (2.0008, 2.0084),
    ("sphere", "surface_out_1cm"): (2.0006, 1.9939),
    ("cylinder", "stiffness_x5"): (2.0012, 2.0000), ("cylinder", "surface_in_1cm"): (2.0009, 2.0007),
    ("cylinder", "surface_out_1cm"): (2.0005, 2.0003),
    ("stiff", "stiffness_x5"): (5.0026, 5.0000), ("stiff", "stiffness_x0.2"): (4.9167, 4.9153),
    ("stiff", "surface_in_1cm"): (5.0011, 5.0129), ("stiff", "surface_out_1cm"): (4.9997, 4.9871),
}


def _run(surface, case, adaptive):
    scenario = with_force_adaptation(SURFACES[surface](PAPER), adaptive)
    return run_case(f"{surface}/{case}", scenario, CASES[case][1])


#: (surface) -> (the depth limit the x0.2 case stops at, m; its reason): 2 N from 20 N/m needs
#: 10 cm of depth. The ellipsoid's belt zone allows 0.95 rho_m - delta = 4.92 cm (rho_m = b^2/a
#: = 8.3 cm); on the sphere and the cylinder (rho_m = 0.3 m) the body does: at 5.26 cm link6
#: is within the 2 cm body clearance margin of the surface (the tool reaches 10 cm beyond the flange).
UNREACHABLE = {"ellipsoid": (0.95 * 0.25 ** 2 / 0.75 - 0.03, "belt zone"),
               "sphere": (0.0526, "body clearance"), "cylinder": (0.0526, "body clearance")}
#: The surface's true stiffness in the stiffness cases, N/m: what K-hat must find (within 5 %).
TRUE_STIFFNESS = {"stiffness_x5": 5.0, "stiffness_x0.2": 0.2}


@pytest.mark.parametrize("surface", [s for s in SURFACES])
@pytest.mark.parametrize("case", FORCE_CASES)
def test_the_force_loop_brings_the_force_to_fd(surface, case):
    r = _run(surface, case, True)
    scenario = SURFACES[surface](PAPER)
    F_d = scenario.task.desired_force
    assert r["finished"] and not r["stopped"], r["stop_reason"]
    assert r["collisions"] == 0
    if case in TRUE_STIFFNESS:
        K = TRUE_STIFFNESS[case] * scenario.surface.stiffness
        assert r["final_stiffness_estimate"] == pytest.approx(K, rel=0.05)
    if case == "stiffness_x0.2" and surface in UNREACHABLE:
        # F_d is out of reach: the run says so by number, stops the depth at the limit (the
        # body keeps its clearance margin to the surface), and the force claims fail.
        limit, reason = UNREACHABLE[surface]
        assert r["final_eps_d"] == pytest.approx(limit, abs=5e-4)
        assert r["force_unreachable"].startswith("force unreachable: needs ≈ 0.1 m depth, limit ")
        assert f"limit {limit:.3g} m ({reason}" in r["force_unreachable"]
        assert r["stabilize_force_mean"] == pytest.approx(20.0 * r["final_eps_d"], rel=0.03)
        assert r["failed_claims"] == ["stabilize_force_mean", "track_force_mean"]
        assert r["min_clearance"] >= 0.0199
        return
    assert r["force_unreachable"] is None
    assert r["passed"], r["failed_claims"]
    assert abs(r["stabilize_force_mean"] - F_d) <= 0.05 * F_d
    assert abs(r["track_force_mean"] - F_d) <= 0.10 * F_d
    assert r["max_joint_velocity_ratio"] <= 1.0
    assert r["force_settling_time"] is not None and r["force_settling_time"] < 3.5
    stabilize, track = MEASURED[(surface, case)]
    assert abs(r["stabilize_force_mean"] - stabilize) <= 0.01 * F_d
    assert abs(r["track_force_mean"] - track) <= 0.01 * F_d


@pytest.mark.parametrize("case,stabilize", [("stiffness_x5", 10.0), ("stiffness_x0.2", 0.4),
                                            ("surface_in_1cm", 2.88)])
def test_without_the_loop_the_paper_law_gives_todays_numbers(case, stabilize):
    r = _run("ellipsoid", case, False)
    assert r["stabilize_force_mean"] == pytest.approx(stabilize, abs=0.01)
    assert r["final_eps_d"] == pytest.approx(PAPER.eps_d)
    assert r["final_stiffness_estimate"] == PAPER.surface.stiffness


def test_the_loop_needs_the_dynamic_controller(paper_dict):
    data = copy.deepcopy(paper_dict)
    data["controller"].update(type="kinematic", force_adaptation=True)
    data["plant"].update(type="kinematic")
    with pytest.raises(ScenarioError) as info:
        scenario_from_dict(data, source="test.toml")
    assert info.value.field == "controller.force_adaptation"
    assert 'got true with controller.type = "kinematic", expected controller.type = "dynamic"' in str(info.value)
    data["controller"].update(type="dynamic", force_adaptation="yes")
    data["plant"].update(type="ode")
    with pytest.raises(ScenarioError, match="controller.force_adaptation"):
        scenario_from_dict(data, source="test.toml")
    data["controller"].update(force_adaptation=True)
    assert scenario_from_dict(data, source="test.toml").controller.force_adaptation is True
    assert PAPER.controller.force_adaptation is False
