"""The summary of a run against its claims; the C++ ``summarizeRun`` computes the same.

    summary = summarize(log, scenario)     # a dict, SI units
    print(format_summary(summary))         # the claims table

Keys (exactly): :data:`SUMMARY_KEYS`. Each claim has a "status": "pass", "fail" or "n/a"
("passed" is True for "pass" only), and the run "passed" when every applicable claim passes.
The definitions (docs/scenario-format.md, "What a run writes"):

- A claim about something the scenario does not have is "n/a" with the value None: both
  tracking claims without a path, min_obstacle_clearance without obstacles,
  min_region_clearance without regions.
- The task's stages are approach, stabilize, each move (task.moves, with the implicit first
  move of ``task.approach = "nearest"``) and track (with a path). A stage is complete when the
  run went on to the next one — the controller leaves a stage only when its own condition is
  met (the belt entered; the hold's duration; the move's route and hold; the laps and the
  settle). ``task_complete`` passes only when every stage is complete and the run was not
  stopped; otherwise its note says in which stage and why the run ended. A claim of a stage
  that did not complete has the value None and fails.
- The force from first contact: ``max_normal_force`` (every row from the first contact on)
  against F_max (``task.max_force``, default 1.5 F_d); ``contact_force_error_rms``, the worst
  RMS of F - F_d over one motion in contact (the touch-down from first contact to arrival at
  the target, the hold, each move, the tracking; rows from CONTACT_FORCE_SETTLE after the
  first contact on), against 10 % of F_d (``contact_force_worst_motion`` names that motion,
  ``transfer_force_error_rms`` is the touch-down's alone).
- The hold at the target starts at arrival: the first Stabilize row from which the tip stays
  within STABILIZATION_BOUND of the target until Stabilize ends (``stabilize_arrival_time``);
  ``stabilize_force_mean`` and ``stabilize_force_error_rms`` are over the hold's last second,
  none of it before arrival (a run whose tip never settles at the target has none).
- Unknown is never a pass. A log without events, without a body-model report, with an
  incomplete body model or with dropped events fails the claims it cannot check (the note
  says "not checked: ..."); a log that does not say how the run ended fails task_complete.

track_path_coverage: the largest fraction of the path's length (on g') that the Track
reference reached (the log's path_progress over the Track rows), 0..1. The tracking errors
compare the tool point with the log's `target`, the path's own point on g' at u(t) (not FK of
q_d), so a reference that fell behind the path cannot pass them. summarize never raises on a
short log, nor on one read back from log.npz (the wall-clock figures are then None).
"""
from __future__ import annotations

import math
from typing import Any, Dict, List, Optional

import numpy as np

from .. import _format
from ..native.enums import PlantEventType, TaskPhase
from ..scenario.spec import Scenario

__all__ = ["summarize", "format_summary", "SUMMARY_KEYS", "CLAIM_STATUSES", "stage_names"]

#: The three states of a claim, as written in summary.json and the claims table.
CLAIM_STATUSES = ("pass", "fail", "n/a")

SUMMARY_KEYS = (
    "max_joint_velocity_ratio", "min_joint_limit_margin", "min_obstacle_clearance", "min_region_clearance",
    "collisions", "dropped_events", "contact_step", "max_normal_force", "max_force", "contact_force_error_rms",
    "contact_force_worst_motion", "transfer_force_error_rms",
    "stabilize_arrival_time", "stabilize_final_position_error", "stabilize_force_mean", "stabilize_force_error_rms",
    "force_settling_time", "moves", "track_error_initial", "track_error_max_second_half", "track_force_mean",
    "track_force_error_rms", "track_path_coverage", "stages", "stages_completed", "sim_time", "wall_time",
    "realtime_factor", "controller_step_us_median", "passed", "claims", "body_model_complete", "body_model",
)
#: The claims that the robot's geometry decides: meaningless for links without spheres.
BODY_CLAIMS = ("min_obstacle_clearance", "min_region_clearance", "collisions")
BODY_MODEL_NA = "not checked: body model incomplete"
NO_BODY_MODEL = "not checked: the log has no body-model report"
NO_EVENTS = "not checked: the log has no events"

