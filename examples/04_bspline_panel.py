"""A freeform surface from Python: a curved panel measured as a grid of points, fitted with a
bicubic B-spline patch (BSplineSurface.fit), and the PA10 covering it with a raster — the
shipped panel scenario (python/surfctl/data/panel.toml; examples/04_bspline_panel.cpp runs it
in C++)."""
import dataclasses

import numpy as np

import surfctl

scenario = surfctl.load_scenario("panel")
panel = surfctl.BSplineSurface(scenario.surface.control_points)
print(f"panel: {panel.shape[0]} x {panel.shape[1]} control points, rho_m = {panel.min_radius_of_curvature():.3f} m")

# "Measure" the panel: a 21 x 25 grid of points with 0.2 mm of noise, then fit a 5 x 6 patch.
rng = np.random.default_rng(0)
s1, s2 = np.linspace(0, 1, 25), np.linspace(0, 1, 21)
measured = np.array([[panel.point(a, b) for a in s1] for b in s2]) + rng.normal(0.0, 2e-4, (21, 25, 3))
fit = surfctl.BSplineSurface.fit(measured, shape=panel.shape)
print(f"fit to {measured.shape[0]} x {measured.shape[1]} measured points: rms {fit.rms_error * 1e3:.3f} mm, "
      f"max {fit.max_error * 1e3:.3f} mm")

# Run the raster on the fitted panel.
fitted = dataclasses.replace(scenario.surface, control_points=tuple(map(tuple, map(lambda r: map(tuple, r),
                                                                                   fit.surface.control_points))))
sim = surfctl.Simulation(dataclasses.replace(scenario, surface=fitted))
log = sim.run()
summary = surfctl.summarize(log, scenario)
print(f"{'stopped: ' + sim.stop_reason if sim.stopped else 'finished'} after {len(log)} steps; "
      f"first contact at step {sim.contact_step}")
for c in summary["claims"]:
    value = "-" if c["value"] is None else f"{c['value']:.6g}"
    print(f"  {c['name']:<31} {c['threshold']:<12} {value:<12} {c.get('note') or c['status']}")
print("every applicable claim met" if summary["passed"] else "NOT PASSED")
raise SystemExit(0 if summary["passed"] and not sim.stopped else 1)
