"""Reading a scenario file's tables into the spec (docs/scenario-format.md).

:func:`read_scenario` takes the dict a TOML file parses to and returns a
:class:`~surfctl.scenario.spec.Scenario`, checking every field on the way: an error is a
:class:`ScenarioError` (a ``ValueError``) whose message names the field by its dotted
path (``task.desired_force``), the value found and what was expected. Unknown keys are
errors that list the allowed keys. Checks that need the robot or the geometry are
:mod:`surfctl.scenario.setup_checks`; :func:`surfctl.load_scenario` runs both.
"""
from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any, Dict, Optional, Tuple

from .. import _format
from ..errors import ScenarioError
from .read_control_points import control_points_from_file, control_points_from_toml
from .read_faults import read_faults, read_force_monitor
from .spec import (
    APPROACHES, TOUCHDOWNS, TIME_SCALINGS, CONTROLLER_TYPES, CROSS_TERMS, FIELD_RATES, GYROSCOPIC_TERMS, NAV_FORMS, PATH_TYPES, PLANT_TYPES, SURFACE_TYPES, BodySphereSpec, ControllerSpec, MoveSpec,
    ObstacleSpec,
    PathSpec, PlantSpec, RegionSpec, RobotSpec, Scenario, SensorSpec, SimulationSpec, SurfaceSpec, TaskSpec,
    check_consistency,
)
from .toml_values import (
    Table, boolean, check_interval, choice, integer, non_negative, number, positive, positive_vector, string,
    type_name, vector,
)

__all__ = ["read_scenario"]


def _read_body_spheres(data: Any, source: Optional[str]) -> Tuple[BodySphereSpec, ...]:
    if not isinstance(data, list):
        raise ScenarioError("robot.body_spheres", f"got {type_name(data)}, expected an array of tables "
                            "([[robot.body_spheres]])", source)
    out = []
    for i, item in enumerate(data):
        t = Table(f"robot.body_spheres[{i}]", item, source, ("link", "center", "radius"))
        out.append(BodySphereSpec(link=t.need("link", string), center=t.need("center", vector, 3),
                                  radius=t.need("radius", positive)))
    return tuple(out)


def _read_robot(data: Any, source: Optional[str]) -> RobotSpec:
    t = Table("robot", data, source, ("urdf", "base_link", "tool_link", "base_position", "base_rpy", "tool_offset",
                                       "tip_radius", "position_limits", "velocity_limits", "body_sphere_spacing",
                                       "body_spheres", "allow_missing_collision", "package_paths",
                                       "passive_joint_positions"))
    d = RobotSpec()
    lower = upper = None
    if t.has("position_limits"):
        pl = Table("robot.position_limits", t.data["position_limits"], source, ("lower", "upper"))
        lower = pl.need("lower", vector)
        upper = pl.need("upper", vector)
        if len(lower) != len(upper):
            raise ScenarioError("robot.position_limits", f"lower has {len(lower)} entries and upper {len(upper)}, "
                                "expected the same length", source)
        for i, (lo, hi) in enumerate(zip(lower, upper)):
            if lo >= hi:
                raise ScenarioError("robot.position_limits", f"joint {i}: lower = {_format.number(lo)} >= upper = "
                                    f"{_format.number(hi)}, expected lower < upper", source)
    velocity = t.get("velocity_limits", positive_vector)
    return RobotSpec(
        urdf=t.get("urdf", string, d.urdf),
        base_link=t.get("base_link", string, d.base_link),
        tool_link=t.get("tool_link", string, d.tool_link),
        base_position=t.get("base_position", vector, d.base_position, 3),
        base_rpy=t.get("base_rpy", vector, d.base_rpy, 3),
        tool_offset=t.get("tool_offset", vector, d.tool_offset, 3),
        tip_radius=t.get("tip_radius", positive, d.tip_radius),
        position_lower=lower, position_upper=upper, velocity_limits=velocity,
        body_sphere_spacing=t.get("body_sphere_spacing", positive, d.body_sphere_spacing),
        body_spheres=_read_body_spheres(t.data.get("body_spheres", []), source),
        allow_missing_collision=t.get("allow_missing_collision", boolean, d.allow_missing_collision),
        package_paths=_read_package_paths(t.data.get("package_paths", []), source),
        passive_joint_positions=_read_passive_joint_positions(t.data.get("passive_joint_positions", {}), source),
    )


