"""Reference bindings: the surface target, paths in (s1, s2), the lifted JointTrajectory and
its arrays, and errors mapped to ValueError / RuntimeError. The numerics themselves are
tested in C++ (tests/cpp/reference/test_reference.cpp); this checks the Python surface on the
paper's scenario (docs/scenario.md)."""
import numpy as np
import pytest

import surfctl
from surfctl import _core
from surfctl.scenario.build import build_belt, build_model, build_scene, build_surface

PAPER = surfctl.load_scenario("paper")
TARGET = PAPER.task.target
START = PAPER.task.start_tool_position


@pytest.fixture(scope="module")
def scenario():
    model = build_model(PAPER)
    surface = build_surface(PAPER.surface)
    return model, build_scene(PAPER, model, surface), build_belt(PAPER, surface)


@pytest.fixture(scope="module")
def target(scenario):
    model, scene, belt = scenario
    return _core.solve_surface_target(model, scene, belt, TARGET)


def test_surface_target(scenario, target):
    model, scene, belt = scenario
    r = target
    assert r.q.shape == (7,)
    assert r.position_error <= 1e-9 and r.axis_error <= 1e-9
    assert r.min_joint_margin >= 0.1 and r.min_clearance > 0.02
    T = model.forward_kinematics(r.q)
    np.testing.assert_allclose(T[:3, 3], r.tip_target, atol=1e-9)
    assert belt.h(T[:3, 3]) == pytest.approx(belt.delta, abs=1e-9)
    np.testing.assert_allclose(T[:3, 2], r.axis_target, atol=1e-9)
    # (s1, s2) and the point it came from give the same target; a seed is accepted.
    same = _core.solve_surface_target(model, scene, belt, r.params, seed=r.q)
    np.testing.assert_allclose(same.tip_target, r.tip_target, atol=1e-12)
    # Options are keyword-constructible, unknown keywords rejected.
    opts = _core.SurfaceIkOptions(joint_margin=0.2, generated_seeds=4)
    assert opts.joint_margin == 0.2 and opts.cost.barrier_weight == 10.0
    assert _core.solve_surface_target(model, scene, belt, TARGET, options=opts).min_joint_margin >= 0.2
    with pytest.raises(TypeError, match="joint_marg"):
        _core.SurfaceIkOptions(joint_marg=0.2)


def test_tool_target_in_free_space(scenario):
    model, scene, _ = scenario
    normal = scene.surface.project(START).normal
    r = _core.solve_tool_target(model, scene, START, -normal)
    np.testing.assert_allclose(model.forward_kinematics(r.q)[:3, 3], START, atol=1e-9)


def test_errors(scenario):
    model, scene, belt = scenario
    with pytest.raises(ValueError, match="length 2 .* or 3"):
        _core.solve_surface_target(model, scene, belt, [0.1, 0.2, 0.3, 0.4])
    with pytest.raises(ValueError, match="seed must be a 1-D array of length 7"):
        _core.solve_surface_target(model, scene, belt, TARGET, seed=np.zeros(3))
    with pytest.raises(RuntimeError, match="task did not converge"):
        _core.solve_surface_target(model, scene, belt, (3.0, 0.0, 0.0))
    with pytest.raises(ValueError, match="radii.s1"):
        _core.EllipsePath((0.0, 0.0), (0.0, 0.1))
    with pytest.raises(ValueError, match="center must be a 1-D array of length 2"):
        _core.EllipsePath((0.0, 0.0, 0.0), (0.1, 0.1))
    with pytest.raises(ValueError, match="passes"):
        _core.RasterPath((0.0, 0.0), 0.3, 0.2, 1)
    with pytest.raises(ValueError, match="u = 2"):
        _core.EllipsePath((0.0, 0.0), (0.1, 0.1)).params(2.0)


def test_paths():
    e = _core.EllipsePath((-1.1, 0.3), (0.3, 0.25), start_angle=0.0)
    assert e.closed
    np.testing.assert_allclose(e.params(0.0), [-0.8, 0.3])
    np.testing.assert_allclose(e.params(1.0), e.params(0.0), atol=1e-15)
    h = 1e-6
    np.testing.assert_allclose(e.derivative(0.3), (e.params(0.3 + h) - e.params(0.3 - h)) / (2 * h), atol=1e-7)
    r = _core.RasterPath((-1.2, 0.1), 0.4, 0.3, 4)
    assert not r.closed and r.passes == 4
    assert r.spacing == pytest.approx(0.1)
    np.testing.assert_allclose(r.params(1.0), [-1.2, 0.4], atol=1e-12)
    np.testing.assert_allclose(r.second_derivative(0.5),
                               (r.derivative(0.5 + h) - r.derivative(0.5 - h)) / (2 * h), rtol=1e-5, atol=1e-4)


