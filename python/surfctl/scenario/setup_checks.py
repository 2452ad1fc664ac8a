"""Checks of a scenario that need the robot model and the geometry together (docs/bad-input.md).

:class:`surfctl.Simulation` runs them when it is set up (:func:`check_scene_setup` before
the start and target IK, :func:`check_reference_setup` after them, before the path
lifting), so a scenario built in code with ``dataclasses.replace`` is
checked as well as one read from a file; :func:`check_geometry` (the robot, the surface,
the obstacles and the belt zone one at a time, and :func:`check_run_length`) runs when a
file is loaded. Every failure is a :class:`ScenarioError` naming the TOML field, the value and
what was expected:

* ``task.target`` more than :data:`TARGET_TOLERANCE` from the surface;
* ``task.target`` (closest point), ``task.start_*`` (tip centre) or ``task.path`` (every
  sample) within the border margin 2δ + ε_d of a bounded surface (docs/geometry.md, "Open surfaces");
* ``obstacles[i]`` overlapping the surface or the robot base;
* ``robot.base_position`` with the base inside the surface;
* ``task.start_joints`` (or ``task.start_tool_position``) whose start configuration puts a
  body sphere or the tip inside an obstacle, a body sphere inside the surface, the tip
  inside a surface region, or the tip on or behind the surface;
* ``task.path`` whose time scaling under α·u_max needs more than
  :data:`MAX_PATH_DURATION`;
* run lengths (``task.*`` durations, ``simulation.max_duration``) that would need more
  than :data:`MAX_RUN_STEPS` control steps (the log is pre-allocated);
* ``surface.stiffness`` (with ``faults.plant.stiffness_scale``) that the ODE sub-step
  h = plant.period / plant.substeps cannot resolve: ω·h above :data:`MAX_CONTACT_OMEGA_H`
  is refused, above :data:`WARN_CONTACT_OMEGA_H` warned about (docs/plant.md).
"""
from __future__ import annotations

import math
import re
import warnings
from typing import Optional, Sequence

import numpy as np

from .. import _core
from .._format import count, number, value, vector
from .build import (
    build_belt, build_body_model, build_destination, build_lifting_options, build_model, build_obstacle, build_path,
    build_scene, build_surface,
)
from ..errors import ScenarioError
from .spec import Scenario

__all__ = ["TARGET_TOLERANCE", "MAX_PATH_DURATION", "MAX_RUN_STEPS", "MAX_CONTACT_OMEGA_H", "WARN_CONTACT_OMEGA_H",
           "contact_omega_h", "check_contact_resolution", "check_geometry", "check_run_length",
           "check_laps_run_length", "check_lead_in_laps", "check_target", "check_obstacles", "check_start", "check_scene",
           "check_path_time_scaling", "check_scene_setup", "check_reference_setup", "check_setup"]

#: m: the target's distance to the surface above which it is refused (below, its closest
#: surface point is the target).
TARGET_TOLERANCE = 0.1
#: s: the longest path duration the time scaling may produce (1.44 M samples at 400 Hz).
MAX_PATH_DURATION = 3600.0
#: control steps: the longest run whose log may be pre-allocated (~4.8 GB for 7 joints).
MAX_RUN_STEPS = 10_000_000
#: ω·h of the contact above which the scenario is refused: a natural period 2π/ω of fewer than
#: 4π ≈ 12.6 sub-steps (docs/plant.md, "Contact stiffness and the sub-step").
MAX_CONTACT_OMEGA_H = 0.5
#: ω·h above which a warning is given: fewer than 10π ≈ 31 sub-steps per natural period.
WARN_CONTACT_OMEGA_H = 0.2


# --------------------------------------------------------------------------- scenario only
def check_run_length(s: Scenario) -> None:
    """The run's step count (its pre-allocated log) and the path's minimum duration are bounded."""
    src, T = s.source, s.plant.period
    if s.task.path.type != "none" and s.task.path.min_duration > MAX_PATH_DURATION:
        raise ScenarioError("task.path.min_duration", f"got {number(s.task.path.min_duration)} s, expected at most "
                            f"{number(MAX_PATH_DURATION)} s", src)
    if s.simulation.max_duration is not None:
        steps = s.simulation.max_duration / T
        if steps > MAX_RUN_STEPS:
            raise ScenarioError("simulation.max_duration", f"got {number(s.simulation.max_duration)} s: "
                                f"{number(steps, 4)} control steps of {number(T)} s, expected at most "
                                f"{count(MAX_RUN_STEPS)} (the log is pre-allocated)", src)
        return
    parts = {"task.approach_timeout": s.task.approach_timeout, "task.stabilize_duration": s.task.stabilize_duration}
    if s.task.path.type != "none":
        parts["task.track_settle"] = s.task.track_settle
        parts["task.path.min_duration"] = s.task.path.min_duration
    steps = sum(parts.values()) / T
    if steps > MAX_RUN_STEPS:
        field = max(parts, key=parts.get)
        raise ScenarioError(field, f"got {number(parts[field])} s: the whole task would need {number(steps, 4)} "
                            f"control steps of {number(T)} s, expected at most {count(MAX_RUN_STEPS)} (the log is "
                            "pre-allocated; set simulation.max_duration to cap the run)", src)