def _read_passive_joint_positions(data: Any, source: Optional[str]) -> Tuple[Tuple[str, float], ...]:
    if not isinstance(data, dict):
        raise ScenarioError("robot.passive_joint_positions", f"got {_format.value(data)} ({type_name(data)}), "
                            "expected a table of joint name = position", source)
    return tuple((name, number(f"robot.passive_joint_positions.{name}", data[name], source)) for name in sorted(data))


def _read_package_paths(data: Any, source: Optional[str]) -> Tuple[str, ...]:
    if not isinstance(data, list):
        raise ScenarioError("robot.package_paths", f"got {_format.value(data)} ({type_name(data)}), expected an "
                            "array of folder paths", source)
    return tuple(string(f"robot.package_paths[{i}]", p, source) for i, p in enumerate(data))


_SURFACE_KEYS = {
    "ellipsoid": ("center", "semi_axes", "rotation_rpy"),
    "sphere": ("center", "radius"),
    "plane": ("position", "rpy", "half_extents", "thickness"),
    "cylinder": ("position", "rpy", "radius", "half_length"),
    "bspline": ("degree", "control_points", "control_points_file", "flip_normal", "thickness"),
}


def _bound(path: str, value: float, ok: bool, interval: str, source: Optional[str]) -> None:
    """Refuse a number outside its bounds; the value as repr, which is what the C++ reader's
    formatNumber prints, so both readers give the same message."""
    if not ok:
        raise ScenarioError(path, f"got {float(value)!r}, expected a number {interval}", source)


#: N/m: the stiffest surface a scenario may give (the ODE check of setup_checks bounds it further).
MAX_STIFFNESS = 1e9


def _read_bspline(t: Table, source: Optional[str], base_dir: Optional[Path]) -> Dict[str, Any]:
    """[surface] type = "bspline": the grid inline or from a file (relative to the scenario's folder)."""
    d = SurfaceSpec()
    kw: Dict[str, Any] = {"degree": t.get("degree", integer, d.degree, 1)}
    if not 3 <= kw["degree"] <= 5:
        raise ScenarioError("surface.degree", f"got {kw['degree']}, expected 3, 4 or 5", source)
    if t.has("control_points") == t.has("control_points_file"):
        raise ScenarioError("surface.control_points", "given with control_points_file, expected one of the two"
                            if t.has("control_points") else "missing required field (or control_points_file)", source)
    if t.has("control_points"):
        kw["control_points"] = control_points_from_toml(t.data["control_points"], source)
    else:
        shown = t.get("control_points_file", string, "")
        file = Path(shown)
        if base_dir is not None and not file.is_absolute():
            file = base_dir / file
        kw["control_points_file"] = shown
        kw["control_points"] = control_points_from_file(file, shown, source)
    kw["flip_normal"] = t.get("flip_normal", boolean, d.flip_normal)
    kw["thickness"] = t.get("thickness", positive, d.thickness)
    return kw


def _read_surface(data: Any, source: Optional[str], base_dir: Optional[Path] = None) -> SurfaceSpec:
    if not isinstance(data, dict):
        raise ScenarioError("surface", f"got {_format.value(data)} ({type_name(data)}), expected a table", source)
    if "type" not in data:
        raise ScenarioError("surface.type", "missing required field; expected one of "
                            + ", ".join(f'"{s}"' for s in SURFACE_TYPES), source)
    kind = choice("surface.type", data["type"], source, SURFACE_TYPES)
    t = Table("surface", data, source, ("type",) + _SURFACE_KEYS[kind] + ("stiffness", "damping", "friction"))
    d = SurfaceSpec()
    stiffness = t.need("stiffness", positive)
    # 1e9 N/m is steel on steel; a stiffer contact is no material (and no sub-step resolves it).
    _bound("surface.stiffness", stiffness, stiffness <= MAX_STIFFNESS, "in (0, 1e9] N/m", source)
    kw: Dict[str, Any] = dict(type=kind, stiffness=stiffness,
                              damping=t.get("damping", non_negative, d.damping),
                              friction=t.get("friction", non_negative, d.friction))
    if kind == "ellipsoid":
        kw["center"] = t.get("center", vector, d.center, 3)
        kw["semi_axes"] = t.need("semi_axes", positive_vector, 3)
        kw["rotation_rpy"] = t.get("rotation_rpy", vector, d.rotation_rpy, 3)
    elif kind == "sphere":
        kw["center"] = t.get("center", vector, d.center, 3)
        kw["radius"] = t.need("radius", positive)
    elif kind == "plane":
        kw["position"] = t.get("position", vector, d.position, 3)
        kw["rpy"] = t.get("rpy", vector, d.rpy, 3)
        kw["half_extents"] = t.need("half_extents", positive_vector, 2)
        kw["thickness"] = t.get("thickness", positive, d.thickness)
    elif kind == "bspline":
        kw.update(_read_bspline(t, source, base_dir))
    else:  # cylinder
        kw["position"] = t.get("position", vector, d.position, 3)
        kw["rpy"] = t.get("rpy", vector, d.rpy, 3)
        kw["radius"] = t.need("radius", positive)
        kw["half_length"] = t.need("half_length", positive)
    return SurfaceSpec(**kw)


