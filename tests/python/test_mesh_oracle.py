"""Mesh robots against an independent oracle (docs/body-model.md): Pinocchio + coal compute
the distance between each chain link's URDF collision geometry and each obstacle along the
logged runs. A robot x task matrix (Panda, UR5, xArm7 with STL meshes; the PA10 with
primitives), each pressing a sphere with an obstacle placed next to its elbow: surfctl's
clearance is conservative (never above the oracle's) and at most the covering's overshoot
below it, every claim holds, and the oracle confirms the real geometry stays clear. The
no-false-pass test: with a link's collision geometry taken out (a hole, allowed), a run that
drives that link through an obstacle does not report PASS, while the oracle sees the overlap.
Runs are short (1 s of stabilization, no path) and the oracle samples every 40th step."""
import copy
import re
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
import coal

import surfctl
from surfctl.scenario.build import rpy_matrix
from surfctl.errors import ScenarioError
from surfctl.scenario.loading import scenario_from_dict
from surfctl.run.simulation import Simulation
from surfctl.run.summary import summarize

from mesh_robots import ROBOTS, Oracle, _tf, body_geometry, pin_configuration, shape_points

ORACLE_EVERY = 40
GAP = 0.05  # m: the obstacle's distance from the arm's real geometry at the target posture
SEMI_AXES = (0.04, 0.04, 0.04)
# Robot, elbow link, tool offset, sphere surface centre: each presses the top of a 0.15 m
# sphere in front of it; the obstacle goes beside its elbow, GAP from its meshes at the target.
MATRIX = {
    "panda": ("panda_link4", (0.0, 0.0, 0.15), (0.45, 0.0, 0.15)),
    "ur5": ("forearm_link", (0.0, 0.0, 0.05), (0.0, 0.45, 0.10)),
    "xarm7": ("link4", (0.0, 0.0, 0.05), (0.45, 0.0, 0.15)),
    "pa10": ("link4", (0.0, 0.0, 0.10), (0.0, 0.0, -0.35)),
}


def scenario_dict(name, obstacle=None):
    robot = ROBOTS[name]
    elbow, offset, centre = MATRIX[name]
    c = np.array(centre)
    top = c + np.array([0.0, 0.0, 0.15])
    base = (0.0, -0.8, -0.5) if name == "pa10" else (0.0, 0.0, 0.0)
    data = {
        "name": f"matrix-{name}",
        "robot": {"urdf": robot.urdf if name != "pa10" else "pa10", "base_link": robot.base_link,
                  "tool_link": robot.tool_link, "tool_offset": list(offset), "base_position": list(base)},
        "surface": {"type": "sphere", "center": list(c), "radius": 0.15, "stiffness": 100.0, "damping": 2.0},
        "task": {"start_tool_position": list(top + np.array([0.0, 0.0, 0.15])), "target": list(top),
                 "desired_force": 2.0, "delta": 0.03, "approach_timeout": 10.0, "stabilize_duration": 1.0,
                 "track_settle": 0.0},
    }
    if name == "pa10":
        data["surface"]["center"] = [0.0, 0.0, -0.35]
    if obstacle is not None:
        data["obstacles"] = [{"center": list(obstacle), "semi_axes": list(SEMI_AXES)}]
    return data


def elbow_obstacle(name):
    """Beside the elbow link at the target posture, away from the base's z axis, moved in until
    coal puts the arm's real geometry GAP from it (bisection on the distance)."""
    sim = Simulation(scenario_from_dict(scenario_dict(name), source=f"{name}.toml"))
    elbow = MATRIX[name][0]
    p = np.array(sim.model.link_pose(sim.q_target, elbow))[:3, 3]
    base = np.array(sim.model.base_placement)[:3, 3]
    out = p - base
    out[2] = 0.0
    out = out / np.linalg.norm(out) if np.linalg.norm(out) > 1e-6 else np.array([1.0, 0.0, 0.0])
    gap = posture_gap(name, sim, sim.q_target)
    # Either side of the elbow; the first whose obstacle the scenario accepts (the start
    # posture, chosen by its own IK, may sweep through one side).
    refusals = []
    for side in (np.cross([0.0, 0.0, 1.0], out), np.cross(out, [0.0, 0.0, 1.0])):
        lo, hi = 0.0, 0.5
        for _ in range(20):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if gap(p + mid * side) < GAP else (lo, mid)
        try:
            Simulation(scenario_from_dict(scenario_dict(name, p + hi * side), source=f"{name}.toml"))
        except ScenarioError as exc:
            refusals.append(str(exc))
            continue
        return p + hi * side
    raise AssertionError(f"{name}: no side of the elbow takes an obstacle: {refusals}")


def posture_gap(name, sim, q):
    """centre -> coal's distance from the chain's collision geometry at q to the obstacle there."""
    oracle = Oracle(ROBOTS[name].urdf)
    oracle.place(pin_configuration(oracle, sim.model, q))
    root_T_world = oracle.data.oMf[oracle.model.getFrameId(sim.model.base_link)] * \
        pin.SE3(np.array(sim.model.base_placement)).inverse()
    shape = coal.Ellipsoid(*SEMI_AXES)
    geoms = list(body_geometry(oracle, sim.model))
    return lambda c: min(oracle.distance(g, shape, root_T_world * pin.SE3(np.eye(3), np.asarray(c))) for g, _, _ in geoms)


