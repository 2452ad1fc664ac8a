"""Sweeps: many variants of one scenario, run in parallel, read as one table (docs/sweeps.md).

    df = surfctl.sweep("paper", vary={"task.desired_force": [2, 3], "surface.stiffness": [100, 150]},
                       overrides={"simulation.max_duration": 4.0}, workers=2, out="sweep-force")

or ``surfctl sweep paper --vary task.desired_force=2,3 --vary surface.stiffness=100,150 --workers 2``.
Each variant is the scenario with overrides (:mod:`surfctl.scenario.overrides`), run as ``surfctl run``
runs it (:mod:`surfctl.sweeps.run_variant`), on local processes or a Dask cluster
(:mod:`surfctl.sweeps.engines`); rows and files are :mod:`surfctl.sweeps.results`. A sweep
keeps going past refused and crashed variants, and resumes: the same command with the same
`out` runs only the variants that have no row yet.

pandas is needed (the table is a DataFrame), and dask + distributed for ``engine="dask"``:
``pip install "surfctl[sweep]"``; without them single runs work as before and a sweep says
what to install.
"""
from __future__ import annotations

import hashlib
import importlib
import sys
import time as _time
from pathlib import Path
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

from ..scenario.loading import parse_scenario, scenario_path
from ..run.progress import ProgressBar
from .engines import ENGINES, run_dask, run_local
from .plot import plot_sweep
from .results import (
    check_sweep_directory, columns, done_rows, format_report, make_row, write_csv, write_run_files,
)
from .variants import Variant, make_variants

__all__ = ["sweep", "SweepDependencyError", "require_dependencies", "SWEEP_EXTRA"]

#: What `pip install "surfctl[sweep]"` brings: the modules a sweep imports, by engine.
SWEEP_EXTRA = {"local": ("pandas",), "dask": ("pandas", "dask", "distributed")}
#: How often results.csv is rewritten while a sweep runs (s); it is written once more at the end.
_CSV_EVERY = 5.0


class SweepDependencyError(ImportError):
    """A package a sweep needs is not installed; the message says what to install."""


def require_dependencies(engine: str) -> None:
    missing = []
    for name in SWEEP_EXTRA[engine]:
        try:
            importlib.import_module(name)
        except ImportError:
            missing.append(name)
    if missing:
        raise SweepDependencyError(
            f"surfctl sweep (engine {engine!r}) needs {', '.join(missing)}, which "
            f"{'is' if len(missing) == 1 else 'are'} not installed: pip install \"surfctl[sweep]\" "
            f"(pandas, dask, distributed). Single runs (surfctl run) do not need them.")


def _scenario_text(scenario: Union[str, Path]) -> Dict[str, Optional[str]]:
    p = scenario_path(scenario)
    return {"text": p.read_text(encoding="utf-8"), "source": str(p), "name": p.stem, "base_dir": str(p.parent)}


def _as_pairs(mapping: Union[Mapping[str, Any], Sequence[Tuple[str, Any]], None]) -> List[Tuple[str, Any]]:
    if mapping is None:
        return []
    if isinstance(mapping, Mapping):
        return list(mapping.items())
    return [tuple(p) for p in mapping]  # type: ignore[misc]


def _claim_names(rows: Sequence[Dict[str, Any]]) -> List[str]:
    names: List[str] = []
    for r in rows:
        for k in r:
            if k.startswith("claim.") and k[6:] not in names:
                names.append(k[6:])
    return names