def check_laps_run_length(s: Scenario, lap_duration: float) -> None:
    """With the lifted path's duration known: laps × lap + the other phases within MAX_RUN_STEPS."""
    if s.simulation.max_duration is not None:
        return  # check_run_length bounded the capped run
    laps = s.task.path.laps
    run = s.task.approach_timeout + s.task.stabilize_duration + s.task.track_settle + laps * lap_duration
    steps = run / s.plant.period
    if steps > MAX_RUN_STEPS:
        raise ScenarioError("task.path.laps", f"got {laps}: {laps} laps of {number(lap_duration, 4)} s need "
                            f"{number(steps, 4)} control steps, expected at most {count(MAX_RUN_STEPS)} (the log is "
                            "pre-allocated; set simulation.max_duration)", s.source)


def check_lead_in_laps(s: Scenario, path, destination, target_params: np.ndarray) -> None:
    """A path that starts away from the target is reached by its lead-in once: laps must be 1."""
    laps = s.task.path.laps
    if isinstance(destination, _core.LeadInPath) and laps > 1:
        raise ScenarioError("task.path.laps", f"got {laps} with a path that starts away from the target (its start "
                            f"(s1, s2) = {vector(path.params(0.0))}, the target's {vector(target_params)}); expected 1 "
                            "(the lead-in onto the path is run once)", s.source)


# --------------------------------------------------------------------------- geometry
def check_geometry(s: Scenario) -> None:
    """At load: the checks that need the C++ objects one at a time — the robot (links, limit sizes, a given
    start), the surface, the obstacles, the belt zone against the curvature — and the run's length."""
    src = s.source
    try:
        model = build_model(s)
    except ScenarioError:
        raise
    except FileNotFoundError as exc:
        raise ScenarioError("robot.urdf", f"got {value(s.robot.urdf)}: {exc}", src) from None
    except ValueError as exc:
        raise ScenarioError("robot", str(exc), src) from None
    build_body_model(s, model)  # a hole in the body model is refused here, at load
    n = model.dof
    if s.task.start_joints is not None:
        if len(s.task.start_joints) != n:
            raise ScenarioError("task.start_joints", f"got {len(s.task.start_joints)} entries, expected {n} (the "
                                "robot's joint count)", src)
        lower, upper = model.position_limits
        for i, (q, lo, hi) in enumerate(zip(s.task.start_joints, lower, upper)):
            if not lo <= q <= hi:
                raise ScenarioError(f"task.start_joints[{i}]", f"got {number(q)}, expected a value inside the joint "
                                    f"limits [{number(lo)}, {number(hi)}]", src)
    try:
        surface = build_surface(s.surface)
    except ValueError as exc:
        raise ScenarioError("surface", str(exc), src) from None
    for i, o in enumerate(s.obstacles):
        try:
            build_obstacle(o)
        except ValueError as exc:
            raise ScenarioError(f"obstacles[{i}]", str(exc), src) from None
    try:
        build_belt(s, surface)
    except ValueError as exc:
        rho = surface.min_radius_of_curvature()
        raise ScenarioError("task.delta", f"got {number(s.task.delta)} (with eps_d = F_d/K_e = "
                            f"{number(s.eps_d)} m, rho_m = {number(rho)} m): {exc}", src) from None
    # The checks of the robot and the scene together run when the Simulation is set up.
    check_run_length(s)


def check_target(s: Scenario, surface: _core.Surface) -> None:
    """The target must lie within TARGET_TOLERANCE of the surface; its closest surface point is used."""
    pr = surface.project(np.array(s.task.target, dtype=float))
    d = abs(float(pr.signed_distance))
    if not d <= TARGET_TOLERANCE:
        raise ScenarioError("task.target", f"got {vector(s.task.target)}, which is {number(d, 4)} m from the surface "
                            f"(closest surface point {vector(pr.point, 4)}); expected a point within "
                            f"{number(TARGET_TOLERANCE)} m of the surface (its closest surface point is the target)",
                            s.source)


