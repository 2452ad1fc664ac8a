"""Fault and disturbance runs of a scenario (docs/robustness.md).

Each case is the scenario with one :class:`~surfctl.scenario.spec.FaultSpec` applied; ``run_case``
runs it and returns the figures the doc tabulates: the limits (rate ratio, clearances,
collisions), the force and tracking errors against the *true* plant state, and what the
supervisors reported (force-monitor events, velocity-limit events, the stop reason).

    python -m surfctl.report.robustness --out results/robustness      # every case, table + figures
    python -m surfctl.report.robustness --case stiffness_x5           # one case
    python -m surfctl.report.robustness --surfaces --out results/force  # the force loop on five surfaces

Every case runs twice, with the paper's fixed depth and with the outer force loop
(``controller.force_adaptation``, docs/force.md); the table and the figure show both.

The times below are for the paper scenario (first contact at 2.33 s, tracking 6.3–24.9 s).
"""
from __future__ import annotations

import argparse
import dataclasses
import json
import sys
import time as _time
from pathlib import Path
from typing import Any, Dict, List, Optional

import numpy as np

from .. import _format
from ..native.enums import TaskPhase
from ..scenario.loading import load_scenario
from ..run.simulation import Simulation
from ..scenario.spec import FaultSpec, PlantMismatchSpec, PushSpec, Scenario, SensorFaultSpec
from ..run.summary import summarize

#: The fault cases, by name: (what it is, the FaultSpec).
CASES: Dict[str, tuple] = {
    "nominal": ("no fault", FaultSpec()),
    "noise_low": ("noise: q 1e-5 rad, qd 1e-3 rad/s, F 0.05 N (σ, white, every period)",
                  FaultSpec(sensor=SensorFaultSpec(q_noise_std=1e-5, qd_noise_std=1e-3, force_noise_std=0.05))),
    "noise_high": ("noise: q 1e-4 rad, qd 1e-2 rad/s, F 0.2 N",
                   FaultSpec(sensor=SensorFaultSpec(q_noise_std=1e-4, qd_noise_std=1e-2, force_noise_std=0.2))),
    "force_dropout": ("force sensor reads 0 for 50 ms at t = 10 s (tracking)",
                      FaultSpec(sensor=SensorFaultSpec(force_dropout_start=10.0, force_dropout_duration=0.05))),
    "force_spikes": ("one-period spikes of 10 N (world +y, into the surface) every 0.5 s from t = 8 s",
                     FaultSpec(sensor=SensorFaultSpec(force_spike_start=8.0, force_spike_interval=0.5,
                                                      force_spike=(0.0, 10.0, 0.0)))),
    "mass_plus20": ("plant link masses and inertias +20 % of the model's",
                    FaultSpec(plant=PlantMismatchSpec(mass_scale=1.2))),
    "mass_minus20": ("plant link masses and inertias −20 %", FaultSpec(plant=PlantMismatchSpec(mass_scale=0.8))),
    "stiffness_x5": ("surface 5× stiffer than the K_e the controller assumes",
                     FaultSpec(plant=PlantMismatchSpec(stiffness_scale=5.0))),
    "stiffness_x0.2": ("surface 0.2× as stiff", FaultSpec(plant=PlantMismatchSpec(stiffness_scale=0.2))),
    "push_tool": ("20 N on the tool, world −y (off the surface), for 0.2 s at t = 12 s (tracking)",
                  FaultSpec(push=PushSpec(force=(0.0, -20.0, 0.0), start=12.0, duration=0.2))),
    "push_elbow": ("50 N on link4 (the elbow), world +x, for 0.2 s at t = 12 s",
                   FaultSpec(push=PushSpec(force=(50.0, 0.0, 0.0), link="link4", start=12.0, duration=0.2))),
    "surface_in_1cm": ("the surface moved 1 cm towards the robot (world −y), unknown to the controller",
                       FaultSpec(plant=PlantMismatchSpec(surface_offset=(0.0, -0.01, 0.0)))),
    "surface_out_1cm": ("the surface moved 1 cm away from the robot (world +y)",
                        FaultSpec(plant=PlantMismatchSpec(surface_offset=(0.0, 0.01, 0.0)))),
}


#: The cases of the force loop's acceptance (issue 16): the stiffness and position faults.
FORCE_CASES = ("stiffness_x5", "stiffness_x0.2", "surface_in_1cm", "surface_out_1cm")


def with_faults(scenario: Scenario, faults: FaultSpec) -> Scenario:
    """The scenario with its [faults] replaced."""
    return dataclasses.replace(scenario, faults=faults)


