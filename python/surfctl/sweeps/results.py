"""A sweep's results: one row per variant, the files in its directory, and the end-of-sweep report.

    DIR/sweep.json                 what the sweep is of (the scenario's text hash), checked on resume
    DIR/results.csv                one row per variant, in the sweep's order
    DIR/runs/<id>/row.json         the row (written last: a variant with a row.json is done)
    DIR/runs/<id>/summary.json     the run's summary, as `surfctl run` writes it
    DIR/runs/<id>/log.npz          the deterministic log (--keep-logs)

A row's columns: ``id``, one column per varied key (named by its dotted key), ``status``
("ran", "refused", "crashed"), ``passed``, ``error``, every scalar key of the summary
(``surfctl.run.summary.SUMMARY_KEYS`` less ``claims`` and ``body_model``, which are in
summary.json), ``claim.<name>`` with each claim's status, and ``variant_wall_time`` (s).
Floats are written at full precision (``repr``), so a row read back equals the run's summary
exactly. Columns measured by the clock (:data:`WALL_CLOCK_COLUMNS`) differ between two runs
of one variant; every other column is the same on any engine, worker count or machine.
"""
from __future__ import annotations

import csv
import json
import math
import os
from pathlib import Path
from typing import Any, Dict, Iterable, List, Optional, Sequence

from ..run.summary import SUMMARY_KEYS
from .variants import Variant

__all__ = ["STATUSES", "SUMMARY_COLUMNS", "WALL_CLOCK_COLUMNS", "columns", "make_row", "write_run_files",
           "done_rows", "write_csv", "read_csv", "format_report", "check_sweep_directory",
           "write_sweep_description"]

STATUSES = ("ran", "refused", "crashed")
#: The summary's keys that are one value each (claims, the per-move list and the per-link body model stay in
#: summary.json; each move's claim has its own column).
SUMMARY_COLUMNS = tuple(k for k in SUMMARY_KEYS if k not in ("claims", "body_model", "passed", "moves"))
#: Measurements of the machine, not of the run.
WALL_CLOCK_COLUMNS = ("wall_time", "realtime_factor", "controller_step_us_median", "variant_wall_time")


def columns(varied_keys: Sequence[str], claim_names: Sequence[str]) -> List[str]:
    return (["id", *varied_keys, "status", "passed", "error", *SUMMARY_COLUMNS]
            + [f"claim.{name}" for name in claim_names] + ["variant_wall_time"])


def make_row(variant: Variant, result: Dict[str, Any]) -> Dict[str, Any]:
    """The row of a variant from its result (run_variant.run_variant, or a crash)."""
    row: Dict[str, Any] = {"id": variant.id}
    row.update({k: v for k, v in variant.varied})
    summary = result.get("summary") or {}
    row["status"] = result["status"]
    row["passed"] = bool(summary["passed"]) if summary else False
    row["error"] = result.get("error")
    for key in SUMMARY_COLUMNS:
        row[key] = summary.get(key)
    for claim in summary.get("claims", []):
        row[f"claim.{claim['name']}"] = claim["status"]
    row["variant_wall_time"] = result.get("variant_wall_time")
    return row


def _atomic_write(path: Path, text: str) -> None:
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(text, encoding="utf-8")
    os.replace(tmp, path)


def write_run_files(out: Path, row: Dict[str, Any], result: Dict[str, Any]) -> None:
    """runs/<id>/: summary.json (a run), log.npz (when kept), then row.json, which marks the variant done."""
    d = out / "runs" / row["id"]
    d.mkdir(parents=True, exist_ok=True)
    if result.get("summary") is not None:
        _atomic_write(d / "summary.json", json.dumps(result["summary"], indent=2) + "\n")
    if result.get("log_npz") is not None:
        (d / "log.npz").write_bytes(result["log_npz"])
    _atomic_write(d / "row.json", json.dumps(row, indent=2) + "\n")


def done_rows(out: Path) -> Dict[str, Dict[str, Any]]:
    """The rows of the variants already done in `out`, by id. A crash is not done: a resume runs it again
    (a process can die for reasons outside the variant, such as the machine running out of memory)."""
    rows: Dict[str, Dict[str, Any]] = {}
    for path in sorted((out / "runs").glob("*/row.json")):
        try:
            row = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, ValueError):
            continue  # a row being written when the sweep was stopped: run the variant again
        if row.get("status") in ("ran", "refused"):
            rows[row["id"]] = row
    return rows