def _read_obstacles(data: Any, source: Optional[str]) -> Tuple[ObstacleSpec, ...]:
    if not isinstance(data, list):
        raise ScenarioError("obstacles", f"got {type_name(data)}, expected an array of tables ([[obstacles]])", source)
    out = []
    for i, item in enumerate(data):
        path = f"obstacles[{i}]"
        t = Table(path, item, source, ("center", "semi_axes", "rotation_rpy"))
        axes = t.need("semi_axes", positive_vector, 3)
        out.append(ObstacleSpec(center=t.need("center", vector, 3), semi_axes=axes,
                                rotation_rpy=t.get("rotation_rpy", vector, (0.0, 0.0, 0.0), 3)))
    return tuple(out)


def _read_regions(data: Any, source: Optional[str]) -> Tuple[RegionSpec, ...]:
    if not isinstance(data, list):
        raise ScenarioError("regions", f"got {type_name(data)}, expected an array of tables ([[regions]])", source)
    out = []
    for i, item in enumerate(data):
        t = Table(f"regions[{i}]", item, source, ("center", "radius"))
        out.append(RegionSpec(center=t.need("center", vector, 3), radius=t.need("radius", positive)))
    return tuple(out)


_PATH_KEYS = {
    "ellipse": ("center_s1s2", "radii_s1s2", "start_angle", "reverse", "start_at_target"),
    "raster": ("corner_s1s2", "width_s1", "height_s2", "passes", "start_at_target"),
    "none": (),
}
_LIFT_KEYS = ("alpha", "min_duration", "steps", "joint_margin", "clearance_margin", "laps", "lead_in", "time_scaling")


def _read_path(data: Any, source: Optional[str]) -> PathSpec:
    if not isinstance(data, dict):
        raise ScenarioError("task.path", f"got {_format.value(data)} ({type_name(data)}), expected a table", source)
    kind = choice("task.path.type", data.get("type", "none"), source, PATH_TYPES)
    keys = ("type",) + _PATH_KEYS[kind] + (_LIFT_KEYS if kind != "none" else ())
    t = Table("task.path", data, source, keys)
    d = PathSpec()
    if kind == "none":
        return PathSpec(type="none")
    kw: Dict[str, Any] = dict(
        type=kind, start_at_target=t.get("start_at_target", boolean, False),
        alpha=t.get("alpha", positive, d.alpha), min_duration=t.get("min_duration", non_negative, d.min_duration),
        steps=t.get("steps", integer, d.steps, 10), joint_margin=t.get("joint_margin", non_negative, d.joint_margin),
        clearance_margin=t.get("clearance_margin", non_negative, d.clearance_margin),
        laps=t.get("laps", integer, d.laps, 1), lead_in=t.get("lead_in", positive, d.lead_in),
        time_scaling=t.get("time_scaling", choice, d.time_scaling, TIME_SCALINGS))
    check_interval("task.path.alpha", kw["alpha"], source, lambda v: v <= 1.0, "in (0, 1]")
    check_interval("task.path.lead_in", kw["lead_in"], source, lambda v: v <= 1.0, "in (0, 1]")
    if kind == "ellipse":
        radii = t.need("radii_s1s2", positive_vector, 2)
        kw.update(radii_s1s2=radii, start_angle=t.get("start_angle", number, 0.0),
                  reverse=t.get("reverse", boolean, False))
        if kw["start_at_target"]:
            if t.has("center_s1s2"):
                raise ScenarioError("task.path.center_s1s2", "given together with start_at_target = true; expected "
                                    "one of the two (start_at_target places the centre)", source)
        else:
            kw["center_s1s2"] = t.need("center_s1s2", vector, 2)
    else:  # raster
        kw.update(width_s1=t.need("width_s1", positive), height_s2=t.need("height_s2", positive),
                  passes=t.need("passes", integer, 2))
        if kw["start_at_target"]:
            if t.has("corner_s1s2"):
                raise ScenarioError("task.path.corner_s1s2", "given together with start_at_target = true; expected "
                                    "one of the two (start_at_target puts the corner at the target)", source)
        else:
            kw["corner_s1s2"] = t.need("corner_s1s2", vector, 2)
    return PathSpec(**kw)


