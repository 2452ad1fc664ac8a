#!/usr/bin/env python3
"""Peer baseline: a QP differential-IK controller (Pink on Pinocchio, DAQP through qpsolvers)
against surfctl's approach, side by side on a fixed random set of variants of the paper
scenario (bench/README.md, "Peer: differential IK").

The peer is what a user would pick instead of surfctl for "bring the tool to that pose":
every 2.5 ms (400 Hz) one QP in the joint rates v,

    min_v  ‖J v − gain·e/dt‖²_W + damping‖v‖²
    s.t.   the joint position limits (Pink's ConfigurationLimit), |v_i| ≤ u_max,i (VelocityLimit),
           a control barrier on every body-sphere × obstacle and tip × obstacle distance with a
           2 cm margin (Pink's SelfCollisionBarrier on coal distances: the obstacles are
           geometry objects of the universe, so only those pairs are in the model),

then q ← q ⊕ v dt (a kinematic plant). It starts from surfctl's own start configuration and
drives the tool-tip frame to the pose of surfctl's own target configuration (the tip centre on
the belt's middle level, the tool along −N). The bodies are surfctl's body spheres (the same
body model, so clearances compare like with like) and the tool tip sphere; the surface is not
an obstacle for it, as for any pose-to-pose controller.

Both are measured by the same oracle along their trajectories: surfctl's Ellipsoid and
ClearanceQuery at every step.

    pip install ".[bench]"                      # then a NEW interpreter (the pin wheel's .pth)
    python bench/peer_pink.py                   # 18 variants, peer + surfctl kinematic + dynamic
    python bench/peer_pink.py --selection margin --no-peer    # surfctl with the previous target rule
    python bench/peer_pink.py --json results/peer_pink.json

Variant k (seeds 0, 1, ... until `--count` are feasible): the paper scenario with the start tool
point moved by U(±0.08 m) per axis, the target point moved by U(±0.15 m) in x and U(±0.10 m)
in z and projected onto the ellipsoid, each obstacle centre moved by U(±0.05 m) per axis
(numpy default_rng(k)); feasible = surfctl's set-up accepts it (start and target IK with their
margins, the set-up checks).
"""
from __future__ import annotations

import argparse
import dataclasses
import json
import multiprocessing
import platform
import sys
import time
from pathlib import Path
from typing import Any, Dict, List, Optional

import numpy as np

CONTACT_TOLERANCE = 2e-3  # m: "reached" = tip centre within 2 mm of the target tip centre
HORIZON = 10.0            # s of simulated time per run (approach timeout of every method)
STABILIZE = 1.0           # s held at the target after the approach (surfctl's Stabilize phase)
BARRIER_PAIRS = 10        # the peer's barrier rows per step: its closest body × obstacle pairs


def variant(base, k: int):
    """The paper scenario perturbed by numpy default_rng(k) (module docstring); no path."""
    from surfctl import _core

    rng = np.random.default_rng(k)
    sf = base.surface
    surface = _core.Ellipsoid(np.array(sf.center), np.array(sf.semi_axes))
    start = np.array(base.task.start_tool_position) + rng.uniform(-0.08, 0.08, 3)
    target = np.array(base.task.target) + rng.uniform([-0.15, 0.0, -0.10], [0.15, 0.0, 0.10])
    target = np.asarray(surface.project(target).point)
    obstacles = tuple(dataclasses.replace(o, center=tuple(np.array(o.center) + rng.uniform(-0.05, 0.05, 3)))
                      for o in base.obstacles)
    task = dataclasses.replace(base.task, start_tool_position=tuple(start), target=tuple(target),
                               approach_timeout=HORIZON, stabilize_duration=STABILIZE,
                               path=dataclasses.replace(base.task.path, type="none"))
    return dataclasses.replace(base, task=task, obstacles=obstacles, name=f"paper-variant-{k}")


def feasible_variants(count: int, max_tries: int = 200):
    from surfctl import ScenarioError, Simulation, load_scenario

    base = load_scenario("paper")
    out = []
    for k in range(max_tries):
        scenario = variant(base, k)
        try:
            Simulation(scenario)
        except ScenarioError:
            continue
        out.append((k, scenario))
        if len(out) == count:
            return out
    raise SystemExit(f"only {len(out)} feasible variants among seeds 0..{max_tries - 1}")


