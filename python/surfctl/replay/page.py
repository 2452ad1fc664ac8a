"""An animated 3-D replay of a run: one self-contained HTML file (docs/replay.md).

    surfctl.replay.page.write_replay("replay.html", log, sim.model, sim.scene, sim.belt)   # after a run
    surfctl.replay.page.write_replay_from_log("out/log.npz", "replay.html")               # from a saved log

The page inlines three.js (vendored in surfctl/data/replay/, see third_party_notes.md), the
viewer script and the run's data as one JSON block, so it opens offline and fetches nothing.
Frames are the log's rows thinned to about ``rate_hz`` per second; every link's pose in each
frame is the C++ model's forward kinematics (``RobotModel.link_poses``), so the page does no
kinematics of its own. :func:`read_replay_data` reads the JSON block back.
"""
from __future__ import annotations

import json
import re
from pathlib import Path
from typing import Any, Dict, Optional, Sequence, Union

import numpy as np

from .. import _core
from ..scenario.build import build_belt, build_body_model, build_model, build_scene, build_surface, urdf_file
from ..native.enums import TaskPhase, phase_name
from ..errors import ScenarioError
from ..run.log import Log, log_file
from ..native.models import data_path
from .scene import scene_description
from ..scenario.spec import Scenario

__all__ = ["DEFAULT_RATE_HZ", "frame_rows", "replay_data", "render_html", "write_replay", "write_replay_from_log",
           "read_replay_data", "scenario_of_log"]

#: Frames per second of simulated time in a replay (the log has 400 rows per second).
DEFAULT_RATE_HZ = 50.0
FORMAT = "surfctl-replay/1"
_DATA_ID = "surfctl-replay-data"


def frame_rows(time: np.ndarray, rate_hz: float = DEFAULT_RATE_HZ) -> np.ndarray:
    """The log rows a replay shows: every k-th row so that frames come about 1/rate_hz apart, and the last."""
    if not (isinstance(rate_hz, (int, float)) and np.isfinite(rate_hz) and rate_hz > 0):
        raise ValueError(f"rate_hz: got {rate_hz!r}, expected a finite number > 0")
    n = len(time)
    if n == 0:
        raise ValueError("the log has no rows: nothing to replay")
    row_dt = float(time[1] - time[0]) if n > 1 else 1.0
    stride = max(1, int(round(1.0 / (rate_hz * row_dt)))) if row_dt > 0 else 1
    rows = np.arange(0, n, stride)
    return rows if rows[-1] == n - 1 else np.append(rows, n - 1)


def _quaternions(R: np.ndarray) -> np.ndarray:
    """(x, y, z, w) unit quaternions of rotation matrices R (... x 3 x 3), as three.js takes them."""
    m = R.reshape(-1, 3, 3)
    w = np.sqrt(np.maximum(0.0, 1.0 + m[:, 0, 0] + m[:, 1, 1] + m[:, 2, 2])) / 2
    x = np.sqrt(np.maximum(0.0, 1.0 + m[:, 0, 0] - m[:, 1, 1] - m[:, 2, 2])) / 2
    y = np.sqrt(np.maximum(0.0, 1.0 - m[:, 0, 0] + m[:, 1, 1] - m[:, 2, 2])) / 2
    z = np.sqrt(np.maximum(0.0, 1.0 - m[:, 0, 0] - m[:, 1, 1] + m[:, 2, 2])) / 2
    x = np.copysign(x, m[:, 2, 1] - m[:, 1, 2])
    y = np.copysign(y, m[:, 0, 2] - m[:, 2, 0])
    z = np.copysign(z, m[:, 1, 0] - m[:, 0, 1])
    q = np.stack([x, y, z, w], axis=-1)
    return (q / np.linalg.norm(q, axis=-1, keepdims=True)).reshape(R.shape[:-2] + (4,))


def _nice_scale(metres_per_newton: float) -> float:
    """The 1-2-5 number at or below the value: an arrow scale a person can read."""
    exponent = np.floor(np.log10(metres_per_newton))
    mantissa = metres_per_newton / 10 ** exponent
    return float(max(m for m in (1.0, 2.0, 5.0) if m <= mantissa) * 10 ** exponent)


def _round(a: Any, decimals: int) -> list:
    """Rounded numbers for JSON; a non-finite value (a force of a diverged step) becomes 0."""
    return np.round(np.nan_to_num(np.asarray(a, dtype=float), nan=0.0, posinf=0.0, neginf=0.0), decimals).tolist()