def _read_moves(data: Any, source: Optional[str]) -> Tuple[MoveSpec, ...]:
    if not isinstance(data, list):
        raise ScenarioError("task.moves", f"got {type_name(data)}, expected an array of tables ([[task.moves]])",
                            source)
    out = []
    d = MoveSpec()
    for i, item in enumerate(data):
        path = f"task.moves[{i}]"
        t = Table(path, item, source, ("to_s1s2", "hold", "alpha", "clearance_margin"))
        to = t.need("to_s1s2", vector, 2)
        hold = t.get("hold", non_negative, d.hold)
        alpha = t.get("alpha", positive, d.alpha)
        margin = t.get("clearance_margin", non_negative, d.clearance_margin)
        if hold > 3600.0:
            raise ScenarioError(f"{path}.hold", f"got {_format.number(hold)} s, expected at most 3600 s", source)
        check_interval(f"{path}.alpha", alpha, source, lambda v: v <= 1.0, "in (0, 1]")
        out.append(MoveSpec(to_s1s2=to, hold=hold, alpha=alpha, clearance_margin=margin))
    return tuple(out)


def _read_task(data: Any, source: Optional[str]) -> TaskSpec:
    t = Table("task", data, source, ("start_tool_position", "start_joints", "target", "desired_force", "max_force",
                                      "delta",
                                      "approach_timeout", "stabilize_duration", "track_settle", "approach", "touchdown", "moves",
                                      "path"))
    start_pos = t.get("start_tool_position", vector, None, 3)
    start_q = t.get("start_joints", vector)
    if start_pos is None and start_q is None:
        raise ScenarioError("task.start_tool_position", "missing: give task.start_tool_position (a world point) or "
                            "task.start_joints (joint angles, rad)", source)
    if start_pos is not None and start_q is not None:
        raise ScenarioError("task.start_joints", "given together with task.start_tool_position; expected one of the "
                            "two", source)
    d = TaskSpec(target=(0.0, 0.0, 0.0), desired_force=1.0, delta=1.0)
    desired_force = t.need("desired_force", positive)
    max_force = t.get("max_force", positive)
    if max_force is not None and not max_force > desired_force:
        raise ScenarioError("task.max_force", f"got {_format.number(max_force)}, expected > task.desired_force = "
                            f"{_format.number(desired_force)} N", source)
    return TaskSpec(
        target=t.need("target", vector, 3), desired_force=desired_force, max_force=max_force,
        delta=t.need("delta", positive), start_tool_position=start_pos, start_joints=start_q,
        approach_timeout=t.get("approach_timeout", positive, d.approach_timeout),
        stabilize_duration=t.get("stabilize_duration", positive, d.stabilize_duration),
        track_settle=t.get("track_settle", non_negative, d.track_settle),
        approach=t.get("approach", choice, d.approach, APPROACHES),
        touchdown=t.get("touchdown", choice, d.touchdown, TOUCHDOWNS),
        moves=_read_moves(t.data["moves"], source) if t.has("moves") else (),
        path=_read_path(t.data["path"], source) if t.has("path") else PathSpec(type="none"),
    )


_CONTROLLER_FLOATS_POSITIVE = ("k1", "eps_D", "kappa", "obstacle_influence", "joint_limit_influence",
                               "manipulability_range", "pi2", "cross_epsilon", "fd_step")
_CONTROLLER_FLOATS_NONNEG = ("w_h", "manipulability_floor", "cross_gain", "rate_guard_margin", "rate_guard_change_margin")
_CONTROLLER_BOOLS = ("log_reshape", "singularity_avoidance", "compensate_contact", "rate_guard")


_DEFAULT_RATE_GUARD_MARGIN = 0.02  # DynamicControllerParams::rate_guard_margin, for the combined bound

_CONTROLLER_GAIN_MAX = {"k1": 1000.0, "pi2": 1000.0, "kappa": 20.0}