def sweep(scenario: Union[str, Path] = "paper", *, vary=None, sample=None, samples: int = 0, seed: int = 0,
          overrides=None, workers: int = 1, engine: str = "local", scheduler: Optional[str] = None,
          out: Union[str, Path, None] = None, keep_logs: bool = False, progress: bool = True,
          plot: bool = True, report: bool = True, _kill: Optional[Tuple[str, int]] = None):
    """Run a sweep and return its table as a pandas DataFrame (one row per variant, the sweep's order).

    vary: {key: [values]} (a grid); sample: {key: (lo, hi)} with `samples` draws from `seed`;
    overrides: {key: value} for every variant; workers, engine ("local" or "dask") and
    scheduler (a Dask scheduler address; None: a LocalCluster) say where the runs go; out:
    the directory (default ./surfctl-sweep-<scenario name>). `progress` shows a bar on stderr,
    `report` prints the pass-rate table at the end, `plot` writes out/sweep.png.
    `_kill=(variant id, step)` makes that variant's worker process kill itself mid-run (tests).
    Raises ValueError for a malformed sweep (keys given twice, bad bounds, another scenario in
    `out`), SweepDependencyError when pandas or dask is missing; a variant never raises.
    """
    if engine not in ENGINES:
        raise ValueError(f"engine: got {engine!r}, expected one of {', '.join(ENGINES)}")
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise ValueError(f"workers: got {workers!r}, expected an integer >= 1")
    if scheduler and engine != "dask":
        raise ValueError("scheduler: a Dask scheduler address needs engine 'dask'")
    require_dependencies(engine)
    import pandas as pd

    text = _scenario_text(scenario)
    # The scenario with the fixed overrides must load: if it does not, no variant would (exit 2, not N rows).
    parse_scenario(text["text"], source=text["source"], name=text["name"], base_dir=Path(text["base_dir"]),
                   overrides=_as_pairs(overrides))
    sample_pairs = [(k, lo, hi) for k, (lo, hi) in _as_pairs(sample)]
    variants = make_variants(fixed=_as_pairs(overrides), vary=_as_pairs(vary), sample=sample_pairs,
                             samples=samples, seed=seed)
    varied_keys = [k for k, _ in _as_pairs(vary)] + [k for k, _, _ in sample_pairs]
    out_dir = Path(out) if out is not None else Path(f"surfctl-sweep-{text['name']}")
    check_sweep_directory(out_dir, {
        "scenario": text["source"], "scenario_sha256": hashlib.sha256(text["text"].encode()).hexdigest(),
        "overrides": _as_pairs(overrides), "vary": _as_pairs(vary), "sample": sample_pairs, "samples": samples,
        "seed": seed})

    done = done_rows(out_dir)
    rows: Dict[str, Dict[str, Any]] = {v.id: done[v.id] for v in variants if v.id in done}
    todo = [v for v in variants if v.id not in rows]
    bar = ProgressBar(unit="run", delay=0.0) if progress else None
    if progress:
        print(f"sweep of {text['name']!r}: {len(variants)} variants ({len(rows)} done already, {len(todo)} to "
              f"run) on {engine} with {workers} worker(s)" + (f" at {scheduler}" if scheduler else "")
              + f"; results in {out_dir}/", file=sys.stderr, flush=True)

    def write_table() -> None:
        ordered = [rows[v.id] for v in variants if v.id in rows]
        write_csv(out_dir / "results.csv", ordered, columns(varied_keys, _claim_names(ordered)))

    counts = {"finished": 0, "refused": 0, "crashed": 0}
    last_csv = [_time.perf_counter()]

    def on_result(variant: Variant, result: Dict[str, Any]) -> None:
        row = make_row(variant, result)
        write_run_files(out_dir, row, result)
        rows[variant.id] = row
        counts["finished"] += 1
        if row["status"] in counts:
            counts[row["status"]] += 1
        if bar is not None:
            bar.note = ", ".join(f"{counts[k]} {k}" for k in ("refused", "crashed") if counts[k])
            bar(counts["finished"], len(todo))
        if _time.perf_counter() - last_csv[0] >= _CSV_EVERY:
            write_table()
            last_csv[0] = _time.perf_counter()

    tasks = [(v, {"scenario": text, "overrides": list(v.overrides), "keep_log": keep_logs,
                  "kill_at_step": _kill[1] if _kill is not None and _kill[0] == v.id else None}) for v in todo]
    if bar is not None and todo:
        bar(0, len(todo))
    try:
        if engine == "local":
            run_local(tasks, workers, on_result)
        else:
            run_dask(tasks, workers, on_result, scheduler)
    finally:
        if bar is not None:
            bar.close(counts["finished"])
        write_table()

    ordered = [rows[v.id] for v in variants]
    claim_names = _claim_names(ordered)
    if report:
        print(format_report(ordered, claim_names), flush=True)
    if plot:
        png = plot_sweep(ordered, varied_keys, claim_names, out_dir / "sweep.png")
        if report:
            print(f"wrote {out_dir / 'results.csv'}, {png}, runs/<id>/summary.json", flush=True)
    cols = columns(varied_keys, claim_names)
    return pd.DataFrame([[r.get(c) for c in cols] for r in ordered], columns=cols)