def _ellipsoid_samples(shape: _core.Ellipsoid, n1: int = 36, n2: int = 19):
    for s2 in np.linspace(-math.pi / 2, math.pi / 2, n2):
        for s1 in np.linspace(-math.pi, math.pi, n1, endpoint=False):
            yield np.asarray(shape.point(float(s1), float(s2)))
            if abs(abs(s2) - math.pi / 2) < 1e-12:
                break  # one sample at a pole


def _obstacle_surface_overlap(ob: _core.EllipsoidObstacle, surface: _core.Surface):
    """(depth, surface point) of a surface point inside the obstacle, or None.

    Candidates: the closest surface points of the obstacle's centre and of a grid on its
    boundary (a surface crossing the obstacle has such a point inside it). An obstacle
    entirely inside the surface's solid (docs/geometry.md, "Open surfaces") overlaps too (depth =
    its deepest boundary sample, point = that sample).
    """
    shape = ob.shape
    samples = [np.asarray(shape.center)] + list(_ellipsoid_samples(shape))
    worst = None
    for p in samples:
        g = np.asarray(surface.project(p).point)
        c = float(ob.clearance(g, 0.0).value)
        if c <= 0.0 and (worst is None or c < worst[0]):
            worst = (c, g)
    if worst is not None:
        return -worst[0], worst[1]
    d = [(float(surface.signed_distance(p)), p) for p in samples[1:]]
    inside = [x for x in d if x[0] <= 0.0]
    if inside:
        depth, p = min(inside, key=lambda x: x[0])
        return -depth, p
    return None


def _base_spheres(model: _core.RobotModel, scene: _core.Scene):
    """Body spheres rigidly attached to the base (links before the first joint)."""
    first = model.joints[0].link_index
    return [b for b in scene.body_spheres if b.link < first]


def check_obstacles(s: Scenario, model: _core.RobotModel, surface: _core.Surface, scene: _core.Scene) -> None:
    """No obstacle overlaps the surface or the robot base; the base is not inside the surface."""
    src = s.source
    obstacles = list(scene.obstacles)
    for i, ob in enumerate(obstacles):
        # Every surface bounds a solid (a patch its slab, a wall its capped cylinder).
        hit = _obstacle_surface_overlap(ob, surface)
        if hit is not None:
            depth, g = hit
            o = s.obstacles[i]
            raise ScenarioError(f"obstacles[{i}]", f"center {vector(o.center)}, semi_axes {vector(o.semi_axes)} "
                                f"overlaps the surface (by {number(depth, 3)} m at {vector(g, 4)}); expected an "
                                "obstacle clear of the surface (the tool must reach the surface around it)", src)
    base = np.array(s.robot.base_position, dtype=float)
    for i, ob in enumerate(obstacles):
        c = float(ob.clearance(base, 0.0).value)
        if c <= 0.0:
            raise ScenarioError(f"obstacles[{i}]", f"center {vector(s.obstacles[i].center)} contains the robot base "
                                f"{model.base_link!r} at robot.base_position = {vector(base)}; expected an obstacle "
                                "clear of the robot base", src)
    spheres = _base_spheres(model, scene)
    if not spheres:
        return
    base_scene = _core.Scene(surface=surface, obstacles=obstacles, regions=[], body_spheres=spheres,
                             tip_radius=scene.tip_radius)
    q = _core.ClearanceQuery(model, base_scene)
    lower, upper = model.position_limits
    q_mid = np.where(np.isfinite(lower) & np.isfinite(upper), 0.5 * (np.asarray(lower) + np.asarray(upper)), 0.0)
    q.evaluate(model, q_mid)  # the base spheres do not move with q
    for k in range(len(q)):
        v = q.value(k)
        if v > 0.0:
            continue
        what = q.describe(k)
        m = re.search(r"obstacle (\d+)", what)
        if q.kind(k) == _core.ClearanceKind.BODY_OBSTACLE and m:
            i = int(m.group(1))
            raise ScenarioError(f"obstacles[{i}]", f"center {vector(s.obstacles[i].center)} overlaps the robot base "
                                f"({what}: clearance {number(v, 3)} m); expected an obstacle clear of the robot base",
                                src)
        raise ScenarioError("robot.base_position", f"got {vector(base)}: the robot base overlaps the surface ({what}: "
                            f"clearance {number(v, 3)} m); expected a base clear of the surface", src)


