"""The approach_stalled event (docs/navigation.md §5): an approach that makes no progress says
so, and what it found is checked to be what the event says — a local minimum of the
navigation function V — by an independent descent on V and random probes around it.

The case is the paper's approach (task.touchdown = "direct") on the surface matrix's tilted wall (tests/python/surface_matrix.py) with its target
at the patch centre (TILTED_CENTRE) and 4 ODE sub-steps per period: its approach passes the
basin of a spurious minimum of V in mode A (link5 about 6 cm from the wall, the tool 0.6 m
from the target). With 4 and with 5 sub-steps it is caught; the matrix's own target, 5 cm to
world −x, lands. Which side a run takes depends on millimetres of its trajectory: the minimum
is the navigation function's, not the plant's."""
import copy

import numpy as np
import pytest

import surfctl
import surfctl._core as core
from surfctl.scenario.loading import scenario_from_dict

from surface_matrix import TILTED_CENTRE, TILTED_TARGET, scenario_dict


def _run(paper_dict, substeps, target=TILTED_CENTRE):
    d = scenario_dict(copy.deepcopy(paper_dict), "plane-tilted", "stabilize")
    d["task"]["target"] = list(target)  # the matrix's own target is moved off this basin
    d["plant"]["substeps"] = substeps
    d["task"]["touchdown"] = "direct"  # the paper's approach, heading for the target itself
    scenario = scenario_from_dict(d, source=f"plane-tilted-{substeps}.toml")
    sim = surfctl.Simulation(scenario)
    sim.run(progress=False)
    return sim, surfctl.summarize(sim.log, scenario)


def _descend(nav, q, destination, steps=20000, rate=2e-3):
    """Normalized gradient descent on V in mode A: where a kinematic flow of −∇V settles."""
    zero = np.zeros_like(q)
    x = q.copy()
    for _ in range(steps):
        g = np.asarray(nav.evaluate(core.NavigationMode.A, x, destination, zero).grad)
        if np.linalg.norm(g) < 1e-12:
            break
        x = x - rate * g / max(1.0, np.linalg.norm(g))
    e = nav.evaluate(core.NavigationMode.A, x, destination, zero)
    return x, e.V, float(np.linalg.norm(np.asarray(e.grad)))


def test_a_stalled_approach_is_reported_as_a_local_minimum_of_v(paper_dict):
    sim, summary = _run(paper_dict, 4)
    stalls = [e for e in sim.events if e["type"] == "approach_stalled"]
    assert len(stalls) == 1, sim.events
    stall = stalls[0]
    assert stall["time"] < 8.0  # measured 5.87 s; the timeout comes at 20 s
    assert not stall["fatal"]
    assert stall["description"].startswith("approach stalled: V = ")
    assert "local minimum of the navigation function" in stall["description"]
    assert stall["value"] == pytest.approx(0.763, abs=0.01)  # measured 0.7629, the tool 0.603 m off
    assert "it had stalled" in sim.stop_reason
    assert not summary["passed"]

    # The oracle: descend V from where the run was held; the flow settles at a critical point
    # that is not the destination, and every probe around it is higher: a local minimum.
    nav = core.NavigationFunction(sim.model, sim.scene, sim.belt, sim.params.kinematic.navigation)
    held = np.asarray(sim.log.q[-1])
    x, V, grad_norm = _descend(nav, held, sim.q_target)
    assert grad_norm < 1e-9
    assert V == pytest.approx(stall["value"], rel=0.01)  # measured 0.76093
    assert np.linalg.norm(x - sim.q_target) > 0.5  # measured 0.744 rad from the destination
    rng = np.random.default_rng(0)
    zero = np.zeros_like(x)
    probes = [nav.evaluate(core.NavigationMode.A, x + 1e-2 * rng.standard_normal(x.size), sim.q_target, zero).V
              for _ in range(200)]
    assert min(probes) > V  # measured: the lowest probe 5.4e-4 above


def test_an_approach_that_lands_raises_no_stall(paper_dict):
    # The matrix's target, 5 cm off the centre's basin, lands (measured: first contact at 1.23 s).
    sim, summary = _run(paper_dict, 5, TILTED_TARGET)
    assert not [e for e in sim.events if e["type"] == "approach_stalled"]
    claims = {c["name"]: c["status"] for c in summary["claims"]}
    # It lands and completes the task; the paper's touch-down far from the target then presses
    # too hard (the force claims, docs/force.md §7), which this test is not about.
    assert claims["task_complete"] == "pass" and claims["contact_step"] == "pass"
    assert {n for n, v in claims.items() if v == "fail"} <= {"max_normal_force", "contact_force_error_rms"}