def check_sweep_directory(out: Path, description: Dict[str, Any]) -> None:
    """A ValueError when DIR/sweep.json is of a sweep of another scenario text (reads only: nothing is written)."""
    path = out / "sweep.json"
    if path.is_file():
        try:
            old = json.loads(path.read_text(encoding="utf-8"))
        except ValueError:
            raise ValueError(f"{out}/sweep.json is not a sweep's description (not JSON): give a new --out, or "
                             "remove it") from None
        if old.get("scenario_sha256") != description["scenario_sha256"]:
            raise ValueError(f"{out} holds a sweep of another scenario ({old.get('scenario')!r}, text "
                             f"sha256 {str(old.get('scenario_sha256'))[:12]}...): give a new --out, or remove it")


def write_sweep_description(out: Path, description: Dict[str, Any]) -> None:
    """DIR/sweep.json: what the sweep is of, which a resume checks (:func:`check_sweep_directory`)."""
    out.mkdir(parents=True, exist_ok=True)
    _atomic_write(out / "sweep.json", json.dumps(description, indent=2) + "\n")


def _cell(value: Any) -> str:
    if value is None:
        return ""
    if isinstance(value, float):
        return repr(value) if math.isfinite(value) else ""
    if isinstance(value, (list, dict)):
        return json.dumps(value)
    return str(value)


def write_csv(path: Path, rows: Iterable[Dict[str, Any]], cols: Sequence[str]) -> None:
    tmp = path.with_name(path.name + ".tmp")
    with open(tmp, "w", newline="", encoding="utf-8") as fh:
        w = csv.writer(fh)
        w.writerow(cols)
        for row in rows:
            w.writerow([_cell(row.get(c)) for c in cols])
    os.replace(tmp, path)


def read_csv(path: Path):
    """results.csv as a pandas DataFrame, floats read back exactly."""
    import pandas as pd

    # pandas < 3 parses floats fast but inexactly unless told; pandas 3 is exact and deprecates the option.
    exact = {"float_precision": "round_trip"} if int(pd.__version__.split(".")[0]) < 3 else {}
    return pd.read_csv(path, keep_default_na=False, na_values=[""], **exact)


def _claim_value(row: Dict[str, Any], name: str) -> Optional[float]:
    v = row.get(name)
    return float(v) if isinstance(v, (int, float)) and not isinstance(v, bool) else None


def format_report(rows: Sequence[Dict[str, Any]], claim_names: Sequence[str]) -> str:
    """Pass rate, refusals and crashes; then each claim: how many runs failed it, its range, a failing variant."""
    n = len(rows)
    ran = [r for r in rows if r["status"] == "ran"]
    passed = sum(1 for r in ran if r["passed"])
    refused = sum(1 for r in rows if r["status"] == "refused")
    crashed = sum(1 for r in rows if r["status"] == "crashed")
    lines = [f"{n} variants: {len(ran)} ran, {refused} refused, {crashed} crashed; "
             f"{passed}/{len(ran)} runs passed" + (f" ({100.0 * passed / len(ran):.0f} %)" if ran else "")]
    table = [("claim", "failed", "min", "max", "e.g. variant")]
    stats = []
    for name in claim_names:
        statuses = [r.get(f"claim.{name}") for r in ran]
        failing = [r for r in ran if r.get(f"claim.{name}") == "fail"]
        applicable = sum(1 for s in statuses if s in ("pass", "fail"))
        values = [v for v in (_claim_value(r, name) for r in ran) if v is not None]
        stats.append((len(failing), name, applicable, values, failing[0]["id"] if failing else "-"))
    stats.sort(key=lambda s: -s[0])  # the worst claims first; stable, so ties keep the summary's order
    for n_fail, name, applicable, values, example in stats:
        if not applicable:
            continue
        lo = f"{min(values):.4g}" if values else "-"
        hi = f"{max(values):.4g}" if values else "-"
        table.append((name, f"{n_fail}/{applicable}", lo, hi, example))
    if len(table) > 1:
        w = [max(len(r[i]) for r in table) for i in range(5)]
        lines.append("")
        lines += ["  ".join(r[i].ljust(w[i]) for i in range(5)).rstrip() for r in table]
        lines.insert(3, "  ".join("-" * w[i] for i in range(5)))
    for r in rows:
        if r["status"] == "crashed":
            lines.append(f"crashed {r['id']}: {r['error']}")
    errors = sorted({r["error"] for r in rows if r["status"] == "refused"})
    for e in errors[:5]:
        lines.append(f"refused: {e}")
    if len(errors) > 5:
        lines.append(f"... and {len(errors) - 5} other refusals (results.csv, column error)")
    return "\n".join(lines)