def with_force_adaptation(scenario: Scenario, on: bool = True) -> Scenario:
    """The scenario with controller.force_adaptation set."""
    return dataclasses.replace(scenario, controller=dataclasses.replace(scenario.controller, force_adaptation=on))


def _with_surface(scenario: Scenario, **fields) -> Scenario:
    return dataclasses.replace(scenario, surface=dataclasses.replace(scenario.surface, **fields))


def _path_at_target(s: Scenario, radii=None) -> Scenario:
    """The paper's loop is placed in the ellipsoid's (s1, s2); elsewhere the same ellipse starts
    at the target, as its +s1 vertex (with `radii`, in the surface's own units)."""
    path = dataclasses.replace(s.task.path, start_at_target=True, start_angle=0.0,
                               **({"radii_s1s2": radii} if radii else {}))
    return dataclasses.replace(s, task=dataclasses.replace(s.task, path=path))


def with_tool(scenario: Scenario, length: float) -> Scenario:
    """The scenario with the tool's tip centre `length` m beyond the flange (robot.tool_offset)."""
    return dataclasses.replace(scenario, robot=dataclasses.replace(scenario.robot, tool_offset=(0.0, 0.0, length)))


#: The surfaces of the force loop's acceptance, each made from the paper scenario: the
#: paper's ellipsoid; a sphere and a cylinder wall (axis z) of radius 0.3 m placed so that the
#: paper's target is 2-3 cm off them (it is projected onto the surface), without the paper's
#: regions (they are placed for the ellipsoid), the tool well inside the cylinder's length;
#: the ellipsoid with K_e = 500 N/m, F_d = 5 N (eps_d = 1 cm); and a plane wall facing the
#: robot 6 cm before the target (normal world -y), 0.8 x 0.7 m, its slab 0.3 m thick (the belt
#: zone's depth delta + eps_d must stay below half of it), the loop an ellipse of 8 x 6 cm
#: from the target, every point of it at least 0.26 m inside the border.
SURFACES: Dict[str, Any] = {
    "ellipsoid": lambda s: s,
    "sphere": lambda s: dataclasses.replace(
        _with_surface(s, type="sphere", center=(0.25, 0.05, 0.05), radius=0.3), regions=()),
    "cylinder": lambda s: dataclasses.replace(_path_at_target(
        _with_surface(s, type="cylinder", position=(0.25, 0.05, 0.1), rpy=(0.0, 0.0, 0.0), radius=0.3,
                      half_length=0.3)), regions=()),
    "stiff": lambda s: dataclasses.replace(_with_surface(s, stiffness=500.0),
                                           task=dataclasses.replace(s.task, desired_force=5.0)),
    "plane": lambda s: dataclasses.replace(_path_at_target(
        _with_surface(s, type="plane", position=(0.1, -0.22, 0.1), rpy=(np.pi / 2, 0.0, 0.0),
                      half_extents=(0.8, 0.35), thickness=0.3), radii=(0.08, 0.06)), regions=()),
}

#: The tool the x0.2 cases at F_d = 2 N need (docs/force.md §5): 2 N from 20 N/m is 10 cm of
#: depth, and with the paper's 10 cm tool the body's clearance bound stops the depth at 5.3 cm
#: (link6 2 cm off the surface); the bound moves out with the tool, so 10 cm needs a tool at
#: least 4.7 cm longer. 15 cm: the shortest in whole centimetres that reaches 10 cm (14 cm
#: stops short of the 5 % band). The cylinder wall is made 1 m long, upwards (its lower cap
#: stays where it was, clear of the obstacle O2): with 0.6 m the path's upper end passes
#: 0.12 m below the upper cap, which becomes nearer than the wall at 0.10 m depth (the work
#: region's reach), so the belt zone allows only 6.5 cm there.
LONG_TOOL = 0.15
#: The cases run with the long tool: the one the 10 cm tool cannot reach.
LONG_TOOL_CASES = ("stiffness_x0.2",)
LONG_TOOL_SURFACES: Dict[str, Any] = {
    "ellipsoid": lambda s: with_tool(SURFACES["ellipsoid"](s), LONG_TOOL),
    "sphere": lambda s: with_tool(SURFACES["sphere"](s), LONG_TOOL),
    "cylinder": lambda s: with_tool(_with_surface(SURFACES["cylinder"](s), position=(0.25, 0.05, 0.3),
                                                  half_length=0.5), LONG_TOOL),
    "plane": lambda s: with_tool(SURFACES["plane"](s), LONG_TOOL),
}


def _track_force_error_max(log, desired: float) -> Optional[float]:
    """Largest |F − F_d| while tracking (N), from the plant's true normal force."""
    idx = np.flatnonzero(log.phase == TaskPhase.TRACK)
    return float(np.max(np.abs(log.normal_force[idx] - desired))) if idx.size else None


