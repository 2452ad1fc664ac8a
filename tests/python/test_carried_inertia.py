"""The masses of the links off the chain are in the dynamics (docs/body-model.md, "Links off
the chain"): surfctl's mass matrix, gravity torques and inverse dynamics at random q against
Pinocchio's on the whole URDF (every link with its <inertial>), with every joint that is not on
surfctl's chain locked at surfctl's passive joint position (pinocchio.buildReducedModel)."""
import xml.etree.ElementTree as ET

import numpy as np
import pinocchio as pin
import pytest

from surfctl import _core

from mesh_robots import ROBOTS, Robot

# (robot, tool link, passive joint positions): the Panda's hand and fingers carried by
# panda_link7 (fingers closed, then opened), its fingers by the hand, the UR5's ee_link, the PA10.
CASES = {
    "panda_link7": (ROBOTS["panda"], "panda_link7", {}),
    "panda_link7_open": (ROBOTS["panda"], "panda_link7", {"panda_finger_joint1": 0.035}),
    "panda_hand": (ROBOTS["panda"], "panda_hand", {}),
    "ur5": (ROBOTS["ur5"], ROBOTS["ur5"].tool_link, {}),
    "pa10": (ROBOTS["pa10"], ROBOTS["pa10"].tool_link, {}),
}
# The carried mass each case must have (kg, from the URDFs), so that the match is not vacuous.
CARRIED_MASS = {"panda_link7": 0.73 + 2 * 0.015, "panda_link7_open": 0.73 + 2 * 0.015, "panda_hand": 2 * 0.015,
                "ur5": 0.0, "pa10": 0.0}


class Oracle:
    """Pinocchio's model of the whole URDF, reduced to surfctl's chain joints."""

    def __init__(self, robot: Robot, model: "_core.RobotModel"):
        full = pin.buildModelFromUrdf(robot.urdf)
        chain = {j.name for j in model.joints}
        held = {j.name: j.position for j in model.passive_joints}
        q_lock = pin.neutral(full)
        lock = []
        for jid in range(1, full.njoints):
            name = full.names[jid]
            if name in chain:
                continue
            lock.append(jid)
            if name in held:
                q_lock[full.joints[jid].idx_q] = held[name]
        self.model = pin.buildReducedModel(full, lock, q_lock)
        self.data = self.model.createData()
        # surfctl's joint i at Pinocchio's velocity index (revolute / prismatic joints: nq = nv = 1).
        self.index = [self.model.joints[self.model.getJointId(j.name)].idx_v for j in model.joints]
        assert all(self.model.joints[self.model.getJointId(j.name)].nq == 1 for j in model.joints)
        # surfctl's base placed where Pinocchio has it (the URDF root may sit above the base link).
        pin.framesForwardKinematics(self.model, self.data, pin.neutral(self.model))
        self.world_T_base = self.data.oMf[self.model.getFrameId(model.base_link)].homogeneous

    def q(self, q: np.ndarray) -> np.ndarray:
        out = np.zeros(self.model.nq)
        out[self.index] = q
        return out

    def reorder(self, v: np.ndarray) -> np.ndarray:
        return v[self.index]

    def mass_matrix(self, q: np.ndarray) -> np.ndarray:
        M = pin.crba(self.model, self.data, self.q(q))
        M = np.triu(M) + np.triu(M, 1).T
        return M[np.ix_(self.index, self.index)]

    def gravity(self, q: np.ndarray) -> np.ndarray:
        return self.reorder(pin.computeGeneralizedGravity(self.model, self.data, self.q(q)))

    def rnea(self, q, qd, qdd) -> np.ndarray:
        return self.reorder(pin.rnea(self.model, self.data, self.q(q), self.q(qd), self.q(qdd)))


def surfctl_model(case: str) -> "_core.RobotModel":
    robot, tool, passive = CASES[case]
    model = _core.RobotModel.from_urdf(robot.urdf, robot.base_link, tool)
    if passive:
        model.set_passive_joint_positions(list(passive.items()))
    return model