class Oracle:
    """The measures of a trajectory, by surfctl's own geometry (the same for every method)."""

    def __init__(self, sim):
        from surfctl import _core

        self.model, self.scene, self.sim = sim.model, sim.scene, sim
        self.query = _core.ClearanceQuery(sim.model, sim.scene)
        self.kinds = [_core.ClearanceKind.BODY_OBSTACLE, _core.ClearanceKind.TIP_OBSTACLE]
        self.tip_radius = sim.scene.tip_radius
        self.target_tip = np.asarray(sim.target.tip_target)
        self.u_max = np.asarray(sim.model.velocity_limits)

    def depth(self, tip: np.ndarray) -> float:
        """How far the tip sphere's deepest point is inside the surface (m; < 0: clear of it)."""
        return self.tip_radius - self.sim.surface.project(tip).signed_distance

    def obstacle_clearance(self, q: np.ndarray) -> float:
        self.query.evaluate(self.model, q)
        return min(self.query.min_value_of(k) for k in self.kinds)


def measures(oracle: Oracle, t: np.ndarray, tip: np.ndarray, depth: np.ndarray, clearance: np.ndarray,
             rate_ratio: np.ndarray, eps_d: float) -> Dict[str, Any]:
    err = np.linalg.norm(tip - oracle.target_tip, axis=1)
    reached = np.flatnonzero(err <= CONTACT_TOLERANCE)
    touched = np.flatnonzero(depth > 0.0)
    return {
        "reached": bool(reached.size), "t_reach": float(t[reached[0]]) if reached.size else None,
        "t_contact": float(t[touched[0]]) if touched.size else None,
        "max_depth": float(depth.max()),
        # Past the commanded press: the target itself has the tip ε_d deep (the spring's F_d).
        "penetration": float(max(0.0, depth.max() - eps_d)),
        "min_clearance": float(clearance.min()), "max_rate_ratio": float(rate_ratio.max()),
        "final_error": float(err[-1]),
    }


def run_surfctl(scenario, controller: str, selection: str) -> Dict[str, Any]:
    from surfctl import Simulation

    sim = Simulation(scenario.with_overrides(controller=controller))
    if selection == "margin":
        _retarget_by_margin(sim)
    oracle = Oracle(sim)
    w0 = time.perf_counter()
    log = sim.run()
    wall = time.perf_counter() - w0
    tip = np.asarray(log.tool)
    depth = np.array([oracle.depth(p) for p in tip])
    clearance = np.minimum(np.asarray(log.min_obstacle_clearance), np.inf)
    out = measures(oracle, np.asarray(log.time), tip, depth, clearance, np.asarray(log.max_velocity_ratio),
                   scenario.eps_d)
    out.update(wall=wall, travel_time=float(sim.target.travel_time), stop=sim.stop_reason)
    return out


def _retarget_by_margin(sim) -> None:
    """The previous target rule (the largest margin score, no travel-time ranking), for the before column."""
    from surfctl import _core

    opts = _core.SurfaceIkOptions(selection=_core.TargetSelection.MARGIN)
    sim.target = _core.solve_surface_target(sim.model, sim.scene, sim.belt, np.array(sim.scenario.task.target),
                                            seed=sim.q0, options=opts)
    sim.q_target = np.array(sim.target.q)
    t = sim.scenario.task
    sim.plan = _core.TaskPlan(q_target=sim.q_target, approach_timeout=t.approach_timeout,
                              stabilize_duration=t.stabilize_duration, track_settle=t.track_settle)
    sim._sim = _core.Simulation(sim.model, sim.scene, sim.belt, sim.plan, sim.params, sim.options, sim.q0)


