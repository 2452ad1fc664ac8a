"""Plant bindings: OdePlant and DoubleIntegratorPlant round-trip through numpy, a short
press reads F = K_e * depth, and bad input raises ValueError naming the argument. The
physics itself is tested in C++ (tests/cpp/plant/test_ode_plant.cpp)."""
import math

import numpy as np
import pytest

import surfctl
from surfctl import _core
from surfctl.scenario.build import build_surface

RAIL_URDF = """<?xml version="1.0"?>
<robot name="rail">
  <link name="base_link"/>
  <joint name="slide" type="prismatic">
    <parent link="base_link"/><child link="carriage"/>
    <origin xyz="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="1" effort="100"/>
  </joint>
  <link name="carriage">
    <inertial><origin xyz="0 0 0.05"/><mass value="1.0"/>
      <inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="tool_joint" type="fixed">
    <parent link="carriage"/><child link="tool_link"/><origin xyz="0 0 0.1"/>
  </joint>
  <link name="tool_link"/>
</robot>"""


@pytest.fixture()
def model():
    return surfctl.pa10(tool_offset=(0.0, 0.0, 0.1))


@pytest.fixture()
def far_surface():
    return _core.Sphere([50.0, 50.0, 50.0], 0.1)


def test_round_trip_and_gravity_hold(model, far_surface):
    plant = _core.OdePlant(model, far_surface, 100.0)
    assert plant.dof == 7 and plant.body_count == 7
    assert plant.period == pytest.approx(0.0025) and plant.substeps == 5
    q = np.array([0.3, 0.5, -0.2, 1.0, 4.1, 0.6, -3.8])  # j5, j7 beyond pi
    qd = np.linspace(-0.5, 0.5, 7)
    plant.set_state(q, qd)
    np.testing.assert_allclose(plant.q, q, atol=1e-9)
    np.testing.assert_allclose(plant.qd, qd, atol=1e-9)
    plant.set_state(q, np.zeros(7))
    for _ in range(40):
        plant.step(model.gravity(plant.q))
    np.testing.assert_allclose(plant.q, q, atol=1e-6)
    assert plant.step_count == 40
    assert plant.time == pytest.approx(0.1)
    assert plant.q.shape == (7,) and plant.contact_force.shape == (3,) and plant.contact_wrench.shape == (6,)
    assert not plant.in_contact and plant.normal_force == 0.0 and plant.events == []
    pose = plant.body_pose(0)
    assert pose.shape == (4, 4)
    with pytest.raises(IndexError):
        plant.body_pose(7)


def test_options_keywords(model, far_surface):
    opts = _core.OdePlantOptions(stiffness=500.0, substeps=10, force_filter_cutoff=20.0)
    assert opts.stiffness == 500.0 and opts.substeps == 10
    plant = _core.OdePlant(model, far_surface, options=opts, damping=2.0)
    assert plant.options.stiffness == 500.0
    assert plant.options.damping == 2.0
    assert plant.substep_size == pytest.approx(0.00025)
    assert opts.damping == 0.0  # the caller's options are not modified
    with pytest.raises(TypeError, match="stifness"):
        _core.OdePlantOptions(stifness=1.0)
    with pytest.raises(TypeError, match="bogus"):
        _core.OdePlant(model, far_surface, 100.0, bogus=3)


def rail_at(p, n, r, gap):
    """The 1-DOF rail pressing along -n onto surface point p, tip `gap` away at q = 0."""
    rail = _core.RobotModel.from_urdf_string(RAIL_URDF, "base_link", "tool_link")
    z = -np.asarray(n)
    x = np.cross([0.0, 1.0, 0.0], z) if abs(z[1]) < 0.9 else np.cross([1.0, 0.0, 0.0], z)
    x /= np.linalg.norm(x)
    T = np.eye(4)
    T[:3, 0], T[:3, 1], T[:3, 2] = x, np.cross(z, x), z
    T[:3, 3] = np.asarray(p) + np.asarray(n) * (r + gap + 0.1)
    rail.base_placement = T
    return rail


