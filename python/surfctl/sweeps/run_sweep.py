"""Sweeps: many variants of one scenario, run in parallel, read as one table (docs/sweeps.md).

    df = surfctl.sweep("paper", vary={"task.desired_force": [2, 3], "surface.stiffness": [100, 150]},
                       overrides={"simulation.max_duration": 4.0}, workers=2, out="sweep-force")

or ``surfctl sweep paper --vary task.desired_force=2,3 --vary surface.stiffness=100,150 --workers 2``.
`vary`, `sample` and `overrides` are mappings of dotted keys (or (key, value) pairs, as
:func:`surfctl.load_scenario` takes them).
Each variant is the scenario with overrides (:mod:`surfctl.scenario.overrides`), run as ``surfctl run``
runs it (:mod:`surfctl.sweeps.run_variant`), on local processes or a Dask cluster
(:mod:`surfctl.sweeps.engines`); rows and files are :mod:`surfctl.sweeps.results`. A sweep
keeps going past refused and crashed variants, and resumes: the same command with the same
`out` runs only the variants that have no row yet.

Before any run, :func:`plan_sweep` reads every variant as ``surfctl run --set`` reads one (the
scenario reader and the load checks of :func:`surfctl.load_scenario`): an unknown key, a value
of the wrong type or out of its field's range refuses the whole sweep with the reader's message,
naming the key and the variant, and nothing is written. "refused" rows are what only the
set-up (:class:`surfctl.Simulation`: the IK, the scene, the contact's resolution) refuses.

pandas is needed (the table is a DataFrame), and dask + distributed for ``engine="dask"``:
``pip install "surfctl[sweep]"``; without them single runs work as before and a sweep says
what to install.
"""
from __future__ import annotations

import hashlib
import importlib
import math
import sys
import time as _time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

from ..scenario.loading import parse_document, read_scenario_file, scenario_from_dict
from ..scenario.overrides import Overrides, as_overrides, override_text
from ..errors import ScenarioError
from ..run.progress import ProgressBar
from .engines import ENGINES, run_dask, run_local
from .plot import plot_sweep
from .results import (
    check_sweep_directory, columns, done_rows, format_report, make_row, write_csv, write_run_files,
    write_sweep_description,
)
from .variants import Variant, make_variants

__all__ = ["sweep", "plan_sweep", "run_plan", "SweepPlan", "SweepDependencyError", "require_dependencies",
           "SWEEP_EXTRA"]

#: What `pip install "surfctl[sweep]"` brings: the modules a sweep imports, by engine.
SWEEP_EXTRA = {"local": ("pandas",), "dask": ("pandas", "dask", "distributed")}
#: How often results.csv is rewritten while a sweep runs (s); it is written once more at the end.
_CSV_EVERY = 5.0
#: How many different refusals of the grid the error lists.
_REFUSALS_SHOWN = 3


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


def _claim_names(rows: Sequence[Dict[str, Any]]) -> List[str]:
    names: List[str] = []
    for r in rows:
        for k in r:
            if k.startswith("claim.") and k[6:] not in names:
                names.append(k[6:])
    return names


@dataclass
class SweepPlan:
    """A checked sweep, nothing run or written yet: what :func:`run_plan` runs."""

    text: Dict[str, Optional[str]]    #: the scenario as run_variant takes it (text, source, name, base_dir)
    variants: List[Variant]
    varied_keys: List[str]
    out_dir: Path
    description: Dict[str, Any]       #: DIR/sweep.json
    repeated: int                     #: grid points given twice (a value listed twice in a --vary): run once


def _refusal(variant: Variant, fixed: int, exc: ScenarioError, sampled: Sequence[str]) -> Tuple[str, str]:
    """(the varied values the reader's error is about — else all of them — with their option, the error)."""
    varied = variant.overrides[fixed:]
    named = [o for o in varied if exc.field == o[0] or exc.field.startswith(o[0] + ".")
             or exc.field.startswith(o[0] + "[") or o[0].startswith(exc.field + ".")]
    where = ", ".join(f"{'sample' if k in sampled else 'vary'} {override_text((k, v))}" for k, v in named or varied)
    message = str(exc)
    if exc.source and message.startswith(f"{exc.source}: "):
        message = message[len(exc.source) + 2:]
    return where, message


