"""The RobotModel bindings: round trips, numpy shapes, and errors mapped to ValueError.
The numerics themselves are tested in C++ (tests/cpp/model/test_robot_model.cpp)."""
import numpy as np
import pytest

import surfctl


@pytest.fixture()
def model():
    return surfctl.pa10(tool_offset=(0.0, 0.0, 0.1))


def test_pa10_summary(model):
    assert model.dof == 7
    assert model.has_dynamics
    assert model.link_names[0] == "base_link" and model.link_names[-1] == "tool_link"
    lower, upper = model.position_limits
    np.testing.assert_allclose(upper, [3.1, 1.6, 3.0, 2.4, 4.5, 2.9, 4.5])
    np.testing.assert_allclose(lower, -upper)
    np.testing.assert_allclose(model.velocity_limits, [0.6, 0.6, 1.2, 1.2, 1.2, 1.2 * np.pi, 1.2 * np.pi])


def test_kinematics_round_trip(model):
    T = model.forward_kinematics(np.zeros(7))
    assert T.shape == (4, 4)
    np.testing.assert_allclose(T[:3, 3], [0.0, 0.0, 1.445], atol=1e-12)
    base = np.eye(4)
    base[:3, 3] = surfctl.load_scenario("paper").robot.base_position
    model.base_placement = base
    np.testing.assert_allclose(model.base_placement, base)
    q = np.linspace(-0.5, 0.5, 7)
    T = model.forward_kinematics(q)
    J = model.jacobian(q)
    assert J.shape == (6, 7)
    # Jacobian against a finite difference of the tool point, through the bindings.
    h = 1e-6
    for j in range(7):
        dq = np.zeros(7)
        dq[j] = h
        fd = (model.forward_kinematics(q + dq)[:3, 3] - model.forward_kinematics(q - dq)[:3, 3]) / (2 * h)
        np.testing.assert_allclose(J[:3, j], fd, atol=1e-8)
    Jp = model.point_jacobian(q, "link4", (0.0, 0.0, 0.1))
    assert Jp.shape == (3, 7) and np.all(Jp[:, 4:] == 0.0)
    assert model.link_pose(q, "tool_link").shape == (4, 4)


def test_dynamics_round_trip(model):
    rng = np.random.default_rng(1)
    q, qd, qdd = rng.uniform(-1, 1, (3, 7))
    M = model.mass_matrix(q)
    np.testing.assert_allclose(M, M.T, atol=1e-12)
    assert np.all(np.linalg.eigvalsh(M) > 0)
    tau = model.inverse_dynamics(q, qd, qdd)
    np.testing.assert_allclose(M @ qdd + model.coriolis(q, qd) + model.gravity(q), tau, atol=1e-9)


def test_copy_is_independent(model):
    other = model.copy()
    base = np.eye(4)
    base[0, 3] = 1.0
    other.base_placement = base
    assert other.forward_kinematics(np.zeros(7))[0, 3] == pytest.approx(1.0)
    assert model.forward_kinematics(np.zeros(7))[0, 3] == pytest.approx(0.0)


@pytest.mark.parametrize("call", [
    lambda m: m.forward_kinematics(np.zeros(6)),
    lambda m: m.jacobian([0.0] * 8),
    lambda m: m.mass_matrix(np.zeros((7, 1))),
    lambda m: m.coriolis(np.zeros(7), np.zeros(3)),
    lambda m: m.inverse_dynamics(np.zeros(7), np.zeros(7), "abc"),
])
def test_wrong_lengths_raise_value_error(model, call):
    with pytest.raises(ValueError, match="length 7"):
        call(model)


def test_errors_map_to_value_error(model, tmp_path):
    with pytest.raises(ValueError, match="nonexistent.urdf"):
        surfctl.RobotModel.from_urdf(str(tmp_path / "nonexistent.urdf"), "base_link", "tool_link")
    bad = tmp_path / "bad.urdf"
    bad.write_text("<robot name='x'><link name='a'>")
    with pytest.raises(ValueError, match="not a valid URDF"):
        surfctl.RobotModel.from_urdf(str(bad), "a", "a")
    with pytest.raises(ValueError, match="unknown tool link 'hand'"):
        surfctl.RobotModel.from_urdf(str(surfctl.data_path("pa10.urdf")), "base_link", "hand")
    with pytest.raises(ValueError, match="is not below base link 'link5'"):
        surfctl.RobotModel.from_urdf(str(surfctl.data_path("pa10.urdf")), "link5", "link2")
    with pytest.raises(ValueError, match=r"q\[3\]"):
        model.forward_kinematics([0, 0, 0, np.nan, 0, 0, 0])
    with pytest.raises(ValueError, match="velocity limit of joint 'j2'"):
        model.set_velocity_limits([1, 0, 1, 1, 1, 1, 1])
    with pytest.raises(ValueError, match="tool_offset"):
        surfctl.pa10(tool_offset=(0.0, 0.1))
    with pytest.raises(ValueError, match="link 'elbow'"):
        model.link_pose(np.zeros(7), "elbow")
    with pytest.raises(ValueError, match="4x4"):
        model.base_placement = np.eye(3)


def test_cli_model_summary(capsys):
    from surfctl.cli.main import main
    assert main(["model", "pa10"]) == 0
    out = capsys.readouterr().out
    assert "7 joints" in out and "j7" in out