def test_lift_path(scenario, target):
    model, scene, belt = scenario
    radii = np.array([0.3, 0.25])
    path = _core.EllipsePath(target.params - [radii[0], 0.0], radii, 0.0)
    assert _core.path_tip_clearance(scene, belt, path).min_clearance > 0.02
    traj = _core.lift_path(model, scene, belt, path, target.q)
    assert isinstance(traj, _core.JointTrajectory)
    n = traj.sample_count
    assert traj.q.shape == (n, 7) and traj.qd.shape == (n, 7) and traj.qdd.shape == (n, 7)
    assert traj.times.shape == (n,)
    assert traj.duration == pytest.approx(traj.times[-1])
    np.testing.assert_allclose(traj.period, 0.0025)
    # |qd_d,i| <= alpha u_max,i with the default alpha = 0.5; at rest at both ends.
    u_max = model.velocity_limits
    assert np.all(np.abs(traj.qd) <= 0.5 * u_max * (1 + 1e-12))
    assert np.all(traj.qd[0] == 0.0) and np.all(traj.qd[-1] == 0.0)
    np.testing.assert_allclose(traj.q[0], target.q, atol=1e-9)
    q, qd, qdd = traj.sample(traj.duration / 3)
    assert q.shape == (7,) and qd.shape == (7,) and qdd.shape == (7,)
    q, qd, qdd = traj.sample(traj.duration + 5.0)
    np.testing.assert_array_equal(q, traj.q[-1])
    assert not qd.any() and not qdd.any()
    # Every sample keeps the tip on the belt's middle level.
    for k in range(0, n, 97):
        p = model.forward_kinematics(traj.q[k])[:3, 3]
        assert belt.h(p) == pytest.approx(belt.delta, abs=1e-6)
    detailed = _core.lift_path_detailed(model, scene, belt, path, target.q,
                                        options=_core.PathLiftingOptions(alpha=0.4))
    assert detailed.max_velocity_ratio <= 0.4 * (1 + 1e-12)
    assert detailed.duration > traj.duration
    assert detailed.min_clearance > 0.02 and detailed.min_joint_margin >= 0.1
    assert detailed.q_nodes.shape == (1001, 7)


def test_lift_path_refuses_a_region(scenario, target):
    model, scene, belt = scenario
    path = _core.EllipsePath(target.params - [0.6, 0.0], (0.6, 0.2), 0.0)
    with pytest.raises(RuntimeError, match="enters surface region 0 at u = 0.4"):
        _core.lift_path(model, scene, belt, path, target.q)
    with pytest.raises(ValueError, match="q0 must be a 1-D array of length 7"):
        _core.lift_path(model, scene, belt, path, np.zeros(6))
    # The simplest re-plan: shrink an ellipse toward its start until its tip clears.
    down = _core.EllipsePath(target.params - [0.0, 0.45], (0.25, 0.45), np.pi / 2)
    with pytest.raises(RuntimeError, match="enters surface region 1"):
        _core.lift_path(model, scene, belt, down, target.q)
    shrunk = _core.shrink_ellipse_to_clear(scene, belt, down, 0.03)
    assert shrunk.radii[1] < 0.45
    np.testing.assert_allclose(shrunk.params(0.0), target.params, atol=1e-12)
    assert _core.lift_path(model, scene, belt, shrunk, target.q).duration > 0.0


def test_joint_trajectory_from_arrays():
    t = np.arange(5) * 0.1
    q = np.stack([np.sin(t), t**2], axis=1)
    qd = np.stack([np.cos(t), 2 * t], axis=1)
    qdd = np.stack([-np.sin(t), 2 * np.ones_like(t)], axis=1)
    traj = _core.JointTrajectory(0.0, 0.1, q, qd, qdd)
    assert traj.dof == 2 and traj.sample_count == 5
    a, ad, add = traj.sample(0.25)
    assert a[1] == pytest.approx(0.0625, abs=1e-12) and ad[1] == pytest.approx(0.5, abs=1e-12)
    np.testing.assert_allclose(traj.q, q)
    with pytest.raises(ValueError, match=r"qd must be a 2-D array of shape \(5, 2\)"):
        _core.JointTrajectory(0.0, 0.1, q, qd[:3], qdd)
    with pytest.raises(ValueError, match="period"):
        _core.JointTrajectory(0.0, 0.0, q, qd, qdd)
    c = _core.JointTrajectory.constant([0.1, 0.2, 0.3])
    assert c.duration == 0.0
    np.testing.assert_array_equal(c.sample(12.0)[0], [0.1, 0.2, 0.3])


def test_the_raster_turns_reach_the_documented_distance_beyond_the_rectangle():
    """docs/scenario-format.md: the turn-arounds reach 1.031 x the pass spacing beyond width_s1."""
    for width, height, passes in ((0.3, 0.16, 3), (0.4, 0.2, 5), (0.2, 0.3, 4)):
        path = _core.RasterPath([0.1, -0.2], width, height, passes)
        s = np.array([path.params(u) for u in np.linspace(0.0, 1.0, 20001)])
        spacing = height / (passes - 1)
        assert s[:, 0].max() - (0.1 + width) == pytest.approx(1.031 * spacing, rel=1e-3)
        assert 0.1 - s[:, 0].min() == pytest.approx(1.031 * spacing, rel=1e-3)
        assert s[:, 1].min() == pytest.approx(-0.2, abs=1e-12) and s[:, 1].max() == pytest.approx(-0.2 + height)
