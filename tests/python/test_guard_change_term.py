"""The rate guard's change term (docs/navigation.md §3, "The held torque") on synthetic full
reversals of every PA10 joint: with a stiff π2 the guard lets the rates reverse within one
period; the midpoint torque alone then leaves the ODE plant above u_max on some joint, and the
term shrinking the box by e·ρ·u_max keeps every joint below it. bench/held_torque.py
imports `reversals` from here, so both measure the same states."""
import numpy as np
import pytest

import surfctl
from surfctl import _core

TRIALS = 40


def reversals(model, trials, seed=7):
    """(q, q̇, q_d): every joint moving at 0.3–0.97 u_max towards the side opposite its destination."""
    lo, hi = (np.asarray(a) for a in model.position_limits)
    u = np.asarray(model.velocity_limits)
    rng = np.random.default_rng(seed)
    for _ in range(trials):
        q = lo + (hi - lo) * (0.1 + 0.8 * rng.random(len(u)))
        side = np.where(rng.random(len(u)) < 0.5, 1.0, -1.0)
        qd = -side * (0.3 + 0.67 * rng.random(len(u))) * u
        yield q, qd, q + 0.4 * side


def worst_rate_ratio(sim, e):
    params = sim.params.copy()
    params.pi2 = 1000.0
    params.contact_stiffness = params.contact_damping = 0.0
    params.rate_guard_change_margin = e
    controller = _core.DynamicController(sim.model, sim.scene, None, params)
    u = np.asarray(sim.model.velocity_limits)
    zero = np.zeros(len(u))
    worst, used = 0.0, 0
    for q, qd, q_d in reversals(sim.model, TRIALS):
        tau, d = controller.step(_core.NavigationMode.A, q, qd, q_d, zero, zero, np.zeros(3))
        if d.status != _core.ControlStatus.OK:
            continue
        used += 1
        plant = _core.OdePlant(sim.model, sim.surface, stiffness=100.0, substeps=5)
        plant.set_state(q, qd)
        plant.step(np.asarray(tau))
        worst = max(worst, float(np.max(np.abs(plant.qd) / u)))
    assert used >= 30
    return worst


@pytest.fixture(scope="module")
def sim():
    return surfctl.Simulation(surfctl.load_scenario("paper"))


def test_without_the_change_term_a_full_reversal_exceeds_the_limit(sim):
    assert worst_rate_ratio(sim, 0.0) > 1.0  # measured 1.0051


def test_the_change_term_keeps_every_joint_below_the_limit(sim):
    assert sim.params.rate_guard_change_margin == pytest.approx(0.02)
    worst = worst_rate_ratio(sim, sim.params.rate_guard_change_margin)
    assert worst <= 1.0
    assert worst <= 0.975  # regression bound; measured 0.9664
