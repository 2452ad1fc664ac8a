"""What a scenario says: one frozen dataclass per table of a scenario file (docs/scenario-format.md).

Plain data, defaults included; reading a file into these is :mod:`surfctl.scenario.read_scenario`,
making C++ objects of them is :mod:`surfctl.scenario.build`. A scenario can also be made in code,
e.g. with ``dataclasses.replace`` on a loaded one; :class:`surfctl.Simulation` checks it
when it is set up.
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Any, Dict, Optional, Sequence, Tuple, Union, get_args, get_origin, get_type_hints

from .. import _format
from ..errors import ScenarioError

#: task.max_force's default, a multiple of F_d (docs/force.md §7; C++ kDefaultMaxForceRatio).
MAX_FORCE_RATIO = 1.5

__all__ = [
    "Scenario", "RobotSpec", "BodySphereSpec", "SurfaceSpec", "ObstacleSpec", "RegionSpec", "PathSpec", "MoveSpec", "TaskSpec", "ControllerSpec",
    "PlantSpec", "SensorSpec", "SimulationSpec", "SensorFaultSpec", "PlantMismatchSpec", "PushSpec", "FaultSpec",
    "ForceMonitorSpec", "SURFACE_TYPES", "PATH_TYPES", "APPROACHES", "TOUCHDOWNS", "TIME_SCALINGS", "CONTROLLER_TYPES", "PLANT_TYPES", "NAV_FORMS", "CROSS_TERMS", "FIELD_RATES", "GYROSCOPIC_TERMS",
    "check_choices", "check_consistency",
]

Vec3 = Tuple[float, float, float]
Vec2 = Tuple[float, float]


@dataclass(frozen=True)
class BodySphereSpec:
    """One [[robot.body_spheres]] entry: a sphere fixed in the named link's frame."""
    link: str = ""
    center: Vec3 = (0.0, 0.0, 0.0)           #: m, link frame
    radius: float = 0.0                      #: m


@dataclass(frozen=True)
class RobotSpec:
    urdf: str = "pa10"                       #: "pa10" (shipped) or a URDF path (relative to the scenario file)
    base_link: str = "base_link"
    tool_link: str = "tool_link"
    base_position: Vec3 = (0.0, 0.0, 0.0)    #: m, world
    base_rpy: Vec3 = (0.0, 0.0, 0.0)         #: rad, roll-pitch-yaw (R = Rz(yaw) Ry(pitch) Rx(roll))
    tool_offset: Vec3 = (0.0, 0.0, 0.0)      #: m, the tip centre in the tool link frame
    tip_radius: float = 0.005                #: m
    position_lower: Optional[Tuple[float, ...]] = None  #: rad, override of the URDF limits
    position_upper: Optional[Tuple[float, ...]] = None
    velocity_limits: Optional[Tuple[float, ...]] = None  #: rad/s, override of the URDF limits
    body_sphere_spacing: float = 1.0         #: spacing ratio of the covering spheres
    #: spheres that replace the covering of the links they name (and complete links without geometry)
    body_spheres: Tuple[BodySphereSpec, ...] = ()
    allow_missing_collision: bool = False    #: run with holes in the body model; the reports say so
    package_paths: Tuple[str, ...] = ()      #: folders searched first for package:// meshes (relative to the scenario file)
    #: (joint, position) where the passive joints off the chain are held, in name order (docs/body-model.md)
    passive_joint_positions: Tuple[Tuple[str, float], ...] = ()


