"""Faults and disturbances on the paper scenario (docs/robustness.md): each case is a whole
run with the ODE plant, and each test checks what the doc claims for it — the limits that
hold, the errors the fault causes, and that a fault which breaks a claim is detected."""
import dataclasses

import numpy as np
import pytest

from surfctl import ScenarioError, Simulation, load_scenario, parse_scenario
from surfctl.native.enums import TaskPhase
from surfctl.report.robustness import CASES, run_case, with_faults
from surfctl.scenario.spec import FaultSpec, ForceMonitorSpec, PlantMismatchSpec

PAPER = load_scenario("paper")
F_D = PAPER.task.desired_force
K_E = PAPER.surface.stiffness


@pytest.fixture(scope="module")
def results():
    cache = {}

    def get(name):
        if name not in cache:
            cache[name] = run_case(name)
        return cache[name]

    return get


def limits_hold(r):
    assert r["finished"] and not r["stopped"], r["stop_reason"]
    assert r["max_joint_velocity_ratio"] <= 1.0
    assert r["min_clearance"] > 0.0
    assert r["collisions"] == 0
    assert r["velocity_limit_events"] == 0


def test_nominal_raises_no_alarm(results):
    r = results("nominal")
    limits_hold(r)
    assert r["force_mismatch_events"] == 0
    assert abs(r["track_force_mean"] - F_D) < 1e-3


def test_low_noise_keeps_every_limit_and_the_claims(results):
    r = results("noise_low")
    limits_hold(r)
    assert r["force_mismatch_events"] == 0
    assert abs(r["stabilize_force_mean"] - F_D) < 0.05 * F_D
    assert r["track_error_max_second_half"] < 1e-3


def test_high_velocity_noise_needs_a_wider_rate_guard(results):
    # σ(q̇) = 0.01 rad/s is 1.7 % of the smallest u_max: the 2 % guard margin is not enough and
    # the true rate crosses u_max — which the run reports as a velocity_limit event.
    r = results("noise_high")
    assert r["max_joint_velocity_ratio"] > 1.0
    assert r["velocity_limit_events"] >= 1
    # With the margin the doc prescribes (2 % + 3σ/u_max ≈ 5 %) every limit holds.
    s = load_scenario("paper")
    wide = dataclasses.replace(s, controller=dataclasses.replace(s.controller, rate_guard_margin=0.05))
    r = run_case("noise_high", scenario=wide, faults=CASES["noise_high"][1])
    limits_hold(r)
    assert abs(r["track_force_mean"] - F_D) < 0.05 * F_D


def test_force_dropout_is_detected_and_harmless(results):
    r = results("force_dropout")
    limits_hold(r)
    assert r["force_mismatch_events"] == 1
    assert 10.0 <= r["first_force_mismatch_time"] <= 10.06
    assert r["track_force_error_max"] < 0.05 * F_D


def test_force_spikes_keep_the_limits(results):
    r = results("force_spikes")
    limits_hold(r)
    assert r["force_mismatch_events"] == 0  # one period each: below the monitor's 50 ms
    assert r["track_error_max_second_half"] < 1e-3
    assert r["track_force_error_max"] < 0.05 * F_D


@pytest.mark.parametrize("case", ["mass_plus20", "mass_minus20"])
def test_mass_mismatch_keeps_the_limits_and_costs_millimetres(results, case):
    r = results(case)
    limits_hold(r)
    # The contact model is right, only the arm is off: at most the touch-down's first instants
    # differ from it (measured: mass_minus20 one event at 2.61 s, 0.05 s after contact).
    assert r["force_mismatch_events"] == 0 or (r["force_mismatch_events"] == 1 and
                                               r["first_force_mismatch_time"] < 3.0)
    assert abs(r["track_force_mean"] - F_D) < 0.05 * F_D
    assert 1e-4 < r["track_error_max_second_half"] < 5e-3


@pytest.mark.parametrize("case,scale", [("stiffness_x5", 5.0), ("stiffness_x0.2", 0.2)])
def test_stiffness_mismatch_scales_the_force_and_is_detected(results, case, scale):
    r = results(case)
    limits_hold(r)
    # The controller holds ε_d = F_d / K_e: the surface answers with scale · F_d.
    assert r["stabilize_force_mean"] == pytest.approx(scale * F_D, rel=0.02)
    assert r["force_mismatch_events"] == 1
    assert r["first_force_mismatch_time"] < 3.0  # within ~0.6 s of the first contact


@pytest.mark.parametrize("case", ["push_tool", "push_elbow"])
def test_pushes_are_rejected_and_the_run_recovers(results, case):
    r = results(case)
    limits_hold(r)
    log = r["log"]
    late = log.time > 13.0  # 0.8 s after the push ended
    err = np.linalg.norm(log.tool[late] - log.target[late], axis=1)
    assert np.max(err[log.phase[late] == TaskPhase.TRACK]) < 1e-3