#: Overlapping covering spheres of nearby links (self contact) are reported by the
#: simulation once and are not fatal: not a collision with the world.
_SELF_CONTACT = PlantEventType.LINK_LINK_COLLISION
#: s: the hold's force statistics are those of its last second (none of it before arrival).
STABILIZE_FORCE_WINDOW = 1.0
#: The band of the force settling time, a fraction of F_d.
SETTLING_BAND = 0.05
#: s after the first contact before the contact-force error counts (C++ kContactForceSettle).
CONTACT_FORCE_SETTLE = 0.5
#: m: the tip within it of the target has arrived (C++ kStabilizationBound).
STABILIZATION_BOUND = 0.002


def _f(x) -> Optional[float]:
    """A plain float, or None for a missing value. ±inf stays (JSON writers map it to null)."""
    if x is None:
        return None
    v = float(x)
    return None if math.isnan(v) else v


def _finite_min(a: np.ndarray) -> Optional[float]:
    return _f(np.min(a)) if a.size else None


def _move_count(meta: Dict[str, Any], scenario: Scenario) -> int:
    if meta.get("moves") is not None:
        return int(meta["moves"])
    return len(scenario.task.moves) + (1 if scenario.task.approach == "nearest" else 0)


def stage_names(moves: int, has_path: bool) -> List[str]:
    """The task's stages in order: approach, stabilize, move 0 ... move M-1, track (with a path)."""
    return ["approach", "stabilize"] + [f"move {k}" for k in range(moves)] + (["track"] if has_path else [])


def _stage_of_rows(phase: np.ndarray, move: np.ndarray, moves: int, has_path: bool) -> np.ndarray:
    count = 2 + moves + (1 if has_path else 0)
    stage = np.zeros(phase.shape, dtype=np.int64)
    stage[phase == TaskPhase.STABILIZE] = 1
    in_move = phase == TaskPhase.MOVE
    stage[in_move] = 2 + np.maximum(move[in_move], 0)
    stage[phase == TaskPhase.TRACK] = 2 + moves
    stage[phase == TaskPhase.DONE] = count
    return stage


def _format_g(v: float) -> str:
    """As C's %g (the C++ summary's thresholds)."""
    return f"{v:g}"


