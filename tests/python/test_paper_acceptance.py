"""Acceptance on the paper's scenario (python/surfctl/data/paper.toml): the ODE plant, the
dynamic controller, the whole run — against the paper's claims — and its determinism
across processes."""
import subprocess
import sys

import pytest

import surfctl


@pytest.fixture(scope="module")
def paper_run():
    scenario = surfctl.load_scenario("paper")
    sim = surfctl.Simulation(scenario)
    sim.run(progress=False)
    return scenario, sim, sim.log


def test_paper_scenario_meets_every_claim(paper_run):
    scenario, sim, log = paper_run
    summary = surfctl.summarize(log, scenario)
    for claim in summary["claims"]:
        print(f"{claim['name']:<32} {claim['threshold']:<14} {claim['value']!s:<24} "
              f"{'PASS' if claim['passed'] else 'FAIL'}")
    failed = [c["name"] for c in summary["claims"] if not c["passed"]]
    assert summary["passed"], f"claims not met: {failed}"
    # The acceptance list of the issue, spelled out.
    assert summary["max_joint_velocity_ratio"] <= 1.0
    assert summary["min_joint_limit_margin"] > 0
    assert summary["min_obstacle_clearance"] > 0
    assert summary["min_region_clearance"] > 0
    assert summary["collisions"] == 0
    assert summary["contact_step"] is not None
    assert summary["stabilize_final_position_error"] <= 2e-3
    F_d = scenario.task.desired_force
    assert summary["stabilize_force_mean"] == pytest.approx(F_d, rel=0.05)
    assert summary["track_error_max_second_half"] <= 1e-2
    assert summary["track_force_mean"] == pytest.approx(F_d, rel=0.10)
    # The paper's Fig. 6: tracking begins 0.19 m from the path's first point (the path starts
    # away from the stabilization target; the lead-in of docs/navigation.md §4.1).
    assert summary["track_error_initial"] == pytest.approx(0.19, abs=0.005)
    # Regression bounds near today's measured values (docs/scenario.md), so a change that
    # makes the run worse but stays inside the paper's bounds is caught (2026-12-24, one ODE
    # sub-step per period, docs/plant.md §9):
    # joint margin 0.291 rad, obstacle clearance 0.0233 m (the forearm passing O1 inside its 0.1 m
    # influence distance), region clearance 0.134 m, contact at step 1020 (the soft touch-down from
    # the hover point; 971 with task.touchdown = "direct"), peak force 2.183 N, stabilization
    # 8.0e-14 m and 2.0000 N, tracking from 0.18992 m to 4.26e-5 m (second half; 1.06e-5 m with
    # five sub-steps) at 2.0001 N; max ratio 0.9803 with the midpoint torque.
    assert summary["max_joint_velocity_ratio"] <= 0.99
    assert summary["min_joint_limit_margin"] >= 0.27
    assert 0.021 <= summary["min_obstacle_clearance"] < 0.1
    assert summary["min_region_clearance"] >= 0.12
    assert 1000 <= summary["contact_step"] <= 1040
    assert summary["max_normal_force"] <= 2.25  # the paper's F_max is 1.5 F_d = 3 N
    assert summary["stages_completed"] == summary["stages"] == 3
    assert summary["stabilize_final_position_error"] <= 1e-9
    assert summary["stabilize_force_mean"] == pytest.approx(F_d, rel=1e-3)
    assert summary["track_error_max_second_half"] <= 6e-5
    assert summary["track_error_initial"] == pytest.approx(0.18992, abs=1e-4)
    assert summary["track_force_mean"] == pytest.approx(F_d, rel=2e-3)
    print(f"realtime factor {summary['realtime_factor']:.1f}x, controller step median "
          f"{summary['controller_step_us_median']:.1f} us")


def test_log_npz_is_bit_identical_across_processes(tmp_path):
    outputs = []
    for run in ("a", "b"):
        out = tmp_path / run
        subprocess.run([sys.executable, "-m", "surfctl", "run", "paper", "--out", str(out), "--no-plots"],
                       check=True, capture_output=True, text=True)
        outputs.append((out / "log.npz").read_bytes())
    assert outputs[0] == outputs[1]