def replay_data(log: Log, model: _core.RobotModel, scene: _core.Scene, belt: Optional[_core.BeltZone] = None, *,
                title: str = "surfctl replay", urdf_path: Optional[str] = None,
                package_paths: Sequence[str] = (), rate_hz: float = DEFAULT_RATE_HZ) -> Dict[str, Any]:
    """Everything the page shows, as JSON-ready data: the scene, the frames and their overlay values."""
    q = np.asarray(log.q, dtype=float)
    if q.ndim != 2 or q.shape[1] != model.dof:
        raise ValueError(f"the log has {q.shape[-1] if q.ndim == 2 else '?'} joints per row, the robot {model.dof}")
    rows = frame_rows(np.asarray(log.time), rate_hz)
    notes = []
    finite = np.all(np.isfinite(q[rows]), axis=1)
    if not finite.all():  # a run stopped by a non-finite state: show it up to there
        notes.append(f"frames from t = {float(np.asarray(log.time)[rows[~finite][0]]):.3f} s on have non-finite "
                     "joint angles and are left out")
        rows = rows[: int(np.argmin(finite))]
        if len(rows) == 0:
            raise ValueError("the log's first row has non-finite joint angles: nothing to replay")
    poses = np.array([model.link_poses(q[r]) for r in rows])  # frames x links x 4 x 4
    links = np.concatenate([poses[:, :, :3, 3], _quaternions(poses[:, :, :3, :3])], axis=-1)
    F_d = float(log.meta.get("desired_force") or 0.0)
    target = np.asarray(log.target, dtype=float)
    track = np.asarray(log.phase) == int(TaskPhase.TRACK)
    # The reference path: the task-space target along Track (the lifted path), thinned like the frames.
    stride = int(rows[1] - rows[0]) if len(rows) > 1 else 1
    reference_rows = np.flatnonzero(track & np.all(np.isfinite(target), axis=1))[::stride]
    described = scene_description(model, scene, belt, urdf_path, force_scale=_nice_scale(0.1 / max(F_d, 0.1)),
                                  package_paths=package_paths)
    described["notes"] = notes + described["notes"]
    return {
        "format": FORMAT,
        "title": title,
        "scenario": log.meta.get("scenario", ""),
        "desired_force": F_d,
        "joint_names": list(log.meta.get("joint_names", [j.name for j in model.joints])),
        "link_names": list(model.link_names),
        "phase_names": {str(int(p)): phase_name(p) for p in TaskPhase},
        "scene": described,
        "reference": _round(target[reference_rows], 5),
        "frames": {
            "row": rows.tolist(),
            "time": _round(np.asarray(log.time)[rows], 6),
            "phase": np.asarray(log.phase)[rows].astype(int).tolist(),
            "mode": np.asarray(log.mode)[rows].astype(int).tolist(),
            "q": _round(q[rows], 7),
            "links": _round(links.reshape(len(rows), -1), 6),
            "tool": _round(np.asarray(log.tool)[rows], 6),
            "target": _round(target[rows], 6),
            "force": _round(np.asarray(log.force)[rows], 4),
            "normal_force": _round(np.asarray(log.normal_force)[rows], 4),
        },
    }


def _asset(name: str) -> str:
    return data_path(f"replay/{name}").read_text(encoding="utf-8")


def render_html(data: Dict[str, Any]) -> str:
    """The page: the template with three.js, the viewer and `data` inlined."""
    # "</" inside the JSON would end its <script> block; "<\/" is the same JSON string.
    payload = json.dumps(data, separators=(",", ":"), allow_nan=False).replace("</", "<\\/")
    title = str(data.get("title", "surfctl replay")).replace("&", "&amp;").replace("<", "&lt;")
    parts = {"TITLE": title, "DATA": payload, "THREE": _asset("three.min.js"), "VIEWER": _asset("viewer.js")}
    return re.sub(r"@(TITLE|DATA|THREE|VIEWER)@", lambda m: parts[m.group(1)], _asset("page.html"))


def write_replay(path: Union[str, Path], log: Log, model: _core.RobotModel, scene: _core.Scene,
                 belt: Optional[_core.BeltZone] = None, *, title: Optional[str] = None,
                 urdf_path: Optional[str] = None, package_paths: Sequence[str] = (),
                 rate_hz: float = DEFAULT_RATE_HZ) -> Path:
    """Write the replay of `log` to `path` (one HTML file); returns the path."""
    name = log.meta.get("scenario", "")
    data = replay_data(log, model, scene, belt, title=title or f"surfctl replay: {name}".rstrip(": "),
                       urdf_path=urdf_path, package_paths=package_paths, rate_hz=rate_hz)
    out = Path(path)
    out.write_text(render_html(data), encoding="utf-8")
    return out


def scenario_of_log(log: Log, log_path: Optional[Path] = None) -> Scenario:
    """The scenario a log was run with: its ``meta['scenario_spec']``, or scenario.json beside the log file."""
    spec = log.meta.get("scenario_spec")
    if spec is None and log_path is not None and (log_path.parent / "scenario.json").exists():
        spec = json.loads((log_path.parent / "scenario.json").read_text(encoding="utf-8"))
    if spec is None:
        raise ScenarioError("(log)", f"{log_path or 'the log'} carries no scenario (meta 'scenario_spec') and has no "
                            "scenario.json beside it: re-run the scenario to replay it")
    return Scenario.from_dict(spec)


def write_replay_from_log(log_path: Union[str, Path], out: Union[str, Path],
                          rate_hz: float = DEFAULT_RATE_HZ) -> Path:
    """The replay of a saved log (log.npz), its scene rebuilt from the scenario it carries."""
    log_path = log_file(log_path)
    log = Log.from_npz(log_path)
    s = scenario_of_log(log, log_path)
    model = build_model(s)
    surface = build_surface(s.surface)
    scene = build_scene(s, model, surface, build_body_model(s, model))
    return write_replay(out, log, model, scene, build_belt(s, surface), urdf_path=urdf_file(s),
                        package_paths=s.robot.package_paths, rate_hz=rate_hz)


def read_replay_data(html: str) -> Dict[str, Any]:
    """The JSON block of a replay page (what the viewer draws)."""
    m = re.search(rf'<script type="application/json" id="{_DATA_ID}">(.*?)</script>', html, re.S)
    if m is None:
        raise ValueError(f"not a surfctl replay page: no <script id={_DATA_ID!r}> block")
    return json.loads(m.group(1))
