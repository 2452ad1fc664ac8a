"""``surfctl sweep SCENARIO``: the command line of :func:`surfctl.sweep` (docs/sweeps.md).

Exit codes: 0 when every variant has a row (refused and crashed variants included: the
table says which); with ``--strict``, 1 unless every variant ran and passed; 2 on a usage
error, a base scenario that does not load, or a missing dependency (the message says what
to install); 130 when interrupted (Ctrl-C: the rows done are kept, and the same command
resumes).
"""
from __future__ import annotations

import argparse
import sys

from ..scenario.overrides import assignment_argument
from ..sweeps.run_sweep import SweepDependencyError, sweep
from ..sweeps.engines import ENGINES
from ..sweeps.variants import parse_sample, parse_vary

__all__ = ["add_sweep_arguments", "sweep_command"]


def _typed(parse):
    def convert(text: str):
        try:
            return parse(text)
        except ValueError as exc:
            raise argparse.ArgumentTypeError(str(exc)) from None

    return convert


def add_sweep_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("scenario", help="'paper' or a scenario TOML file")
    p.add_argument("--vary", action="append", default=[], type=_typed(parse_vary), metavar="KEY=V1,V2,...",
                   help="a grid axis: every listed value of KEY (repeat for more keys: their product)")
    p.add_argument("--sample", action="append", default=[], type=_typed(parse_sample), metavar="KEY=LO:HI",
                   help="draw KEY uniformly in [LO, HI] (integers when both bounds are): --samples draws")
    p.add_argument("--samples", type=int, default=0, metavar="N", help="number of random draws of the --sample keys")
    p.add_argument("--seed", type=int, default=0, help="seed of the draws (default 0)")
    p.add_argument("--set", action="append", default=[], type=assignment_argument, metavar="KEY=VALUE",
                   dest="overrides", help="override KEY in every variant (dotted key, TOML value)")
    p.add_argument("--workers", type=int, default=1, metavar="N", help="runs at once (default 1)")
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
    p.add_argument("--strict", action="store_true", help="exit 1 unless every variant ran and passed")


def sweep_command(args: argparse.Namespace) -> int:
    if args.scheduler and args.engine != "dask":
        args.engine = "dask"  # an address says which engine
    try:
        table = sweep(args.scenario, vary=args.vary, sample=[(k, (lo, hi)) for k, lo, hi in args.sample],
                      samples=args.samples, seed=args.seed, overrides=args.overrides, workers=args.workers,
                      engine=args.engine, scheduler=args.scheduler, out=args.out, keep_logs=args.keep_logs,
                      progress=not args.no_progress, plot=not args.no_plots)
    except SweepDependencyError as exc:
        print(f"surfctl: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:  # the rows done so far are written: the same command resumes
        print("surfctl: sweep interrupted; the same command with the same --out runs the rest", file=sys.stderr)
        return 130
    if args.strict and not bool((table["status"] == "ran").all() and table["passed"].astype(bool).all()):
        print("surfctl: not every variant ran and passed (exit 1 with --strict)", file=sys.stderr)
        return 1
    return 0
