"""The outer force loop (controller.force_adaptation, docs/force.md): the acceptance cases of
issue 16 as whole runs on the ODE plant — a surface 5x stiffer or 0.2x as stiff as told, or
moved 1 cm along its normal either way, on the paper's ellipsoid, a sphere, a cylinder wall,
a stiffer ellipsoid (K_e 500 N/m, F_d 5 N) and a plane wall. With the loop on the
stabilization force is within 5 % of F_d and the tracking force within 10 %, every other claim
kept — except the 0.2x cases at F_d = 2 N with the paper's 10 cm tool, which need 10 cm of depth
the body does not allow and say so; with a 15 cm tool they reach F_d. With the loop off the
runs give today's numbers (docs/robustness.md)."""
import copy

import pytest

from surfctl import ScenarioError, load_scenario
from surfctl.scenario.loading import scenario_from_dict
from surfctl.report.robustness import (CASES, FORCE_CASES, LONG_TOOL, LONG_TOOL_SURFACES, SURFACES, run_case,
                                with_force_adaptation)

PAPER = load_scenario("paper")

# (surface, case) -> (stabilize F, track F) measured with the loop on, N (2026-12-23): the
# regression bound is within 1 % of F_d of these (the spec's bounds are 5 % and 10 %).
MEASURED = {
    ("ellipsoid", "stiffness_x5"): (2.0011, 2.0000), ("ellipsoid", "surface_in_1cm"): (2.0003, 2.0018),
    ("ellipsoid", "surface_out_1cm"): (2.0000, 1.9987),
    ("sphere", "stiffness_x5"): (2.0011, 2.0000), ("sphere", "surface_in_1cm"): (2.0008, 2.0071),
    ("sphere", "surface_out_1cm"): (2.0006, 1.9947),
    ("cylinder", "stiffness_x5"): (2.0012, 2.0000), ("cylinder", "surface_in_1cm"): (2.0009, 2.0006),
    ("cylinder", "surface_out_1cm"): (2.0005, 2.0002),
    ("stiff", "stiffness_x5"): (5.0026, 5.0000), ("stiff", "stiffness_x0.2"): (4.9989, 5.0000),
    ("stiff", "surface_in_1cm"): (5.0011, 5.0089), ("stiff", "surface_out_1cm"): (4.9997, 4.9910),
    ("plane", "stiffness_x5"): (2.0012, 2.0000), ("plane", "surface_in_1cm"): (2.0002, 2.0000),
    ("plane", "surface_out_1cm"): (1.9999, 2.0000),
}
#: The x0.2 case with the 15 cm tool (LONG_TOOL_SURFACES), measured the same way.
MEASURED_LONG_TOOL = {"ellipsoid": (1.9961, 1.9999), "sphere": (1.9961, 2.0000), "cylinder": (1.9963, 2.0000),
                      "plane": (1.9964, 1.9999)}


def _run(surface, case, adaptive, surfaces=SURFACES):
    scenario = with_force_adaptation(surfaces[surface](PAPER), adaptive)
    return run_case(f"{surface}/{case}", scenario, CASES[case][1])


#: (surface) -> the depth the x0.2 case stops at, m: 2 N from 20 N/m needs 10 cm of depth, and
#: on every surface the body stops it at 5.26 cm, where link6 is within the 2 cm body clearance
#: margin of the surface (the paper's tool reaches 10 cm beyond the flange). The ellipsoid's
#: belt zone no longer binds first: the work region's reach there is 0.167 m, not rho_m = b^2/a.
UNREACHABLE = {"ellipsoid": 0.0526, "sphere": 0.0526, "cylinder": 0.0526, "plane": 0.0526}
#: (surface) -> the work region's reach, m, and what sets it: the ellipsoid's medial axis (the
#: sheet in its x-z plane, 0.167 m below the path's nearest point, vs rho_m = 0.0833 m), the
#: sphere's centre (R), the cylinder's upper cap (0.12 m above the path, less the region's
#: 1.5 cm), the plane's slab (half of 0.3 m).
REACH = {"ellipsoid": 0.1673, "sphere": 0.3000, "cylinder": 0.1001, "stiff": 0.1673, "plane": 0.1500}
#: The same with the 15 cm tool; the 1 m cylinder's lower cap is 0.18 m below the path.
REACH_LONG_TOOL = {"ellipsoid": 0.1673, "sphere": 0.3000, "cylinder": 0.1601, "plane": 0.1500}
#: The surface's true stiffness in the stiffness cases, N/m: what K-hat must find (within 5 %).
TRUE_STIFFNESS = {"stiffness_x5": 5.0, "stiffness_x0.2": 0.2}


