"""The Python API of a run: Simulation set-up, stepping, the zero-copy log, files, the
summary on short runs, the control bindings, and the CLI. Kinematic plant and controller,
short runs: the physics is tested in C++ and by the acceptance run."""
import json

import numpy as np
import pytest

import surfctl
from surfctl import Log, Simulation, _core
from surfctl.cli import main as cli
from surfctl.native.enums import NavigationMode, PlantEventType, TaskPhase, collision_name, phase_name
from surfctl.run.log import CORE_FIELDS, LOG_FIELDS
from surfctl.run.summary import SUMMARY_KEYS, summarize


@pytest.fixture(scope="module")
def scenario():
    return surfctl.load_scenario("paper").with_overrides(controller="kinematic", max_duration=3.0)


@pytest.fixture(scope="module")
def stepped(scenario):
    sim = Simulation(scenario)
    for _ in range(300):
        assert sim.step()
    return sim


def test_setup_resolves_start_and_target(stepped, scenario):
    sim = stepped
    assert sim.q0.shape == (7,) and sim.q_target.shape == (7,)
    tip = np.asarray(sim.model.forward_kinematics(sim.q0))[:3, 3]
    np.testing.assert_allclose(tip, scenario.task.start_tool_position, atol=1e-6)
    assert sim.target.position_error < 1e-8
    assert sim.lifted is not None and sim.plan.path is not None
    assert sim.capacity == round(scenario.simulation.max_duration / scenario.plant.period)
    text = sim.describe_setup()
    assert "start q0" in text and "target q_d" in text


def test_log_shapes(stepped, scenario):
    log = stepped.log
    n = 300
    assert len(log) == n
    assert log.time.shape == (n,) and log.step.shape == (n,)
    np.testing.assert_allclose(np.diff(log.time), scenario.plant.period)
    for name in ("q", "qd", "q_d", "qd_d", "tau"):
        assert getattr(log, name).shape == (n, 7), name
    for name in ("tool", "target", "force"):
        assert getattr(log, name).shape == (n, 3), name
    for name in ("h", "penetration", "normal_force", "phi", "V", "xi_norm", "min_clearance", "min_clearance_pair",
                 "phase", "mode", "status", "max_velocity_ratio", "controller_us"):
        assert getattr(log, name).shape == (n,), name
    assert log.saturated.shape == (n, 7) and log.saturated.dtype == bool
    # The bit mask and the boolean array agree; the arm starts saturated (far from the goal).
    np.testing.assert_array_equal(log.saturated.sum(axis=1), [bin(int(m)).count("1") for m in log.saturated_mask])
    assert log.saturated.any()
    assert np.all(log.phase == TaskPhase.APPROACH) and np.all(log.mode == NavigationMode.A)
    # The logged tool point is the forward kinematics of the logged q.
    k = 123
    np.testing.assert_allclose(np.asarray(stepped.model.forward_kinematics(log.q[k]))[:3, 3], log.tool[k], atol=1e-12)
    # The pair index of the smallest clearance resolves to a name.
    assert log.pair_name(int(log.min_clearance_pair[0])) == stepped.core.clearance_pair_name(
        int(log.min_clearance_pair[0]))
    assert " x " in log.pair_name(int(log.min_clearance_pair[0]))
    assert isinstance(stepped.events, list)


def test_log_fields_declare_every_buffer(stepped):
    # The table of the log's fields and the C++ buffers agree, names and shapes.
    assert set(CORE_FIELDS) == set(stepped.core.log_fields)
    log = stepped.log
    assert log.fields == [f.name for f in LOG_FIELDS]
    width = {"scalar": (), "joints": (stepped.model.dof,), "xyz": (3,)}
    for f in LOG_FIELDS:
        assert getattr(log, f.name).shape == (len(log),) + width[f.shape], f.name