def run_case(name: str, scenario: Optional[Scenario] = None, faults: Optional[FaultSpec] = None) -> Dict[str, Any]:
    """Run one case (by name from CASES, or `faults` on `scenario`) and return its figures and the log."""
    base = scenario if scenario is not None else load_scenario("paper")
    spec = faults if faults is not None else CASES[name][1]
    sim = Simulation(with_faults(base, spec))
    t0 = _time.perf_counter()
    log = sim.run()
    wall = _time.perf_counter() - t0
    summ = summarize(log, sim.scenario)
    events = sim.events
    kinds = [e["type"] for e in events]
    out: Dict[str, Any] = {
        "case": name,
        "finished": sim.finished,
        "stopped": sim.stopped,
        "stop_reason": sim.stop_reason,
        "max_joint_velocity_ratio": float(np.max(log.max_velocity_ratio)),
        "min_clearance": float(np.min(log.min_clearance)),
        "min_obstacle_clearance": summ["min_obstacle_clearance"],
        "min_region_clearance": summ["min_region_clearance"],
        "min_joint_limit_margin": summ["min_joint_limit_margin"],
        "collisions": summ["collisions"],
        "velocity_limit_events": kinds.count("velocity_limit"),
        "force_mismatch_events": kinds.count("force_mismatch"),
        "first_force_mismatch_time": next((e["time"] for e in events if e["type"] == "force_mismatch"), None),
        "force_unreachable": next((e["description"] for e in events if e["type"] == "force_unreachable"), None),
        # The summary's figures are the plant's truth (the log's tool and normal force).
        "track_error_max_second_half": summ["track_error_max_second_half"],
        "stabilize_force_mean": summ["stabilize_force_mean"],
        "track_force_mean": summ["track_force_mean"],
        "track_force_error_max": _track_force_error_max(log, base.task.desired_force),
        "max_abs_force_model_error": float(np.max(np.abs(log.force_model_error))) if len(log) else 0.0,
        "force_settling_time": summ["force_settling_time"],
        "passed": summ["passed"],
        "failed_claims": [c["name"] for c in summ["claims"] if c["status"] == "fail"],
        "final_eps_d": float(log.eps_d[-1]) if len(log) else None,
        "final_stiffness_estimate": float(log.stiffness_estimate[-1]) if len(log) else None,
        "final_stiffness_std_error": float(log.stiffness_std_error[-1]) if len(log) else None,
        # m: the work region's reach the force loop's depth bound uses (0 with the loop off).
        "force_work_region_reach": sim.core.force_work_region_reach,
        "sim_time": float(log.time[-1]) if len(log) else 0.0,
        "wall_time": wall,
    }
    out["log"] = log
    return out


def _cell(v: Any) -> str:
    """A table cell: three significant digits, two in exponent form below 1e-3."""
    if v is None:
        return "–"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, float):
        if v == 0.0:
            return "0"
        return _format.number(v, 3) if abs(v) >= 1e-3 else _format.number(v, 2, exponent=True)
    return str(v)


COLUMNS = ("max_joint_velocity_ratio", "min_clearance", "collisions", "stabilize_force_mean", "track_force_mean",
           "track_force_error_max", "track_error_max_second_half", "force_mismatch_events", "velocity_limit_events",
           "stopped")
HEADERS = ("max q̇/u", "min clearance (m)", "collisions", "stabilize F (N)", "track F (N)", "track |F−F_d| max (N)",
           "track error (m)", "force_mismatch", "velocity_limit events", "stopped")


ADAPTIVE_COLUMNS = ("stabilize_force_mean", "track_force_mean", "force_settling_time", "max_joint_velocity_ratio",
                    "min_clearance", "force_mismatch_events", "passed")
ADAPTIVE_HEADERS = ("adaptive: stabilize F (N)", "track F (N)", "settling (s)", "max q̇/u", "min clearance (m)",
                    "force_mismatch", "all claims")


#: The force loop's own figures, added to the table of the surfaces' runs (--surfaces).
FORCE_COLUMNS = ("final_eps_d", "final_stiffness_estimate", "force_work_region_reach", "force_unreachable")
FORCE_HEADERS = ("ε_d (m)", "K̂ (N/m)", "work region's reach (m)", "force_unreachable")


