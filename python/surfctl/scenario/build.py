"""Making the C++ objects of a scenario: the robot model, surface, scene, belt zone,
controller parameters, simulation options (faults and force monitor included) and path.

Every builder takes the spec (:mod:`surfctl.scenario.spec`) and returns a ``surfctl._core`` object;
a value the C++ side refuses becomes a :class:`ScenarioError` naming the field. The C++
names of the controller parameters appear only here.
"""
from __future__ import annotations

import math
from pathlib import Path
from typing import Optional, Sequence

import numpy as np

from .. import _core
from ..errors import ScenarioError
from ..native.models import SHIPPED_ROBOTS, data_path, example_robot_urdfs
from .spec import FaultSpec, ForceMonitorSpec, ObstacleSpec, Scenario, SensorFaultSpec, SurfaceSpec

__all__ = ["rpy_matrix", "urdf_file", "missing_urdf_message", "example_robot_hint", "build_model", "build_surface", "build_obstacle", "build_belt", "build_body_model",
           "body_model_report", "build_scene",
           "build_params", "build_options", "build_faults", "build_force_monitor", "build_path", "build_destination",
           "build_lifting_options", "NAVIGATION_PARAMETERS", "KINEMATIC_PARAMETERS", "DYNAMIC_PARAMETERS"]

_PLANTS = {"ode": _core.PlantKind.ODE, "double_integrator": _core.PlantKind.DOUBLE_INTEGRATOR,
           "kinematic": _core.PlantKind.KINEMATIC}

#: Scenario field -> attribute of the C++ parameter struct it sets, per struct.
NAVIGATION_PARAMETERS = {name: name for name in (
    "kappa", "log_reshape", "w_h", "obstacle_influence", "joint_limit_influence", "workspace_margin",
    "singularity_avoidance", "manipulability_floor", "manipulability_range")}
KINEMATIC_PARAMETERS = {"k1": "k1", "eps_D": "destination_regularization", "belt_entry_fraction": "belt_entry_fraction"}
DYNAMIC_PARAMETERS = {name: name for name in (
    "pi2", "cross_gain", "cross_epsilon", "fd_step", "compensate_contact", "rate_guard", "rate_guard_margin", "rate_guard_change_margin")}


def rpy_matrix(rpy: Sequence[float]) -> np.ndarray:
    """R = Rz(yaw) Ry(pitch) Rx(roll) for rpy = (roll, pitch, yaw) in rad (URDF's convention)."""
    r, p, y = rpy
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def _pose(position: Sequence[float], rpy: Sequence[float]) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = rpy_matrix(rpy)
    T[:3, 3] = position
    return T


def urdf_file(s: Scenario) -> str:
    """The URDF file of robot.urdf ("pa10": the shipped one); its meshes resolve against it."""
    return str(data_path("pa10.urdf")) if s.robot.urdf == "pa10" else s.robot.urdf


def missing_urdf_message(path: str, relative_to: str = "the scenario file") -> str:
    """Why a URDF path is no robot, with the shipped robots' names and any matching example-robot-data file."""
    what = "is a directory" if Path(path).is_dir() else "does not exist"
    return (f"URDF file {path!r} {what}; expected a URDF file's path (relative to {relative_to}) or a shipped "
            f"robot's name ({', '.join(repr(n) for n in SHIPPED_ROBOTS)})") + example_robot_hint(path)


def example_robot_hint(name: str) -> str:
    """"; example-robot-data has FILE, ..." for the URDF files of that package named like `name`, else ""."""
    matches = example_robot_urdfs(Path(name).name)
    if not matches:
        return ""
    return "; example-robot-data has " + ", ".join(str(m) for m in matches[:4]) + (" ..." if len(matches) > 4 else "")


