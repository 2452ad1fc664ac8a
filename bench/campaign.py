"""A randomized campaign over surface tasks: every surface type, random poses, starts,
targets, forces, stiffnesses and belt widths, each run with the ODE plant and the dynamic
controller, and every outcome counted and classified (docs/campaign.md).

    python bench/campaign.py --count 200 --seed 1 --workers 2 --out out/campaign

A scenario is the shipped paper scenario (the PA10 and its base, the controller, the plant)
with a random surface and task. Each one ends in exactly one of:

  refused     the set-up refused it (reading, IK, the path, the set-up checks): counted by the
              field the error names (ScenarioError.field) or the error's type
  ran         the loop ran: then the *hard* claims — every joint rate <= u_max at every plant
              sub-step, no collision, no joint limit or clearance crossed — and every
              applicable claim of the summary are checked; a run that misses one is classified
              by its cause (the stop reason, else the first failing claim)

The target of the campaign: every run that starts keeps the hard claims (100 %).
"""
from __future__ import annotations

import argparse
import copy
import json
import math
import multiprocessing
import platform
import sys
import time
from collections import Counter
from pathlib import Path
from typing import Any, Dict, List, Optional

import numpy as np

import surfctl
from surfctl.scenario.read_scenario import read_scenario

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

SURFACE_TYPES = ("ellipsoid", "sphere", "plane", "cylinder")
#: Claims no run may break once it has started (a break is a failure of the controller or the plant).
HARD_CLAIMS = ("max_joint_velocity_ratio", "collisions", "min_joint_limit_margin", "min_obstacle_clearance",
               "min_region_clearance")
STIFFNESS_RANGE = (50.0, 10000.0)   # N/m, log-uniform: the paper's 100 N/m to stiff surfaces
FORCE_RANGE = (0.5, 5.0)            # N
DELTA_RANGE = (0.01, 0.06)          # m; the ellipsoid's (rho_m ~ 0.06-0.1 m) up to 0.04
START_DISTANCE = (0.1, 0.25)        # m from the surface along the target's normal
START_SIDEWAYS = 0.3                # m, each tangential direction (the paper's start is 1.1 m to the side)


def _rpy_matrix(rpy) -> np.ndarray:
    r, p, y = rpy
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    return rz @ ry @ rx


def _surface(kind: str, rng: np.random.Generator):
    """(the [surface] table without stiffness, the target point, its outward normal, path radii)."""
    if kind == "ellipsoid":
        center = rng.uniform(-0.05, 0.05, 3)
        axes = np.array([0.75, 0.25, 0.35]) * rng.uniform(0.85, 1.15, 3)
        rpy = rng.uniform(-0.2, 0.2, 3)
        R = _rpy_matrix(rpy)
        s1, s2 = rng.uniform(-2.3, -0.8), rng.uniform(-0.45, 0.45)
        local = axes * np.array([math.cos(s2) * math.cos(s1), math.cos(s2) * math.sin(s1), math.sin(s2)])
        normal = R @ (local / axes ** 2)
        table = {"type": "ellipsoid", "center": center.tolist(), "semi_axes": axes.tolist(),
                 "rotation_rpy": rpy.tolist()}
        return table, center + R @ local, normal / np.linalg.norm(normal), (0.05, 0.2)
    if kind == "sphere":
        center = rng.uniform(-0.05, 0.05, 3)
        radius = rng.uniform(0.25, 0.4)
        s1, s2 = rng.uniform(-2.3, -0.8), rng.uniform(-0.45, 0.45)
        n = np.array([math.cos(s2) * math.cos(s1), math.cos(s2) * math.sin(s1), math.sin(s2)])
        return {"type": "sphere", "center": center.tolist(), "radius": radius}, center + radius * n, n, (0.05, 0.2)
    if kind == "plane":
        # A wall facing the robot (pose z, the normal, toward −y), tilted and turned a little.
        rpy = np.array([math.pi / 2, 0.0, 0.0]) + rng.uniform(-0.3, 0.3, 3)
        position = np.array([0.0, -0.05, 0.0]) + rng.uniform(-0.05, 0.05, 3)
        half = rng.uniform(0.3, 0.5, 2)
        R = _rpy_matrix(rpy)
        uv = rng.uniform(-1.0, 1.0, 2) * (half - 0.12)  # inside the patch by 12 cm
        table = {"type": "plane", "position": position.tolist(), "rpy": rpy.tolist(), "half_extents": half.tolist()}
        return table, position + R @ np.array([uv[0], uv[1], 0.0]), R[:, 2], (0.03, 0.08)
    if kind == "cylinder":
        # A vertical wall (axis = pose z), tilted a little, the robot outside it.
        rpy = rng.uniform(-0.15, 0.15, 3)
        position = np.array([0.0, 0.25, -0.1]) + rng.uniform(-0.05, 0.05, 3)
        radius, half_length = rng.uniform(0.25, 0.4), rng.uniform(0.3, 0.5)
        R = _rpy_matrix(rpy)
        s1, s2 = rng.uniform(-2.2, -0.9), rng.uniform(-1.0, 1.0) * (half_length - 0.12)
        n = R @ np.array([math.cos(s1), math.sin(s1), 0.0])
        table = {"type": "cylinder", "position": position.tolist(), "rpy": rpy.tolist(), "radius": radius,
                 "half_length": half_length}
        return table, position + R @ np.array([radius * math.cos(s1), radius * math.sin(s1), s2]), n, (0.05, 0.08)
    raise ValueError(f"unknown surface type {kind!r}")


