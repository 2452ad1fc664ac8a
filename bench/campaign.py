"""A randomized campaign over surface tasks: every surface type, random poses, starts,
targets, forces, stiffnesses, belt widths and obstacles, each run with the ODE plant and the
dynamic controller, and every outcome counted and classified (docs/campaign.md).

    python bench/campaign.py --count 200 --seed 1 --workers 2 --out out/campaign

A scenario is the shipped paper scenario (the PA10 and its base, the controller, the plant)
with a random surface and task. Each one ends in exactly one of:

  refused     the set-up refused it (reading, IK, the path, the set-up checks): counted by the
              field the error names (ScenarioError.field) or the error's type, and checked
              independently: a geometric condition recomputed (the belt against the curvature,
              the border margin, an obstacle overlapping the surface) proves it; for an IK refusal
              a multi-start least-squares search (search_ik) that finds no configuration confirms it
  ran         the loop ran: then the *hard* claims — every joint rate <= u_max at every plant
              sub-step, no collision, no joint limit or clearance crossed (a stop for a clearance
              crossed or a collision is a hard failure), the force's peak <= F_max — and every
              applicable claim of the summary are checked; a run that misses one is classified
              by its cause (a hard failure, else the stop reason, else the first failing claim)

The headline gives each share of ALL drawn scenarios (refused, ran and met every claim), and the
hard-claim share of the runs. The target: every run that starts keeps the hard claims (100 %).
"""
from __future__ import annotations

import argparse
import copy
import json
import math
import multiprocessing
import platform
import re
import sys
import time
from collections import Counter
from pathlib import Path
from typing import Any, Dict, List, Optional

import numpy as np

import surfctl
from surfctl.scenario.build import build_model, build_obstacle, build_surface
from surfctl.scenario.read_scenario import read_scenario
from surfctl.scenario.setup_checks import _obstacle_surface_overlap

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

SURFACE_TYPES = ("ellipsoid", "sphere", "plane", "cylinder")
#: Claims no run may break once it has started (a break is a failure of the controller or the plant).
HARD_CLAIMS = ("max_joint_velocity_ratio", "collisions", "min_joint_limit_margin", "min_obstacle_clearance",
               "min_region_clearance", "max_normal_force")
#: Stop reasons (the start of Simulation.stop_reason) that are a hard failure: a body sphere or the
#: tip inside the surface, an obstacle or a region, a collision, a joint past its limit, a state
#: that is no longer a number. The other stops (the approach's timeout, the controller's valid set,
#: the force monitor) end a run without breaking a hard claim.
HARD_STOPS = ("a clearance became negative", "collision in the plant", "a joint left its position limits",
              "non-finite state", "the ODE plant produced a non-finite state")
#: Force peaks counted in the table, as multiples of F_d (F_max itself is counted too).
FORCE_RATIO_MARK = 1.25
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


#: m: an obstacle's clearance from the target point and from the start, at least.
OBSTACLE_KEEP_OUT = 0.1