def build_model(s: Scenario) -> _core.RobotModel:
    """The RobotModel of the scenario: URDF chain, tool offset, base placement, limit overrides."""
    r = s.robot
    path = urdf_file(s)
    if r.urdf != "pa10" and not Path(path).is_file():
        raise FileNotFoundError(missing_urdf_message(path))
    try:
        model = _core.RobotModel.from_urdf(path, r.base_link, r.tool_link, r.tool_offset)
    except ValueError as exc:
        text = str(exc)
        where = "robot.tool_link" if "tool link" in text else "robot.base_link" if "base link" in text else "robot.urdf"
        raise ScenarioError(where, text, s.source) from None
    model.base_placement = _pose(r.base_position, r.base_rpy)
    n = model.dof
    if r.position_lower is not None:
        if len(r.position_lower) != n:
            raise ScenarioError("robot.position_limits", f"got {len(r.position_lower)} entries per bound, expected {n} "
                                "(the robot's joint count)", s.source)
        model.set_position_limits(np.array(r.position_lower), np.array(r.position_upper))
    if r.velocity_limits is not None:
        if len(r.velocity_limits) != n:
            raise ScenarioError("robot.velocity_limits", f"got {len(r.velocity_limits)} entries, expected {n} (the "
                                "robot's joint count)", s.source)
        model.set_velocity_limits(np.array(r.velocity_limits))
    try:
        model.set_passive_joint_positions(list(r.passive_joint_positions))
    except ValueError as exc:
        raise ScenarioError("robot.passive_joint_positions", str(exc), s.source) from None
    # The navigation function's joint-limit and workspace terms need finite limits; a continuous
    # joint has none (docs/bad-input.md, "Continuous joints"). Same words as the C++ builder.
    lower, upper = model.position_limits
    for i, j in enumerate(model.joints):
        if not (math.isfinite(lower[i]) and math.isfinite(upper[i])):
            raise ScenarioError("robot.position_limits", f"joint {i} ('{j.name}')"
                                + (" is continuous and" if j.type == _core.JointType.CONTINUOUS else "")
                                + " has no finite position limits; the navigation function needs them. Set "
                                "[robot.position_limits] lower = [...] and upper = [...] with one finite entry per "
                                f"joint ({n}), e.g. -3.1416 and 3.1416 rad for this joint", s.source)
    return model


def build_surface(spec: SurfaceSpec) -> _core.Surface:
    if spec.type == "ellipsoid":
        return _core.Ellipsoid(spec.center, spec.semi_axes, rpy_matrix(spec.rotation_rpy))
    if spec.type == "sphere":
        return _core.Sphere(spec.center, spec.radius)
    if spec.type == "plane":
        return _core.Plane(_pose(spec.position, spec.rpy), spec.half_extents[0], spec.half_extents[1],
                           spec.thickness)
    if spec.type == "cylinder":
        return _core.Cylinder(_pose(spec.position, spec.rpy), spec.radius, spec.half_length)
    if spec.type == "bspline":
        return _core.BSplineSurface(spec.control_points, spec.degree, spec.flip_normal, spec.thickness)
    raise ScenarioError("surface.type", f"got {spec.type!r}")  # unreachable after validation


def build_obstacle(o: ObstacleSpec) -> _core.EllipsoidObstacle:
    return _core.EllipsoidObstacle(o.center, o.semi_axes, rpy_matrix(o.rotation_rpy))


def build_belt(s: Scenario, surface: _core.Surface) -> _core.BeltZone:
    return _core.BeltZone(surface, s.task.delta, s.eps_d, s.robot.tip_radius)


def build_body_model(s: Scenario, model: _core.RobotModel) -> _core.BodyModel:
    """robot.body_spheres for the links they name, the covering of the others; a hole is an
    error unless robot.allow_missing_collision (C++ buildBodyModel, the same words)."""
    names = list(model.link_names)
    given = []
    for i, b in enumerate(s.robot.body_spheres):
        if b.link not in names:
            raise ScenarioError(f"robot.body_spheres[{i}].link", f"got \"{b.link}\", expected a link of the chain ("
                                + ", ".join(names) + ")", s.source)
        given.append(_core.BodySphere(names.index(b.link), b.center, b.radius, f"{b.link}/given/{i}"))
    try:
        body = _core.body_model(model, s.robot.body_sphere_spacing, given, urdf_file(s),
                                list(s.robot.package_paths))
    except ValueError as exc:
        raise ScenarioError("robot.body_spheres", str(exc), s.source) from None
    if not body.complete and not s.robot.allow_missing_collision:
        raise ScenarioError("robot", "the body model has holes: " + body.missing_description(s.robot.urdf)
                            + ". Give spheres for these links in [[robot.body_spheres]] (link, center, radius), or "
                            "set robot.allow_missing_collision = true to run with clearances that cover only the "
                            "modelled links", s.source)
    return body