def oracle_clearances(name, sim, log, obstacles):
    """coal's smallest distance, per sampled step, from the chain's collision geometry and the tip
    to the obstacles; and the steps sampled."""
    robot = ROBOTS[name]
    oracle = Oracle(robot.urdf)
    shapes = [(coal.Ellipsoid(*o.semi_axes), pin.SE3(rpy_matrix(o.rotation_rpy), np.array(o.center)))
              for o in obstacles]
    tip = coal.Sphere(sim.scenario.robot.tip_radius)
    geoms = list(body_geometry(oracle, sim.model))
    steps = list(range(0, len(log), ORACLE_EVERY)) + [len(log) - 1]
    oracle.place(pin_configuration(oracle, sim.model, log.q[0]))
    # surfctl's world = base placement x the base link; Pinocchio's = the URDF root.
    root_T_base = oracle.data.oMf[oracle.model.getFrameId(sim.model.base_link)]
    root_T_world = root_T_base * pin.SE3(np.array(sim.model.base_placement)).inverse()
    out = []
    for k in steps:
        oracle.place(pin_configuration(oracle, sim.model, log.q[k]))
        best = np.inf
        for shape, pose in shapes:
            local = root_T_world * pose
            for g, _, _ in geoms:
                best = min(best, oracle.distance(g, shape, local))
            tip_pose = pin.SE3(np.eye(3), np.array(sim.model.forward_kinematics(log.q[k]))[:3, 3])
            best = min(best, coal_distance(tip, tip_pose, shape, pose))
        out.append(best)
    return np.array(steps), np.array(out)


def coal_distance(a, pa, b, pb):
    result = coal.DistanceResult()
    coal.distance(a, _tf(pa), b, _tf(pb), coal.DistanceRequest(),
                  result)
    return result.min_distance


def worst_overshoot(sim):
    return max(l["overshoot"] for l in sim.body_report["links"] if l["overshoot"] is not None)


@pytest.mark.parametrize("name", sorted(MATRIX))
def test_matrix_claims_hold_and_the_oracle_confirms(name):
    obstacle = elbow_obstacle(name)
    s = scenario_from_dict(scenario_dict(name, obstacle), source=f"{name}.toml")
    sim = Simulation(s)
    assert sim.body_report["complete"]
    log = sim.run()
    summary = summarize(log, s)
    failed = [c["name"] for c in summary["claims"] if c["status"] == "fail"]
    steps, truth = oracle_clearances(name, sim, log, s.obstacles)
    ours = log.min_obstacle_clearance[steps]
    over = worst_overshoot(sim)
    print(f"{name}: passed={summary['passed']} failed={failed} max_rate_ratio="
          f"{summary['max_joint_velocity_ratio']:.3f} min clearance ours {ours.min():.4f} oracle {truth.min():.4f} "
          f"overshoot {over:.4f} steps {len(log)}")
    assert np.all(ours <= truth + 1e-6), "surfctl's clearance exceeds the mesh's"
    assert np.all(truth - ours <= over + 1e-6), "surfctl's clearance is more conservative than its overshoot says"
    assert truth.min() > 0.0
    assert summary["passed"], failed


def without_collision(urdf: str, link: str) -> str:
    text = Path(urdf).read_text()
    head, rest = text.split(f'<link name="{link}">', 1)
    body, tail = rest.split("</link>", 1)
    return head + f'<link name="{link}">' + re.sub(r"<collision.*?</collision>", "", body, flags=re.S) + "</link>" + tail


def test_no_false_pass_with_a_link_left_out():
    """The Panda's elbow link without collision geometry (an allowed hole) and a small obstacle
    on its real mesh at the start, clear of every other link's spheres: the run goes ahead
    (nothing modelled touches the obstacle) and does not pass; coal sees the overlap."""
    name = "panda"
    elbow = MATRIX[name][0]
    urdf = Path(ROBOTS[name].urdf).with_name("panda_no_elbow_test.urdf")
    urdf.write_text(without_collision(ROBOTS[name].urdf, elbow))
    try:
        data = scenario_dict(name)
        data["robot"].update(urdf=str(urdf), allow_missing_collision=True)
        _, s = obstacle_on_link_at_start(name, data, elbow, 0.015, 0.03, "panda-hole.toml")
        sim = Simulation(s)
        assert sim.body_report["missing_links"] == [elbow]
        log = sim.run()
        summary = summarize(log, s)
        steps, truth = oracle_clearances(name, sim, log, s.obstacles)
        print(f"no-false-pass: oracle min clearance {truth.min():.4f} m (ours {log.min_obstacle_clearance.min():.4f}), "
              f"passed {summary['passed']}")
        assert truth.min() < 0.0  # the real elbow mesh overlaps the obstacle
        assert summary["passed"] is False
        assert summary["body_model_complete"] is False
    finally:
        urdf.unlink()