def _check_variants(document: Dict[str, Any], text: Dict[str, Optional[str]], variants: Sequence[Variant],
                    fixed: int, sampled: Sequence[str]) -> None:
    """Read every variant as load_scenario would; a ValueError listing the refusals when any is refused."""
    refusals: Dict[str, List[str]] = {}  # the reader's message -> the variants it refuses
    count = 0
    base_dir = Path(text["base_dir"]) if text["base_dir"] else None
    for v in variants:
        try:
            scenario_from_dict(document, source=text["source"], name=str(text["name"]), base_dir=base_dir,
                               overrides=list(v.overrides))
        except ScenarioError as exc:
            count += 1
            where, message = _refusal(v, fixed, exc, sampled)
            refusals.setdefault(message, []).append(where)
    if refusals:
        shown = [f"{wheres[0]}" + (f" (and {len(wheres) - 1} more variant(s))" if len(wheres) > 1 else "")
                 + f": {message}" for message, wheres in list(refusals.items())[:_REFUSALS_SHOWN]]
        more = f"; ... and {len(refusals) - _REFUSALS_SHOWN} other refusal(s)" if len(refusals) > _REFUSALS_SHOWN else ""
        raise ValueError(f"the sweep's grid is refused before any run ({count} of {len(variants)} variant(s) do not "
                         f"read): " + "; ".join(shown) + more)


def plan_sweep(scenario: Union[str, Path] = "paper", *, vary: Overrides = None, sample: Overrides = None,
               samples: int = 0, seed: int = 0, overrides: Overrides = None, workers: int = 1,
               engine: str = "local", scheduler: Optional[str] = None,
               out: Union[str, Path, None] = None) -> SweepPlan:
    """Check a sweep without running or writing anything: the arguments, the base scenario with the
    fixed overrides, every variant (the module's docstring) and the directory `out`.

    Raises ValueError (a ScenarioError for the base scenario) naming what is wrong,
    SweepDependencyError when pandas or dask is missing.
    """
    if engine not in ENGINES:
        raise ValueError(f"engine: got {engine!r}, expected one of {', '.join(ENGINES)}")
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise ValueError(f"workers: got {workers!r}, expected an integer >= 1")
    if isinstance(samples, bool) or not isinstance(samples, int) or samples < 0:
        raise ValueError(f"samples: got {samples!r}, expected an integer >= 0")
    if scheduler and engine != "dask":
        raise ValueError("scheduler: a Dask scheduler address needs engine 'dask'")
    require_dependencies(engine)

    path, scenario_text = read_scenario_file(scenario)
    text = {"text": scenario_text, "source": str(path), "name": path.stem, "base_dir": str(path.parent)}
    document = parse_document(scenario_text, str(path))
    fixed = as_overrides(overrides, "overrides")
    vary_pairs = as_overrides(vary, "vary")
    sample_pairs = [(k, *_bounds(k, b)) for k, b in as_overrides(sample, "sample")]
    # The scenario with the fixed overrides must load: if it does not, no variant would (exit 2, not N rows).
    scenario_from_dict(document, source=text["source"], name=path.stem, base_dir=path.parent, overrides=fixed)
    variants = make_variants(fixed=fixed, vary=vary_pairs, sample=sample_pairs, samples=samples, seed=seed)
    _check_variants(document, text, variants, len(fixed), [k for k, _, _ in sample_pairs])
    given = math.prod(len(values) for _, values in vary_pairs) * max(samples, 1)
    out_dir = Path(out) if out is not None else Path(f"surfctl-sweep-{path.stem}")
    if out_dir.exists() and not out_dir.is_dir():
        raise ValueError(f"out: {str(out_dir)!r} is an existing file; expected a directory")
    description = {
        "scenario": text["source"], "scenario_sha256": hashlib.sha256(scenario_text.encode()).hexdigest(),
        "overrides": fixed, "vary": vary_pairs, "sample": sample_pairs, "samples": samples, "seed": seed}
    check_sweep_directory(out_dir, description)
    return SweepPlan(text=text, variants=variants,
                     varied_keys=[k for k, _ in vary_pairs] + [k for k, _, _ in sample_pairs], out_dir=out_dir,
                     description=description, repeated=given - len(variants))


def _bounds(key: str, bounds: Any) -> Tuple[Any, Any]:
    try:
        lo, hi = bounds
    except (TypeError, ValueError):
        raise ValueError(f"sample {key}: got {bounds!r}, expected the bounds (LO, HI)") from None
    for b in (lo, hi):
        if isinstance(b, bool) or not isinstance(b, (int, float)) or not math.isfinite(b):
            raise ValueError(f"sample {key}: got the bound {b!r}, expected a finite number")
    if not lo <= hi:
        raise ValueError(f"sample {key}: got ({lo!r}, {hi!r}), expected LO <= HI")
    return lo, hi


def _engine_text(engine: str, workers: int, scheduler: Optional[str]) -> str:
    return f" on {engine} with {workers} worker(s)" + (f" at {scheduler}" if scheduler else "")


