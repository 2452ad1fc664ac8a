"""The Python set-up path picks the target configuration by saturated travel time from the start
(docs/reference.md §3): among the solver's candidates, the one with the smallest
T = max_i |q_i − q0_i| / u_max,i that meets both margin thresholds — recomputed here from each
candidate's q with numpy and a fresh ClearanceQuery, not read from the solver."""
import numpy as np
import pytest

import surfctl
from surfctl import _core


@pytest.fixture(scope="module")
def sim():
    return surfctl.Simulation(surfctl.load_scenario("paper"))


def _travel(sim, q):
    return float(np.max(np.abs(np.asarray(q) - sim.q0) / sim.model.velocity_limits))


def _meets(sim, q, joint_margin, clearance_margin):
    lower, upper = sim.model.position_limits
    q = np.asarray(q)
    if np.any(q < lower + joint_margin) or np.any(q > upper - joint_margin):
        return False
    query = _core.ClearanceQuery(sim.model, sim.scene)
    query.evaluate(sim.model, q)
    return query.min_value() >= clearance_margin


def _best_feasible(sim, result, joint_margin, clearance_margin):
    return min(_travel(sim, c.q) for c in result.candidates
               if c.converged and _meets(sim, c.q, joint_margin, clearance_margin))


def test_set_up_target_has_the_shortest_travel_time_among_feasible_candidates(sim):
    opts = _core.SurfaceIkOptions()
    t = _travel(sim, sim.q_target)
    assert sim.target.travel_time == pytest.approx(t, abs=1e-12)
    assert _meets(sim, sim.q_target, opts.joint_margin, opts.clearance_margin)
    assert t <= _best_feasible(sim, sim.target, opts.joint_margin, opts.clearance_margin) + 1e-9
    # The same call as the set-up's gives the same q_d (the C++ builder makes it too).
    again = _core.solve_surface_target(sim.model, sim.scene, sim.belt, np.array(sim.scenario.task.target), seed=sim.q0)
    np.testing.assert_array_equal(np.asarray(again.q), sim.q_target)
    # Faster than the margin rule's choice on the paper scenario.
    by_margin = _core.solve_surface_target(sim.model, sim.scene, sim.belt, np.array(sim.scenario.task.target),
                                           seed=sim.q0, options=_core.SurfaceIkOptions(
                                               selection=_core.TargetSelection.MARGIN))
    assert t < _travel(sim, by_margin.q)


def test_a_candidate_below_a_threshold_is_not_chosen(sim):
    target = np.array(sim.scenario.task.target)
    # Seeded at its own thinnest feasible candidate, the solver stays there (T ~ 0) ...
    thin = min((c for c in sim.target.candidates if c.feasible), key=lambda c: c.min_joint_margin)
    seed = np.asarray(thin.q)
    near = _core.solve_surface_target(sim.model, sim.scene, sim.belt, target, seed=seed)
    assert near.travel_time <= 0.05
    # ... until a joint-margin threshold just above that margin excludes it.
    strict = _core.SurfaceIkOptions(joint_margin=near.min_joint_margin + 1e-3)
    assert any(c.converged and _meets(sim, c.q, strict.joint_margin, strict.clearance_margin)
               for c in near.candidates), "the test needs a candidate that meets the raised threshold"
    r = _core.solve_surface_target(sim.model, sim.scene, sim.belt, target, seed=seed, options=strict)
    assert np.max(np.abs(np.asarray(r.q) - np.asarray(near.q))) > 1e-6
    assert r.min_joint_margin >= strict.joint_margin
    t = float(np.max(np.abs(np.asarray(r.q) - seed) / sim.model.velocity_limits))
    best = min(float(np.max(np.abs(np.asarray(c.q) - seed) / sim.model.velocity_limits)) for c in r.candidates
               if c.converged and _meets(sim, c.q, strict.joint_margin, strict.clearance_margin))
    assert t <= best + 1e-9


def test_bad_travel_gain_is_refused_by_name(sim):
    with pytest.raises(ValueError, match="travel_gain = -1, expected >= 0"):
        _core.solve_surface_target(sim.model, sim.scene, sim.belt, np.array(sim.scenario.task.target), seed=sim.q0,
                                   options=_core.SurfaceIkOptions(travel_gain=-1.0))
