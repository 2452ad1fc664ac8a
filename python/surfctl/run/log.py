"""The log of a run: one row per logged control step, its fields, and its files (npz, csv).

:data:`LOG_FIELDS` declares every array of a log, in the order of its files: name, shape
("scalar", "joints" or "xyz"), unit and meaning; the fields read from the C++ buffers
(``source`` "core") come from the C++ core's own table (``_core.log_fields()``, declared
once in cpp/include/surfctl/simulation/log_fields.hpp), the others are derived here.
Everything that lists the log's fields (:class:`surfctl.Simulation`'s log, the csv
columns, the docs) goes through this table.
"""
from __future__ import annotations

import io
import json
import math
import zipfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Dict, List, Union

import numpy as np

from .. import _core
from ..native.enums import TaskPhase, phase_name

__all__ = ["Log", "LogField", "LOG_FIELDS", "CORE_FIELDS", "WALL_CLOCK_FIELDS", "log_arrays", "to_jsonable",
           "log_file"]


@dataclass(frozen=True)
class LogField:
    name: str
    shape: str          #: "scalar" (steps), "joints" (steps × dof) or "xyz" (steps × 3)
    unit: str
    meaning: str
    source: str = "core"  #: "core": a C++ log buffer; "derived": computed from the others


_SHAPES = {1: "scalar", 3: "xyz", "dof": "joints"}
#: Fields computed here from the C++ buffers, each placed after the core field it follows.
_DERIVED = {
    "time": LogField("step", "scalar", "", "control step index of the row", "derived"),
    "controller_us": LogField("saturated", "joints", "", "saturated_mask as booleans", "derived"),
}


def _log_fields():
    fields = []
    for f in _core.log_fields():  # the C++ table (simulation/log_fields.hpp): the one declaration
        fields.append(LogField(f["name"], _SHAPES[f["width"]], f["unit"], f["doc"]))
        if f["name"] in _DERIVED:
            fields.append(_DERIVED[f["name"]])
    return tuple(fields)


LOG_FIELDS = _log_fields()
#: The fields read from the C++ buffers, in file order.
CORE_FIELDS = tuple(f.name for f in LOG_FIELDS if f.source == "core")
#: Measurements of the machine, not of the run: kept out of the deterministic log file.
WALL_CLOCK_FIELDS = ("controller_us",)
_WALL_CLOCK_META = ("wall_time", "setup_time")
_XYZ_FIELDS = tuple(f.name for f in LOG_FIELDS if f.shape == "xyz")


def log_arrays(core: Dict[str, np.ndarray], dof: int, log_every: int) -> Dict[str, np.ndarray]:
    """The arrays of a log in LOG_FIELDS order: the C++ buffers (`core`, by name) and the derived fields."""
    mask = core["saturated_mask"].astype(np.int64)
    derived = {
        "step": np.arange(len(core["time"]), dtype=np.int64) * log_every,
        "saturated": ((mask[:, None] >> np.arange(dof)[None, :]) & 1).astype(bool),
    }
    return {f.name: (core if f.source == "core" else derived)[f.name] for f in LOG_FIELDS}