def _read_controller(data: Any, source: Optional[str]) -> ControllerSpec:
    keys = (("type", "nav_form", "cross_term", "field_rate", "belt_entry_fraction", "workspace_margin", "force_adaptation")
            + _CONTROLLER_FLOATS_POSITIVE + _CONTROLLER_FLOATS_NONNEG + _CONTROLLER_BOOLS)
    t = Table("controller", data, source, keys)
    kw: Dict[str, Any] = {}
    kw["type"] = t.get("type", choice, "dynamic", CONTROLLER_TYPES)
    kw["nav_form"] = t.get("nav_form", choice, "rk", NAV_FORMS)
    kw["cross_term"] = t.get("cross_term", choice, "standard", CROSS_TERMS)
    kw["field_rate"] = t.get("field_rate", choice, "forward", FIELD_RATES)
    for k in _CONTROLLER_FLOATS_POSITIVE:
        kw[k] = t.get(k, positive)
    for k in _CONTROLLER_FLOATS_NONNEG:
        kw[k] = t.get(k, non_negative)
    for k in _CONTROLLER_BOOLS:
        kw[k] = t.get(k, boolean)
    kw["force_adaptation"] = t.get("force_adaptation", boolean, False)
    if kw["force_adaptation"] and kw["type"] != "dynamic":
        raise ScenarioError("controller.force_adaptation", f'got true with controller.type = "{kw["type"]}", expected '
                            'controller.type = "dynamic" (the loop reads the force sensor)', source)
    kw["belt_entry_fraction"] = t.get("belt_entry_fraction", number)
    check_interval("controller.belt_entry_fraction", kw["belt_entry_fraction"], source, lambda v: 0.5 < v < 1.0,
                   "in (0.5, 1)")
    kw["workspace_margin"] = t.get("workspace_margin", number)
    check_interval("controller.workspace_margin", kw["workspace_margin"], source, lambda v: v > 1.0, "> 1")
    check_interval("controller.joint_limit_influence", kw["joint_limit_influence"], source, lambda v: v <= 1.0,
                   "in (0, 1]")
    check_interval("controller.rate_guard_margin", kw["rate_guard_margin"], source, lambda v: v < 1.0, "in [0, 1)")
    margin = kw["rate_guard_margin"] if kw["rate_guard_margin"] is not None else _DEFAULT_RATE_GUARD_MARGIN
    check_interval("controller.rate_guard_change_margin", kw["rate_guard_change_margin"], source,
                   lambda v: margin + 2.0 * v < 1.0, ">= 0 with rate_guard_margin + 2 * it < 1")
    # Upper bounds on the gains: beyond them the 400 Hz loop cannot realize the law (k1 and pi2
    # in 1/s against a 2.5 ms period) or φ's powers overflow (kappa); docs/bad-input.md.
    for k, top in _CONTROLLER_GAIN_MAX.items():
        if kw[k] is not None:
            _bound(f"controller.{k}", kw[k], kw[k] <= top, f"in (0, {top:g}]", source)
    return ControllerSpec(**kw)


def _read_plant(data: Any, source: Optional[str]) -> PlantSpec:
    t = Table("plant", data, source, ("type", "period", "substeps", "quick_step", "quick_step_iterations",
                                       "joint_damping", "joint_erp", "gyroscopic"))
    d = PlantSpec()
    erp = t.get("joint_erp", positive)
    check_interval("plant.joint_erp", erp, source, lambda v: v <= 1.0, "in (0, 1]")
    kind = t.get("type", choice, d.type, PLANT_TYPES)
    period = t.get("period", positive, d.period)
    # 10 kHz to 10 Hz: the controller's finite differences and the rate guard assume a period
    # this short, and a longer one would not be the paper's 400 Hz loop in any sense.
    _bound("plant.period", period, MIN_PERIOD <= period <= MAX_PERIOD, "in [0.0001, 0.1]", source)
    substeps = _bounded_integer(t, "substeps", d.substeps, MAX_SUBSTEPS, source)
    iterations = _bounded_integer(t, "quick_step_iterations", d.quick_step_iterations, MAX_SUBSTEPS, source)
    return PlantSpec(type=kind, period=period, substeps=substeps, quick_step=t.get("quick_step", boolean, d.quick_step),
                     quick_step_iterations=iterations,
                     joint_damping=t.get("joint_damping", non_negative, d.joint_damping), joint_erp=erp,
                     gyroscopic=t.get("gyroscopic", choice, d.gyroscopic, GYROSCOPIC_TERMS))