def check_start(s: Scenario, model: _core.RobotModel, surface: _core.Surface, scene: _core.Scene,
                q0: Sequence[float], field: str = "task.start_joints") -> None:
    """The start configuration q0 is collision-free and the tip is outside the surface."""
    src = s.source
    q0 = np.asarray(q0, dtype=float)
    query = _core.ClearanceQuery(model, scene)
    query.evaluate(model, q0)
    if len(query):
        k = int(np.argmin(query.values))
        v = query.value(k)
        if v < 0.0:
            raise ScenarioError(field, f"got {vector(q0, 4)}: at this start the pair {query.describe(k)} overlaps "
                                f"(clearance {number(v, 3)} m); expected a collision-free start (every body sphere "
                                "and the tip clear of the obstacles, the regions and the surface)", src)
    tip = np.asarray(model.forward_kinematics(q0))[:3, 3]
    d = float(surface.signed_distance(tip))
    r = s.robot.tip_radius
    if d < r:
        raise ScenarioError(field, f"got {vector(q0, 4)}: the tip centre {vector(tip, 4)} is {number(d, 3)} m from "
                            f"the surface (signed; negative = inside/behind it); expected the tip outside the surface, "
                            f"at least robot.tip_radius = {number(r)} m away", src)


def check_scene(s: Scenario, model: _core.RobotModel, surface: _core.Surface,
                scene: Optional[_core.Scene] = None) -> None:
    """The run length, the obstacles against the surface and the base, a given start_joints."""
    check_run_length(s)
    if scene is None:
        scene = build_scene(s, model, surface)
    check_obstacles(s, model, surface, scene)
    if s.task.start_joints is not None:
        check_start(s, model, surface, scene, s.task.start_joints)


# --------------------------------------------------------------------------- the path's time scaling
def _smoothstep_ds(u: np.ndarray) -> np.ndarray:
    """s'(τ(u)) for the quintic smoothstep s(τ) = 10τ³ − 15τ⁴ + 6τ⁵ (as path lifting uses)."""
    tau = np.linspace(0.0, 1.0, 20001)
    s = 10 * tau ** 3 - 15 * tau ** 4 + 6 * tau ** 5
    t = np.interp(np.clip(u, 0.0, 1.0), s, tau)
    return 30 * t ** 2 - 60 * t ** 3 + 30 * t ** 4


def path_duration_estimate(s: Scenario, model: _core.RobotModel, q_nodes: np.ndarray, u_nodes: np.ndarray) -> float:
    """T of the path's time scaling (task.path.time_scaling) for the lifted nodes, b_i = α u_max,i:
    uniform, max over nodes and joints of |dq_i/du| s' / b_i; rate-aware, 15/8 ∫ r du with
    r = √(‖dq/du / b‖_8² + f²) and f a tenth of the 8-norm's mean (RateAwareScaling,
    docs/reference.md §4), here by the trapezoid rule on the nodes."""
    Q = np.asarray(q_nodes, dtype=float)          # (steps + 1) x dof
    u = np.asarray(u_nodes, dtype=float)
    need = np.abs(np.gradient(Q, u, axis=0, edge_order=2)) / (s.task.path.alpha *
                                                               np.asarray(model.velocity_limits, dtype=float)[None, :])
    if s.task.path.time_scaling == "rate_aware":
        p_norm = np.sum(need ** 8, axis=1) ** (1.0 / 8.0)
        floor = 0.1 * np.trapezoid(p_norm, u) / (u[-1] - u[0])
        T = 1.875 * float(np.trapezoid(np.sqrt(p_norm ** 2 + floor ** 2), u))
    else:
        T = float((need * _smoothstep_ds(u)[:, None]).max())
    return max(T, s.task.path.min_duration)


def check_path_time_scaling(sim) -> None:
    """Refuse a path whose time scaling under α·u_max would last longer than MAX_PATH_DURATION.

    A probe lifting with one time sample (the sample period is set beyond any duration)
    gives the joint path q(u); T follows from it as in the C++ lifting. A probe that fails
    is left to the real lifting, which reports its own error (task.path).
    """
    s = sim.scenario
    pl = s.task.path
    if pl.type == "none":
        return
    try:
        path = build_destination(s, build_path(s, np.asarray(sim.target.params)), np.asarray(sim.target.params))
        opts = build_lifting_options(s, sample_period=1e15, min_duration=0.0, steps=min(pl.steps, 200))
        probe = _core.lift_path_detailed(sim.model, sim.scene, sim.belt, path, sim.q_target, opts)
    except (RuntimeError, ValueError):
        return
    T = path_duration_estimate(s, sim.model, probe.q_nodes, probe.u_nodes)
    if not T <= MAX_PATH_DURATION:
        u_max = np.asarray(sim.model.velocity_limits)
        raise ScenarioError("task.path", f"the path cannot be time-scaled under the velocity limits: with alpha = "
                            f"{number(pl.alpha)} and u_max = {vector(u_max, 4)} rad/s it needs T = {number(T, 4)} s, "
                            f"expected at most {number(MAX_PATH_DURATION)} s (raise robot.velocity_limits or "
                            "task.path.alpha, or shorten the path)", s.source)


