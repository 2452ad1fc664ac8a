"""The randomized campaign (bench/campaign.py, docs/campaign.md) in small: the first 12 scenarios
of the public campaign (seed 1) over the four surface types. Every run that starts keeps the hard
claims (joint rates <= u_max at every plant sub-step, no collision, no joint limit or clearance
crossed, the force's peak <= F_max), every scenario ends in exactly one outcome, the refusals are
checked independently, and the classification can say FAIL."""
import importlib.util
from pathlib import Path

import pytest

CAMPAIGN = Path(__file__).resolve().parents[2] / "bench" / "campaign.py"


@pytest.fixture(scope="module")
def campaign():
    spec = importlib.util.spec_from_file_location("campaign", CAMPAIGN)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def records(campaign):
    return campaign.run_campaign(seed=1, count=12, workers=1)


def test_scenarios_are_reproducible_and_cover_every_surface_type(campaign):
    a, b = campaign.generate(5, 8), campaign.generate(5, 8)
    assert a == b
    assert {d["surface"]["type"] for d in a} == set(campaign.SURFACE_TYPES)
    assert a != campaign.generate(6, 8)


def test_every_run_that_starts_keeps_the_hard_claims(campaign, records):
    table = campaign.tabulate(records)
    print(campaign.format_table(table))
    assert table["scenarios"] == 12 == table["refused"] + table["ran"]
    assert table["ran"] >= 6, "most small-campaign scenarios must run"
    broken = [(r["name"], r["cause"]) for r in records if r["outcome"] == "ran" and not r["hard_ok"]]
    assert not broken, broken
    ran = [r for r in records if r["outcome"] == "ran"]
    assert {r["surface"] for r in ran} == set(campaign.SURFACE_TYPES), "every surface type must run"
    # Regression (seed 1, the first 12 of docs/campaign.md's 200; measured 2026-12-25): 10 runs,
    # every claim met; the 2 refusals (starts 003, 007) confirmed by the IK search; max ratio
    # 0.9809; the force's peak 1.125 F_d (009-sphere, which touches down 9.7 cm from the target).
    assert table["ran"] >= 9 and table["passed"] >= 9
    assert table["refused_not_confirmed"] <= 1
    assert max(r["max_joint_velocity_ratio"] for r in ran) <= 0.985
    assert max(r["h_jump"] for r in ran) < campaign.H_JUMP
    assert table["peak_force_ratio"]["max"] <= 1.2
    assert table["peak_force_ratio"]["above_max_force"] == 0
    assert table["touchdown_distance"]["max"] <= 0.12
    assert sum(r["obstacles"] > 0 for r in records) == 8, "obstacles in every other group of four (000-003, 008-011)"
    for r in records:
        if r["outcome"] == "refused":
            assert r["reason"] and r["message"] and r["check"]
        else:  # the sub-step maximum never reads below the 400 Hz samples
            assert r["max_joint_velocity_ratio"] >= r["max_sampled_velocity_ratio"]
            assert (r["cause"] == "") == r["passed"]


def test_the_classification_can_fail(campaign):
    claims = [{"name": "max_joint_velocity_ratio", "status": "fail"}, {"name": "collisions", "status": "pass"},
              {"name": "track_force_mean", "status": "fail"}]
    assert campaign.hard_failures({"claims": claims}) == ["max_joint_velocity_ratio"]
    assert campaign.classify({"claims": claims}, "") == "hard: max_joint_velocity_ratio"
    soft = [{"name": "max_joint_velocity_ratio", "status": "pass"}, {"name": "track_force_mean", "status": "fail"}]
    assert campaign.classify({"claims": soft}, "") == "claim: track_force_mean"
    assert campaign.classify({"claims": soft}, "the approach (mode A) did not reach (x)").startswith("stopped: ")
    assert campaign.classify({"claims": [{"name": "collisions", "status": "pass"}]}, "") == ""
    assert campaign.classify({"claims": claims}, "", h_jump=0.2).endswith("(open-surface border)")


def _ran(name, passed=True, hard_ok=True, cause="", peak=1.1, F_d=1.0):
    return {"name": name, "surface": "plane", "outcome": "ran", "stopped": bool(cause.startswith("stopped")),
            "hard_ok": hard_ok, "passed": passed, "cause": cause, "max_joint_velocity_ratio": 0.9,
            "desired_force": F_d, "max_normal_force": peak * F_d, "max_force": 1.5 * F_d, "peak_force_ratio": peak,
            "transfer_force_error_rms": 0.05 * F_d, "touchdown_distance": 0.006, "touchdown_tangential": 0.001}