#: plant.period bounds (s) and the largest plant.substeps and quick_step_iterations: each sub-step
#: is one ODE world step (the paper's scenario takes 5 per period), so 1000 is already 200 times
#: its work per control step; 100000000 would never finish (docs/bad-input.md).
MIN_PERIOD, MAX_PERIOD, MAX_SUBSTEPS = 1e-4, 0.1, 1000


def _bounded_integer(t: Table, key: str, default: int, maximum: int, source: Optional[str]) -> int:
    v = t.get(key, integer, default, 1)
    if v > maximum:
        raise ScenarioError(f"plant.{key}", f"got {v}, expected an integer in [1, {maximum}]", source)
    return v


def _read_sensor(data: Any, source: Optional[str]) -> SensorSpec:
    t = Table("sensor", data, source, ("force_noise_std", "filter_cutoff", "seed"))
    seed = t.get("seed", integer, 0, 0)
    if seed >= 2 ** 32:
        raise ScenarioError("sensor.seed", f"got {_format.number(seed)}, expected an integer in [0, 2^32)", source)
    return SensorSpec(force_noise_std=t.get("force_noise_std", non_negative, 0.0),
                      filter_cutoff=t.get("filter_cutoff", non_negative, 0.0), seed=seed)


def _read_simulation(data: Any, source: Optional[str]) -> SimulationSpec:
    t = Table("simulation", data, source, ("max_duration", "stop_on_collision", "log_every"))
    return SimulationSpec(max_duration=t.get("max_duration", positive),
                          stop_on_collision=t.get("stop_on_collision", boolean, True),
                          log_every=t.get("log_every", integer, 1, 1))


# --------------------------------------------------------------------------- whole file
_TOP_KEYS = ("name", "description", "robot", "surface", "obstacles", "regions", "task", "controller", "plant",
             "sensor", "simulation", "faults", "force_monitor")


_TOP_KEYS = ("name", "description", "robot", "surface", "obstacles", "regions", "task", "controller", "plant",
             "sensor", "simulation", "faults", "force_monitor")


def _description(value: Any, source: Optional[str]) -> str:
    if not isinstance(value, str):
        raise ScenarioError("description", f"got {_format.value(value)} ({type_name(value)}), expected a string",
                            source)
    return value


def read_scenario(data: Dict[str, Any], source: Optional[str] = None, name: str = "scenario",
                  base_dir: Optional[Path] = None) -> Scenario:
    """The Scenario of a parsed TOML document: every field checked, relative URDF paths resolved against base_dir."""
    if not isinstance(data, dict):
        raise ScenarioError("(scenario)", f"got {type_name(data)}, expected a table", source)
    unknown = [k for k in data if k not in _TOP_KEYS]
    if unknown:
        raise ScenarioError(unknown[0], "unknown key; allowed top-level keys: " + ", ".join(_TOP_KEYS), source)
    for req in ("robot", "surface", "task"):
        if req not in data:
            raise ScenarioError(req, f"missing required table [{req}]", source)
    robot = _read_robot(data["robot"], source)
    if robot.urdf != "pa10" and base_dir is not None and not Path(robot.urdf).is_absolute():
        robot = dataclasses.replace(robot, urdf=str((base_dir / robot.urdf).resolve()))
    if base_dir is not None:
        robot = dataclasses.replace(robot, package_paths=tuple(p if Path(p).is_absolute() else str((base_dir / p).resolve())
                                                               for p in robot.package_paths))
    scenario = Scenario(
        name=string("name", data["name"], source) if "name" in data else name,
        description=_description(data.get("description", ""), source),
        robot=robot,
        surface=_read_surface(data["surface"], source, base_dir),
        obstacles=_read_obstacles(data.get("obstacles", []), source),
        regions=_read_regions(data.get("regions", []), source),
        task=_read_task(data["task"], source),
        controller=_read_controller(data.get("controller", {}), source),
        plant=_read_plant(data.get("plant", {}), source),
        sensor=_read_sensor(data.get("sensor", {}), source),
        simulation=_read_simulation(data.get("simulation", {}), source),
        faults=read_faults(data.get("faults", {}), source),
        force_monitor=read_force_monitor(data.get("force_monitor", {}), source),
        source=source,
    )
    check_consistency(scenario)
    return scenario
