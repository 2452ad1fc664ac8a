"""The held torque over one control period (docs/navigation.md §3, "The held torque"): how far
the rate at the end of a period misses the q̇ + T y the rate guard bounds, for the computed torque
evaluated at the period's start and at its predicted midpoint, against the ODE plant (5 and 50
sub-steps) and the model's own rigid-body dynamics integrated by RK4. The states are synthetic
full reversals — every PA10 joint at 0.3–0.97 u_max, the destination on the other side, a stiff
π2 so that the guard's y reverses the rates within one period — the case the midpoint does not
cover. The misses are measured with the guard's change term off (e = 0); the last table runs the
controller's own term, q̇ + T y within ±(1 − m − e ρ) u_max, ρ = max_j |T y_j| / u_max,j
(`rate_guard_change_margin`), for several e. Usage: python bench/held_torque.py [trials]"""
import pathlib
import sys

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "tests" / "python"))

import surfctl  # noqa: E402
from surfctl import _core  # noqa: E402
from test_guard_change_term import reversals  # noqa: E402  (the same synthetic states as the test)

T_STEPS_RK4 = 100


def rk4_rate(model, q, qd, tau, period, steps=T_STEPS_RK4):
    """q̇ at the end of `period` under the held torque, M q̈ = τ − C q̇ − G integrated by RK4."""
    h = period / steps

    def f(x):
        qq, vv = x[:len(q)], x[len(q):]
        a = np.linalg.solve(model.mass_matrix(qq), tau - model.coriolis(qq, vv) - model.gravity(qq))
        return np.concatenate([vv, a])

    x = np.concatenate([q, qd])
    for _ in range(steps):
        k1 = f(x)
        k2 = f(x + 0.5 * h * k1)
        k3 = f(x + 0.5 * h * k2)
        k4 = f(x + h * k3)
        x = x + (h / 6.0) * (k1 + 2 * k2 + 2 * k3 + k4)
    return x[len(q):]


def controller_for(sim, e):
    """The paper's dynamic controller in free space with a stiff π2 and change term e."""
    params = sim.params.copy()
    params.pi2 = 1000.0
    params.contact_stiffness = params.contact_damping = 0.0  # free space
    params.rate_guard_change_margin = e
    return _core.DynamicController(sim.model, sim.scene, None, params), params


def step(controller, q, qd, q_d):
    zero = np.zeros(len(q))
    return controller.step(_core.NavigationMode.A, q, qd, q_d, zero, zero, np.zeros(3))


def main(trials):
    sim = surfctl.Simulation(surfctl.load_scenario("paper"))
    model, surface = sim.model, sim.surface
    u = np.asarray(model.velocity_limits)
    controller, params = controller_for(sim, 0.0)
    T = params.period
    misses = {"start": [], "midpoint": []}
    term = {e: 0.0 for e in (0.0, 0.02, 0.03)}
    term_controllers = {e: controller_for(sim, e)[0] for e in term}
    used = 0
    for q, qd, q_d in reversals(model, trials):
        _, d = step(controller, q, qd, q_d)
        if d.status != _core.ControlStatus.OK:
            continue  # a posture outside the valid set: the safe torque, not the law
        used += 1
        y = np.asarray(d.y)
        rho = np.max(np.abs(T * y) / u)
        torques = {"start": model.inverse_dynamics(q, qd, y),
                   "midpoint": model.inverse_dynamics(q + 0.5 * T * qd + 0.125 * T * T * y, qd + 0.5 * T * y, y)}
        for name, tau in torques.items():
            row = [rho]
            for substeps in (5, 50):
                plant = _core.OdePlant(model, surface, stiffness=100.0, substeps=substeps)
                plant.set_state(q, qd)
                plant.step(tau)
                row.append(np.max(np.abs(plant.qd - (qd + T * y)) / u))
            row.append(np.max(np.abs(rk4_rate(model, q, qd, tau, T) - (qd + T * y)) / u))
            misses[name].append(row)
        for e, c in term_controllers.items():
            tau, _ = step(c, q, qd, q_d)
            plant = _core.OdePlant(model, surface, stiffness=100.0, substeps=5)
            plant.set_state(q, qd)
            plant.step(np.asarray(tau))
            term[e] = max(term[e], float(np.max(np.abs(plant.qd) / u)))
    print(f"{used} full reversals ({trials} drawn), T = {T} s: max over trials and joints of |q̇(T) − (q̇ + T y)| / u_max")
    print(f"{'torque':<10} {'max rho':>8} {'ODE 5':>8} {'ODE 50':>8} {'RK4':>8}")
    for name, rows in misses.items():
        r = np.max(np.asarray(rows), axis=0)
        print(f"{name:<10} {r[0]:8.3f} {r[1]:8.4f} {r[2]:8.4f} {r[3]:8.4f}")
    print("the controller's change term (midpoint torque, ODE 5 sub-steps): max |q̇| / u_max at the period's end")
    for e, worst in term.items():
        print(f"  e = {e:<5} {worst:.4f}")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 40)