@pytest.mark.parametrize("case,sign", [("surface_in_1cm", 1.0), ("surface_out_1cm", -1.0)])
def test_moved_surface_changes_the_force_by_k_times_the_offset_and_is_detected(results, case, sign):
    r = results(case)
    limits_hold(r)
    # The offset along the outward normal at the target (|N_y| = 0.88) changes the depth.
    expected = F_D + sign * K_E * 0.01 * 0.88
    assert r["stabilize_force_mean"] == pytest.approx(expected, abs=0.05)
    assert r["force_mismatch_events"] == 1


def test_monitor_can_stop_the_run_keeping_the_log():
    s = load_scenario("paper")
    s = dataclasses.replace(with_faults(s, FaultSpec(plant=PlantMismatchSpec(stiffness_scale=5.0))),
                            force_monitor=ForceMonitorSpec(stop=True))
    sim = Simulation(s)
    log = sim.run()
    assert sim.stopped and "force_monitor" in sim.stop_reason
    assert len(log) == sim.core.step_count
    assert any(e["type"] == "force_mismatch" and e["fatal"] for e in sim.events)


def test_faults_table_in_a_scenario_file():
    text = open(load_scenario("paper").source).read() + """
[faults.sensor]
force_dropout_start = 3.0
force_dropout_duration = 0.05
[faults.plant]
stiffness_scale = 2.0
[faults.push]
force = [1.0, 0.0, 0.0]
link = "link4"
duration = 0.1
[force_monitor]
stop = true
"""
    s = parse_scenario(text, source="inline")
    assert s.faults.plant.stiffness_scale == 2.0
    assert s.faults.push.link == "link4"
    assert s.force_monitor.stop
    sim = Simulation(s)
    assert sim.options.faults.push.link == sim.model.link_index("link4")


@pytest.mark.parametrize("snippet,field", [
    ("[faults.sensor]\nq_noise_std = -1.0\n", "faults.sensor.q_noise_std"),
    ("[faults.plant]\nmass_scale = 0.0\n", "faults.plant.mass_scale"),
    ("[faults.plant]\nsurface_offset = [0.0, 0.01]\n", "faults.plant.surface_offset"),
    ("[faults.push]\nlink = \"nose\"\nforce = [1.0, 0.0, 0.0]\nduration = 1.0\n", "faults.push.link"),
    ("[faults.push]\nspeed = 1.0\n", "faults.push.speed"),
    ("[force_monitor]\ntolerance = -0.1\n", "force_monitor.tolerance"),
])
def test_bad_fault_fields_name_the_field(snippet, field):
    text = open(load_scenario("paper").source).read() + snippet
    with pytest.raises(ScenarioError) as info:
        Simulation(parse_scenario(text, source="inline"))
    assert field in str(info.value)


def test_plant_faults_need_the_ode_plant():
    s = with_faults(load_scenario("paper"), FaultSpec(plant=PlantMismatchSpec(mass_scale=1.2)))
    with pytest.raises(ScenarioError, match="need plant = ode"):
        Simulation(s.with_overrides(plant="double_integrator"))


def test_laps_repeat_without_drift_and_log_every_decimates():
    # The long run (bench/long_run.py, docs/robustness.md §3) in small: three laps, logged at
    # 40 Hz. Laps 1 and 3 run forward, lap 2 backward; 1 and 3 must agree.
    # Laps repeat a path without a lead-in: the paper's loop placed to start at the target.
    s = load_scenario("paper")
    loop = dataclasses.replace(s.task.path, laps=3, start_at_target=True, center_s1s2=None, start_angle=0.0)
    s = dataclasses.replace(s, task=dataclasses.replace(s.task, path=loop),
                            simulation=dataclasses.replace(s.simulation, log_every=10))
    sim = Simulation(s)
    log = sim.run()
    assert sim.finished, sim.stop_reason
    assert np.all(np.diff(log.step) == 10)
    track = np.flatnonzero(log.phase == TaskPhase.TRACK)
    D = sim.lifted.trajectory.duration
    t0 = log.time[track[0]]
    laps = [track[(log.time[track] >= t0 + k * D) & (log.time[track] < t0 + (k + 1) * D)] for k in range(3)]
    err = [np.max(np.linalg.norm(log.tool[i] - log.target[i], axis=1)) for i in laps]
    force = [np.mean(log.normal_force[i]) for i in laps]
    # Measured: the tracking errors of laps 1 and 3 within 1e-14 m, their mean forces within 3e-7 N.
    assert abs(err[2] - err[0]) < 1e-9 and abs(force[2] - force[0]) < 1e-6
    # Measured 1.48e-4 / 1.68e-4 / 1.48e-4 m with the paper's one ODE sub-step (≤ 1e-4 with five).
    assert max(err) < 2.5e-4 and max(abs(f - F_D) for f in force) < 1e-3
    # The reference of lap 2 is lap 1 reversed: it ends where lap 1 began.
    assert np.allclose(log.q_d[laps[1][-1]], log.q_d[laps[0][0]], atol=2e-3)
