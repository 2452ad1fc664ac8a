"""Property-based runs (hypothesis) over random perturbations of the paper's scenario:
every run either completes inside its limits or stops with a named reason, and none
crashes or logs a NaN. Set-up problems (an unreachable target, a belt zone too wide for
the curvature, ...) must surface as a ValueError (ScenarioError) naming what failed."""
import dataclasses

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import surfctl

BASE = surfctl.load_scenario("paper")
OUTCOMES = []  # printed by the last test, so a run shows what the property covered


def perturbed(dx_target, dz_target, dx_start, dz_start, force, stiffness, delta, k1, plant):
    task = dataclasses.replace(
        BASE.task,
        target=(BASE.task.target[0] + dx_target, BASE.task.target[1], BASE.task.target[2] + dz_target),
        start_tool_position=(BASE.task.start_tool_position[0] + dx_start, BASE.task.start_tool_position[1],
                             BASE.task.start_tool_position[2] + dz_start),
        desired_force=force, delta=delta, stabilize_duration=1.0,
        path=dataclasses.replace(BASE.task.path, type="none"))
    surface = dataclasses.replace(BASE.surface, stiffness=stiffness)
    controller = dataclasses.replace(BASE.controller, k1=k1,
                                     type="kinematic" if plant == "kinematic" else "dynamic")
    return dataclasses.replace(BASE, task=task, surface=surface, controller=controller,
                               plant=dataclasses.replace(BASE.plant, type=plant),
                               simulation=dataclasses.replace(BASE.simulation, max_duration=8.0))


@settings(max_examples=25, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow])
@given(dx_target=st.floats(-0.15, 0.15), dz_target=st.floats(-0.1, 0.1),
       dx_start=st.floats(-0.15, 0.15), dz_start=st.floats(-0.15, 0.15),
       force=st.floats(0.5, 4.0), stiffness=st.floats(50.0, 500.0), delta=st.floats(0.01, 0.06),
       k1=st.floats(5.0, 40.0), plant=st.sampled_from(["kinematic", "kinematic", "double_integrator", "ode"]))
def test_every_run_completes_within_limits_or_stops_with_a_reason(dx_target, dz_target, dx_start, dz_start,
                                                                  force, stiffness, delta, k1, plant):
    scenario = perturbed(dx_target, dz_target, dx_start, dz_start, force, stiffness, delta, k1, plant)
    try:
        sim = surfctl.Simulation(scenario)
    except (ValueError, RuntimeError) as exc:  # ScenarioError is a ValueError
        assert str(exc).strip(), "a set-up error must say what failed"
        OUTCOMES.append(("refused", type(exc).__name__, str(exc)[:100]))
        return
    log = sim.run()
    OUTCOMES.append(("stopped: " + sim.stop_reason if sim.stopped else "completed", plant, len(log)))
    for name in ("q", "qd", "tau", "tool", "force", "h", "normal_force"):
        assert np.all(np.isfinite(getattr(log, name))), f"NaN/inf in log.{name}"
    if sim.stopped:
        assert sim.stop_reason.strip(), "a stopped run must say why"
    else:
        # Completed (or reached max_duration): inside every limit throughout.
        assert log.max_velocity_ratio.max() <= 1.0 + 1e-9
        assert log.min_joint_limit_margin.min() > 0.0
        assert log.min_clearance.min() > 0.0


def test_outcomes_cover_runs_and_refusals():
    """Print what the property test covered (it must have run some simulations)."""
    for o in OUTCOMES:
        print(o)
    assert any(o[0] != "refused" for o in OUTCOMES), "no perturbation produced a run"