def body_model_report(body: _core.BodyModel, allowed: bool) -> dict:
    """The body model as summary.json and `surfctl check` show it (docs/geometry.md)."""
    links = [{"link": l.link, "moving": l.moving, "source": l.source, "spheres": l.spheres,
              "overshoot": None if math.isnan(l.overshoot) else l.overshoot, "unusable": list(l.unusable),
              "missing": l.missing, "attached_to": l.attached_to or None,
              "passive_joints": dict(l.passive_joints),
              "uncovered": None if math.isnan(l.uncovered) else l.uncovered} for l in body.links]
    out = {"complete": body.complete, "allow_missing_collision": allowed, "spheres": len(body.spheres),
           "links": links, "links_without_geometry": [l["link"] for l in links if l["source"] == "none"],
           "missing_links": [l["link"] for l in links if l["missing"]], "warning": None}
    if not body.complete:
        out["warning"] = ("BODY MODEL INCOMPLETE: no collision model for " + ", ".join(out["missing_links"])
                          + "; every clearance and collision claim covers only the modelled links")
    return out


def build_scene(s: Scenario, model: _core.RobotModel, surface: _core.Surface,
                body: Optional[_core.BodyModel] = None) -> _core.Scene:
    body = build_body_model(s, model) if body is None else body
    return _core.Scene(surface=surface, obstacles=[build_obstacle(o) for o in s.obstacles],
                       regions=[_core.SurfaceRegion(r.center, r.radius) for r in s.regions],
                       body_spheres=list(body.spheres), tip_radius=s.robot.tip_radius)


def _set_given(target, spec, fields) -> None:
    for name, attribute in fields.items():
        if getattr(spec, name) is not None:
            setattr(target, attribute, getattr(spec, name))


def build_params(s: Scenario) -> _core.DynamicControllerParams:
    """Controller parameters: the C++ defaults, with every field the scenario sets."""
    c = s.controller
    p = _core.DynamicControllerParams()
    kin, nav = p.kinematic, p.kinematic.navigation
    nav.form = _core.NavigationForm.PAPER if c.nav_form == "paper" else _core.NavigationForm.RIMON_KODITSCHEK
    _set_given(nav, c, NAVIGATION_PARAMETERS)
    _set_given(kin, c, KINEMATIC_PARAMETERS)
    kin.navigation = nav
    p.kinematic = kin
    p.cross_term = _core.CrossTerm.PAPER if c.cross_term == "paper" else _core.CrossTerm.STANDARD
    p.field_rate = _core.FieldRate.CENTRAL if c.field_rate == "central" else _core.FieldRate.FORWARD
    _set_given(p, c, DYNAMIC_PARAMETERS)
    p.period = s.plant.period
    if c.force_adaptation:
        fa = p.force_adaptation
        fa.enabled, fa.desired_force, fa.stiffness = True, s.task.desired_force, s.surface.stiffness
        p.force_adaptation = fa
    p.contact_force_margin = s.max_force - s.task.desired_force  # the touch-down's speed bound (docs/force.md §7)
    try:
        p.validate()
    except ValueError as exc:
        raise ScenarioError("controller", str(exc), s.source) from None
    return p


def build_options(s: Scenario, model: _core.RobotModel) -> _core.SimulationOptions:
    """The plant, run and log options, with the faults and the force monitor."""
    ode = _core.OdePlantOptions()
    ode.stiffness = s.surface.stiffness
    ode.damping = s.surface.damping
    ode.friction = s.surface.friction
    ode.tip_radius = s.robot.tip_radius
    ode.period = s.plant.period
    ode.substeps = s.plant.substeps
    ode.quick_step = s.plant.quick_step
    ode.quick_step_iterations = s.plant.quick_step_iterations
    ode.joint_damping = s.plant.joint_damping
    if s.plant.joint_erp is not None:
        ode.joint_erp = s.plant.joint_erp
    ode.gyroscopic = _core.GyroscopicTerm.ODE_IMPLICIT if s.plant.gyroscopic == "ode_implicit" else _core.GyroscopicTerm.MIDPOINT
    ode.noise_seed = s.sensor.seed
    ode.force_filter_cutoff = s.sensor.filter_cutoff
    max_steps = 0
    if s.simulation.max_duration is not None:
        max_steps = max(1, int(math.ceil(s.simulation.max_duration / s.plant.period - 1e-9)))
    o = _core.SimulationOptions(
        plant=_PLANTS[s.plant.type],
        controller=_core.ControllerKind.KINEMATIC if s.controller.type == "kinematic" else _core.ControllerKind.DYNAMIC,
        ode=ode, stop_on_collision=s.simulation.stop_on_collision, max_steps=max_steps)
    o.log_every = s.simulation.log_every
    faults = build_faults(s.faults, model, s.source)
    if s.sensor.force_noise_std > 0.0:
        # One force-noise model, the faults' (docs/plant.md §3): [sensor] noise adds to it.
        sensor = faults.sensor
        sensor.force_noise_std = math.hypot(sensor.force_noise_std, s.sensor.force_noise_std)
        faults.sensor = sensor
    o.faults = faults
    o.force_monitor = build_force_monitor(s.force_monitor)
    return o


