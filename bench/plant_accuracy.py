#!/usr/bin/env python3
"""What each ODE plant option costs in accuracy, against a fine-step reference.

    python bench/plant_accuracy.py [--json results/plant_accuracy.json] [--options 5,3,2,1]

The reference is the paper run (paper.toml) with 50 `dWorldStep` sub-steps per 2.5 ms
period (h = 0.05 ms). Every option is the same run with its plant settings changed
(`plant.substeps`, `plant.joint_erp`, `plant.gyroscopic`), compared step by step with the reference:

- joint error: max over the run and RMS of |q_i(t) − q_i,ref(t)| (rad), over every logged
  step both runs have;
- tool error: max ‖p_tool − p_tool,ref‖ (m);
- force error: max |F_n − F_n,ref| (N) over the steps where either run is in contact
  (what the sensor reports, so a 1-step shift of the first contact counts as a large error
  at that step), and the difference of the mean normal force in the tracking phase;
- the paper's claims (surfctl.run.summary), each option's pass/fail and its values;
- free-swing energy drift: the protocol of tests/cpp/plant/test_ode_plant.cpp
  (FreeSwingConservesEnergy: the PA10 with the test's base placement and a far surface,
  q0 = (0.2, 1, 0.3, −0.9, 0.5, 1.2, 0), τ = 0, 800 periods), max |E − E0| / max KE;
- the wall time of the run (machine-dependent: compare within one table only).

An option is "label=key:value,key:value" (`--option 2erp=substeps:2,joint_erp:0.2`,
`--option "1 ODE=substeps:1,gyroscopic:ode_implicit"`);
`--options 5,3,2,1` is shorthand for sub-step counts only.
"""
from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

import numpy as np

import surfctl
from surfctl import _core
from surfctl.run.summary import summarize

REFERENCE_SUBSTEPS = 50


def run_paper(settings: dict):
    overrides = [(f"plant.{k}", v) for k, v in settings.items()]
    scenario = surfctl.load_scenario("paper", overrides=overrides)
    sim = surfctl.Simulation(scenario)
    start = time.perf_counter()
    log = sim.run()
    wall = time.perf_counter() - start
    return scenario, log, wall


def free_swing_drift(settings: dict) -> float:
    model = surfctl.pa10(tool_offset=(0.0, 0.0, 0.1))
    axis = np.array([0.2, -0.4, 1.0]) / np.linalg.norm([0.2, -0.4, 1.0])
    K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    T = np.eye(4)
    T[:3, :3] = np.eye(3) + np.sin(0.3) * K + (1 - np.cos(0.3)) * K @ K  # Rodrigues: 0.3 rad about the axis
    T[:3, 3] = [0.1, -0.8, -0.5]
    model.base_placement = T
    options = dict(settings)
    if "gyroscopic" in options:
        options["gyroscopic"] = getattr(_core.GyroscopicTerm, options["gyroscopic"].upper())
    plant = _core.OdePlant(model, _core.Sphere([50.0, 50.0, 50.0], 0.1), **options)
    plant.set_state(np.array([0.2, 1.0, 0.3, -0.9, 0.5, 1.2, 0.0]), np.zeros(7))
    e0 = plant.kinetic_energy + plant.potential_energy
    max_ke = max_de = 0.0
    zero = np.zeros(7)
    for _ in range(800):
        plant.step(zero)
        ke = plant.kinetic_energy
        max_ke = max(max_ke, ke)
        max_de = max(max_de, abs(ke + plant.potential_energy - e0))
    return max_de / max_ke


def parse_option(text: str):
    if "=" not in text:
        return f"{int(text)} sub-steps", {"substeps": int(text)}
    label, body = text.split("=", 1)
    settings = {}
    for item in body.split(","):
        key, value = item.split(":")
        settings[key] = int(value) if key == "substeps" else value if key == "gyroscopic" else float(value)
    return label, settings


def compare(ref, log, scenario) -> dict:
    n = min(len(ref), len(log))
    dq = np.abs(np.asarray(log.q)[:n] - np.asarray(ref.q)[:n])
    dp = np.linalg.norm(np.asarray(log.tool)[:n] - np.asarray(ref.tool)[:n], axis=1)
    f, f_ref = np.asarray(log.normal_force)[:n], np.asarray(ref.normal_force)[:n]
    contact = (f > 0) | (f_ref > 0)
    summary = summarize(log, scenario)
    track = np.asarray(log.phase)[:n] == np.asarray(ref.phase)[:n]
    return {
        "rows": len(log), "rows_reference": len(ref),
        "joint_err_max_rad": float(dq.max()), "joint_err_rms_rad": float(np.sqrt(np.mean(dq ** 2))),
        "tool_err_max_m": float(dp.max()),
        "force_err_max_N": float(np.abs(f - f_ref)[contact].max()) if contact.any() else 0.0,
        "force_err_median_N": float(np.median(np.abs(f - f_ref)[contact])) if contact.any() else 0.0,
        "phase_agreement": float(track.mean()),
        "contact_step": summary["contact_step"],
        "claims_passed": summary["passed"],
        "claims": {c["name"]: c["value"] for c in summary["claims"]},
        "failed_claims": [c["name"] for c in summary["claims"] if c["status"] == "fail"],
    }


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--options", default="10,5,3,2,1", help="sub-step counts, comma-separated")
    parser.add_argument("--option", action="append", default=[], help="label=key:value,... (repeatable)")
    parser.add_argument("--json", type=Path, default=None)
    args = parser.parse_args()
    options = [parse_option(o) for o in args.options.split(",") if o] + [parse_option(o) for o in args.option]

    ref_settings = {"substeps": REFERENCE_SUBSTEPS}
    ref_scenario, ref, ref_wall = run_paper(ref_settings)
    rows = [{"option": f"reference: {REFERENCE_SUBSTEPS} sub-steps (h = 0.05 ms)", "settings": ref_settings,
             "wall_s": ref_wall, "energy_drift": free_swing_drift(ref_settings), **compare(ref, ref, ref_scenario)}]
    for label, settings in options:
        scenario, log, wall = run_paper(settings)
        rows.append({"option": label, "settings": settings, "wall_s": wall,
                     "energy_drift": free_swing_drift(settings), **compare(ref, log, scenario)})
        print(f"  measured {label}", file=sys.stderr)

    print(f"load average {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    print(f"{'option':<42} {'joint max/rms [rad]':>22} {'tool max [m]':>12} {'F max/med [N]':>16} "
          f"{'contact':>7} {'claims':>6} {'E drift':>8} {'wall [s]':>8}")
    for r in rows:
        print(f"{r['option']:<42} {r['joint_err_max_rad']:>11.2e}/{r['joint_err_rms_rad']:<10.2e} "
              f"{r['tool_err_max_m']:>12.2e} {r['force_err_max_N']:>8.2e}/{r['force_err_median_N']:<7.1e} "
              f"{r['contact_step']!s:>7} {'pass' if r['claims_passed'] else 'FAIL':>6} "
              f"{100 * r['energy_drift']:>7.2f}% {r['wall_s']:>8.2f}")
        if r["failed_claims"]:
            print(f"    failed: {', '.join(r['failed_claims'])}")
    if args.json is not None:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps({"load_average": list(os.getloadavg()), "rows": rows}, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
