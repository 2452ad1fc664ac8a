"""The randomized campaign (bench/campaign.py, docs/campaign.md) in small: 12 scenarios from a
fixed seed over the four surface types. Every run that starts keeps the hard claims (joint
rates <= u_max at every plant sub-step, no collision, no joint limit or clearance crossed),
every scenario ends in exactly one outcome, and the classification can say FAIL."""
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
    return campaign.run_campaign(seed=3, count=12, workers=1)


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
    # Regression: measured 0.9821 (sphere) with the midpoint computed torque; the open surfaces
    # (the border, docs/geometry.md) no longer see a distance jump.
    assert max(r["max_joint_velocity_ratio"] for r in ran) <= 0.985
    assert max(r["h_jump"] for r in ran) < campaign.H_JUMP
    for r in records:
        if r["outcome"] == "refused":
            assert r["reason"] and r["message"]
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