def run_plan(plan: SweepPlan, *, workers: int = 1, engine: str = "local", scheduler: Optional[str] = None,
             keep_logs: bool = False, progress: bool = True, plot: bool = True, report: bool = True,
             _kill: Optional[Tuple[str, int]] = None):
    """Run a checked sweep (:func:`plan_sweep`) and return its table; see :func:`sweep`."""
    import pandas as pd

    out_dir, variants, text = plan.out_dir, plan.variants, plan.text
    write_sweep_description(out_dir, plan.description)
    done = done_rows(out_dir)
    rows: Dict[str, Dict[str, Any]] = {v.id: done[v.id] for v in variants if v.id in done}
    todo = [v for v in variants if v.id not in rows]
    bar = ProgressBar(unit="run", delay=0.0) if progress else None
    repeated = f"; {plan.repeated} repeated grid point(s) run once" if plan.repeated else ""
    header = (f"sweep of {text['name']!r}: {len(variants)} variants ({len(rows)} done already, {len(todo)} to "
              f"run){{engine}}{repeated}; results in {out_dir}/")

    def on_ready(worker_count: int) -> None:  # once the engine knows its workers (a cluster: how many it has)
        if progress:
            print(header.format(engine=_engine_text(engine, worker_count, scheduler)), file=sys.stderr, flush=True)

    def write_table() -> None:
        ordered = [rows[v.id] for v in variants if v.id in rows]
        write_csv(out_dir / "results.csv", ordered, columns(plan.varied_keys, _claim_names(ordered)))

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
    try:
        if not todo:
            if progress:
                print(header.format(engine=""), file=sys.stderr, flush=True)
        elif engine == "local":
            run_local(tasks, workers, on_result, on_ready=on_ready)
        else:
            run_dask(tasks, workers, on_result, scheduler, on_ready=on_ready)
    finally:
        if bar is not None:
            bar.close(counts["finished"])
        write_table()

    ordered = [rows[v.id] for v in variants]
    claim_names = _claim_names(ordered)
    written = [str(out_dir / "results.csv")]
    if plot:
        written.append(str(plot_sweep(ordered, plan.varied_keys, claim_names, out_dir / "sweep.png")))
    with_summary = sum(1 for v in variants if (out_dir / "runs" / v.id / "summary.json").is_file())
    if with_summary:
        written.append(f"runs/<id>/summary.json ({with_summary} of {len(variants)} variants)")
    with_log = sum(1 for v in variants if (out_dir / "runs" / v.id / "log.npz").is_file())
    if keep_logs and with_log:
        written.append(f"runs/<id>/log.npz ({with_log})")
    if report:
        print(format_report(ordered, claim_names), flush=True)
        print("wrote " + ", ".join(written), flush=True)
    cols = columns(plan.varied_keys, claim_names)
    return pd.DataFrame([[r.get(c) for c in cols] for r in ordered], columns=cols)


def sweep(scenario: Union[str, Path] = "paper", *, vary: Overrides = None, sample: Overrides = None,
          samples: int = 0, seed: int = 0, overrides: Overrides = None, workers: int = 1, engine: str = "local",
          scheduler: Optional[str] = None, out: Union[str, Path, None] = None, keep_logs: bool = False,
          progress: bool = True, plot: bool = True, report: bool = True,
          _kill: Optional[Tuple[str, int]] = None):
    """Run a sweep and return its table as a pandas DataFrame (one row per variant, the sweep's order).

    vary: {key: [values]} (a grid); sample: {key: (lo, hi)} with `samples` distinct draws from
    `seed`; overrides: {key: value} for every variant (each of the three also as (key, ...)
    pairs); workers, engine ("local" or "dask") and scheduler (a Dask scheduler address; None: a
    LocalCluster) say where the runs go; out: the directory (default ./surfctl-sweep-<scenario
    name>). `progress` shows a bar on stderr, `report` prints the pass-rate table at the end,
    `plot` writes out/sweep.png. `_kill=(variant id, step)` makes that variant's worker process
    kill itself mid-run (tests).
    Raises, before anything runs or is written (:func:`plan_sweep`): ValueError for a malformed
    sweep (keys given twice, bad bounds, a variant the scenario reader refuses, another
    scenario's sweep in `out`), SweepDependencyError when pandas or dask is missing; a variant
    that only the set-up refuses is a "refused" row, and a variant never raises.
    """
    plan = plan_sweep(scenario, vary=vary, sample=sample, samples=samples, seed=seed, overrides=overrides,
                      workers=workers, engine=engine, scheduler=scheduler, out=out)
    return run_plan(plan, workers=workers, engine=engine, scheduler=scheduler, keep_logs=keep_logs,
                    progress=progress, plot=plot, report=report, _kill=_kill)