class Log:
    """The log of a run: numpy arrays with one row per logged control step, plus metadata.

    The arrays are attributes (``log.q``), listed with their units in :data:`LOG_FIELDS`.
    q, qd, tool, force, normal_force, penetration and the clearance and limit columns are
    the plant's truth, also under sensor faults. With ``simulation.log_every = n`` a row is
    every n-th step (``step`` holds the step index).

    Metadata (attribute ``meta``): period, dof, pair_names, velocity_limits,
    position_lower/upper, events (list of dicts), contact_step, mode_switch_step,
    finished, stopped, stop_reason, wall_time, desired_force, delta, eps_d, scenario_spec (the
    resolved scenario, :meth:`surfctl.Scenario.from_dict` rebuilds it).
    """

    def __init__(self, arrays: Dict[str, np.ndarray], meta: Dict[str, Any]):
        self.arrays = arrays
        self.meta = meta

    def __getattr__(self, name: str):
        arrays = self.__dict__.get("arrays", {})
        if name in arrays:
            return arrays[name]
        meta = self.__dict__.get("meta", {})
        if name in meta:
            return meta[name]
        raise AttributeError(f"Log has no field {name!r}; arrays: {', '.join(arrays)}")

    def __len__(self) -> int:
        return int(self.arrays["time"].shape[0])

    @property
    def fields(self) -> List[str]:
        return list(self.arrays)

    def pair_name(self, index: int) -> str:
        """Name of clearance pair `index` (as in min_clearance_pair); '' for -1."""
        names = self.meta.get("pair_names", [])
        return names[index] if 0 <= index < len(names) else ""

    def phase_mask(self, phase: Union[int, str]) -> np.ndarray:
        """Rows of a phase, given as a TaskPhase (or its value) or by name ("track")."""
        if isinstance(phase, str):
            try:
                phase = TaskPhase[phase.upper()]
            except KeyError:
                names = ", ".join(phase_name(p) for p in TaskPhase)
                raise ValueError(f"no phase {phase!r}; the phases: {names}") from None
        return self.arrays["phase"] == int(phase)

    def copy(self) -> "Log":
        """A log whose arrays are independent (writable) copies."""
        return Log({k: np.array(v, copy=True) for k, v in self.arrays.items()}, json.loads(json.dumps(self.meta)))

    # ------------------------------------------------------------------ files
    def to_npz(self, path: Union[str, Path], include_timing: bool = False) -> None:
        """Every array, plus the metadata as JSON (key ``meta_json``).

        Wall-clock measurements (the array ``controller_us`` and ``meta['wall_time']``) are
        left out unless ``include_timing``: the file then depends on the inputs only, and
        two runs of one scenario write bit-identical files (the zip entries carry a fixed
        date instead of the time of writing).
        """
        arrays = {k: v for k, v in self.arrays.items() if include_timing or k not in WALL_CLOCK_FIELDS}
        meta = {k: v for k, v in self.meta.items() if include_timing or k not in _WALL_CLOCK_META}
        arrays["meta_json"] = np.array(json.dumps(to_jsonable(meta), sort_keys=True))
        with zipfile.ZipFile(str(path), "w", compression=zipfile.ZIP_DEFLATED) as zf:
            for name, value in arrays.items():
                info = zipfile.ZipInfo(name + ".npy", date_time=(1980, 1, 1, 0, 0, 0))
                info.compress_type = zipfile.ZIP_DEFLATED
                buffer = io.BytesIO()
                np.lib.format.write_array(buffer, np.asarray(value), allow_pickle=False)
                zf.writestr(info, buffer.getvalue())

    @classmethod
    def from_npz(cls, path: Union[str, Path]) -> "Log":
        with np.load(str(path), allow_pickle=False) as data:
            arrays = {k: data[k] for k in data.files if k != "meta_json"}
            meta = json.loads(str(data["meta_json"])) if "meta_json" in data.files else {}
        return cls(arrays, meta)

    def csv_columns(self) -> List[str]:
        cols: List[str] = []
        for k, v in self.arrays.items():
            if k == "saturated":
                continue  # saturated_mask carries it
            if v.ndim == 1:
                cols.append(k)
            else:
                suffixes = ("x", "y", "z") if k in _XYZ_FIELDS else [str(i + 1) for i in range(v.shape[1])]
                cols.extend(f"{k}_{s}" for s in suffixes)
        return cols

    def to_csv(self, path: Union[str, Path]) -> None:
        """One row per step; vector fields as columns q_1..q_n, tool_x.. (floats at full precision)."""
        blocks, fmts = [], []
        for k, v in self.arrays.items():
            if k == "saturated":
                continue
            v2 = v.reshape(len(v), -1)
            blocks.append(v2.astype(np.float64))
            fmts.extend(["%d" if np.issubdtype(v.dtype, np.integer) else "%.17g"] * v2.shape[1])
        table = np.hstack(blocks) if blocks else np.zeros((0, 0))
        np.savetxt(str(path), table, delimiter=",", header=",".join(self.csv_columns()), comments="", fmt=fmts)

    @staticmethod
    def read_csv(path: Union[str, Path]) -> Dict[str, np.ndarray]:
        """The columns of a CSV written by to_csv, by name."""
        with open(path, encoding="utf-8") as fh:
            header = fh.readline().strip().split(",")
        data = np.loadtxt(str(path), delimiter=",", skiprows=1, ndmin=2)
        return {name: data[:, i] for i, name in enumerate(header)}


def to_jsonable(obj: Any) -> Any:
    if isinstance(obj, dict):
        return {str(k): to_jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [to_jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return to_jsonable(obj.tolist())
    if isinstance(obj, (np.integer,)):
        return int(obj)
    if isinstance(obj, (float, np.floating)):
        v = float(obj)
        return v if math.isfinite(v) else None
    return obj


#: What a file that is not a log.npz is, by its suffix, and what to give instead.
_NOT_A_LOG = {
    ".csv": "a CSV table (log.csv holds the numbers but not the scenario)",
    ".toml": "a scenario file (run it first: surfctl run SCENARIO --out DIR, then replay DIR)",
    ".json": "a JSON file (summary.json and scenario.json hold no log)",
    ".html": "an HTML page (a replay already)",
}


def log_file(path: Union[str, Path]) -> Path:
    """The log.npz that `path` names: the file itself, or a run's folder that holds one.

    A log.npz is recognized by its content (a zip of arrays with the ``meta_json`` entry that
    :meth:`Log.to_npz` writes), so that a CSV, a scenario or another ``.npz`` is refused by a
    ValueError naming the path and what it is, before numpy is asked to read it.
    """
    p = Path(path)
    if p.is_dir():
        if not (p / "log.npz").is_file():
            raise ValueError(f"{str(p)!r}: a directory without a log.npz; expected a run's output directory "
                             "(surfctl run --out DIR) or a log.npz file")
        p = p / "log.npz"
    elif not p.exists():
        raise FileNotFoundError(f"{str(p)!r}: no such file or directory; expected a log.npz or a run's directory")
    what = _NOT_A_LOG.get(p.suffix.lower())
    if what:
        raise ValueError(f"{str(p)!r}: {what}, not a log.npz; expected a log.npz or a run's directory")
    try:
        with zipfile.ZipFile(str(p)) as zf:
            names = set(zf.namelist())
    except zipfile.BadZipFile:
        raise ValueError(f"{str(p)!r}: not a log.npz (not an .npz archive); expected a log.npz written by surfctl "
                         "run, or a run's directory") from None
    except OSError as exc:
        raise ValueError(f"{str(p)!r}: cannot be read ({exc.strerror or exc})") from None
    if "meta_json.npy" not in names:
        raise ValueError(f"{str(p)!r}: an .npz archive but not a surfctl log (it has no meta_json); expected a "
                         "log.npz written by surfctl run, or a run's directory")
    return p