def summarize(log, scenario: Scenario) -> Dict[str, Any]:
    """Summary of a run (a Log from Simulation.log or Log.from_npz) against its claims."""
    meta = log.meta
    F_d = float(scenario.task.desired_force)
    F_max = float(meta.get("max_force") or scenario.max_force)
    period = float(meta.get("period", scenario.plant.period))
    n = len(log)
    phase = np.asarray(log.phase)
    t = np.asarray(log.time)
    out: Dict[str, Any] = {k: None for k in SUMMARY_KEYS}
    has_path = scenario.task.path.type != "none"
    has_obstacles = len(scenario.obstacles) > 0
    has_regions = len(scenario.regions) > 0
    moves = _move_count(meta, scenario)
    arrays = log.arrays
    move = np.asarray(arrays["move"]) if "move" in arrays else np.full(n, -1, dtype=np.int64)

    # ---- limits and clearances over the whole run
    if n:
        # At the physics rate: the plant's state after every sub-step (and every unlogged period).
        out["max_joint_velocity_ratio"] = _f(np.max(log.max_substep_velocity_ratio))
        out["min_joint_limit_margin"] = _finite_min(np.asarray(log.min_joint_limit_margin))
        if has_obstacles:
            out["min_obstacle_clearance"] = _finite_min(np.asarray(log.min_obstacle_clearance))
        if has_regions:
            out["min_region_clearance"] = _finite_min(np.asarray(log.min_region_clearance))
    has_events = "events" in meta and meta["events"] is not None
    events = meta.get("events") or []
    out["collisions"] = int(sum(1 for e in events if e.get("type") == "collision" and e.get("index") != _SELF_CONTACT))
    out["dropped_events"] = None if meta.get("dropped_events") is None else int(meta["dropped_events"])
    cs = meta.get("contact_step")
    out["contact_step"] = None if cs is None or cs < 0 else int(cs)

    tool = np.asarray(log.tool).reshape(n, 3) if n else np.zeros((0, 3))
    target = np.asarray(log.target).reshape(n, 3) if n else np.zeros((0, 3))
    normal_force = np.asarray(log.normal_force)
    error = np.linalg.norm(tool - target, axis=1) if n else np.zeros(0)

    # ---- stages: how far the task got
    stopped = meta.get("stopped")
    names = stage_names(moves, has_path)
    count = len(names)
    stage = _stage_of_rows(phase, move, moves, has_path)
    counted = stage if not stopped else stage[stage < count]  # a stopped run did not finish its stage
    completed = int(counted.max()) if counted.size else 0
    out["stages"], out["stages_completed"] = count, completed

    def stage_rows(k: int) -> np.ndarray:
        return np.flatnonzero(stage == k)

    # ---- the force from first contact on: its peak (the motions' RMS below)
    touch = out["contact_step"] * period if out["contact_step"] is not None else None
    if touch is not None:
        after = t >= touch - 0.5 * period
        if np.any(after):
            out["max_normal_force"] = _f(np.max(normal_force[after]))
    out["max_force"] = F_max

    # ---- stabilization: the hold at the target, from arrival
    if completed > 1:
        idx = stage_rows(1)
        last = idx[-1]
        out["stabilize_final_position_error"] = _f(error[last])
        far = np.flatnonzero(error[idx] > STABILIZATION_BOUND)
        arrival = 0 if far.size == 0 else far[-1] + 1
        if arrival < idx.size:
            hold = idx[arrival:]
            out["stabilize_arrival_time"] = _f(t[hold[0]])
            # The hold's force: its last STABILIZE_FORCE_WINDOW, and none of it before arrival.
            hold = hold[t[hold] >= t[last] - STABILIZE_FORCE_WINDOW + 0.5 * period]
            f = normal_force[hold]
            out["stabilize_force_mean"] = _f(np.mean(f))
            out["stabilize_force_error_rms"] = _f(np.sqrt(np.mean((f - F_d) ** 2)))
        # From the first contact until the force stays within 5 % of F_d for the rest of Stabilize.
        outside = np.flatnonzero(np.abs(normal_force[idx] - F_d) > SETTLING_BAND * F_d)
        settled_at = 0 if outside.size == 0 else outside[-1] + 1
        if out["contact_step"] is not None and settled_at < idx.size:
            out["force_settling_time"] = _f(max(0.0, t[idx[settled_at]] - out["contact_step"] * period))

    # ---- the force in each motion in contact, from CONTACT_FORCE_SETTLE after the first contact:
    # the touch-down (to arrival), the hold, each move, the tracking; the worst one is the claim.
    if touch is not None:
        arrival = out["stabilize_arrival_time"]
        arrival = math.inf if arrival is None else arrival - 0.5 * period
        rows = (t >= touch + CONTACT_FORCE_SETTLE - 0.5 * period) & (stage > 0) & (stage < count)
        motion = np.where(stage == 1, np.where(t < arrival, 0, 1), stage)
        for m in range(count + 1):
            sel = rows & (motion == m)
            if not np.any(sel):
                continue
            rms = float(np.sqrt(np.mean((normal_force[sel] - F_d) ** 2)))
            if m == 0:
                out["transfer_force_error_rms"] = _f(rms)
            if out["contact_force_error_rms"] is None or rms > out["contact_force_error_rms"]:
                out["contact_force_error_rms"] = _f(rms)
                out["contact_force_worst_motion"] = "touch-down" if m == 0 else "hold" if m == 1 else names[m]

    # ---- the moves: each reached its route's end and held it
    out["moves"] = []
    for k in range(moves):
        rows = stage_rows(2 + k)
        complete = completed > 2 + k
        out["moves"].append({"complete": bool(complete),
                             "final_position_error": _f(error[rows[-1]]) if complete and rows.size else None})

    # ---- coverage: over every Track row, finished or not
    track_rows = np.flatnonzero(phase == TaskPhase.TRACK)
    if has_path and track_rows.size:
        out["track_path_coverage"] = _f(np.max(np.asarray(log.path_progress)[track_rows]))

    # ---- tracking: tool vs the path's point on g' at u(t)
    if has_path and completed > 2 + moves:
        idx = stage_rows(2 + moves)
        err = error[idx]
        out["track_error_initial"] = _f(err[0])
        t_track = t[idx]
        half = t_track >= t_track[0] + 0.5 * (t_track[-1] - t_track[0])
        out["track_error_max_second_half"] = _f(np.max(err[half]))
        f = normal_force[idx]
        out["track_force_mean"] = _f(np.mean(f))
        out["track_force_error_rms"] = _f(np.sqrt(np.mean((f - F_d) ** 2)))

    # ---- timing (wall-clock figures: None for a log saved without them)
    sim_time = float(t[-1]) + period if n else 0.0  # rows may be every log_every-th step
    wall = float(meta.get("wall_time", 0.0) or 0.0)
    out["sim_time"] = _f(sim_time)
    out["wall_time"] = _f(wall) if wall > 0 else None
    out["realtime_factor"] = _f(sim_time / wall) if wall > 0 else None
    us = arrays.get("controller_us")
    out["controller_step_us_median"] = _f(np.median(us)) if us is not None and n else None

    # ---- the claims
    def claim(name: str, threshold: str, value, ok, applies: bool = True) -> Dict[str, Any]:
        if not applies:
            status = "n/a"
            value = None
        else:
            status = "pass" if value is not None and ok(value) else "fail"
        return {"name": name, "threshold": threshold, "value": value, "status": status, "passed": status == "pass"}

    bound = f"<= {_format_g(STABILIZATION_BOUND)} m"
    claims: List[Dict[str, Any]] = [
        claim("max_joint_velocity_ratio", "<= 1.0", out["max_joint_velocity_ratio"], lambda v: v <= 1.0),
        claim("min_joint_limit_margin", "> 0 rad", out["min_joint_limit_margin"], lambda v: v > 0.0),
        claim("min_obstacle_clearance", "> 0 m", out["min_obstacle_clearance"], lambda v: v > 0.0, has_obstacles),
        claim("min_region_clearance", "> 0 m", out["min_region_clearance"], lambda v: v > 0.0, has_regions),
        claim("collisions", "= 0", out["collisions"] if n else None, lambda v: v == 0),
        claim("contact_step", "present", out["contact_step"], lambda v: v >= 0),
        claim("max_normal_force", f"<= {_format_g(F_max)} N", out["max_normal_force"], lambda v: v <= F_max),
        claim("contact_force_error_rms", f"<= {_format_g(0.1 * F_d)} N", out["contact_force_error_rms"],
              lambda v: v <= 0.1 * F_d),
        claim("stabilize_final_position_error", bound, out["stabilize_final_position_error"],
              lambda v: v <= STABILIZATION_BOUND),
        claim("stabilize_force_mean", f"{_format.number(F_d)} N +- 5 %", out["stabilize_force_mean"],
              lambda v: abs(v - F_d) <= 0.05 * F_d),
    ]
    for k, m in enumerate(out["moves"]):
        claims.append(claim(f"move_{k}_final_position_error", bound, m["final_position_error"],
                            lambda v: v <= STABILIZATION_BOUND))
    claims += [
        claim("track_error_max_second_half", "<= 0.01 m", out["track_error_max_second_half"], lambda v: v <= 0.01,
              has_path),
        claim("track_force_mean", f"{_format.number(F_d)} N +- 10 %", out["track_force_mean"],
              lambda v: abs(v - F_d) <= 0.10 * F_d, has_path),
    ]
    ended_known = "stopped" in meta and "finished" in meta
    all_done = ended_known and completed == count and not stopped
    task = claim("task_complete", f"= {count} stages", completed, lambda v: all_done)
    if not ended_known:
        task["note"] = "not checked: the log does not say how the run ended"
    elif not all_done:
        at = names[min(completed, count - 1)]
        why = f"stopped: {meta.get('stop_reason', '')}" if stopped else \
            "the step limit (simulation.max_duration) ended the run"
        task["note"] = f"ended in {at} at {float(t[-1]) if n else 0.0:.4g} s; {why}"
    claims.append(task)

    def unchecked(names_: tuple, note: str) -> None:
        for c in claims:
            if c["name"] in names_ and c["status"] != "n/a":
                c.update(status="fail", passed=False, note=note)

    body = meta.get("body_model")
    out["body_model"] = body
    out["body_model_complete"] = None if body is None else bool(body["complete"])
    if body is None:
        unchecked(BODY_CLAIMS, NO_BODY_MODEL)
    elif not body["complete"]:
        unchecked(BODY_CLAIMS, BODY_MODEL_NA)
    if not has_events:
        unchecked(("collisions",), NO_EVENTS)
    elif out["dropped_events"] is None:
        unchecked(("collisions",), "not checked: the log does not say whether events were dropped")
    elif out["dropped_events"] > 0:
        unchecked(("collisions",), f"not checked: {out['dropped_events']} events dropped")
    out["claims"] = claims
    out["passed"] = all(c["status"] != "fail" for c in claims)
    return out