def contact_omega_h(s: Scenario, model: _core.RobotModel, surface: _core.Surface, q: np.ndarray):
    """(ω·h, ω, m_eff, h) of the contact at q: ω = sqrt(K_e / m_eff), m_eff = 1 / (nᵀ J_v M⁻¹ J_vᵀ n)
    the arm's effective mass at the tool point along the surface normal n, h = period / substeps."""
    tip = np.asarray(model.forward_kinematics(q))[:3, 3]
    n = np.asarray(surface.project(tip).normal)
    jn = np.asarray(model.jacobian(q))[:3].T @ n
    inv_mass = float(jn @ np.linalg.solve(np.asarray(model.mass_matrix(q)), jn))
    h = s.plant.period / s.plant.substeps
    if not inv_mass > 0.0:
        return 0.0, 0.0, math.inf, h  # the arm cannot move along n here: no contact mode to resolve
    m_eff = 1.0 / inv_mass
    omega = math.sqrt(s.surface.stiffness * s.faults.plant.stiffness_scale / m_eff)
    return omega * h, omega, m_eff, h


def check_contact_resolution(sim) -> None:
    """The ODE sub-step resolves the contact at the target configuration (mirrored in the C++ builder)."""
    s = sim.scenario
    if s.plant.type != "ode" or not sim.model.has_dynamics:
        return
    wh, omega, m_eff, h = contact_omega_h(s, sim.model, sim.surface, np.asarray(sim.q_target))
    what = (f"with the tool's effective mass {number(m_eff)} kg the contact's natural frequency is "
            f"{number(omega)} rad/s, and omega*h = {number(wh)} for the sub-step h = plant.period/plant.substeps = "
            f"{number(h)} s")
    if not wh <= MAX_CONTACT_OMEGA_H:
        raise ScenarioError("surface.stiffness", f"got {number(s.surface.stiffness)} N/m: {what}; expected "
                            f"omega*h <= {number(MAX_CONTACT_OMEGA_H)} (lower the stiffness or raise plant.substeps)",
                            s.source)
    if wh > WARN_CONTACT_OMEGA_H:
        warnings.warn(f"surface.stiffness = {number(s.surface.stiffness)} N/m: {what}, above "
                      f"{number(WARN_CONTACT_OMEGA_H)}: the contact's transients are under-resolved (raise "
                      "plant.substeps)", stacklevel=2)


def check_border(s: Scenario, model: _core.RobotModel, surface: _core.Surface, belt: _core.BeltZone) -> None:
    """A bounded surface's belt ends before its border: the target and the start keep the border margin."""
    target = np.array(s.task.target, dtype=float)
    why = belt.border_problem(np.asarray(surface.project(target).point))
    if why:
        raise ScenarioError("task.target", f"got {vector(s.task.target)}: {why}", s.source)
    if s.task.start_joints is not None:
        field, given = "task.start_joints", np.array(s.task.start_joints, dtype=float)
        tip = np.asarray(model.forward_kinematics(given))[:3, 3]
    else:
        field, given = "task.start_tool_position", np.array(s.task.start_tool_position, dtype=float)
        tip = given
    why = belt.start_border_problem(tip)
    if why:
        raise ScenarioError(field, f"got {vector(given)}: {why}", s.source)


def check_scene_setup(sim) -> None:
    """Simulation.__init__, before the start and target IK: the target, border, obstacles, base and a given start."""
    s = sim.scenario
    check_target(s, sim.surface)
    check_border(s, sim.model, sim.surface, sim.belt)
    check_scene(s, sim.model, sim.surface, sim.scene)


def check_reference_setup(sim) -> None:
    """Simulation.__init__, after the target IK and before the path lifting: the start IK's result, the path."""
    s = sim.scenario
    if s.task.start_joints is None:
        check_start(s, sim.model, sim.surface, sim.scene, sim.q0, field="task.start_tool_position")
    check_contact_resolution(sim)
    check_path_time_scaling(sim)


def check_setup(sim) -> None:
    """Both set-up checks (for a Simulation-like object with model, surface, scene, q0, target, ...)."""
    check_scene_setup(sim)
    check_reference_setup(sim)