def test_short_press_reads_k_times_depth():
    surface = build_surface(surfctl.load_scenario("paper").surface)
    s1, s2 = -1.3, 0.2
    p, n = surface.point(s1, s2), surface.normal(s1, s2)
    K, F, r = 500.0, 2.0, 0.005
    rail = rail_at(p, n, r, 0.002)
    plant = _core.OdePlant(rail, surface, K, damping=2.0 * math.sqrt(K), tip_radius=r)
    for _ in range(400):
        plant.step(rail.gravity(plant.q) + F)
    assert plant.in_contact
    assert plant.penetration == pytest.approx(F / K, rel=0.01)
    assert plant.normal_force == pytest.approx(K * plant.penetration, rel=0.01)
    np.testing.assert_allclose(plant.contact_force, -F * n, atol=0.01 * F)
    s = plant.force_sensor
    assert s.contact_substeps == 5 and s.gap < 0.0
    np.testing.assert_allclose(s.normal, n, atol=1e-6)
    # Pull away: exactly zero force.
    for _ in range(200):
        plant.step(rail.gravity(plant.q) - F)
    assert not plant.in_contact
    assert plant.normal_force == 0.0
    np.testing.assert_array_equal(plant.contact_force, np.zeros(3))


def test_events_are_reported(model, far_surface):
    q = np.array([0.0, 0.8, 0.0, 1.0, 0.0, 0.5, 0.0])
    link4 = model.link_index("link4")
    centre = model.link_pose(q, "link4") @ np.array([0.0, 0.0, 0.15, 1.0])
    sphere = _core.BodySphere(link4, [0.0, 0.0, 0.15], 0.06, "forearm")
    obstacle = _core.EllipsoidObstacle(centre[:3] + [0.08, 0.0, 0.0], [0.05, 0.05, 0.05])
    plant = _core.OdePlant(model, far_surface, 100.0, body_spheres=[sphere], obstacles=[obstacle])
    plant.set_state(q, np.zeros(7))
    plant.step(model.gravity(q))
    events = plant.events
    assert len(events) == 1
    e = events[0]
    assert e.type == _core.PlantEventType.LINK_OBSTACLE_COLLISION
    assert (e.body_sphere, e.other, e.step, e.substep) == (0, 0, 0, 0)
    assert e.depth == pytest.approx(0.03, abs=1e-3)
    assert plant.total_event_count == 1
    assert "LINK_OBSTACLE_COLLISION" in repr(e)


def test_value_errors(model, far_surface):
    plant = _core.OdePlant(model, far_surface, 100.0)
    plant.set_state(np.zeros(7), np.zeros(7))
    with pytest.raises(ValueError, match="tau must be a 1-D array of length 7"):
        plant.step(np.zeros(6))
    with pytest.raises(ValueError, match=r"tau\[2\] = nan"):
        plant.step([0.0, 0.0, float("nan"), 0.0, 0.0, 0.0, 0.0])
    with pytest.raises(ValueError, match="qd must be a 1-D array of length 7"):
        plant.set_state(np.zeros(7), np.zeros(3))
    with pytest.raises(ValueError, match=r"q\[0\] = inf"):
        plant.set_state([math.inf] + [0.0] * 6, np.zeros(7))
    assert plant.step_count == 0
    np.testing.assert_array_equal(plant.q, np.zeros(7))
    with pytest.raises(ValueError, match="stiffness = -1"):
        _core.OdePlant(model, far_surface, -1.0)
    with pytest.raises(ValueError, match="substeps = 0"):
        _core.OdePlant(model, far_surface, 100.0, substeps=0)
    with pytest.raises(ValueError, match="damping"):
        _core.OdePlant(model, far_surface, 100.0, damping=-2.0)
    with pytest.raises(ValueError, match="period = 0"):
        _core.OdePlant(model, far_surface, 100.0, period=0.0)


def test_double_integrator_plant():
    plant = _core.DoubleIntegratorPlant(3, 0.01)
    q0, qd0, y = np.array([0.1, 0.2, 0.3]), np.array([1.0, -1.0, 0.0]), np.array([0.5, 0.0, -2.0])
    plant.set_state(q0, qd0)
    for _ in range(100):
        plant.step(y)
    t = 1.0
    np.testing.assert_allclose(plant.q, q0 + qd0 * t + 0.5 * y * t * t, atol=1e-12)
    np.testing.assert_allclose(plant.qd, qd0 + y * t, atol=1e-12)
    assert plant.step_count == 100 and plant.time == pytest.approx(1.0)
    with pytest.raises(ValueError, match="y must be a 1-D array of length 3"):
        plant.step(np.zeros(2))
    with pytest.raises(ValueError, match="period"):
        _core.DoubleIntegratorPlant(3, -0.1)
