"""Reading the ``[faults]`` and ``[force_monitor]`` tables of a scenario file (docs/robustness.md).

A ``[faults]`` table makes the world differ from what the controller was told:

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

Everything defaults to "no fault" and the monitor to on, non-stopping. A push's link name
is checked against the robot when the options are built (:func:`surfctl.scenario.build.build_faults`).
"""
from __future__ import annotations

from typing import Any, Optional

from .. import _format
from ..errors import ScenarioError
from .spec import FaultSpec, ForceMonitorSpec, PlantMismatchSpec, PushSpec, SensorFaultSpec
from .toml_values import Table, boolean, integer, non_negative, positive, string, vector

__all__ = ["read_faults", "read_force_monitor"]

_SENSOR_NON_NEGATIVE = ("q_noise_std", "qd_noise_std", "force_noise_std", "force_dropout_start",
                       "force_dropout_duration", "force_spike_start", "force_spike_interval")


def read_faults(data: Any, source: Optional[str]) -> FaultSpec:
    t = Table("faults", data, source, ("sensor", "plant", "push"))
    d = SensorFaultSpec()
    s = Table("faults.sensor", t.data.get("sensor", {}), source, _SENSOR_NON_NEGATIVE + ("seed", "force_spike"))
    seed = s.get("seed", integer, d.seed, 0)
    if seed >= 2 ** 32:
        raise ScenarioError("faults.sensor.seed", f"got {_format.number(seed)}, expected an integer in [0, 2^32)",
                            source)
    sensor = SensorFaultSpec(**{k: s.get(k, non_negative, getattr(d, k)) for k in _SENSOR_NON_NEGATIVE},
                             seed=seed, force_spike=s.get("force_spike", vector, d.force_spike, 3))
    p = Table("faults.plant", t.data.get("plant", {}), source, ("mass_scale", "stiffness_scale", "surface_offset"))
    plant = PlantMismatchSpec(mass_scale=p.get("mass_scale", positive, 1.0),
                              stiffness_scale=p.get("stiffness_scale", positive, 1.0),
                              surface_offset=p.get("surface_offset", vector, (0.0, 0.0, 0.0), 3))
    u = Table("faults.push", t.data.get("push", {}), source, ("force", "link", "point", "start", "duration"))
    push = PushSpec(force=u.get("force", vector, (0.0, 0.0, 0.0), 3), link=u.get("link", string, "tool"),
                    point=u.get("point", vector, (0.0, 0.0, 0.0), 3), start=u.get("start", non_negative, 0.0),
                    duration=u.get("duration", non_negative, 0.0))
    return FaultSpec(sensor=sensor, plant=plant, push=push)


def read_force_monitor(data: Any, source: Optional[str]) -> ForceMonitorSpec:
    t = Table("force_monitor", data, source, ("enabled", "tolerance", "relative_tolerance", "duration", "stop"))
    d = ForceMonitorSpec()
    return ForceMonitorSpec(enabled=t.get("enabled", boolean, d.enabled),
                            tolerance=t.get("tolerance", non_negative, d.tolerance),
                            relative_tolerance=t.get("relative_tolerance", non_negative, d.relative_tolerance),
                            duration=t.get("duration", non_negative, d.duration),
                            stop=t.get("stop", boolean, d.stop))