def test_a_body_to_surface_stop_is_a_hard_failure(campaign):
    met = [{"name": "max_joint_velocity_ratio", "status": "pass"}, {"name": "collisions", "status": "pass"},
           {"name": "min_obstacle_clearance", "status": "n/a"}]
    stop = "a clearance became negative (body sphere or tip inside an obstacle, region or the surface)"
    assert campaign.hard_failures({"claims": met}, stop) == ["stopped: a clearance became negative"]
    assert campaign.classify({"claims": met}, stop) == "hard: stopped: a clearance became negative"
    collision = "collision in the plant (a link or the tip touched an obstacle or the surface)"
    assert campaign.classify({"claims": met}, collision).startswith("hard: stopped: collision in the plant")
    # A stop that breaks no hard claim stays a stop; a force peak above F_max is hard.
    timeout = "the approach (mode A) did not reach the belt zone before approach_timeout"
    assert campaign.hard_failures({"claims": met}, timeout) == []
    assert campaign.classify({"claims": met}, timeout).startswith("stopped: ")
    peak = met + [{"name": "max_normal_force", "status": "fail", "value": 2.0}]
    assert campaign.classify({"claims": peak}, "") == "hard: max_normal_force"
    untouched = met + [{"name": "max_normal_force", "status": "fail", "value": None}]  # never touched: no peak
    assert campaign.classify({"claims": untouched}, timeout).startswith("stopped: the approach")


def test_refused_scenarios_count_in_the_headline_denominator(campaign):
    records = [{"name": "a", "surface": "plane", "outcome": "refused", "reason": "task.delta", "confirmed": "geometric"},
               {"name": "b", "surface": "plane", "outcome": "refused", "reason": "task.target", "confirmed": ""},
               _ran("c"), _ran("d", passed=False, hard_ok=False, cause="hard: stopped: a clearance became negative",
                            peak=1.6)]
    t = campaign.tabulate(records)
    assert (t["scenarios"], t["refused"], t["ran"], t["passed"], t["hard_ok"]) == (4, 2, 2, 1, 1)
    assert t["passed_fraction_of_all"] == 0.25
    assert (t["refused_confirmed_geometric"], t["refused_confirmed_ik_search"], t["refused_not_confirmed"]) == (1, 0, 1)
    assert (t["peak_force_ratio"]["above_mark"], t["peak_force_ratio"]["above_max_force"]) == (1, 1)
    text = campaign.format_table(t)
    assert "ran and met every claim 1 (25.0 %)" in text
    assert "not confirmed 1 (25.0 %)" in text and "hard claims kept 1 (50.0 %)" in text


def test_the_ik_search_finds_a_reachable_pose_and_not_an_unreachable_one(campaign):
    import numpy as np
    import surfctl
    from surfctl.scenario.build import build_model

    model = build_model(surfctl.load_scenario(surfctl.data_path("paper.toml")))
    lower, upper = (np.asarray(b) for b in model.position_limits)
    T = model.forward_kinematics(0.5 * (lower + upper) + 0.2)
    found = campaign.search_ik(model, T[:3, 3], T[:3, 2], 0.1, starts=16)
    assert found["found"], found
    far = campaign.search_ik(model, T[:3, 3] + [3.0, 0.0, 0.0], T[:3, 2], 0.1, starts=4)
    assert not far["found"] and far["position_error"] > 1.0


def test_an_ik_refusal_is_proved_confirmed_or_not_by_its_independent_check(campaign):
    import numpy as np
    import surfctl

    scenario = surfctl.load_scenario(surfctl.data_path("paper.toml"))
    sim = surfctl.Simulation(scenario)
    T = sim.model.forward_kinematics(sim.q_target)

    def refusal(tip, axis):
        return (f"task.target: got (...): no feasible target configuration: solveSurfaceTarget: no feasible q_d "
                f"(tip centre ({', '.join(map(str, tip))}), tool axis ({', '.join(map(str, axis))})) from 25 seeds")

    region = np.asarray(scenario.regions[0].center)  # the tip inside a region: refused whatever the arm does
    assert campaign.confirm_refusal(scenario, "task.target", refusal(region, T[:3, 2]))["confirmed"] == "geometric"
    far = campaign.confirm_refusal(scenario, "task.target", refusal(T[:3, 3] + [0.0, 0.0, 2.5], T[:3, 2]))
    assert far["confirmed"] == "ik search", far
    reachable = campaign.confirm_refusal(scenario, "task.target", refusal(T[:3, 3], T[:3, 2]))
    assert reachable["confirmed"] == "" and "found a configuration" in reachable["check"]
    assert campaign.confirm_refusal(scenario, "task.target", "no goal named")["confirmed"] == ""
