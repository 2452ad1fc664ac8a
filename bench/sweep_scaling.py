"""Runs per minute of a fixed 16-variant sweep with 1 and 2 workers, alternating (bench/README.md).

    python bench/sweep_scaling.py                     # local engine, workers 1 then 2
    python bench/sweep_scaling.py --engine dask       # the same on a Dask LocalCluster
    python bench/sweep_scaling.py --repeats 3         # alternate 1, 2, 1, 2, ... and report medians

The sweep is the full paper scenario (18.5 s simulated each) over a 4 x 4 grid of the desired
force and k1, each run into a new directory (nothing resumed). The load average is printed
before and after each sweep: on a shared machine other work takes cores from the second
worker, and the figure is only meaningful next to it.
"""
from __future__ import annotations

import argparse
import os
import platform
import statistics
import tempfile
import time
from pathlib import Path

import surfctl

GRID = {"task.desired_force": [1.5, 2.0, 2.5, 3.0], "controller.k1": [15.0, 20.0, 25.0, 30.0]}


def _cpu() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def _load() -> str:
    return " ".join(f"{x:.2f}" for x in os.getloadavg())


def one_sweep(workers: int, engine: str, vary=None):
    """Wall time of the sweep and the median of its variants' own wall times (s)."""
    with tempfile.TemporaryDirectory(prefix="surfctl-bench-sweep-") as tmp:
        t0 = time.perf_counter()
        df = surfctl.sweep("paper", vary=vary or GRID, workers=workers, engine=engine, out=Path(tmp) / "s",
                           progress=False, report=False, plot=False)
        wall = time.perf_counter() - t0
    assert (df["status"] != "crashed").all(), df[["id", "status", "error"]]
    return wall, float(df["variant_wall_time"].median())


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--engine", choices=["local", "dask"], default="local")
    ap.add_argument("--repeats", type=int, default=1)
    args = ap.parse_args()
    print(f"machine: {os.cpu_count()} CPUs, {_cpu()}, {platform.system()} {platform.release()}, "
          f"Python {platform.python_version()}; engine {args.engine}")
    # Start the local engine's fork server (it imports surfctl once) outside the timing.
    one_sweep(1, args.engine, vary={"controller.k1": [0]})
    walls = {1: [], 2: []}
    for rep in range(args.repeats):
        for workers in (1, 2):
            before = _load()
            wall, per_run = one_sweep(workers, args.engine)
            walls[workers].append(wall)
            print(f"  repeat {rep + 1}, {workers} worker(s): {wall:.1f} s, {16 * 60 / wall:.1f} runs/min, median "
                  f"run {per_run:.2f} s (load average before {before}, after {_load()})", flush=True)
    w1, w2 = statistics.median(walls[1]), statistics.median(walls[2])
    print(f"median: 1 worker {16 * 60 / w1:.1f} runs/min, 2 workers {16 * 60 / w2:.1f} runs/min, "
          f"speed-up {w1 / w2:.2f}x")


if __name__ == "__main__":
    main()