def _tangents(n: np.ndarray):
    helper = np.array([0.0, 0.0, 1.0]) if abs(n[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
    t1 = np.cross(n, helper)
    t1 /= np.linalg.norm(t1)
    return t1, np.cross(n, t1)


def generate(seed: int, count: int, base: Optional[Dict[str, Any]] = None) -> List[Dict[str, Any]]:
    """`count` scenario tables (paper.toml's layout) from one seed; scenario i uses surface type i mod 4."""
    if base is None:
        with open(surfctl.data_path("paper.toml"), "rb") as fh:
            base = tomllib.load(fh)
    rng = np.random.default_rng(seed)
    out = []
    for i in range(count):
        kind = SURFACE_TYPES[i % len(SURFACE_TYPES)]
        data = copy.deepcopy(base)
        # Five ODE sub-steps, not paper.toml's one: the campaign checks the rates at every
        # sub-step, which means something only when the plant resolves the period (docs/plant.md §9).
        data.setdefault("plant", {})["substeps"] = 5
        surface, target, normal, radii = _surface(kind, rng)
        stiffness = float(math.exp(rng.uniform(*np.log(STIFFNESS_RANGE))))
        surface.update(stiffness=stiffness, damping=float(rng.uniform(0.0, 4.0)), friction=0.0)
        data["surface"] = surface
        if kind != "ellipsoid":
            data.pop("regions", None)  # the paper's regions are placed on its ellipsoid
        if kind in ("plane", "cylinder") or rng.uniform() < 0.5:
            data.pop("obstacles", None)
        t1, t2 = _tangents(normal)
        start = (target + rng.uniform(*START_DISTANCE) * normal
                 + rng.uniform(-START_SIDEWAYS, START_SIDEWAYS) * t1 + rng.uniform(-START_SIDEWAYS, START_SIDEWAYS) * t2)
        task = data["task"]
        task.update(start_tool_position=start.tolist(), target=target.tolist(),
                    desired_force=float(rng.uniform(*FORCE_RANGE)),
                    delta=float(rng.uniform(DELTA_RANGE[0], 0.04 if kind == "ellipsoid" else DELTA_RANGE[1])),
                    stabilize_duration=2.0, track_settle=0.5, approach_timeout=20.0)
        path = rng.choice(["none", "ellipse", "raster"], p=[0.4, 0.4, 0.2])
        if path == "ellipse":
            task["path"] = {"type": "ellipse", "start_at_target": True, "start_angle": float(rng.uniform(0, 2 * math.pi)),
                            "radii_s1s2": [float(rng.uniform(*radii)), float(rng.uniform(*radii))], "alpha": 0.5}
        elif path == "raster":
            task["path"] = {"type": "raster", "start_at_target": True, "width_s1": float(rng.uniform(*radii)),
                            "height_s2": float(rng.uniform(*radii)), "passes": int(rng.integers(2, 4)), "alpha": 0.5}
        else:
            task["path"] = {"type": "none"}
        data["name"] = f"campaign-{seed}-{i:03d}-{kind}"
        out.append(data)
    return out


def _refusal_reason(exc: Exception) -> str:
    field = getattr(exc, "field", None)
    if field:
        return field.split("[")[0]
    text = str(exc)
    for key in ("task.target", "task.start_tool_position", "task.path", "obstacles"):
        if key in text:
            return key
    return type(exc).__name__


def hard_failures(summary: Dict[str, Any]) -> List[str]:
    """The hard claims a run's summary fails (n/a claims do not count)."""
    return [c["name"] for c in summary["claims"] if c["name"] in HARD_CLAIMS and c["status"] == "fail"]


#: A tip moves < 1 m/s, 2.5 mm per 400 Hz period: a larger step of the belt level h is the
#: surface's distance jumping (the infinite plane's sign past a patch's border; issue 14, part 1).
H_JUMP = 0.02


def classify(summary: Dict[str, Any], stop_reason: str, h_jump: float = 0.0) -> str:
    """The cause of a run that did not meet every claim ("" when it met them all); `h_jump` is the
    largest change of the belt level h between two log rows."""
    hard = hard_failures(summary)
    if hard:
        jumped = " after the surface distance jumped (open-surface border)" if h_jump > H_JUMP else ""
        return "hard: " + ", ".join(hard) + jumped
    if stop_reason:
        return "stopped: " + stop_reason.split(" (")[0]
    failed = [c["name"] for c in summary["claims"] if c["status"] == "fail"]
    return "claim: " + failed[0] if failed else ""


def run_one(data: Dict[str, Any]) -> Dict[str, Any]:
    """One scenario: refused (and why) or run (its hard claims, its summary, its cause)."""
    record: Dict[str, Any] = {"name": data["name"], "surface": data["surface"]["type"],
                              "stiffness": data["surface"]["stiffness"], "path": data["task"]["path"]["type"],
                              "desired_force": data["task"]["desired_force"], "delta": data["task"]["delta"]}
    try:
        scenario = read_scenario(data, name=data["name"])
        sim = surfctl.Simulation(scenario)
    except (ValueError, RuntimeError) as exc:
        record.update(outcome="refused", reason=_refusal_reason(exc), message=str(exc)[:300])
        return record
    t0 = time.perf_counter()
    log = sim.run()
    summary = surfctl.summarize(log, scenario)
    h = np.asarray(log.h)
    h_jump = float(np.max(np.abs(np.diff(h)))) if h.size > 1 else 0.0
    cause = classify(summary, sim.stop_reason if sim.stopped else "", h_jump)
    record.update(outcome="ran", wall_time=time.perf_counter() - t0, sim_time=summary["sim_time"],
                  stopped=sim.stopped, stop_reason=sim.stop_reason if sim.stopped else "",
                  max_joint_velocity_ratio=summary["max_joint_velocity_ratio"],
                  max_sampled_velocity_ratio=float(np.max(log.max_velocity_ratio)) if len(log) else None,
                  collisions=summary["collisions"], h_jump=h_jump, hard_ok=not hard_failures(summary),
                  passed=bool(summary["passed"]), cause=cause,
                  failed_claims=[c["name"] for c in summary["claims"] if c["status"] == "fail"])
    return record


def tabulate(records: List[Dict[str, Any]]) -> Dict[str, Any]:
    """The campaign's figures: counts by outcome, refusal reason and failure cause, per surface type."""
    ran = [r for r in records if r["outcome"] == "ran"]
    refused = [r for r in records if r["outcome"] == "refused"]
    per_type = {}
    for kind in SURFACE_TYPES:
        rs = [r for r in records if r["surface"] == kind]
        rr = [r for r in rs if r["outcome"] == "ran"]
        per_type[kind] = {"scenarios": len(rs), "refused": len(rs) - len(rr), "ran": len(rr),
                          "completed": sum(not r["stopped"] for r in rr), "hard_ok": sum(r["hard_ok"] for r in rr),
                          "passed": sum(r["passed"] for r in rr),
                          "max_ratio": max((r["max_joint_velocity_ratio"] for r in rr
                                            if r["max_joint_velocity_ratio"] is not None), default=None)}
    return {
        "scenarios": len(records), "refused": len(refused), "ran": len(ran),
        "completed": sum(not r["stopped"] for r in ran), "hard_ok": sum(r["hard_ok"] for r in ran),
        "passed": sum(r["passed"] for r in ran),
        "hard_ok_fraction": sum(r["hard_ok"] for r in ran) / len(ran) if ran else None,
        "max_joint_velocity_ratio": max((r["max_joint_velocity_ratio"] for r in ran
                                         if r["max_joint_velocity_ratio"] is not None), default=None),
        "refusals": dict(Counter(r["reason"] for r in refused).most_common()),
        "causes": dict(Counter(r["cause"] for r in ran if r["cause"]).most_common()),
        "per_type": per_type,
    }


def format_table(t: Dict[str, Any]) -> str:
    n = t["scenarios"]

    def pct(k, of):
        return f"{k} ({100.0 * k / of:.1f} %)" if of else f"{k}"

    lines = [f"scenarios {n}: refused at set-up {pct(t['refused'], n)}, ran {pct(t['ran'], n)}",
             f"of the runs: completed {pct(t['completed'], t['ran'])}, hard claims kept {pct(t['hard_ok'], t['ran'])}, "
             f"every claim met {pct(t['passed'], t['ran'])}; max |qd|/u_max over every sub-step "
             f"{t['max_joint_velocity_ratio']}", "",
             "| surface | scenarios | refused | ran | completed | hard claims kept | every claim | max ratio |",
             "|---|---|---|---|---|---|---|---|"]
    for kind, p in t["per_type"].items():
        ratio = "-" if p["max_ratio"] is None else f"{p['max_ratio']:.4f}"
        lines.append(f"| {kind} | {p['scenarios']} | {p['refused']} | {p['ran']} | {p['completed']} | "
                     f"{p['hard_ok']} | {p['passed']} | {ratio} |")
    lines += ["", "| refused because of | count |", "|---|---|"]
    lines += [f"| `{k}` | {v} |" for k, v in t["refusals"].items()]
    lines += ["", "| run failed because of | count |", "|---|---|"]
    lines += [f"| {k} | {v} |" for k, v in t["causes"].items()]
    return "\n".join(lines)


def run_campaign(seed: int, count: int, workers: int = 2) -> List[Dict[str, Any]]:
    scenarios = generate(seed, count)
    if workers <= 1:
        return [run_one(s) for s in scenarios]
    # spawn: each worker imports surfctl afresh (ODE keeps per-thread state; no fork of a live world)
    with multiprocessing.get_context("spawn").Pool(workers) as pool:
        return pool.map(run_one, scenarios, chunksize=1)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--count", type=int, default=200)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--out", type=Path, default=None, help="directory for campaign.json and campaign.md")
    args = ap.parse_args(argv)
    t0 = time.perf_counter()
    records = run_campaign(args.seed, args.count, args.workers)
    table = tabulate(records)
    text = format_table(table)
    header = (f"command: python bench/campaign.py --count {args.count} --seed {args.seed} --workers {args.workers}\n"
              f"machine: {platform.node()} {platform.machine()}, {multiprocessing.cpu_count()} cores, "
              f"python {platform.python_version()}; date {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}; "
              f"wall time {time.perf_counter() - t0:.0f} s\n")
    print(header + "\n" + text)
    if args.out:
        args.out.mkdir(parents=True, exist_ok=True)
        (args.out / "campaign.json").write_text(json.dumps({"table": table, "records": records}, indent=1))
        (args.out / "campaign.md").write_text(header + "\n" + text + "\n")
    return 0 if table["ran"] and table["hard_ok"] == table["ran"] else 1


if __name__ == "__main__":
    sys.exit(main())
