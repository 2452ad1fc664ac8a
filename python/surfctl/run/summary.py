"""The summary of a run against the paper's claims (issue "The 400 Hz backstepping controller ...").

    summary = summarize(log, scenario)     # a dict, SI units
    print(format_summary(summary))         # the claims table

Keys (exactly): max_joint_velocity_ratio, min_joint_limit_margin, min_obstacle_clearance,
min_region_clearance, collisions, contact_step, stabilize_final_position_error,
stabilize_force_mean, stabilize_force_error_rms, force_settling_time, track_error_initial,
track_error_max_second_half, track_force_mean, track_force_error_rms, track_path_coverage, sim_time, wall_time,
realtime_factor, controller_step_us_median, passed, claims, body_model_complete, body_model.

The body model (docs/geometry.md): ``body_model`` is the per-link report the run was built
with (None for a log that does not carry one), ``body_model_complete`` whether every link
with mass or collision geometry has spheres. A run with holes (robot.allow_missing_collision)
never passes: its clearance and collision claims cover only the modelled links, so they get
the status "fail" with the note "not checked: body model incomplete", and ``passed`` is false,
whatever the modelled parts did.

Each claim has a "status": "pass", "fail" or "n/a" ("passed" is True for "pass" only). A claim
about something the scenario does not have is "n/a" with the value None: both tracking claims
without a path, min_obstacle_clearance without obstacles, min_region_clearance without regions.
A claim that applies but whose phase the run did not complete (stopped early, cut by
max_duration) has the value None and fails: it was asked for and not reached. The run
"passed" when every applicable claim passes. summarize never raises on a short log.

track_path_coverage: the largest fraction of the path's length (on g') that the Track
reference reached (the log's path_progress over the Track rows), 0..1; None without a path or
when Track was never reached. The tracking errors compare the tool point with the log's
`target`, the path's own point on g' at u(t) (not FK of q_d), so a reference that fell behind
the path cannot pass them.
"""
from __future__ import annotations

import math
from typing import Any, Dict, List, Optional

import numpy as np

from .. import _format
from ..native.enums import PlantEventType, TaskPhase
from ..scenario.spec import Scenario

__all__ = ["summarize", "format_summary", "SUMMARY_KEYS", "CLAIM_STATUSES"]

#: The three states of a claim, as written in summary.json and the claims table.
CLAIM_STATUSES = ("pass", "fail", "n/a")

SUMMARY_KEYS = (
    "max_joint_velocity_ratio", "min_joint_limit_margin", "min_obstacle_clearance", "min_region_clearance",
    "collisions", "contact_step", "stabilize_final_position_error", "stabilize_force_mean",
    "stabilize_force_error_rms", "force_settling_time", "track_error_initial", "track_error_max_second_half",
    "track_force_mean", "track_force_error_rms", "track_path_coverage", "sim_time", "wall_time", "realtime_factor",
    "controller_step_us_median", "passed", "claims", "body_model_complete", "body_model",
)
#: The claims that the robot's geometry decides: meaningless for links without spheres.
BODY_CLAIMS = ("min_obstacle_clearance", "min_region_clearance", "collisions")
BODY_MODEL_NA = "not checked: body model incomplete"

#: Overlapping covering spheres of nearby links (self contact) are reported by the
#: simulation once and are not fatal: not a collision with the world.
_SELF_CONTACT = PlantEventType.LINK_LINK_COLLISION
#: The window of the stabilization force statistics: its last second.
STABILIZE_FORCE_WINDOW = 1.0
#: The band of the force settling time, a fraction of F_d.
SETTLING_BAND = 0.05


def _f(x) -> Optional[float]:
    """A plain float, or None for a missing value. ±inf stays (JSON writers map it to null)."""
    if x is None:
        return None
    v = float(x)
    return None if math.isnan(v) else v


def _finite_min(a: np.ndarray) -> Optional[float]:
    return _f(np.min(a)) if a.size else None


def _phase_completed(phase: np.ndarray, which: int) -> bool:
    """A phase counts as complete when a later phase was logged after it."""
    idx = np.flatnonzero(phase == which)
    if idx.size == 0:
        return False
    return bool(np.any(phase[idx[-1] + 1:] > which))