def test_enums_mirror_the_core():
    for mirror, core in ((TaskPhase, _core.TaskPhase), (NavigationMode, _core.NavigationMode),
                         (PlantEventType, _core.PlantEventType)):
        assert {m.name: int(m) for m in mirror} == {n: int(v) for n, v in core.__members__.items()}
    assert [phase_name(p) for p in TaskPhase] == ["approach", "stabilize", "track", "done", "move"]
    assert phase_name(9) == "9"
    assert all(collision_name(k) != str(int(k)) for k in PlantEventType)  # every kind has a name


def test_log_is_a_zero_copy_view(stepped):
    core = stepped.core
    a = core.log_array("q")
    b = core.log_array("q")
    assert np.shares_memory(a, b)
    assert a.base is core
    assert not a.flags.writeable
    with pytest.raises(ValueError):
        a[0, 0] = 1.0
    assert a.shape == (core.log_size, 7) and a.strides == (7 * 8, 8)
    assert core.log_array("time").shape == (core.log_size,)
    assert core.log_array("phase").dtype == np.int32
    assert set(core.log_fields) >= {"time", "q", "tool", "saturated_mask", "controller_us"}
    for name in core.log_fields:
        assert core.log_array(name).shape[0] == core.log_size
    with pytest.raises(KeyError, match="fields"):
        core.log_array("nope")
    # The Python Log shares the same buffers; a view keeps the simulation alive.
    assert np.shares_memory(stepped.log.q, a)
    sim = Simulation(surfctl.load_scenario("paper").with_overrides(controller="kinematic", max_duration=0.1))
    sim.step()
    q = sim.log.q
    q_before = q.copy()
    del sim
    np.testing.assert_array_equal(q, q_before)


def test_npz_and_csv_round_trip(stepped, scenario, tmp_path):
    log = stepped.log
    log.to_npz(tmp_path / "log.npz")
    back = Log.from_npz(tmp_path / "log.npz")
    # Wall-clock timing stays out of the deterministic file unless asked for.
    assert set(back.fields) == set(log.fields) - {"controller_us"}
    assert "wall_time" not in back.meta
    log.to_npz(tmp_path / "timed.npz", include_timing=True)
    assert "controller_us" in Log.from_npz(tmp_path / "timed.npz").fields
    for name in back.fields:
        np.testing.assert_array_equal(getattr(back, name), getattr(log, name), err_msg=name)
    assert back.meta["pair_names"] == log.meta["pair_names"]
    assert back.meta["period"] == scenario.plant.period

    log.to_csv(tmp_path / "log.csv")
    cols = Log.read_csv(tmp_path / "log.csv")
    assert list(cols) == log.csv_columns()
    for i in range(7):
        np.testing.assert_array_equal(cols[f"q_{i + 1}"], log.q[:, i])
    np.testing.assert_array_equal(cols["tool_z"], log.tool[:, 2])
    np.testing.assert_array_equal(cols["time"], log.time)
    np.testing.assert_array_equal(cols["saturated_mask"], log.saturated_mask)


def test_summary_of_a_truncated_run(stepped, scenario):
    s = summarize(stepped.log, scenario)
    assert tuple(s) == SUMMARY_KEYS
    assert s["contact_step"] is None
    for key in ("stabilize_final_position_error", "stabilize_force_mean", "stabilize_force_error_rms",
                "track_error_initial", "track_error_max_second_half", "track_force_mean", "track_force_error_rms"):
        assert s[key] is None, key
    assert s["max_joint_velocity_ratio"] <= 1.0 + 1e-12
    assert s["collisions"] == 0
    assert s["sim_time"] == pytest.approx(300 * scenario.plant.period)
    assert s["passed"] is False
    by_name = {c["name"]: c for c in s["claims"]}
    assert not by_name["stabilize_force_mean"]["passed"] and by_name["stabilize_force_mean"]["value"] is None
    assert by_name["max_joint_velocity_ratio"]["passed"]
    json.dumps(s)  # serializable
    empty = Log({k: v[:0] for k, v in stepped.log.arrays.items()}, dict(stepped.log.meta, contact_step=None))
    assert summarize(empty, scenario)["passed"] is False


