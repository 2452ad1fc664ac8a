#!/usr/bin/env python3
"""The paper run's wall time and the controller step inside it, per plant sub-step count.

    python bench/paper_timing.py [--earlier-loop] [--substeps 5,1] [--repeats 3]

Runs `Simulation.run()` of the paper scenario (construction excluded from the wall time) and
reports, per run: the wall time, the real-time factor, the median / p99 / max of the log's
`controller_us` (the controller step inside the run) and whether every claim holds.
`--earlier-loop` runs the paper loop used before it was moved near O1 (7355 steps, uniform
time scaling), so that a build from before that change and one from after compare the same run.
Wall times depend on the machine and its load: compare rows of one sitting only
(bench/README.md, "Method").
"""
from __future__ import annotations

import argparse
import time

import numpy as np

import surfctl
from surfctl.run.summary import summarize

EARLIER_LOOP = [("task.path.center_s1s2", [-1.0357, 0.3854]), ("task.path.radii_s1s2", [0.25, 0.15]),
                ("task.path.start_angle", 4.34), ("task.path.time_scaling", "uniform")]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--earlier-loop", action="store_true")
    parser.add_argument("--substeps", default="5,1", help="plant.substeps values, comma-separated")
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    extra = EARLIER_LOOP if args.earlier_loop else []
    failed = False
    for substeps in (int(v) for v in args.substeps.split(",")):
        for _ in range(args.repeats):
            scenario = surfctl.load_scenario("paper", overrides=[("plant.substeps", substeps)] + extra)
            sim = surfctl.Simulation(scenario)
            start = time.perf_counter()
            log = sim.run()
            wall = time.perf_counter() - start
            us = np.asarray(log.arrays["controller_us"])
            passed = summarize(log, scenario)["passed"]
            failed |= not passed
            print(f"substeps {substeps}: {len(log)} steps, wall {wall:.3f} s, "
                  f"{len(log) * scenario.plant.period / wall:.1f}x real time, controller median {np.median(us):.2f} us, "
                  f"p99 {np.percentile(us, 99):.2f} us, max {us.max():.1f} us, every claim {'met' if passed else 'NOT met'}",
                  flush=True)
    return 1 if failed else 0


if __name__ == "__main__":
    raise SystemExit(main())