def markdown_table(results: List[Dict[str, Any]], adaptive: Optional[List[Dict[str, Any]]] = None,
                   force_columns: bool = False) -> str:
    """The fixed-depth figures of each case, and with `adaptive` (the same cases with the force
    loop on, in the same order) the loop's figures beside them (with `force_columns` also its
    depth, estimate, reach and any force_unreachable event)."""
    extra = FORCE_COLUMNS if adaptive and force_columns else ()
    headers = HEADERS + (ADAPTIVE_HEADERS if adaptive else ()) + (FORCE_HEADERS if extra else ())
    lines = ["| case | " + " | ".join(headers) + " |", "|---" * (len(headers) + 1) + "|"]
    for i, r in enumerate(results):
        cells = [_cell(r[c]) for c in COLUMNS]
        if adaptive:
            cells += [_cell(adaptive[i][c]) for c in ADAPTIVE_COLUMNS + extra]
        lines.append(f"| {r['case']} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def _figure(results: List[Dict[str, Any]], adaptive: List[Dict[str, Any]], out: Path, desired: float) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(4, 1, figsize=(10, 12), sharex=True)
    colors = plt.cm.tab20(np.linspace(0.0, 1.0, 20))
    for i, r in enumerate(results):
        log = r["log"]
        c = colors[(2 * i) % 20 if i < 10 else (2 * i + 1) % 20]
        axes[0].plot(log.time, log.normal_force, lw=0.8, color=c, label=r["case"])
        if adaptive:
            axes[1].plot(adaptive[i]["log"].time, adaptive[i]["log"].normal_force, lw=0.8, color=c)
        err = np.linalg.norm(log.tool - log.target, axis=1)
        axes[2].semilogy(log.time, np.maximum(err, 1e-9), lw=0.8, color=c)
        axes[3].plot(log.time, log.max_velocity_ratio, lw=0.8, color=c)
    for ax, title in ((axes[0], "fixed depth (the paper's law)"), (axes[1], "force_adaptation = true")):
        ax.axhline(desired, color="k", ls=":", lw=0.8)
        ax.set_ylabel("normal force (N)")
        ax.set_ylim(-0.5, 12)
        ax.set_title(title, fontsize=9)
    axes[2].set_ylabel("|tool − target| (m), fixed")
    axes[3].axhline(1.0, color="r", ls=":", lw=0.8)
    axes[3].set_ylabel("max |q̇_i|/u_max,i, fixed")
    axes[3].set_xlabel("t (s)")
    axes[0].legend(ncol=4, fontsize=7)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def run_pair(name: str, scenario: Scenario, faults: FaultSpec) -> tuple:
    """One case with the fixed depth and with the force loop: (fixed, adaptive)."""
    return (run_case(name, with_force_adaptation(scenario, False), faults),
            run_case(name, with_force_adaptation(scenario, True), faults))


def _write(out: Path, fixed: List[Dict[str, Any]], adaptive: List[Dict[str, Any]], desired: float,
           force_columns: bool = False) -> str:
    table = markdown_table(fixed, adaptive, force_columns)
    (out / "table.md").write_text(table + "\n")
    def bare(r):
        return {k: v for k, v in r.items() if k != "log"}
    rows = [{"fixed": bare(f), "adaptive": bare(a)} for f, a in zip(fixed, adaptive)]
    (out / "results.json").write_text(json.dumps(rows, indent=1))
    _figure(fixed, adaptive, out / "robustness.png", desired)
    return table


def main(argv: Optional[List[str]] = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m surfctl.report.robustness", description=__doc__.split("\n\n")[0])
    ap.add_argument("--case", action="append", choices=sorted(CASES), help="run only these cases")
    ap.add_argument("--surfaces", action="store_true",
                    help="the force loop's acceptance: FORCE_CASES on every surface of SURFACES")
    ap.add_argument("--out", type=Path, default=Path("results/robustness"))
    args = ap.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    paper = load_scenario("paper")
    if args.surfaces:
        names = args.case or FORCE_CASES
        runs = [(f"{surface}/{name}", make(paper), CASES[name][1]) for surface, make in SURFACES.items()
                for name in names]
        runs += [(f"{surface}+tool {LONG_TOOL:g} m/{name}", make(paper), CASES[name][1])
                 for surface, make in LONG_TOOL_SURFACES.items() for name in LONG_TOOL_CASES if name in names]
    else:
        runs = [(name, paper, CASES[name][1]) for name in (args.case or list(CASES))]
    fixed, adaptive = [], []
    for label, scenario, faults in runs:
        f, a = run_pair(label, scenario, faults)
        fixed.append(f)
        adaptive.append(a)
        print(f"{label:26s} " + "  ".join(f"{c}={_cell(f[c])}" for c in COLUMNS[3:5]) + "  adaptive: " +
              "  ".join(f"{c}={_cell(a[c])}" for c in ADAPTIVE_COLUMNS), flush=True)
    print(_write(args.out, fixed, adaptive, paper.task.desired_force, force_columns=args.surfaces))
    return 0


if __name__ == "__main__":
    sys.exit(main())