#: The claims on the force from first contact (its peak, each motion's RMS): a surface that is not
#: what the controller was told (stiffer, softer, moved) presses too hard or too little from
#: touch-down until the force loop has adapted, so these fail in the fault cases by design.
TRANSIENT_CLAIMS = {"max_normal_force", "contact_force_error_rms"}


def _steady_claims_pass(r):
    """Every claim but the touch-down transient's passes."""
    return set(r["failed_claims"]) <= TRANSIENT_CLAIMS


@pytest.mark.parametrize("surface", [s for s in SURFACES])
@pytest.mark.parametrize("case", FORCE_CASES)
def test_the_force_loop_brings_the_force_to_fd(surface, case):
    r = _run(surface, case, True)
    scenario = SURFACES[surface](PAPER)
    F_d = scenario.task.desired_force
    assert r["finished"] and not r["stopped"], r["stop_reason"]
    assert r["collisions"] == 0
    assert r["force_work_region_reach"] == pytest.approx(REACH[surface], abs=1e-4)
    if case in TRUE_STIFFNESS:
        K = TRUE_STIFFNESS[case] * scenario.surface.stiffness
        assert r["final_stiffness_estimate"] == pytest.approx(K, rel=0.05)
    if case == "stiffness_x0.2" and surface in UNREACHABLE:
        # F_d is out of reach: the run says so by number, stops the depth at the limit (the
        # body keeps its clearance margin to the surface), and the force claims fail.
        limit = UNREACHABLE[surface]
        assert r["final_eps_d"] == pytest.approx(limit, abs=5e-4)
        assert r["force_unreachable"].startswith("force unreachable: needs ≈ 0.1 m depth, limit ")
        assert f"limit {limit:.3g} m (body clearance: a link other than the tool" in r["force_unreachable"]
        assert r["stabilize_force_mean"] == pytest.approx(20.0 * r["final_eps_d"], rel=0.03)
        assert set(r["failed_claims"]) - TRANSIENT_CLAIMS == {"stabilize_force_mean", "track_force_mean"}
        assert r["min_clearance"] >= 0.0195  # the 2 cm margin, first order (measured 19.7-22 mm)
        return
    assert r["force_unreachable"] is None
    assert _steady_claims_pass(r), r["failed_claims"]
    assert abs(r["stabilize_force_mean"] - F_d) <= 0.05 * F_d
    assert abs(r["track_force_mean"] - F_d) <= 0.10 * F_d
    assert r["max_joint_velocity_ratio"] <= 1.0
    assert r["force_settling_time"] is not None and r["force_settling_time"] < 3.5
    stabilize, track = MEASURED[(surface, case)]
    assert abs(r["stabilize_force_mean"] - stabilize) <= 0.01 * F_d
    assert abs(r["track_force_mean"] - track) <= 0.01 * F_d


