"""A fault the controller cannot see — the surface is 5x stiffer than assumed — caught by
the contact-force monitor. The same run as examples/03_fault_detection.cpp."""
import dataclasses

import surfctl
from surfctl.scenario.spec import FaultSpec, ForceMonitorSpec, PlantMismatchSpec

scenario = surfctl.load_scenario("paper")
scenario = dataclasses.replace(scenario, faults=FaultSpec(plant=PlantMismatchSpec(stiffness_scale=5.0)),
                               force_monitor=ForceMonitorSpec(stop=True))
sim = surfctl.Simulation(scenario)
log = sim.run()

print(f"first contact at step {sim.contact_step} (t = {sim.contact_step * scenario.plant.period:.3f} s)")
for e in sim.events:
    if e["type"] == "force_mismatch":
        print(f"force_mismatch at step {e['step']}: sensed - predicted = {e['value']:+.2f} N")
print(f"{'stopped: ' + sim.stop_reason if sim.stopped else 'finished'}; "
      f"last logged step {len(log) - 1}: normal force {log.normal_force[-1]:.2f} N")
assert sim.stopped, "the monitor should have stopped the run"
