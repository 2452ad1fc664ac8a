"""The soft touch-down (task.touchdown = "above", docs/force.md §7) against the paper's
("direct") on touch-downs that today land far from the target: a stiff plane wall, the pipe, the
sphere and the B-spline panel. From first contact on the force stays near F_d with every claim
kept; the paper's touch-down FAILS the new force claims on the same runs (or does not land)."""
import copy
import tomllib

import numpy as np
import pytest

import surfctl
from surfctl.scenario.loading import scenario_from_dict

from surface_matrix import scenario_dict


def _case(name, paper_dict):
    if name == "stiff-wall":
        d = scenario_dict(copy.deepcopy(paper_dict), "plane-wall", "stabilize")
        d["surface"]["stiffness"] = 5000.0
        d["task"].update(desired_force=2.4, delta=0.02)
        return d
    if name == "panel":
        d = tomllib.loads(surfctl.data_path("panel.toml").read_text(encoding="utf-8"))
        d["task"]["path"] = {"type": "none"}
        return d
    return scenario_dict(copy.deepcopy(paper_dict), name, "stabilize")


def _run(paper_dict, name, touchdown):
    d = _case(name, paper_dict)
    d["task"]["touchdown"] = touchdown
    scenario = scenario_from_dict(d, source=f"{name}-{touchdown}.toml")
    sim = surfctl.Simulation(scenario)
    log = sim.run(progress=False)
    summary = surfctl.summarize(log, scenario)
    claims = {c["name"]: c for c in summary["claims"]}
    cs = summary["contact_step"]
    touch = None if cs is None else float(np.linalg.norm(np.asarray(log.tool)[cs] - np.asarray(log.target)[cs]))
    return scenario, summary, claims, touch, log


#: (case) -> the peak normal force over F_d measured with the soft touch-down (a regression bound
#: near it), and the paper's touch-down's: where it lands from the target and its peak.
MEASURED = {
    "stiff-wall": (1.000, None),
    "cylinder-pipe": (1.015, 1.729),
    "sphere-centre": (1.040, 1.281),
    "panel": (1.018, 1.292),
}


@pytest.mark.parametrize("name", list(MEASURED))
def test_the_soft_touch_down_lands_at_its_target_and_keeps_every_claim(paper_dict, name):
    scenario, summary, claims, touch, log = _run(paper_dict, name, "above")
    F_d = scenario.task.desired_force
    assert summary["passed"], [c for c in claims if claims[c]["status"] == "fail"]
    assert log.meta["touchdown"].startswith("above")
    assert summary["max_normal_force"] <= MEASURED[name][0] * F_d + 0.02 * F_d
    assert summary["contact_force_error_rms"] <= 0.01 * F_d  # every motion in contact near F_d
    assert touch is not None and touch < 0.08  # the tool meets the surface above its target
    assert not [e for e in log.meta["events"] if e["type"] == "hover_abandoned"]


@pytest.mark.parametrize("name", ["stiff-wall", "cylinder-pipe"])
def test_the_papers_touch_down_fails_the_force_claims_there(paper_dict, name):
    scenario, summary, claims, touch, _ = _run(paper_dict, name, "direct")
    assert not summary["passed"]
    if name == "stiff-wall":
        # The approach to a target on the stiff wall never lands: nothing to regulate, and no pass.
        assert claims["contact_step"]["status"] == "fail" and claims["max_normal_force"]["status"] == "fail"
    else:
        F_d = scenario.task.desired_force
        assert claims["max_normal_force"]["status"] == "fail"
        assert summary["max_normal_force"] == pytest.approx(MEASURED[name][1] * F_d, rel=0.03)
        assert touch > 0.25  # it lands 0.33 m from the target and slides there


@pytest.mark.parametrize("name", ["sphere-centre", "panel"])
def test_the_soft_touch_down_presses_less_than_the_papers(paper_dict, name):
    _, direct, _, touch_direct, _ = _run(paper_dict, name, "direct")
    _, above, _, touch_above, _ = _run(paper_dict, name, "above")
    assert above["max_normal_force"] < direct["max_normal_force"]
    assert touch_above < touch_direct