@pytest.mark.parametrize("surface", list(LONG_TOOL_SURFACES))
def test_with_a_long_enough_tool_the_soft_surface_reaches_fd(surface):
    # 10 cm of depth with the tip 15 cm beyond the flange: the body keeps its 2 cm margin and the
    # belt zone is regular down to the work region's reach (the ellipsoid's 0.167 m, not rho_m).
    r = _run(surface, "stiffness_x0.2", True, LONG_TOOL_SURFACES)
    assert LONG_TOOL == 0.15
    assert r["finished"] and not r["stopped"], r["stop_reason"]
    assert r["collisions"] == 0
    assert r["force_unreachable"] is None
    assert _steady_claims_pass(r), r["failed_claims"]
    assert r["force_work_region_reach"] == pytest.approx(REACH_LONG_TOOL[surface], abs=1e-4)
    assert r["final_eps_d"] == pytest.approx(0.1, abs=2e-4)
    assert r["final_stiffness_estimate"] == pytest.approx(20.0, rel=0.05)
    assert r["min_clearance"] >= 0.0195  # the 2 cm margin, first order (measured 19.7-22 mm)
    assert r["max_joint_velocity_ratio"] <= 1.0
    assert r["force_settling_time"] is not None and r["force_settling_time"] < 3.5
    stabilize, track = MEASURED_LONG_TOOL[surface]
    assert abs(r["stabilize_force_mean"] - stabilize) <= 0.01 * 2.0
    assert abs(r["track_force_mean"] - track) <= 0.01 * 2.0


def test_the_depth_limit_outside_the_work_region_is_the_whole_surfaces():
    # The work region's reach raises the bound only there: the set-up still holds the told eps_d to
    # the paper's conditions (2 delta < rho_m, eps_d + delta < rho_m), and outside the region (the
    # landing, before the tool is within its allowance of the reference) the bound is rho_m's.
    from surfctl.run.simulation import Simulation
    sim = Simulation(with_force_adaptation(SURFACES["ellipsoid"](PAPER), True))
    rho_m = 0.25 ** 2 / 0.75
    assert sim.core.force_whole_surface_max_depth == pytest.approx(0.95 * rho_m - 0.03)
    assert sim.core.force_max_depth == pytest.approx(0.95 * sim.core.force_work_region_reach - 0.03)
    assert sim.core.force_work_region_reach > 2 * rho_m
    off = Simulation(with_force_adaptation(SURFACES["ellipsoid"](PAPER), False))
    assert off.core.force_work_region_reach == 0.0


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


def test_the_set_up_still_holds_the_told_depth_to_the_papers_conditions(paper_dict):
    # Only the adaptation's growth uses the work region's reach: the told eps_d = F_d / K_e and
    # delta must still meet 2 delta < rho_m and eps_d + delta < rho_m, loop on or off.
    from surfctl.run.simulation import Simulation
    for adaptive in (False, True):
        data = copy.deepcopy(paper_dict)
        data["controller"]["force_adaptation"] = adaptive
        data["task"]["delta"] = 0.05  # 2 delta = 0.1 m > rho_m = 0.0833 m
        with pytest.raises(ScenarioError) as info:
            Simulation(scenario_from_dict(data, source="test.toml"))
        assert info.value.field == "task.delta"
        assert "rho_m = 0.0833" in str(info.value)
        data["task"].update(delta=0.03, desired_force=6.0)  # eps_d 6 cm: eps_d + delta = 0.09 m > rho_m
        with pytest.raises(ScenarioError, match="eps_d \\+ delta"):
            Simulation(scenario_from_dict(data, source="test.toml"))


def test_a_plane_slab_too_thin_for_the_adaptation_is_refused():
    # The slab is part of the depth bound: a 0.1 m slab leaves 0.95 * 0.05 - delta = 1.75 cm,
    # below the told eps_d = 2 cm. The belt zone itself (delta + eps_d - r_tip = 4.5 cm < 5 cm)
    # and the run with the loop off are fine.
    from surfctl.report.robustness import _with_surface
    from surfctl.run.simulation import Simulation
    thin = _with_surface(SURFACES["plane"](PAPER), thickness=0.1)
    assert Simulation(with_force_adaptation(thin, False)).core.force_work_region_reach == 0.0
    with pytest.raises(ScenarioError, match=r"depth_margin \* depth_bound - delta = 0.0175 \(depth_bound = 0.05\) "
                                            r"is below eps_d = 0.02"):
        Simulation(with_force_adaptation(thin, True))