def summarize(log, scenario: Scenario) -> Dict[str, Any]:
    """Summary of a run (a Log from Simulation.log or Log.from_npz) against the paper's claims."""
    meta = log.meta
    F_d = float(scenario.task.desired_force)
    period = float(meta.get("period", scenario.plant.period))
    n = len(log)
    phase = np.asarray(log.phase)
    t = np.asarray(log.time)
    out: Dict[str, Any] = {k: None for k in SUMMARY_KEYS}
    has_path = scenario.task.path.type != "none"
    has_obstacles = len(scenario.obstacles) > 0
    has_regions = len(scenario.regions) > 0

    # ---- limits and clearances over the whole run
    if n:
        # At the physics rate: the plant's state after every sub-step (and every unlogged period).
        out["max_joint_velocity_ratio"] = _f(np.max(log.max_substep_velocity_ratio))
        out["min_joint_limit_margin"] = _finite_min(np.asarray(log.min_joint_limit_margin))
        if has_obstacles:
            out["min_obstacle_clearance"] = _finite_min(np.asarray(log.min_obstacle_clearance))
        if has_regions:
            out["min_region_clearance"] = _finite_min(np.asarray(log.min_region_clearance))
    events = meta.get("events", []) or []
    out["collisions"] = int(sum(1 for e in events if e.get("type") == "collision" and e.get("index") != _SELF_CONTACT))
    cs = meta.get("contact_step")
    out["contact_step"] = None if cs is None or cs < 0 else int(cs)

    tool = np.asarray(log.tool).reshape(n, 3) if n else np.zeros((0, 3))
    target = np.asarray(log.target).reshape(n, 3) if n else np.zeros((0, 3))
    normal_force = np.asarray(log.normal_force)

    # ---- stabilization: position error at its end, force over its last second
    if _phase_completed(phase, TaskPhase.STABILIZE):
        idx = np.flatnonzero(phase == TaskPhase.STABILIZE)
        last = idx[-1]
        out["stabilize_final_position_error"] = _f(np.linalg.norm(tool[last] - target[last]))
        window = idx[t[idx] >= t[last] - STABILIZE_FORCE_WINDOW + 0.5 * period]
        f = normal_force[window]
        out["stabilize_force_mean"] = _f(np.mean(f))
        out["stabilize_force_error_rms"] = _f(np.sqrt(np.mean((f - F_d) ** 2)))
        # From the first contact until the force stays within 5 % of F_d for the rest of Stabilize.
        outside = np.flatnonzero(np.abs(normal_force[idx] - F_d) > SETTLING_BAND * F_d)
        settled = 0 if outside.size == 0 else outside[-1] + 1
        if out["contact_step"] is not None and settled < idx.size:
            out["force_settling_time"] = _f(max(0.0, t[idx[settled]] - out["contact_step"] * period))

    # ---- coverage: over every Track row, finished or not
    track_rows = np.flatnonzero(phase == TaskPhase.TRACK)
    if has_path and track_rows.size:
        out["track_path_coverage"] = _f(np.max(np.asarray(log.path_progress)[track_rows]))

    # ---- tracking: tool vs the path's point on g' at u(t)
    if _phase_completed(phase, TaskPhase.TRACK):
        idx = np.flatnonzero(phase == TaskPhase.TRACK)
        err = np.linalg.norm(tool[idx] - target[idx], axis=1)
        out["track_error_initial"] = _f(err[0])
        t_track = t[idx]
        half = t_track >= t_track[0] + 0.5 * (t_track[-1] - t_track[0])
        out["track_error_max_second_half"] = _f(np.max(err[half]))
        f = normal_force[idx]
        out["track_force_mean"] = _f(np.mean(f))
        out["track_force_error_rms"] = _f(np.sqrt(np.mean((f - F_d) ** 2)))

    # ---- timing
    sim_time = float(t[-1]) + period if n else 0.0  # rows may be every log_every-th step
    wall = float(meta.get("wall_time", 0.0) or 0.0)
    out["sim_time"] = _f(sim_time)
    out["wall_time"] = _f(wall)
    out["realtime_factor"] = _f(sim_time / wall) if wall > 0 else None
    out["controller_step_us_median"] = _f(np.median(log.controller_us)) if n else None

    # ---- the paper's claims
    def claim(name: str, threshold: str, value, ok, applies: bool = True) -> Dict[str, Any]:
        if not applies:
            status = "n/a"
            value = None
        else:
            status = "pass" if value is not None and ok(value) else "fail"
        return {"name": name, "threshold": threshold, "value": value, "status": status, "passed": status == "pass"}

    claims: List[Dict[str, Any]] = [
        claim("max_joint_velocity_ratio", "<= 1.0", out["max_joint_velocity_ratio"], lambda v: v <= 1.0),
        claim("min_joint_limit_margin", "> 0 rad", out["min_joint_limit_margin"], lambda v: v > 0.0),
        claim("min_obstacle_clearance", "> 0 m", out["min_obstacle_clearance"], lambda v: v > 0.0, has_obstacles),
        claim("min_region_clearance", "> 0 m", out["min_region_clearance"], lambda v: v > 0.0, has_regions),
        claim("collisions", "= 0", out["collisions"] if n else None, lambda v: v == 0),
        claim("contact_step", "present", out["contact_step"], lambda v: v >= 0),
        claim("stabilize_final_position_error", "<= 0.002 m", out["stabilize_final_position_error"],
              lambda v: v <= 0.002),
        claim("stabilize_force_mean", f"{_format.number(F_d)} N +- 5 %", out["stabilize_force_mean"],
              lambda v: abs(v - F_d) <= 0.05 * F_d),
        claim("track_error_max_second_half", "<= 0.01 m", out["track_error_max_second_half"], lambda v: v <= 0.01,
              has_path),
        claim("track_force_mean", f"{_format.number(F_d)} N +- 10 %", out["track_force_mean"],
              lambda v: abs(v - F_d) <= 0.10 * F_d, has_path),
    ]
    body = meta.get("body_model")
    out["body_model"] = body
    out["body_model_complete"] = None if body is None else bool(body["complete"])
    if body is not None and not body["complete"]:
        for c in claims:
            if c["name"] in BODY_CLAIMS:
                c["passed"] = False
                c["status"] = "fail"
                c["note"] = BODY_MODEL_NA
    out["claims"] = claims
    out["passed"] = all(c["status"] != "fail" for c in claims) and out["body_model_complete"] is not False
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
        rows.append((c["name"], c["threshold"], _cell(c["value"]),
                     c["note"] if c.get("note") else word[c["status"]]))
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
    units = {"stabilize_force_error_rms": "N", "force_settling_time": "s", "track_error_initial": "m",
             "track_force_error_rms": "N",
             "track_path_coverage": "", "sim_time": "s", "wall_time": "s", "realtime_factor": "x",
             "controller_step_us_median": "us"}
    for key, unit in units.items():
        lines.append(f"{key:<28}{_cell(summary.get(key)):>12} {unit}")
    return "\n".join(lines)
