"""One force-noise model (docs/plant.md §3): the scenario's [sensor] force_noise_std is
the faults' sensor noise, combined with a [faults.sensor] one as the σ of their sum."""
import dataclasses
import math

import surfctl
from surfctl.scenario.spec import FaultSpec, SensorFaultSpec
from surfctl.run.simulation import Simulation


def _scenario(sensor_sigma, fault_sigma):
    s = surfctl.load_scenario("paper").with_overrides(max_duration=0.01)
    s = dataclasses.replace(s, sensor=dataclasses.replace(s.sensor, force_noise_std=sensor_sigma))
    return dataclasses.replace(s, faults=FaultSpec(sensor=SensorFaultSpec(force_noise_std=fault_sigma)))


def test_sensor_noise_is_the_faults_noise():
    assert Simulation(_scenario(0.0, 0.0)).options.faults.sensor.force_noise_std == 0.0
    assert Simulation(_scenario(0.3, 0.0)).options.faults.sensor.force_noise_std == 0.3
    assert Simulation(_scenario(0.0, 0.2)).options.faults.sensor.force_noise_std == 0.2
    assert math.isclose(Simulation(_scenario(0.3, 0.4)).options.faults.sensor.force_noise_std, 0.5)