@dataclass(frozen=True)
class SurfaceSpec:
    type: str = "ellipsoid"                  #: ellipsoid | sphere | plane | cylinder | bspline
    center: Vec3 = (0.0, 0.0, 0.0)           #: m (ellipsoid, sphere)
    semi_axes: Vec3 = (1.0, 1.0, 1.0)        #: m (ellipsoid)
    radius: float = 1.0                      #: m (sphere, cylinder)
    rotation_rpy: Vec3 = (0.0, 0.0, 0.0)     #: rad (ellipsoid)
    position: Vec3 = (0.0, 0.0, 0.0)         #: m, origin of the pose (plane, cylinder)
    rpy: Vec3 = (0.0, 0.0, 0.0)              #: rad, orientation of the pose (plane, cylinder)
    half_extents: Vec2 = (1.0, 1.0)          #: m (plane)
    half_length: float = 1.0                 #: m (cylinder)
    degree: int = 3                          #: bspline: 3, 4 or 5
    #: m, bspline: control_points[r][c] = (x, y, z), rows along s2, columns along s1
    control_points: Tuple[Tuple[Vec3, ...], ...] = ()
    control_points_file: str = ""            #: bspline: the file as the scenario names it ("" when inline)
    flip_normal: bool = False                #: bspline: the free side is -(dg/ds1 x dg/ds2)
    thickness: float = 0.2                   #: m, plane, bspline: the slab behind the patch
    stiffness: float = 100.0                 #: K_e, N/m
    damping: float = 0.0                     #: c_e, N s/m
    friction: float = 0.0                    #: Coulomb mu