class PinkPeer:
    """Pinocchio model of surfctl's robot (same URDF, base placement, tool point, body spheres)."""

    def __init__(self, sim):
        import coal
        import pinocchio as pin

        s = sim.scenario
        self.pin = pin
        from surfctl import data_path

        urdf = str(data_path("pa10.urdf")) if s.robot.urdf == "pa10" else s.robot.urdf
        model = pin.buildModelFromUrdf(urdf)
        base = pin.SE3(np.asarray(sim.model.base_placement))
        # The URDF root sits at the base placement: move everything attached to the universe.
        for j in range(1, model.njoints):
            if model.parents[j] == 0:
                model.jointPlacements[j] = base * model.jointPlacements[j]
        for f in model.frames:
            if f.parentJoint == 0 and f.name != "universe":
                f.placement = base * f.placement
        tool = model.frames[model.getFrameId(s.robot.tool_link)]
        tip = pin.SE3(np.eye(3), np.array(s.robot.tool_offset))
        self.tip_frame = model.addFrame(pin.Frame("tool_tip", tool.parentJoint, model.getFrameId(s.robot.tool_link),
                                                  tool.placement * tip, pin.FrameType.OP_FRAME))
        lower, upper = sim.model.position_limits
        model.lowerPositionLimit = np.asarray(lower, dtype=float)
        model.upperPositionLimit = np.asarray(upper, dtype=float)
        model.velocityLimit = np.asarray(sim.model.velocity_limits, dtype=float)
        geom = pin.GeometryModel()
        bodies = []
        names = list(sim.model.link_names)
        for i, sphere in enumerate(sim.scene.body_spheres):
            frame = model.frames[model.getFrameId(names[sphere.link])]
            placement = frame.placement * pin.SE3(np.eye(3), np.asarray(sphere.center))
            bodies.append(geom.addGeometryObject(pin.GeometryObject(f"body{i}", frame.parentJoint, placement,
                                                                    coal.Sphere(sphere.radius))))
        bodies.append(geom.addGeometryObject(pin.GeometryObject("tip", tool.parentJoint, tool.placement * tip,
                                                                coal.Sphere(sim.scene.tip_radius))))
        for k, o in enumerate(s.obstacles):
            placement = pin.SE3(pin.rpy.rpyToMatrix(*o.rotation_rpy), np.array(o.center))
            ob = geom.addGeometryObject(pin.GeometryObject(f"obstacle{k}", 0, placement, coal.Ellipsoid(*o.semi_axes)))
            for b in bodies:
                geom.addCollisionPair(pin.CollisionPair(b, ob))
        self.model, self.geom = model, geom

    def tip(self, data) -> np.ndarray:
        return data.oMf[self.tip_frame].translation.copy()

    def run(self, q0: np.ndarray, q_target: np.ndarray, oracle: Oracle, eps_d: float,
            period: float) -> Dict[str, Any]:
        import pink
        from pink.barriers import SelfCollisionBarrier
        from pink.tasks import FrameTask

        pin = self.pin
        data = self.model.createData()
        pin.framesForwardKinematics(self.model, data, q_target)
        target_pose = data.oMf[self.tip_frame].copy()
        config = pink.Configuration(self.model, self.model.createData(), np.array(q0),
                                    collision_model=self.geom, collision_data=pin.GeometryData(self.geom))
        task = FrameTask("tool_tip", position_cost=1.0, orientation_cost=1.0)
        task.set_target(target_pose)
        # coal computes every pair's distance each step; the barrier rows are the closest
        # BARRIER_PAIRS of them (Pink's own selection), which keeps the QP small.
        barrier = SelfCollisionBarrier(n_collision_pairs=min(BARRIER_PAIRS, len(self.geom.collisionPairs)),
                                       d_min=0.02)
        steps = int(round((HORIZON + STABILIZE) / period))
        t, tips, depth, clearance, ratio = [], [], [], [], []
        settled = None  # step at which the tip came within 1e-6 m of the target pose's point
        w0 = time.perf_counter()
        for n in range(steps + 1):
            q = config.q
            t.append(n * period)
            tips.append(self.tip(config.data))
            depth.append(oracle.depth(tips[-1]))
            clearance.append(oracle.obstacle_clearance(q))
            if settled is None and np.linalg.norm(tips[-1] - target_pose.translation) < 1e-6:
                settled = n
            # Converged: it holds the pose from here on (the QP's answer is v ≈ 0), so STABILIZE
            # more seconds of it add nothing but wall time.
            if n == steps or (settled is not None and n - settled >= int(round(STABILIZE / period))):
                ratio.append(0.0)
                break
            v = pink.solve_ik(config, [task], period, solver="daqp", barriers=[barrier], safety_break=False)
            ratio.append(float(np.max(np.abs(v) / oracle.u_max)))
            config.integrate_inplace(v, period)
        wall = time.perf_counter() - w0
        out = measures(oracle, np.array(t), np.array(tips), np.array(depth), np.array(clearance), np.array(ratio),
                       eps_d)
        out.update(wall=wall)
        return out


def run_variant(job) -> Dict[str, Dict[str, Any]]:
    """Every method on one variant (a worker process: the peers share nothing)."""
    from surfctl import Simulation

    k, scenario, methods, selection = job
    row = {}
    for m in methods:
        if m.startswith("Pink"):
            sim = Simulation(scenario.with_overrides(controller="kinematic"))
            if selection == "margin":
                _retarget_by_margin(sim)
            peer = PinkPeer(sim)
            r = peer.run(sim.q0, sim.q_target, Oracle(sim), scenario.eps_d, scenario.plant.period)
            r["model_error"] = check_peer_model(peer, sim)
        else:
            r = run_surfctl(scenario, "kinematic" if "kinematic" in m else "dynamic", selection)
        r["seed"] = k
        row[m] = r
    return row


