"""``surfctl sweep SCENARIO``: the command line of :func:`surfctl.sweep` (docs/sweeps.md).

The whole sweep is checked before any run (:func:`surfctl.sweeps.run_sweep.plan_sweep`): the
options, the base scenario with ``--set``, every variant as ``surfctl run --set`` would read it,
and ``--out``. Exit codes (docs/cli.md): 0 when every variant ran and passed; 1 when one failed
a claim, crashed or was refused at set-up (``--no-fail``: 0, the table still says which); 2 on
a usage error, a scenario or a variant the reader refuses, or a missing dependency (the message
says what to install), with nothing run or written; 130 when interrupted (Ctrl-C: the rows done
are kept, and the same command resumes).
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from ..scenario.overrides import assignment_argument
from ..sweeps.engines import ENGINES
from ..sweeps.run_sweep import plan_sweep, run_plan
from ..sweeps.variants import parse_sample, parse_vary
from .arguments import (
    EXIT_FAILED, EXIT_INTERRUPTED, EXIT_OK, check_scheduler, check_sweep_out, nonnegative_int, positive_int,
    reading_input,
)

__all__ = ["add_sweep_arguments", "sweep_command"]


def _typed(parse):
    def convert(text: str):
        try:
            return parse(text)
        except ValueError as exc:
            raise argparse.ArgumentTypeError(str(exc)) from None

    return convert


def add_sweep_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("scenario", help="a shipped scenario's name ('paper') or a scenario TOML file")
    p.add_argument("--vary", action="append", default=[], type=_typed(parse_vary), metavar="KEY=V1,V2,...",
                   help="a grid axis: every listed value of KEY (repeat for more keys: their product)")
    p.add_argument("--sample", action="append", default=[], type=_typed(parse_sample), metavar="KEY=LO:HI",
                   help="draw KEY uniformly in [LO, HI] (integers when both bounds are): --samples draws")
    p.add_argument("--samples", type=nonnegative_int, default=0, metavar="N", help="number of random draws of the --sample keys")
    p.add_argument("--seed", type=int, default=0, help="seed of the draws (default 0)")
    p.add_argument("--set", action="append", default=[], type=assignment_argument, metavar="KEY=VALUE",
                   dest="overrides", help="override KEY in every variant (dotted key, TOML value)")
    p.add_argument("--workers", type=positive_int, default=1, metavar="N", help="runs at once (default 1)")
    p.add_argument("--engine", choices=ENGINES, default="local",
                   help="local processes (default) or a Dask cluster")
    p.add_argument("--scheduler", default=None, metavar="ADDRESS",
                   help="a running Dask scheduler, e.g. tcp://10.0.0.5:8786 (--engine dask; without it a "
                        "LocalCluster of --workers processes)")
    p.add_argument("--out", default=None, help="output directory (default: ./surfctl-sweep-<scenario name>); "
                   "the same directory again resumes")
    p.add_argument("--keep-logs", action="store_true", help="also keep each run's log.npz in runs/<id>/")
    p.add_argument("--no-plots", action="store_true", help="skip sweep.png")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument("--no-fail", action="store_true",
                   help="exit 0 even when a variant fails, crashes or is refused (the table says which)")
    # Exit 1 unless every variant ran and passed is the default; --strict still says so explicitly.
    p.add_argument("--strict", action="store_true", help=argparse.SUPPRESS)


def sweep_command(args: argparse.Namespace) -> int:
    if args.scheduler and args.engine != "dask":
        args.engine = "dask"  # an address says which engine
    with reading_input():
        plan = plan_sweep(args.scenario, vary=args.vary, sample=[(k, (lo, hi)) for k, lo, hi in args.sample],
                          samples=args.samples, seed=args.seed, overrides=args.overrides, workers=args.workers,
                          engine=args.engine, scheduler=args.scheduler, out=args.out)
        check_sweep_out(plan.out_dir)
        if args.scheduler:
            check_scheduler(args.scheduler)
    args.out_dir = Path(plan.out_dir)  # where an internal error's traceback goes, once the sweep made it
    try:
        table = run_plan(plan, workers=args.workers, engine=args.engine, scheduler=args.scheduler,
                         keep_logs=args.keep_logs, progress=not args.no_progress, plot=not args.no_plots)
    except KeyboardInterrupt:  # the rows done so far are written: the same command resumes
        print("surfctl: sweep interrupted; the same command with the same --out runs the rest", file=sys.stderr)
        return EXIT_INTERRUPTED
    bad = int((~((table["status"] == "ran") & table["passed"].astype(bool))).sum())
    if bad and not args.no_fail:
        print(f"surfctl: {bad} of {len(table)} variant(s) did not run and pass (exit 1; --no-fail exits 0)",
              file=sys.stderr)
        return EXIT_FAILED
    return EXIT_OK