def build_faults(spec: FaultSpec, model: _core.RobotModel, source: Optional[str] = None) -> _core.FaultOptions:
    """The injected faults; a push's link must be "tool" or a link of the chain."""
    f = _core.FaultOptions()
    sf = _core.SensorFaults(**{k: getattr(spec.sensor, k) for k in SensorFaultSpec.__dataclass_fields__})
    pm = _core.PlantMismatch(mass_scale=spec.plant.mass_scale, stiffness_scale=spec.plant.stiffness_scale,
                             surface_offset=spec.plant.surface_offset)
    if spec.push.link == "tool":
        link = -1
    else:
        try:
            link = model.link_index(spec.push.link)
        except ValueError:
            raise ScenarioError("faults.push.link", f'got "{spec.push.link}", expected "tool" or a link of the '
                                f'chain: {", ".join(model.link_names)}', source) from None
    push = _core.ExternalPush(force=spec.push.force, link=link, point=spec.push.point, start=spec.push.start,
                              duration=spec.push.duration)
    f.sensor, f.plant, f.push = sf, pm, push
    return f


def build_force_monitor(monitor: ForceMonitorSpec) -> _core.ForceMonitorOptions:
    return _core.ForceMonitorOptions(enabled=monitor.enabled, tolerance=monitor.tolerance,
                                     relative_tolerance=monitor.relative_tolerance, duration=monitor.duration,
                                     stop=monitor.stop)


def build_path(s: Scenario, target_params: np.ndarray) -> Optional[_core.SurfacePath]:
    """The surface path in (s1, s2); None for ``task.path.type = "none"``."""
    p = s.task.path
    if p.type == "ellipse":
        radii = np.array(p.radii_s1s2)
        if p.start_at_target:
            a = p.start_angle
            center = np.asarray(target_params) - radii * np.array([math.cos(a), math.sin(a)])
        else:
            center = np.array(p.center_s1s2)
        return _core.EllipsePath(center, radii, p.start_angle, p.reverse)
    if p.type == "raster":
        corner = np.asarray(target_params) if p.start_at_target else np.array(p.corner_s1s2)
        return _core.RasterPath(corner, p.width_s1, p.height_s2, p.passes)
    return None


def build_destination(s: Scenario, path: _core.SurfacePath, target_params: np.ndarray) -> _core.SurfacePath:
    """The curve to lift: `path` itself when it starts at the target, else the lead-in onto it (LeadInPath)."""
    return _core.destination_path(path, np.asarray(target_params), s.task.path.lead_in)


def build_lifting_options(s: Scenario, sample_period: Optional[float] = None, min_duration: Optional[float] = None,
                          steps: Optional[int] = None) -> _core.PathLiftingOptions:
    """The path lifting's options from task.path; the arguments replace the scenario's values (for probes)."""
    pl = s.task.path
    return _core.PathLiftingOptions(
        alpha=pl.alpha, sample_period=s.plant.period if sample_period is None else sample_period,
        min_duration=pl.min_duration if min_duration is None else min_duration,
        steps=pl.steps if steps is None else steps, joint_margin=pl.joint_margin,
        clearance_margin=pl.clearance_margin,
        time_scaling=_core.TimeScaling.RATE_AWARE if pl.time_scaling == "rate_aware" else _core.TimeScaling.UNIFORM)