@dataclass(frozen=True)
class ObstacleSpec:
    center: Vec3
    semi_axes: Vec3
    rotation_rpy: Vec3 = (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class RegionSpec:
    center: Vec3
    radius: float


@dataclass(frozen=True)
class PathSpec:
    type: str = "none"                       #: ellipse | raster | none
    # ellipse
    center_s1s2: Optional[Vec2] = None
    radii_s1s2: Optional[Vec2] = None
    start_angle: float = 0.0                 #: rad, the ellipse angle of the path's start
    reverse: bool = False
    # raster
    corner_s1s2: Optional[Vec2] = None
    width_s1: Optional[float] = None
    height_s2: Optional[float] = None
    passes: Optional[int] = None
    # both
    start_at_target: bool = False            #: place the path so that it starts at the target's (s1, s2)
    alpha: float = 0.5                       #: |qd_d| <= alpha u_max
    min_duration: float = 0.0                #: s
    steps: int = 1000                        #: intervals of the lifting grid
    joint_margin: float = 0.1                #: rad, required along the reference
    clearance_margin: float = 0.02           #: m, required along the reference
    laps: int = 1                            #: laps tracked back to back (an open joint path: back and forth)
    lead_in: float = 0.3                     #: share of u over which the destination merges onto a path that
                                             #: starts away from the target (LeadInPath); in (0, 1]
    time_scaling: str = "uniform"            #: "uniform" or "rate_aware" (docs/reference.md §4)


@dataclass(frozen=True)
class MoveSpec:
    """One [[task.moves]] entry: a move in contact to another surface point (docs/navigation.md §4.2)."""
    to_s1s2: Vec2 = (0.0, 0.0)               #: the surface point, in the surface's (s1, s2); required in a file
    hold: float = 1.0                        #: s of point stabilization at the end
    alpha: float = 0.5                       #: |qd_d| <= alpha u_max along the move
    clearance_margin: float = 0.02           #: m, tip to every region and obstacle along the move


@dataclass(frozen=True)
class TaskSpec:
    target: Vec3                             #: world point, projected onto the surface
    desired_force: float                     #: F_d, N (eps_d = F_d / K_e)
    delta: float                             #: belt half width, m
    #: F_max, N: the largest normal force allowed from first contact on (> F_d); None = 1.5 F_d
    #: (MAX_FORCE_RATIO, docs/force.md §7)
    max_force: Optional[float] = None
    start_tool_position: Optional[Vec3] = None
    start_joints: Optional[Tuple[float, ...]] = None
    approach_timeout: float = 30.0           #: s
    stabilize_duration: float = 4.0          #: s
    track_settle: float = 1.0                #: s
    approach: str = "direct"                 #: direct | nearest (land nearest the start, then move to the target)
    touchdown: str = "above"                 #: above (a soft touch-down from a hover point) | direct (the paper's)
    moves: Tuple[MoveSpec, ...] = ()         #: after the stabilization, before the path
    path: PathSpec = field(default_factory=PathSpec)


@dataclass(frozen=True)
class ControllerSpec:
    """Controller gains and options. None = the C++ default (docs/design.md §3–4)."""
    type: str = "dynamic"                    #: dynamic | kinematic
    nav_form: str = "rk"                     #: rk (Rimon-Koditschek) | paper
    cross_term: str = "standard"             #: standard | paper
    field_rate: str = "forward"              #: forward | central (pi1's difference along the motion)
    k1: Optional[float] = None
    eps_D: Optional[float] = None
    belt_entry_fraction: Optional[float] = None
    kappa: Optional[float] = None
    log_reshape: Optional[bool] = None
    w_h: Optional[float] = None
    obstacle_influence: Optional[float] = None
    joint_limit_influence: Optional[float] = None
    workspace_margin: Optional[float] = None
    singularity_avoidance: Optional[bool] = None
    manipulability_floor: Optional[float] = None
    manipulability_range: Optional[float] = None
    pi2: Optional[float] = None
    cross_gain: Optional[float] = None
    cross_epsilon: Optional[float] = None
    fd_step: Optional[float] = None
    compensate_contact: Optional[bool] = None
    rate_guard: Optional[bool] = None
    rate_guard_margin: Optional[float] = None
    rate_guard_change_margin: Optional[float] = None
    force_adaptation: bool = False           #: the outer force loop (docs/force.md); needs type = dynamic


@dataclass(frozen=True)
class PlantSpec:
    type: str = "ode"                        #: ode | double_integrator | kinematic
    period: float = 0.0025                   #: control period, s
    substeps: int = 5                        #: ODE steps per period
    quick_step: bool = False
    quick_step_iterations: int = 20
    joint_damping: float = 0.0               #: N m s/rad
    joint_erp: Optional[float] = None        #: ODE ERP of the joint constraints, (0, 1]; None = the C++ default
    gyroscopic: str = "midpoint"             #: midpoint | ode_implicit: how the bodies' gyroscopic torque is integrated


@dataclass(frozen=True)
class SensorSpec:
    force_noise_std: float = 0.0             #: N
    filter_cutoff: float = 0.0               #: Hz, 0 = no filter
    seed: int = 0


@dataclass(frozen=True)
class SimulationSpec:
    max_duration: Optional[float] = None     #: s, cap on the simulated time (None: the whole task)
    stop_on_collision: bool = True
    log_every: int = 1                       #: log one row every n control periods


@dataclass(frozen=True)
class SensorFaultSpec:
    q_noise_std: float = 0.0              #: rad
    qd_noise_std: float = 0.0             #: rad/s
    force_noise_std: float = 0.0          #: N per component
    seed: int = 1
    force_dropout_start: float = 0.0      #: s
    force_dropout_duration: float = 0.0   #: s, 0 = none
    force_spike_start: float = 0.0        #: s
    force_spike_interval: float = 0.0     #: s, 0 = none
    force_spike: Vec3 = (0.0, 0.0, 0.0)   #: N, world


@dataclass(frozen=True)
class PlantMismatchSpec:
    mass_scale: float = 1.0
    stiffness_scale: float = 1.0
    surface_offset: Vec3 = (0.0, 0.0, 0.0)  #: m, world


@dataclass(frozen=True)
class PushSpec:
    force: Vec3 = (0.0, 0.0, 0.0)          #: N, world
    link: str = "tool"                     #: "tool" or a link name
    point: Vec3 = (0.0, 0.0, 0.0)          #: m, in the link frame
    start: float = 0.0                     #: s
    duration: float = 0.0                  #: s, 0 = none


@dataclass(frozen=True)
class FaultSpec:
    """The [faults] table (surfctl.scenario.read_faults shows every key): what the world does that the controller
    was not told."""
    sensor: SensorFaultSpec = field(default_factory=SensorFaultSpec)
    plant: PlantMismatchSpec = field(default_factory=PlantMismatchSpec)
    push: PushSpec = field(default_factory=PushSpec)


@dataclass(frozen=True)
class ForceMonitorSpec:
    enabled: bool = True
    tolerance: float = 0.25                #: N
    relative_tolerance: float = 0.1
    duration: float = 0.05                 #: s
    stop: bool = False


@dataclass(frozen=True)
class Scenario:
    name: str
    robot: RobotSpec
    surface: SurfaceSpec
    task: TaskSpec
    obstacles: Tuple[ObstacleSpec, ...] = ()
    regions: Tuple[RegionSpec, ...] = ()
    controller: ControllerSpec = field(default_factory=ControllerSpec)
    plant: PlantSpec = field(default_factory=PlantSpec)
    sensor: SensorSpec = field(default_factory=SensorSpec)
    simulation: SimulationSpec = field(default_factory=SimulationSpec)
    faults: FaultSpec = field(default_factory=FaultSpec)  #: none by default
    force_monitor: ForceMonitorSpec = field(default_factory=ForceMonitorSpec)
    source: Optional[str] = None             #: the file it was read from
    description: str = ""

    @property
    def eps_d(self) -> float:
        """The desired penetration eps_d = F_d / K_e (m)."""
        return self.task.desired_force / self.surface.stiffness

    @property
    def max_force(self) -> float:
        """F_max, N: task.max_force, or MAX_FORCE_RATIO x F_d when the file does not set it."""
        t = self.task
        return float(t.max_force) if t.max_force is not None else MAX_FORCE_RATIO * float(t.desired_force)

    def with_overrides(self, *, plant: Optional[str] = None, controller: Optional[str] = None,
                       nav_form: Optional[str] = None, cross_term: Optional[str] = None,
                       max_duration: Optional[float] = None) -> "Scenario":
        """A copy with the plant, controller type, navigation form, cross term or max duration replaced.

        The kinematic controller needs the kinematic plant and vice versa: overriding one of
        the two alone brings the other along (``controller="kinematic"`` sets ``plant =
        "kinematic"``; ``plant="ode"`` on a kinematic scenario sets ``controller = "dynamic"``).
        """
        ctrl, pl, sim = self.controller, self.plant, self.simulation
        if controller is not None:
            _check_choice("controller.type", controller, self.source, CONTROLLER_TYPES)
            ctrl = dataclasses.replace(ctrl, type=controller)
            if plant is None:
                if controller == "kinematic":
                    pl = dataclasses.replace(pl, type="kinematic")
                elif pl.type == "kinematic":
                    pl = dataclasses.replace(pl, type="ode")
        if plant is not None:
            _check_choice("plant.type", plant, self.source, PLANT_TYPES)
            pl = dataclasses.replace(pl, type=plant)
            if controller is None:
                ctrl = dataclasses.replace(ctrl, type="kinematic" if plant == "kinematic" else "dynamic")
        if nav_form is not None:
            _check_choice("controller.nav_form", nav_form, self.source, NAV_FORMS)
            ctrl = dataclasses.replace(ctrl, nav_form=nav_form)
        if cross_term is not None:
            _check_choice("controller.cross_term", cross_term, self.source, CROSS_TERMS)
            ctrl = dataclasses.replace(ctrl, cross_term=cross_term)
        if max_duration is not None:
            if isinstance(max_duration, bool) or not (isinstance(max_duration, (int, float))
                                                      and math.isfinite(max_duration) and max_duration > 0):
                raise ScenarioError("simulation.max_duration", f"got {_format.value(max_duration)}, expected a "
                                    "finite number > 0", self.source)
            sim = dataclasses.replace(sim, max_duration=float(max_duration))
        out = dataclasses.replace(self, controller=ctrl, plant=pl, simulation=sim)
        check_consistency(out)
        return out

    def to_dict(self) -> Dict[str, Any]:
        """A plain dict (JSON-serializable) of every resolved field."""
        return dataclasses.asdict(self)

    @classmethod
    def from_dict(cls, data: Dict[str, Any]) -> "Scenario":
        """The scenario of a :meth:`to_dict` dict, also after a JSON round trip (lists become tuples).

        For scenarios a program saved itself (a log's ``meta['scenario_spec']``): the values are
        taken as resolved, not read again like a file (that is :mod:`surfctl.scenario.read_scenario`).
        """
        return _dataclass_from_dict(cls, data, "scenario")


SURFACE_TYPES = ("ellipsoid", "sphere", "plane", "cylinder", "bspline")
PATH_TYPES = ("ellipse", "raster", "none")
APPROACHES = ("direct", "nearest")
TOUCHDOWNS = ("above", "direct")
TIME_SCALINGS = ("uniform", "rate_aware")
CONTROLLER_TYPES = ("dynamic", "kinematic")
PLANT_TYPES = ("ode", "double_integrator", "kinematic")
NAV_FORMS = ("rk", "paper")
CROSS_TERMS = ("standard", "paper")
GYROSCOPIC_TERMS = ("midpoint", "ode_implicit")
FIELD_RATES = ("forward", "central")


def _check_choice(path: str, value: str, source: Optional[str], allowed: Sequence[str]) -> None:
    if value not in allowed:
        raise ScenarioError(path, f"got {_format.value(value)}, expected one of {_format.choices(allowed)}", source)


def check_choices(s: Scenario) -> None:
    """The choice fields again (scenario_builder.cpp's checkChoices): a spec changed in code has
    not been through the reader, and the builders map an unknown string to a default."""
    for path, value, allowed in (
            ("surface.type", s.surface.type, SURFACE_TYPES), ("task.path.type", s.task.path.type, PATH_TYPES),
            ("task.approach", s.task.approach, APPROACHES),
            ("task.touchdown", s.task.touchdown, TOUCHDOWNS),
            ("task.path.time_scaling", s.task.path.time_scaling, TIME_SCALINGS), ("controller.type", s.controller.type, CONTROLLER_TYPES),
            ("controller.nav_form", s.controller.nav_form, NAV_FORMS),
            ("controller.cross_term", s.controller.cross_term, CROSS_TERMS),
            ("controller.field_rate", s.controller.field_rate, FIELD_RATES), ("plant.type", s.plant.type, PLANT_TYPES),
            ("plant.gyroscopic", s.plant.gyroscopic, GYROSCOPIC_TERMS)):
        _check_choice(path, value, s.source, allowed)
    check_consistency(s)


def check_consistency(s: Scenario) -> None:
    """The controller and the plant fit each other (a velocity-controlled robot takes the kinematic pair)."""
    if (s.controller.type == "kinematic") != (s.plant.type == "kinematic"):
        raise ScenarioError("controller.type", f'got "{s.controller.type}" with plant.type = "{s.plant.type}"; '
                            'expected controller "kinematic" with plant "kinematic" (a velocity-controlled robot), '
                            'controller "dynamic" with plant "ode" or "double_integrator"', s.source)


def _value_from_json(tp: Any, value: Any, where: str) -> Any:
    if value is None:
        return None
    if dataclasses.is_dataclass(tp):
        return _dataclass_from_dict(tp, value, where)
    origin, args = get_origin(tp), get_args(tp)
    if origin is Union:
        return _value_from_json(next(a for a in args if a is not type(None)), value, where)
    if origin is tuple and isinstance(value, (list, tuple)):
        if len(args) == 2 and args[1] is Ellipsis:
            return tuple(_value_from_json(args[0], v, f"{where}[{i}]") for i, v in enumerate(value))
        return tuple(_value_from_json(a, v, f"{where}[{i}]") for i, (a, v) in enumerate(zip(args, value)))
    return value


def _dataclass_from_dict(cls: Any, data: Any, where: str) -> Any:
    if not isinstance(data, dict):
        raise ScenarioError(where, f"got {_format.value(data)}, expected a table of {cls.__name__} fields")
    hints = get_type_hints(cls)
    names = {f.name for f in dataclasses.fields(cls)}
    unknown = sorted(set(data) - names)
    if unknown:
        raise ScenarioError(f"{where}.{unknown[0]}", f"unknown field of {cls.__name__}")
    missing = [f.name for f in dataclasses.fields(cls) if f.name not in data
               and f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING]
    if missing:
        raise ScenarioError(f"{where}.{missing[0]}", f"missing field of {cls.__name__}")
    return cls(**{k: _value_from_json(hints[k], v, f"{where}.{k}") for k, v in data.items()})