def test_an_obstacle_on_the_fingers_off_the_chain_does_not_pass():
    """The Panda's fingers hang off the chain (tool link panda_hand, passive finger joints held
    closed). A 1 cm obstacle on the left finger's real geometry at the start, clear of every other
    link's spheres: the set-up refuses the start, naming the finger's sphere (before the fingers
    were in the body model it was accepted). The same obstacle where the finger is at the target
    posture: the target's IK finds no posture that keeps the fingers clear, and says so. (The
    matrix run above checks the fingers' clearance against coal along a run.)"""
    name, finger = "panda", "panda_leftfinger"
    sim0, s = obstacle_on_link_at_start(name, scenario_dict(name), finger, 0.01, 0.012, "panda-fingers.toml")
    assert any(l["link"] == finger and l["attached_to"] == "panda_hand" and l["spheres"] > 0
               for l in sim0.body_report["links"])
    with pytest.raises(ScenarioError, match=r"at this start the pair panda_leftfinger/\d+/\d+ x obstacle 0 overlaps"):
        Simulation(s)
    p, free = point_only_on(name, sim0, finger, np.array(sim0.q_target))
    assert free > 0.012
    data = scenario_dict(name)
    data["obstacles"] = [{"center": list(p), "semi_axes": [0.01] * 3}]
    with pytest.raises(ScenarioError, match=r"no feasible q_d .* clearance 'panda_leftfinger/\d+/\d+ x obstacle 0'"):
        Simulation(scenario_from_dict(data, source="panda-fingers.toml"))


def test_fingers_pressed_into_the_surface_are_a_collision_naming_them():
    """The Panda's tip 10 cm beyond panda_hand is inside the closed fingers (they end 11.3 cm out):
    pressing, the fingers reach the surface. The body model sees it — a fatal collision event
    naming the finger and its carrier — where, without the fingers, the run passed."""
    data = scenario_dict("panda")
    data["robot"]["tool_offset"] = [0.0, 0.0, 0.10]
    s = scenario_from_dict(data, source="panda-short-tip.toml")
    sim = Simulation(s)
    log = sim.run()
    hits = [e["description"] for e in sim.events if e["type"] == "collision"]
    assert any(f"link 'panda_{side}finger' (carried by 'panda_hand') and the surface" in h
               for h in hits for side in ("left", "right")), hits
    summary = summarize(log, s)
    assert summary["passed"] is False
    left = next(l for l in summary["body_model"]["links"] if l["link"] == "panda_leftfinger")
    assert left["attached_to"] == "panda_hand" and left["passive_joints"] == {"panda_finger_joint1": 0.0}
    assert left["spheres"] > 0 and left["uncovered"] is None


def obstacle_on_link_at_start(name, data, link, radius, min_free, source):
    """The scenario `data` started at its own start posture q0 with a ball of `radius` centred on
    the point of `link`'s real geometry farthest from every other link's spheres (at least
    `min_free` from them); returns the simulation without the obstacle and the scenario."""
    sim0 = Simulation(scenario_from_dict(copy.deepcopy(data), source=source))
    q0 = np.array(sim0.q0)
    p, free = point_only_on(name, sim0, link, q0)
    assert free > min_free, f"no point of {link} is {min_free} m clear of the other links' spheres ({free:.3f} m)"
    data = copy.deepcopy(data)
    data["task"]["start_joints"] = list(q0)
    del data["task"]["start_tool_position"]
    data["obstacles"] = [{"center": list(p), "semi_axes": [radius] * 3}]
    return sim0, scenario_from_dict(data, source=source)


def point_only_on(name, sim, link, q):
    """A vertex (a surface sample of a primitive) of `link`'s collision geometry at posture q (world, coal's reading, passive joints
    where surfctl holds them) farthest from surfctl's spheres of every other link (a carrier's
    and the links it carries are other links), and that distance."""
    oracle = Oracle(ROBOTS[name].urdf)
    oracle.place(pin_configuration(oracle, sim.model, q))
    root_T_base = oracle.data.oMf[oracle.model.getFrameId(sim.model.base_link)]
    world_T_root = pin.SE3(np.array(sim.model.base_placement)) * root_T_base.inverse()
    names = list(sim.model.link_names)
    others = []
    for b in sim.scene.body_spheres:
        if not b.name.startswith(link + "/"):
            T = np.array(sim.model.link_pose(q, names[b.link]))
            others.append((T[:3, :3] @ np.array(b.center) + T[:3, 3], b.radius))
    centres = np.array([c for c, _ in others])
    radii = np.array([r for _, r in others])
    best, where = -1.0, None
    for g, owner, _ in body_geometry(oracle, sim.model):
        if owner != link:
            continue
        for v in shape_points(oracle.geom.geometryObjects[g].geometry, 1):
            p = world_T_root.act(oracle.gdata.oMg[g].act(v))
            d = (np.linalg.norm(centres - p, axis=1) - radii).min()
            if d > best:
                best, where = d, p
    return where, best