def _fmt(x: Optional[float]) -> str:
    return "–" if x is None else f"{x:.4f}"


def check_peer_model(peer: PinkPeer, sim) -> float:
    """The peer's tool tip at surfctl's target configuration against surfctl's own (m); must be ~0."""
    data = peer.model.createData()
    peer.pin.framesForwardKinematics(peer.model, data, np.asarray(sim.q_target))
    return float(np.linalg.norm(peer.tip(data) - np.asarray(sim.target.tip_target)))


def _median(values: List[Optional[float]]) -> Optional[float]:
    v = [x for x in values if x is not None]
    return float(np.median(v)) if v else None


def table(results: Dict[str, List[Dict[str, Any]]]) -> str:
    def f(x, spec="{:.2f}"):
        return "–" if x is None else spec.format(x)

    lines = ["| method | reached (≤ 2 mm) | median time to 2 mm [s] | first contact | median first contact [s] | "
             "runs past ε_d | max penetration past ε_d [mm] | max tip depth [mm] | min obstacle clearance [mm] | "
             "max rate ratio |", "|---|---|---|---|---|---|---|---|---|---|"]
    for name, rows in results.items():
        n = len(rows)
        past = [r["penetration"] for r in rows]
        lines.append(
            f"| {name} | {sum(r['reached'] for r in rows)}/{n} | {f(_median([r['t_reach'] for r in rows]))} | "
            f"{sum(r['t_contact'] is not None for r in rows)}/{n} | {f(_median([r['t_contact'] for r in rows]))} | "
            f"{sum(p > 1e-4 for p in past)}/{n} | {f(1e3 * max(past), '{:.1f}')} | "
            f"{f(1e3 * max(r['max_depth'] for r in rows), '{:.1f}')} | "
            f"{f(1e3 * min(r['min_clearance'] for r in rows), '{:.1f}')} | "
            f"{f(max(r['max_rate_ratio'] for r in rows), '{:.3f}')} |")
    return "\n".join(lines)


def main(argv: Optional[List[str]] = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--count", type=int, default=18, help="feasible variants (default 18)")
    ap.add_argument("--selection", choices=["travel", "margin"], default="travel",
                    help="surfctl's target rule: travel (the default of the library) or margin (the previous one)")
    ap.add_argument("--no-peer", action="store_true", help="surfctl only (no Pink needed)")
    ap.add_argument("--no-dynamic", action="store_true", help="skip surfctl's dynamic controller on ODE")
    ap.add_argument("--jobs", type=int, default=2, help="worker processes (default 2)")
    ap.add_argument("--json", type=Path, help="write every run's measures here")
    args = ap.parse_args(argv)

    cases = feasible_variants(args.count)
    methods = ([] if args.no_peer else ["Pink QP diff-IK (kinematic)"]) + ["surfctl kinematic"] + \
        ([] if args.no_dynamic else ["surfctl dynamic (ODE)"])
    results: Dict[str, List[Dict[str, Any]]] = {m: [] for m in methods}
    jobs = [(k, scenario, methods, args.selection) for k, scenario in cases]
    with multiprocessing.get_context("spawn").Pool(args.jobs) as pool:
        rows = pool.map(run_variant, jobs)
    model_error = 0.0
    for (k, _), row in zip(cases, rows):
        for m, r in row.items():
            results[m].append(r)
            model_error = max(model_error, r.get("model_error", 0.0))
        print(f"seed {k:3d}: " + "; ".join(f"{m.split()[0]}{'-dyn' if 'dynamic' in m else ''} "
                                             f"t2mm={_fmt(r['t_reach'])} contact={_fmt(r['t_contact'])} "
                                             f"past_eps={1e3 * r['penetration']:.1f}mm"
                                             for m, r in row.items()), flush=True)
    print()
    print(f"{len(cases)} variants (seeds {[k for k, _ in cases]}), target rule '{args.selection}', "
          f"{platform.node()} {platform.processor() or platform.machine()}, "
          f"{time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}")
    if not args.no_peer:
        print(f"peer model check: tool tip at surfctl's q_target within {model_error:.2e} m of surfctl's")
    print(table(results))
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps({"selection": args.selection, "results": results}, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
