"""Contact transients and the joint-rate limit at the physics rate (docs/navigation.md §3,
"Contact transients"): approaches at different speeds into surfaces of different stiffness,
on the sphere and the ellipsoid, with the ODE plant and the dynamic controller. Every joint
rate stays <= u_max at every sub-step, and the tool meets the surface no faster than the
guard's v_c = min_i (m/2) u_max,i / (|k_i| T (c_e + 3 K_e T)), k = M^-1 J_v^T N — computed here
by hand from the model, independently of the controller's code."""
import copy

import numpy as np
import pytest

import surfctl
from surfctl import _core
from surfctl.scenario.read_scenario import read_scenario

# (K_e N/m, c_e N s/m, k1): the paper's surface; stiff surfaces with a fast and a slow field; a very stiff one.
CASES = [(100.0, 2.0, 20.0), (500.0, 2.0, 40.0), (5000.0, 2.0, 20.0), (5000.0, 10.0, 8.0), (100.0, 20.0, 20.0), (1e5, 20.0, 20.0)]


def contact_scenario(paper_dict, kind, stiffness, damping, k1):
    d = copy.deepcopy(paper_dict)
    if kind == "sphere":
        d["surface"] = {"type": "sphere", "center": [0.0, 0.0, 0.0], "radius": 0.35}
        d["task"]["target"] = [0.3, -0.25, 0.1]
        d.pop("regions")
        d.pop("obstacles")
    d["surface"].update(stiffness=stiffness, damping=damping)
    # The paper's approach (task.touchdown = "direct"): its fast arrival is what the contact bound must brake.
    d["task"].update(stabilize_duration=1.0, path={"type": "none"}, touchdown="direct")
    d.setdefault("controller", {})["k1"] = k1
    # Five ODE sub-steps, not paper.toml's one: the transient inside a period is what is tested,
    # and one explicit step per period would integrate exactly the held-torque model (docs/plant.md §9).
    d["plant"]["substeps"] = 5
    return read_scenario(d, name=f"contact-{kind}-{stiffness:g}")


def run(scenario, contact_guard=True):
    sim = surfctl.Simulation(scenario)
    if not contact_guard:
        params = sim.params.copy()
        params.contact_speed_guard = False
        sim._sim = _core.Simulation(sim.model, sim.scene, sim.belt, sim.plan, params, sim.options, sim.q0)
    log = sim.run()
    return sim, log, surfctl.summarize(log, scenario)


def contact_speed_ratio(sim, log, scenario):
    """The largest (speed along the normal) / v_c over the periods that begin or end in contact
    (first touch, rebounds, pressing), v_c at the state the period starts from, and that speed."""
    T = scenario.plant.period
    touching = np.asarray(log.penetration) > 0.0
    rows = np.flatnonzero(touching[:-1] | touching[1:])
    speeds = np.abs(np.diff(np.asarray(log.h)))[rows] / T
    per = T * (scenario.surface.damping + 3.0 * scenario.surface.stiffness * T)
    u = np.asarray(sim.model.velocity_limits)
    ratios = []
    for k, speed in zip(rows, speeds):
        q = np.asarray(log.q[k])
        n = np.asarray(sim.surface.project(np.asarray(log.tool[k])).gradient)
        k_i = np.linalg.solve(np.asarray(sim.model.mass_matrix(q)), np.asarray(sim.model.jacobian(q))[:3].T @ n)
        v_c = np.min(0.5 * sim.params.rate_guard_margin * u / (np.abs(k_i) * per))
        ratios.append(speed / v_c)
    return float(np.max(ratios)), float(np.max(speeds))


@pytest.mark.parametrize("kind", ["ellipsoid", "sphere"])
@pytest.mark.parametrize("stiffness,damping,k1", CASES)
def test_contact_keeps_every_joint_rate_inside_its_limit(paper_dict, kind, stiffness, damping, k1):
    scenario = contact_scenario(paper_dict, kind, stiffness, damping, k1)
    sim, log, summary = run(scenario)
    over, speed = contact_speed_ratio(sim, log, scenario)
    print(f"{kind} K_e {stiffness:g} c_e {damping:g} k1 {k1:g}: max ratio {summary['max_joint_velocity_ratio']:.5f} "
          f"(400 Hz samples {np.max(log.max_velocity_ratio):.5f}), normal speed in contact up to {speed:.4f} m/s "
          f"= {over:.3f} v_c")
    assert not sim.stopped, sim.stop_reason
    assert summary["collisions"] == 0
    assert summary["max_joint_velocity_ratio"] <= 1.0
    assert summary["max_joint_velocity_ratio"] <= 0.985  # regression: measured 0.9803-0.9808
    assert over <= 1.05  # the guard holds the predicted end-of-period speed at v_c; the period's mean is close


def test_without_the_contact_bound_the_tool_presses_in_far_faster(paper_dict):
    """A damped surface (c_e = 20 N s/m) met by the paper's saturated approach: the bound is what
    keeps the contact speed at v_c (measured: 0.31 m/s = 1.00 v_c with it, 0.75 m/s without)."""
    scenario = contact_scenario(paper_dict, "sphere", 100.0, 20.0, 20.0)
    results = {}
    for guard in (True, False):
        sim, log, summary = run(scenario, contact_guard=guard)
        results[guard] = contact_speed_ratio(sim, log, scenario) + (summary["max_joint_velocity_ratio"],)
        print(f"contact bound {'on' if guard else 'off'}: {results[guard][0]:.3f} v_c, up to {results[guard][1]:.4f} m/s, "
              f"max joint ratio {results[guard][2]:.5f}")
    assert results[True][0] <= 1.05
    assert results[False][0] > 2.0
    assert results[True][2] <= results[False][2]  # measured 0.98054 against 0.98190