def clear_obstacles(data: Dict[str, Any], target: np.ndarray, start: np.ndarray) -> List[Dict[str, Any]]:
    """The scenario's obstacles that do not overlap its surface (the set-up's own check,
    setup_checks._obstacle_surface_overlap) and keep OBSTACLE_KEEP_OUT from the target and the start."""
    try:
        scenario = read_scenario(data, name=data["name"])
    except (ValueError, RuntimeError):
        return list(data["obstacles"])  # the set-up refuses it and names the reason
    surface = build_surface(scenario.surface)
    kept = []
    for table, spec in zip(data["obstacles"], scenario.obstacles):
        ob = build_obstacle(spec)
        if _obstacle_surface_overlap(ob, surface) is not None:
            continue
        if min(float(ob.clearance(np.asarray(p, dtype=float), 0.0).value) for p in (target, start)) < OBSTACLE_KEEP_OUT:
            continue
        kept.append(table)
    return kept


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
        # The paper's obstacles in every other scenario of each surface type (half of each type),
        # each kept only when it is clear of the drawn surface, target and start.
        if (i // len(SURFACE_TYPES)) % 2 == 0 and data.get("obstacles"):
            data["obstacles"] = clear_obstacles(data, target, start)
        else:
            data["obstacles"] = []
        if not data["obstacles"]:
            data.pop("obstacles", None)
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


#: The independent check of an IK refusal: a multi-start least-squares search (SciPy) of the tool
#: point and axis within the joint limits shrunk by the IK's joint margin, clearances ignored. Its
#: tolerances are far looser than the set-up's (1e-10), so "not found" is the stronger statement.
IK_CHECK_STARTS = 48
IK_CHECK_TOLERANCE = (1e-4, 1e-3)   # m, rad
_IK_GOAL = re.compile(r"tip centre \(([^)]*)\), tool axis \(([^)]*)\)")
_NUMBER = r"([-+0-9.eE]+)"


def _vector(text: str) -> np.ndarray:
    return np.array([float(x) for x in text.split(",")])


def search_ik(model, position, axis, joint_margin: float, starts: int = IK_CHECK_STARTS,
              seed: int = 0) -> Dict[str, Any]:
    """A configuration with the tool point at `position`, the tool axis (the tool frame's z) along
    `axis` and every joint `joint_margin` inside its limits, by least squares from `starts` random
    starts: {"found", "position_error", "axis_error", "starts"} (the best errors when none is found).
    A search, not a proof: "not found" means no start converged."""
    from scipy.optimize import least_squares

    position = np.asarray(position, dtype=float)
    axis = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    lower, upper = (np.asarray(b, dtype=float) for b in model.position_limits)
    lower = np.where(np.isfinite(lower), lower, -math.pi) + joint_margin
    upper = np.where(np.isfinite(upper), upper, math.pi) - joint_margin
    best = {"found": False, "position_error": math.inf, "axis_error": math.inf, "starts": 0}
    if np.any(lower >= upper):
        return best

    def errors(q):
        T = model.forward_kinematics(q)
        return T[:3, 3] - position, T[:3, 2] - axis

    def residual(q):
        dp, da = errors(q)
        return np.concatenate([dp, 0.1 * da])  # 0.1 m per rad

    rng = np.random.default_rng(seed)
    for k in range(starts):
        fit = least_squares(residual, rng.uniform(lower, upper), bounds=(lower, upper), xtol=1e-12, ftol=1e-12,
                            gtol=1e-12, max_nfev=300)
        dp, da = errors(np.clip(fit.x, lower, upper))
        pe, ae = float(np.linalg.norm(dp)), float(2.0 * math.asin(min(1.0, 0.5 * np.linalg.norm(da))))
        if pe <= IK_CHECK_TOLERANCE[0] and ae <= IK_CHECK_TOLERANCE[1]:
            return {"found": True, "position_error": pe, "axis_error": ae, "starts": k + 1}
        if pe + 0.1 * ae < best["position_error"] + 0.1 * best["axis_error"]:
            best.update(position_error=pe, axis_error=ae)
    best["starts"] = starts
    return best


def confirm_refusal(scenario, reason: str, message: str) -> Dict[str, str]:
    """Whether a refusal is confirmed independently: {"confirmed": "geometric" (the geometric
    condition recomputed or re-read holds: for an IK refusal, the goal's tip within the clearance
    margin of a region or an obstacle), "ik search" (search_ik finds no configuration) or ""
    (not confirmed), "check": what was checked}."""
    task = scenario.task
    if reason in ("task.start_tool_position", "task.target"):
        goal = _IK_GOAL.search(message)
        if goal is None:
            return {"confirmed": "", "check": "no IK goal in the message"}
        tip = _vector(goal.group(1))
        options = surfctl._core.SurfaceIkOptions()
        # The tip's clearance from a region or an obstacle does not depend on q: a goal within
        # the clearance margin of one is refused whatever the arm does.
        tip_radius = float(scenario.robot.tip_radius)
        near = [(float(build_obstacle(o).clearance(tip, tip_radius).value), f"obstacle {k}")
                for k, o in enumerate(scenario.obstacles)]
        near += [(float(surfctl._core.SurfaceRegion(r.center, r.radius).clearance(tip, tip_radius).value), f"region {k}")
                 for k, r in enumerate(scenario.regions)]
        if near and min(near)[0] < options.clearance_margin:
            value, what = min(near)
            return {"confirmed": "geometric", "check": f"the tip at the goal has clearance {value:.4g} m from {what}, "
                    f"below the {options.clearance_margin:g} m clearance margin whatever the arm does"}
        model = build_model(scenario)
        margin = float(options.joint_margin)
        found = search_ik(model, tip, _vector(goal.group(2)), margin)
        if found["found"]:
            return {"confirmed": "", "check": f"search_ik found a configuration (start {found['starts']}); the "
                    "refusal rests on the clearances or on the set-up's own search"}
        return {"confirmed": "ik search", "check": f"search_ik: none of {found['starts']} starts within "
                f"{IK_CHECK_TOLERANCE[0]:g} m / {IK_CHECK_TOLERANCE[1]:g} rad and the {margin:g} rad joint margin "
                f"(best {found['position_error']:.3g} m, {found['axis_error']:.3g} rad)"}
    if reason == "task.delta":
        rho = float(build_surface(scenario.surface).min_radius_of_curvature())
        delta, eps = float(task.delta), float(scenario.eps_d)
        if 2.0 * delta >= rho or delta + eps >= rho:
            return {"confirmed": "geometric", "check": f"2 delta = {2 * delta:.4g} m, delta + eps_d = "
                    f"{delta + eps:.4g} m, rho_m = {rho:.4g} m"}
        deep = re.search(r"tip_radius = " + _NUMBER + r" .*expected < " + _NUMBER, message)
        if deep and float(deep.group(1)) >= float(deep.group(2)):
            return {"confirmed": "geometric", "check": f"the belt's deepest tip centre {float(deep.group(1)):.4g} m "
                    f">= half the solid's thickness {float(deep.group(2)):.4g} m"}
        return {"confirmed": "", "check": "no geometric condition found"}
    if reason == "task.path":
        border = re.search(r"comes within " + _NUMBER + r" m of .* border margin .* = " + _NUMBER + " m", message)
        if border and float(border.group(1)) < float(border.group(2)):
            return {"confirmed": "geometric", "check": f"the path comes within {float(border.group(1)):.4g} m of the "
                    f"border, the margin 2 delta + eps_d is {float(border.group(2)):.4g} m"}
        return {"confirmed": "", "check": "the lifting refused it (not checked independently)"}
    if reason == "obstacles":
        surface = build_surface(scenario.surface)
        hits = [_obstacle_surface_overlap(build_obstacle(o), surface) for o in scenario.obstacles]
        if any(h is not None for h in hits):
            return {"confirmed": "geometric", "check": "an obstacle overlaps the surface"}
        return {"confirmed": "", "check": "no obstacle overlaps the surface"}
    return {"confirmed": "", "check": "not checked"}


def hard_stop(stop_reason: str) -> bool:
    """Whether a run's stop is a hard failure (HARD_STOPS: a clearance crossed, a collision, ...)."""
    return any(stop_reason.startswith(h) for h in HARD_STOPS)


def hard_failures(summary: Dict[str, Any], stop_reason: str = "") -> List[str]:
    """The hard claims a run's summary fails (n/a claims do not count; max_normal_force without a
    value is a run that never touched, not a peak), and "stopped: <reason>" for a stop that is
    itself a hard failure (a body sphere or the tip inside the surface, ...)."""
    failed = [c["name"] for c in summary["claims"] if c["name"] in HARD_CLAIMS and c["status"] == "fail"
              and not (c["name"] == "max_normal_force" and c.get("value", 0.0) is None)]  # no contact: no peak
    if hard_stop(stop_reason):
        failed.append("stopped: " + stop_reason.split(" (")[0])
    return failed


#: A tip moves < 1 m/s, 2.5 mm per 400 Hz period: a larger step of the belt level h is the
#: surface's distance jumping (the infinite plane's sign past a patch's border; issue 14, part 1).
H_JUMP = 0.02


def classify(summary: Dict[str, Any], stop_reason: str, h_jump: float = 0.0) -> str:
    """The cause of a run that did not meet every claim ("" when it met them all); `h_jump` is the
    largest change of the belt level h between two log rows."""
    hard = hard_failures(summary, stop_reason)
    if hard:
        jumped = " after the surface distance jumped (open-surface border)" if h_jump > H_JUMP else ""
        return "hard: " + ", ".join(hard) + jumped
    if stop_reason:
        return "stopped: " + stop_reason.split(" (")[0]
    failed = [c["name"] for c in summary["claims"] if c["status"] == "fail"]
    return "claim: " + failed[0] if failed else ""


def touchdown_distance(log, sim) -> Dict[str, Optional[float]]:
    """Where the tool first touched: |tool - g| at the log row of the contact step, g the target's
    point on the surface, and its part along the surface (the normal part removed); None without contact."""
    step = log.meta.get("contact_step")
    if step is None or step < 0 or not len(log):
        return {"touchdown_distance": None, "touchdown_tangential": None}
    period = float(log.meta.get("period", sim.scenario.plant.period))
    row = int(np.argmin(np.abs(np.asarray(log.time) - step * period)))
    projection = sim.surface.project(np.asarray(sim.scenario.task.target, dtype=float))
    d = np.asarray(log.tool).reshape(len(log), 3)[row] - np.asarray(projection.point)
    n = np.asarray(projection.normal)
    return {"touchdown_distance": float(np.linalg.norm(d)),
            "touchdown_tangential": float(np.linalg.norm(d - np.dot(d, n) * n))}


def run_one(data: Dict[str, Any]) -> Dict[str, Any]:
    """One scenario: refused (why, and whether that is confirmed independently) or run (its hard
    claims, its summary, its cause, its force figures)."""
    record: Dict[str, Any] = {"name": data["name"], "surface": data["surface"]["type"],
                              "stiffness": data["surface"]["stiffness"], "path": data["task"]["path"]["type"],
                              "desired_force": data["task"]["desired_force"], "delta": data["task"]["delta"],
                              "obstacles": len(data.get("obstacles") or [])}
    try:
        scenario = read_scenario(data, name=data["name"])
    except (ValueError, RuntimeError) as exc:
        record.update(outcome="refused", reason=_refusal_reason(exc), message=str(exc)[:300], confirmed="",
                      check="the reading refused it")
        return record
    try:
        sim = surfctl.Simulation(scenario)
    except (ValueError, RuntimeError) as exc:
        reason = _refusal_reason(exc)
        record.update(outcome="refused", reason=reason, message=str(exc)[:300],
                      **confirm_refusal(scenario, reason, str(exc)))
        return record
    t0 = time.perf_counter()
    log = sim.run()
    summary = surfctl.summarize(log, scenario)
    h = np.asarray(log.h)
    h_jump = float(np.max(np.abs(np.diff(h)))) if h.size > 1 else 0.0
    stop_reason = sim.stop_reason if sim.stopped else ""
    cause = classify(summary, stop_reason, h_jump)
    F_d = float(scenario.task.desired_force)
    peak = summary["max_normal_force"]
    record.update(outcome="ran", wall_time=time.perf_counter() - t0, sim_time=summary["sim_time"],
                  stopped=sim.stopped, stop_reason=stop_reason,
                  max_joint_velocity_ratio=summary["max_joint_velocity_ratio"],
                  max_sampled_velocity_ratio=float(np.max(log.max_velocity_ratio)) if len(log) else None,
                  collisions=summary["collisions"], h_jump=h_jump, hard_ok=not hard_failures(summary, stop_reason),
                  passed=bool(summary["passed"]), cause=cause,
                  failed_claims=[c["name"] for c in summary["claims"] if c["status"] == "fail"],
                  max_normal_force=peak, max_force=summary["max_force"],
                  peak_force_ratio=None if peak is None else peak / F_d,
                  transfer_force_error_rms=summary["transfer_force_error_rms"],
                  contact_time=None if summary["contact_step"] is None else summary["contact_step"] * scenario.plant.period,
                  arrival_time=summary["stabilize_arrival_time"],
                  **touchdown_distance(log, sim))
    return record


def _quantiles(values: List[float]) -> Dict[str, Any]:
    v = np.asarray([x for x in values if x is not None], dtype=float)
    if not v.size:
        return {"count": 0, "median": None, "max": None}
    return {"count": int(v.size), "median": float(np.median(v)), "max": float(np.max(v))}


def tabulate(records: List[Dict[str, Any]]) -> Dict[str, Any]:
    """The campaign's figures: the headline (shares of every drawn scenario), counts by outcome,
    refusal reason and failure cause, per surface type, and the force figures of the runs."""
    ran = [r for r in records if r["outcome"] == "ran"]
    refused = [r for r in records if r["outcome"] == "refused"]
    per_type = {}
    for kind in SURFACE_TYPES:
        rs = [r for r in records if r["surface"] == kind]
        rr = [r for r in rs if r["outcome"] == "ran"]
        per_type[kind] = {"scenarios": len(rs), "with_obstacles": sum(r.get("obstacles", 0) > 0 for r in rs),
                          "refused": len(rs) - len(rr), "ran": len(rr),
                          "completed": sum(not r["stopped"] for r in rr), "hard_ok": sum(r["hard_ok"] for r in rr),
                          "passed": sum(r["passed"] for r in rr),
                          "max_ratio": max((r["max_joint_velocity_ratio"] for r in rr
                                            if r["max_joint_velocity_ratio"] is not None), default=None)}
    confirmed = Counter(r.get("confirmed", "") for r in refused)
    peaks = [r for r in ran if r.get("peak_force_ratio") is not None]
    transfer = [r["transfer_force_error_rms"] / r["desired_force"] for r in ran
                if r.get("transfer_force_error_rms") is not None]
    return {
        "scenarios": len(records), "refused": len(refused), "ran": len(ran),
        "refused_confirmed": len(refused) - confirmed.get("", 0),
        "refused_confirmed_geometric": confirmed.get("geometric", 0),
        "refused_confirmed_ik_search": confirmed.get("ik search", 0),
        "refused_not_confirmed": confirmed.get("", 0),
        "completed": sum(not r["stopped"] for r in ran), "hard_ok": sum(r["hard_ok"] for r in ran),
        "passed": sum(r["passed"] for r in ran),
        "passed_fraction_of_all": sum(r["passed"] for r in ran) / len(records) if records else None,
        "hard_ok_fraction": sum(r["hard_ok"] for r in ran) / len(ran) if ran else None,
        "max_joint_velocity_ratio": max((r["max_joint_velocity_ratio"] for r in ran
                                         if r["max_joint_velocity_ratio"] is not None), default=None),
        "peak_force_ratio": dict(_quantiles([r["peak_force_ratio"] for r in peaks]),
                                 above_mark=sum(r["peak_force_ratio"] > FORCE_RATIO_MARK for r in peaks),
                                 above_max_force=sum(r["max_normal_force"] > r["max_force"] for r in peaks),
                                 worst=max(peaks, key=lambda r: r["peak_force_ratio"])["name"] if peaks else None),
        "transfer_force_error_rms_over_F_d": _quantiles(transfer),
        "touchdown_distance": _quantiles([r.get("touchdown_distance") for r in ran]),
        "touchdown_tangential": _quantiles([r.get("touchdown_tangential") for r in ran]),
        "refusals": dict(Counter(r["reason"] for r in refused).most_common()),
        "refusals_confirmed": dict(Counter(f"{r['reason']}: {r.get('confirmed') or 'not confirmed'}"
                                           for r in refused).most_common()),
        "causes": dict(Counter(r["cause"] for r in ran if r["cause"]).most_common()),
        "per_type": per_type,
    }


def format_table(t: Dict[str, Any]) -> str:
    n = t["scenarios"]

    def pct(k, of):
        return f"{k} ({100.0 * k / of:.1f} %)" if of else f"{k}"

    def num(v, fmt):
        return "-" if v is None else format(v, fmt)

    pf, tr = t["peak_force_ratio"], t["transfer_force_error_rms_over_F_d"]
    td, tt = t["touchdown_distance"], t["touchdown_tangential"]
    lines = [f"scenarios {n} (every share below of all {n}):",
             f"- refused at set-up {pct(t['refused'], n)}: proved infeasible by a geometric condition "
             f"{pct(t['refused_confirmed_geometric'], n)}, independently confirmed by a multi-start IK search "
             f"{pct(t['refused_confirmed_ik_search'], n)}, not confirmed {pct(t['refused_not_confirmed'], n)}",
             f"- ran and met every claim {pct(t['passed'], n)}",
             f"- ran {pct(t['ran'], n)}; of the runs: hard claims kept {pct(t['hard_ok'], t['ran'])}, completed "
             f"{pct(t['completed'], t['ran'])}, every claim met {pct(t['passed'], t['ran'])}; max |qd|/u_max over "
             f"every sub-step {num(t['max_joint_velocity_ratio'], '.5f')}",
             f"- force from first contact (the {pf['count']} runs with contact): peak F/F_d median "
             f"{num(pf['median'], '.3f')}, max {num(pf['max'], '.3f')} ({pf['worst']}); above {FORCE_RATIO_MARK:g} F_d "
             f"{pf['above_mark']}, above F_max {pf['above_max_force']}",
             f"- touch-down ({tr['count']} runs with a touch-down interval): RMS(F - F_d)/F_d median "
             f"{num(tr['median'], '.3f')}, max {num(tr['max'], '.3f')}; distance from the target's surface point at "
             f"first contact median {num(td['median'], '.4f')} m, max {num(td['max'], '.4f')} m (along the surface "
             f"median {num(tt['median'], '.4f')} m, max {num(tt['max'], '.4f')} m)", "",
             "| surface | scenarios | with obstacles | refused | ran | completed | hard claims kept | every claim | max ratio |",
             "|---|---|---|---|---|---|---|---|---|"]
    for kind, p in t["per_type"].items():
        ratio = "-" if p["max_ratio"] is None else f"{p['max_ratio']:.4f}"
        lines.append(f"| {kind} | {p['scenarios']} | {p['with_obstacles']} | {p['refused']} | {p['ran']} | "
                     f"{p['completed']} | {p['hard_ok']} | {p['passed']} | {ratio} |")
    lines += ["", "| refused because of | confirmed | count |", "|---|---|---|"]
    for k, v in t["refusals_confirmed"].items():
        field, how = k.split(": ", 1)
        lines.append(f"| `{field}` | {how} | {v} |")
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
