"""Faults and disturbances a scenario can inject, and the contact-force monitor.

A ``[faults]`` table in a scenario file makes the world differ from what the controller
was told (docs/robustness.md has the measured runs):

.. code-block:: toml

    [faults.sensor]              # what the controller reads
    q_noise_std = 1e-4           # rad, white Gaussian on each joint
    qd_noise_std = 1e-3          # rad/s
    force_noise_std = 0.1        # N per component
    seed = 1
    force_dropout_start = 10.0   # s: the force reads zero ...
    force_dropout_duration = 0.05  # ... for 50 ms
    force_spike_start = 10.0     # s: from then on, every interval s, one period reads F + spike
    force_spike_interval = 1.0
    force_spike = [0.0, 0.0, 5.0]  # N, world

    [faults.plant]               # the plant is not the model
    mass_scale = 1.2             # link masses and inertias x 1.2
    stiffness_scale = 5.0        # the surface is 5x stiffer than K_e
    surface_offset = [0.0, 0.01, 0.0]  # m: the surface was moved

    [faults.push]                # an external force on the arm
    force = [0.0, 0.0, -20.0]    # N, world
    link = "tool"                # "tool" (the tool point) or a link name of the chain
    point = [0.0, 0.0, 0.0]      # m, in that link's frame (unused for "tool")
    start = 12.0                 # s
    duration = 0.2               # s

    [force_monitor]              # sensed vs K_e x penetration in contact
    enabled = true
    tolerance = 0.25             # N
    relative_tolerance = 0.1
    duration = 0.05              # s outside the band before it raises force_mismatch
    stop = false                 # stop the run on a mismatch

Everything defaults to "no fault" and the monitor to on, non-stopping.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Optional, Tuple

Vec3 = Tuple[float, float, float]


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


def parse_faults(data: Any, source: Optional[str]) -> FaultSpec:
    from .scenario import ScenarioError, _Table, _integer, _non_negative, _positive, _string, _vector

    t = _Table("faults", data, source, ("sensor", "plant", "push"))
    d = SensorFaultSpec()
    s = _Table("faults.sensor", t.data.get("sensor", {}), source,
               ("q_noise_std", "qd_noise_std", "force_noise_std", "seed", "force_dropout_start",
                "force_dropout_duration", "force_spike_start", "force_spike_interval", "force_spike"))
    seed = s.get("seed", _integer, d.seed, 0)
    if seed >= 2 ** 32:
        raise ScenarioError("faults.sensor.seed", f"got {seed}, expected an integer in [0, 2^32)", source)
    sensor = SensorFaultSpec(
        **{k: s.get(k, _non_negative, getattr(d, k)) for k in
           ("q_noise_std", "qd_noise_std", "force_noise_std", "force_dropout_start", "force_dropout_duration",
            "force_spike_start", "force_spike_interval")},
        seed=seed, force_spike=s.get("force_spike", _vector, d.force_spike, 3))
    p = _Table("faults.plant", t.data.get("plant", {}), source, ("mass_scale", "stiffness_scale", "surface_offset"))
    plant = PlantMismatchSpec(mass_scale=p.get("mass_scale", _positive, 1.0),
                              stiffness_scale=p.get("stiffness_scale", _positive, 1.0),
                              surface_offset=p.get("surface_offset", _vector, (0.0, 0.0, 0.0), 3))
    u = _Table("faults.push", t.data.get("push", {}), source, ("force", "link", "point", "start", "duration"))
    push = PushSpec(force=u.get("force", _vector, (0.0, 0.0, 0.0), 3), link=u.get("link", _string, "tool"),
                    point=u.get("point", _vector, (0.0, 0.0, 0.0), 3), start=u.get("start", _non_negative, 0.0),
                    duration=u.get("duration", _non_negative, 0.0))
    return FaultSpec(sensor=sensor, plant=plant, push=push)


def parse_force_monitor(data: Any, source: Optional[str]) -> ForceMonitorSpec:
    from .scenario import _Table, _boolean, _non_negative

    t = _Table("force_monitor", data, source, ("enabled", "tolerance", "relative_tolerance", "duration", "stop"))
    d = ForceMonitorSpec()
    return ForceMonitorSpec(enabled=t.get("enabled", _boolean, d.enabled),
                            tolerance=t.get("tolerance", _non_negative, d.tolerance),
                            relative_tolerance=t.get("relative_tolerance", _non_negative, d.relative_tolerance),
                            duration=t.get("duration", _non_negative, d.duration),
                            stop=t.get("stop", _boolean, d.stop))


def apply_faults(options, spec: FaultSpec, monitor: ForceMonitorSpec, model, source: Optional[str]) -> None:
    """Copy the specs into a ``_core.SimulationOptions`` (in place); names the field on a bad link."""
    from . import _core
    from .scenario import ScenarioError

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
    options.faults = f
    options.force_monitor = _core.ForceMonitorOptions(
        enabled=monitor.enabled, tolerance=monitor.tolerance, relative_tolerance=monitor.relative_tolerance,
        duration=monitor.duration, stop=monitor.stop)