def test_complete_kinematic_run(scenario):
    sim = Simulation(scenario.with_overrides(max_duration=60.0))
    log = sim.run(progress=False)
    assert sim.finished and not sim.stopped
    assert log.phase[-1] == TaskPhase.DONE
    s = summarize(log, scenario)
    assert s["contact_step"] is not None and s["contact_step"] == sim.contact_step
    # None where the run has nothing to say: no touch-down slide (the tool lands at its target).
    for key in set(SUMMARY_KEYS) - {"transfer_force_error_rms"}:
        assert s[key] is not None, key
    types = [e["type"] for e in sim.events]
    assert "first_contact" in types and "mode_to_B" in types
    calls = []
    sim2 = Simulation(scenario.with_overrides(max_duration=2.0))
    sim2.run(progress=lambda step, cap: calls.append((step, cap)))
    steps = round(2.0 / scenario.plant.period)
    assert calls[0] == (400, steps) and calls[-1] == (steps, steps)  # every 400 steps


def test_control_bindings(stepped):
    p = _core.NavigationParams(kappa=3.0, w_h=10.0)
    assert p.kappa == 3.0 and p.w_h == 10.0
    with pytest.raises(TypeError, match="kapa"):
        _core.NavigationParams(kapa=1.0)
    d = _core.DynamicControllerParams(pi2=10.0, cross_term=_core.CrossTerm.PAPER)
    assert d.pi2 == 10.0 and d.cross_term == _core.CrossTerm.PAPER
    assert _core.NavigationForm.PAPER != _core.NavigationForm.RIMON_KODITSCHEK
    sim = stepped
    nav = _core.NavigationFunction(sim.model, sim.scene, sim.belt)
    zero = np.zeros(7)
    e = nav.evaluate(_core.NavigationMode.A, sim.q0, sim.q_target, zero)
    assert e.valid and 0.0 < e.phi < 1.0 and e.grad.shape == (7,)
    assert e.violated == _core.NavigationFactor.NONE
    kc = _core.KinematicController(sim.model, sim.scene, sim.belt)
    out = kc.compute(_core.NavigationMode.A, sim.q0, sim.q_target, zero)
    assert out.status == _core.ControlStatus.OK
    assert np.all(np.abs(out.qd_cmd) <= np.asarray(sim.model.velocity_limits) + 1e-12)
    with pytest.raises(ValueError, match="length 7"):
        kc.compute(_core.NavigationMode.A, zero[:3], sim.q_target, zero)
    plan = _core.TaskPlan(q_target=sim.q_target, stabilize_duration=2.0)
    assert plan.path is None and plan.stabilize_duration == 2.0
    plan.path = sim.lifted.trajectory
    assert plan.path.duration == pytest.approx(sim.lifted.duration)


def test_cli_check_and_run(tmp_path, capsys, paper_toml_with):
    assert cli.main(["check", "paper"]) == 0
    out = capsys.readouterr().out
    assert "start q0" in out and "target q_d" in out and "scenario OK" in out

    bad = tmp_path / "bad.toml"
    bad.write_text(paper_toml_with("desired_force", "-2.0"))
    assert cli.main(["check", str(bad)]) == 2
    assert "task.desired_force" in capsys.readouterr().err

    out_dir = tmp_path / "run"
    code = cli.main(["run", "paper", "--controller", "kinematic", "--max-duration", "1.0", "--out", str(out_dir),
                     "--no-progress"])
    assert code == 1  # a 1 s run cannot meet the claims (test_cli_exit_codes.py covers 0 and --no-fail)
    printed = capsys.readouterr().out
    assert "FAIL" in printed and "claim" in printed
    summary = json.loads((out_dir / "summary.json").read_text())
    assert tuple(summary) == SUMMARY_KEYS
    for name in ("log.npz", "log.csv", "fig5_cartesian_position.png", "fig8_joint_velocities.png",
                 "fig3_scene_stabilization.png"):
        assert (out_dir / name).exists(), name


def test_runs_are_deterministic(scenario):
    a = Simulation(scenario).run().copy()
    b = Simulation(scenario).run()
    for name in a.fields:
        if name != "controller_us":  # wall time, not deterministic
            np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)