def urdf_inertia(urdf: str, link: str) -> "pin.Inertia":
    """A link's own <inertial> read from the URDF text (Pinocchio's model merges fixed children into it)."""
    inertial = ET.parse(urdf).getroot().find(f"link[@name='{link}']/inertial")
    origin = inertial.find("origin")
    xyz = np.fromstring(origin.get("xyz", "0 0 0"), sep=" ") if origin is not None else np.zeros(3)
    rpy = np.fromstring(origin.get("rpy", "0 0 0"), sep=" ") if origin is not None else np.zeros(3)
    i = {k: float(v) for k, v in inertial.find("inertia").attrib.items()}
    I = np.array([[i["ixx"], i["ixy"], i["ixz"]], [i["ixy"], i["iyy"], i["iyz"]], [i["ixz"], i["iyz"], i["izz"]]])
    R = pin.rpy.rpyToMatrix(rpy)
    return pin.Inertia(float(inertial.find("mass").get("value")), xyz, R @ I @ R.T)


def relative(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.linalg.norm(a - b) / np.linalg.norm(b))


@pytest.mark.parametrize("case", sorted(CASES))
def test_dynamics_match_pinocchio_on_the_whole_urdf(case):
    model = surfctl_model(case)
    oracle = Oracle(CASES[case][0], model)
    model.base_placement = oracle.world_T_base
    carried = sum(a.has_mass for a in model.attached_links if a.chain_link > 0)
    assert (carried > 0) == (CARRIED_MASS[case] > 0)
    # Pinocchio's total mass below the root equals surfctl's moving mass plus what is fixed to the base.
    total = sum(i.mass for i in oracle.model.inertias[1:])
    assert model.moving_mass == pytest.approx(total, rel=1e-12), (model.moving_mass, total)
    rng = np.random.default_rng(13)
    lower, upper = (np.asarray(v) for v in model.position_limits)
    worst = worst_mass = 0.0
    for _ in range(10):
        q = rng.uniform(np.maximum(lower, -3.0), np.minimum(upper, 3.0))
        qd, qdd = rng.normal(size=model.dof), rng.normal(size=model.dof)
        # M: surfctl's composite-rigid-body algorithm against Pinocchio's; G and τ: KDL's RNE.
        mass = relative(np.asarray(model.mass_matrix(q)), oracle.mass_matrix(q))
        errors = (mass, relative(np.asarray(model.gravity(q)), oracle.gravity(q)),
                  relative(np.asarray(model.inverse_dynamics(q, qd, qdd)), oracle.rnea(q, qd, qdd)))
        worst_mass = max(worst_mass, mass)
        worst = max(worst, *errors)
    print(f"{case}: worst relative error {worst:.1e} (M {worst_mass:.1e})")
    assert worst < 1e-12  # measured ≤ 8e-16 (2026-12-15)


def test_the_hand_would_be_missed_without_its_mass():
    # The comparison above can fail: Pinocchio with panda_link7 alone (the hand and fingers
    # weightless, as surfctl had them) is far from surfctl's gravity torques.
    model = surfctl_model("panda_link7")
    oracle = Oracle(CASES["panda_link7"][0], model)
    jid = oracle.model.getJointId("panda_joint7")
    link7_alone = urdf_inertia(CASES["panda_link7"][0].urdf, "panda_link7")
    assert oracle.model.inertias[jid].mass == pytest.approx(link7_alone.mass + CARRIED_MASS["panda_link7"], rel=1e-9)
    q = np.array([0.3, -0.4, 0.2, -1.8, 0.1, 1.6, 0.7])
    g = np.asarray(model.gravity(q))
    assert relative(g, oracle.gravity(q)) < 1e-9
    oracle.model.inertias[jid] = link7_alone
    assert relative(g, oracle.gravity(q)) > 1e-2