def _cell(v) -> str:
    if v is None:
        return "-"
    if isinstance(v, bool):
        return str(v)
    if isinstance(v, (int, float)):
        return _format.number(v)
    return str(v)


def format_summary(summary: Dict[str, Any]) -> str:
    """The claims as a table (claim, threshold, value, PASS/FAIL/n/a), then the other numbers."""
    rows = [("claim", "threshold", "value", "")]
    word = {"pass": "PASS", "fail": "FAIL", "n/a": "n/a"}
    for c in summary["claims"]:
        verdict = word[c["status"]]
        rows.append((c["name"], c["threshold"], _cell(c["value"]),
                     f"{verdict}: {c['note']}" if c.get("note") else verdict))
    w = [max(len(r[i]) for r in rows) for i in range(4)]
    lines = ["  ".join(r[i].ljust(w[i]) for i in range(4)).rstrip() for r in rows]
    lines.insert(1, "  ".join("-" * w[i] for i in range(4)))
    passed = sum(c["status"] == "pass" for c in summary["claims"])
    applicable = sum(c["status"] != "n/a" for c in summary["claims"])
    na = len(summary["claims"]) - applicable
    lines.append(f"{passed}/{applicable} applicable claims met" + (f" ({na} n/a)" if na else "") +
                 f": {'PASSED' if summary['passed'] else 'NOT PASSED'}")
    body = summary.get("body_model")
    if body is not None and body.get("warning"):
        lines.append("WARNING: " + body["warning"] + "; the run cannot pass")
    lines.append("")
    units = {"stabilize_arrival_time": "s", "stabilize_force_error_rms": "N", "force_settling_time": "s",
             "track_error_initial": "m",
             "track_force_error_rms": "N",
             "track_path_coverage": "", "sim_time": "s", "wall_time": "s", "realtime_factor": "x",
             "controller_step_us_median": "us"}
    for key, unit in units.items():
        lines.append(f"{key:<28}{_cell(summary.get(key)):>12} {unit}")
    return "\n".join(lines)
