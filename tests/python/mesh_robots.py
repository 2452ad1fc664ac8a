"""The test robots of the mesh body model (docs/body-model.md): Franka Panda (STL meshes and
the primitive variant), UR5 (STL), xArm7 (STL) from the PyPI package example-robot-data (a
test dependency), and the shipped PA10 (primitives); and Pinocchio + coal (PyPI `pin`) as the
independent loader of their collision geometry and the oracle of mesh distances."""
from __future__ import annotations

import sysconfig
from pathlib import Path
from typing import Dict, Iterator, NamedTuple, Tuple

import numpy as np
import coal
import pinocchio as pin

import surfctl

SHARE = Path(sysconfig.get_paths()["purelib"]) / "cmeel.prefix" / "share"
ROBOTS_DIR = SHARE / "example-robot-data" / "robots"


class Robot(NamedTuple):
    urdf: str
    base_link: str
    tool_link: str


ROBOTS: Dict[str, Robot] = {
    "panda": Robot(str(ROBOTS_DIR / "panda_description/urdf/panda.urdf"), "panda_link0", "panda_hand"),
    "panda_collision": Robot(str(ROBOTS_DIR / "panda_description/urdf/panda_collision.urdf"), "panda_link0",
                             "panda_hand"),
    "ur5": Robot(str(ROBOTS_DIR / "ur_description/urdf/ur5_robot.urdf"), "base_link", "tool0"),
    "xarm7": Robot(str(ROBOTS_DIR / "xarm_description/urdf/xarm7.urdf"), "link_base", "link_eef"),
    "pa10": Robot(str(surfctl.data_path("pa10.urdf")), "base_link", "tool_link"),
}


class Oracle:
    """Pinocchio's model and coal's collision geometry of a URDF (its own loaders: package://
    through package_dirs, the URDF scale and origin applied by Pinocchio)."""

    def __init__(self, urdf: str):
        self.model = pin.buildModelFromUrdf(urdf)
        self.geom = pin.buildGeomFromUrdf(self.model, urdf, pin.COLLISION, package_dirs=[str(SHARE)])
        self.data = self.model.createData()
        self.gdata = self.geom.createData()

    def link_of(self, k: int) -> str:
        return self.model.frames[self.geom.geometryObjects[k].parentFrame].name

    def place(self, q_pin: np.ndarray) -> None:
        pin.framesForwardKinematics(self.model, self.data, q_pin)
        pin.updateGeometryPlacements(self.model, self.data, self.geom, self.gdata, q_pin)

    def points_in_link(self, k: int, samples: int = 4, frame: str = "") -> np.ndarray:
        """Vertices and barycentric samples of the triangles (meshes), or surface samples
        (primitives) of geometry k, in its link's frame or the named link's (placements of place())."""
        g = self.geom.geometryObjects[k]
        pts = shape_points(g.geometry, samples)
        parent = self.model.getFrameId(frame) if frame else g.parentFrame
        lMg = self.data.oMf[parent].inverse() * self.gdata.oMg[k]
        return pts @ lMg.rotation.T + lMg.translation

    def distance(self, k: int, shape: coal.CollisionGeometry, pose: pin.SE3) -> float:
        """coal's distance between geometry k (placed by place()) and `shape` at `pose` (world)."""
        result = coal.DistanceResult()
        coal.distance(self.geom.geometryObjects[k].geometry, _tf(self.gdata.oMg[k]),
                      shape, _tf(pose), coal.DistanceRequest(), result)
        return result.min_distance


def shape_points(shape, samples: int) -> np.ndarray:
    if isinstance(shape, coal.BVHModelOBBRSS) or hasattr(shape, "tri_indices"):
        v = np.array(shape.vertices())
        out = [v]
        w = [(i / samples, j / samples) for i in range(samples + 1) for j in range(samples + 1 - i)]
        tris = np.array([[shape.tri_indices(t)[i] for i in range(3)] for t in range(shape.num_tris)])
        for a, b in w:
            out.append((1 - a - b) * v[tris[:, 0]] + a * v[tris[:, 1]] + b * v[tris[:, 2]])
        return np.vstack(out)
    rng = np.random.default_rng(0)
    n = 400
    d = rng.normal(size=(n, 3))
    d /= np.linalg.norm(d, axis=1)[:, None]
    if isinstance(shape, coal.Sphere):
        return shape.radius * d
    if isinstance(shape, coal.Box):
        h = np.array(shape.halfSide)
        corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) * h
        return np.vstack([corners, np.clip(d * np.abs(h).max() * 3, -h, h)])
    if isinstance(shape, coal.Cylinder):
        a = rng.uniform(0, 2 * np.pi, n)
        z = rng.uniform(-shape.halfLength, shape.halfLength, n)
        rim = np.array([[shape.radius * np.cos(t), shape.radius * np.sin(t), s * shape.halfLength]
                        for t in np.linspace(0, 2 * np.pi, 64) for s in (-1, 1)])
        return np.vstack([np.c_[shape.radius * np.cos(a), shape.radius * np.sin(a), z], rim])
    raise AssertionError(f"no sampler for {type(shape).__name__}")


def pin_configuration(oracle: Oracle, model: "surfctl.RobotModel", q: np.ndarray) -> np.ndarray:
    """Pinocchio's q for surfctl's joint vector and passive joints' positions (by joint name;
    other joints at neutral)."""
    qp = pin.neutral(oracle.model)
    values = [(j.name, q[i]) for i, j in enumerate(model.joints)]
    values += [(j.name, j.position) for j in model.passive_joints]
    for name, value in values:
        jid = oracle.model.getJointId(name)
        idx = oracle.model.joints[jid].idx_q
        if oracle.model.joints[jid].nq == 2:  # a continuous joint: (cos, sin)
            qp[idx:idx + 2] = (np.cos(value), np.sin(value))
        else:
            qp[idx] = value
    return qp


def chain_geometry(oracle: Oracle, model) -> Iterator[Tuple[int, str]]:
    """(geometry index, link) for every collision geometry of a link of surfctl's chain."""
    names = set(model.link_names)
    for k in range(len(oracle.geom.geometryObjects)):
        if oracle.link_of(k) in names:
            yield k, oracle.link_of(k)


def body_geometry(oracle: Oracle, model) -> Iterator[Tuple[int, str, str]]:
    """(geometry index, link, carrier) for every collision geometry of a chain link (its own
    carrier) or of a link off the chain (the chain link carrying it in surfctl's body model)."""
    names = list(model.link_names)
    carrier = {n: n for n in names}
    carrier.update({a.name: names[a.chain_link] for a in model.attached_links})
    for k in range(len(oracle.geom.geometryObjects)):
        link = oracle.link_of(k)
        if link in carrier:
            yield k, link, carrier[link]


def _tf(M: "pin.SE3") -> "coal.Transform3s":
    return coal.Transform3s(np.array(M.rotation), np.array(M.translation))
