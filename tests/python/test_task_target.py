"""The log's `target` is the task-space reference (docs/scenario-format.md, "What a run writes"):
during Track the tip centre on g' at the path parameter u(t) of the lifted path — not the
forward kinematics of q_d — so a reference that stands still cannot pass the tracking claims."""
import numpy as np
import pytest

import surfctl
from surfctl import _core
from surfctl.native.enums import TaskPhase


@pytest.fixture(scope="module")
def run():
    scenario = surfctl.load_scenario("paper")
    sim = surfctl.Simulation(scenario)
    log = sim.run().copy()
    return scenario, sim, log


def _path_points(sim, n=2001):
    """The path's tip centres at level δ on a grid of u."""
    return np.array([sim.belt.tip_center_at(*sim.path.params(x), sim.belt.delta) for x in np.linspace(0, 1, n)])


def test_target_is_on_the_path_at_level_delta(run):
    scenario, sim, log = run
    track = np.flatnonzero(log.phase == TaskPhase.TRACK)
    assert track.size
    targets = log.target[track]
    # Every Track target is the tip centre at level δ (its deepest point on g').
    levels = np.array([sim.belt.h(p) for p in targets[::50]])
    np.testing.assert_allclose(levels, scenario.task.delta, atol=1e-9)
    # ... and a point of the path: within the grid spacing of the sampled curve.
    pts = _path_points(sim)
    gaps = [np.min(np.linalg.norm(pts - p, axis=1)) for p in targets[::50]]
    assert max(gaps) < 1e-3
    # It starts at the path's first point, 0.19 m from the stabilization target (the paper's path
    # starts away from it: the lead-in, docs/navigation.md §4.1), and moves along the whole path.
    stab = np.flatnonzero(log.phase == TaskPhase.STABILIZE)
    np.testing.assert_allclose(log.target[stab[-1]], log.target[stab[0]])
    assert np.linalg.norm(targets[0] - pts[0]) < 1e-9
    assert np.linalg.norm(targets[0] - log.target[stab[-1]]) == pytest.approx(0.19, abs=0.005)
    assert log.path_progress[track].max() == pytest.approx(1.0)
    assert np.all(log.path_progress[log.phase < TaskPhase.TRACK] == 0.0)


def test_target_is_not_the_forward_kinematics_of_q_d(run):
    """The old definition, FK(q_d), agrees with the new only as well as the lifting solved the
    task; both are measured here, and a stand-still reference is caught by the new one."""
    scenario, sim, log = run
    track = np.flatnonzero(log.phase == TaskPhase.TRACK)
    fk_at = lambda rows: np.array([np.asarray(sim.model.forward_kinematics(q))[:3, 3] for q in log.q_d[rows]])
    # During the lead-in q_d is the merging destination, not the path: FK(q_d) starts at the
    # stabilization target, 0.19 m from the path's point.
    assert np.linalg.norm(fk_at(track[:1])[0] - log.target[track[0]]) == pytest.approx(0.19, abs=0.005)
    # Once merged (the second half of Track), the lifting solves the task to 1e-10 m at its
    # samples: the two agree closely ...
    late = track[track.size // 2::100]
    assert np.max(np.linalg.norm(fk_at(late) - log.target[late], axis=1)) < 1e-6
    # ... but with q_d held at the start of the path (a reference that stood still), FK(q_d) is
    # the tool's own position while the path's point moves on: the error reaches the path's size.
    still = np.asarray(sim.model.forward_kinematics(log.q_d[track[0]]))[:3, 3]
    assert np.max(np.linalg.norm(log.target[track] - still, axis=1)) > 0.01


def test_a_surface_path_that_is_not_the_lifted_one_is_refused(run):
    scenario, sim, log = run
    plan = _core.TaskPlan(q_target=sim.q_target, path_laps=1)
    plan.path = sim.lifted.trajectory
    center = np.asarray(sim.path.center) + np.array([0.2, 0.0])
    plan.surface_path = _core.EllipsePath(center, np.asarray(sim.path.radii))
    with pytest.raises(ValueError, match="surface_path ends"):
        _core.Simulation(sim.model, sim.scene, sim.belt, plan, sim.params, sim.options, sim.q0)
    # Without a joint path the surface path is unused (no Track): accepted.
    bare = _core.TaskPlan(q_target=sim.q_target)
    bare.surface_path = plan.surface_path
    _core.Simulation(sim.model, sim.scene, sim.belt, bare, sim.params, sim.options, sim.q0)
