#!/usr/bin/env python3
"""The long run (docs/robustness.md §3): the paper scenario tracking its path lap after lap
for an hour of simulated time, with the ODE plant and the dynamic controller.

It steps the run from Python, samples the resident set size (VmRSS) every simulated
minute, and reports per lap the force error and the tracking error, against the plant's
truth. "No drift" is read from the first and the last ten laps and from a straight-line fit
over all laps.

    python bench/long_run.py                     # 3600 s simulated (~3 min on 2 cores)
    python bench/long_run.py --duration 120 --out results/long_run
"""
from __future__ import annotations

import argparse
import dataclasses
import json
import math
import platform
import resource
import sys
import time
from pathlib import Path

import numpy as np


def rss_kib() -> int:
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    return -1


def run(duration: float, log_every: int = 40):
    import surfctl
    from surfctl import load_scenario

    base = load_scenario("paper")
    # Laps repeat a path without a lead-in (docs/navigation.md §4.1): the paper's loop placed to
    # start at the target.
    loop = dataclasses.replace(base.task.path, start_at_target=True, center_s1s2=None, start_angle=0.0)
    base = dataclasses.replace(base, task=dataclasses.replace(base.task, path=loop))
    probe = surfctl.Simulation(base)
    lap_time = probe.lifted.trajectory.duration
    pre = 8.0  # approach (~2.4 s) + stabilize (4 s) + margin
    laps = max(1, int(math.ceil((duration - pre) / lap_time)))
    task = dataclasses.replace(base.task, path=dataclasses.replace(base.task.path, laps=laps))
    sim_spec = dataclasses.replace(base.simulation, log_every=log_every)
    scenario = dataclasses.replace(base, task=task, simulation=sim_spec)
    del probe

    t0 = time.perf_counter()
    sim = surfctl.Simulation(scenario)
    setup = time.perf_counter() - t0
    period = scenario.plant.period
    per_minute = int(round(60.0 / period))
    rss = [(0.0, rss_kib())]
    t0 = time.perf_counter()
    k = 0
    while sim.step():
        k += 1
        if k % per_minute == 0:
            rss.append((k * period, rss_kib()))
    wall = time.perf_counter() - t0
    rss.append((k * period, rss_kib()))
    log = sim.log
    return scenario, sim, log, lap_time, laps, setup, wall, rss


def lap_metrics(log, lap_time: float, laps: int, desired: float):
    from surfctl.native.enums import TaskPhase

    track = np.flatnonzero(log.phase == TaskPhase.TRACK)
    t0 = log.time[track[0]]
    out = []
    for lap in range(laps):
        idx = track[(log.time[track] >= t0 + lap * lap_time) & (log.time[track] < t0 + (lap + 1) * lap_time)]
        if idx.size == 0:
            continue
        f = log.normal_force[idx] - desired
        e = np.linalg.norm(log.tool[idx] - log.target[idx], axis=1)
        out.append({"lap": lap, "force_error_mean": float(np.mean(f)), "force_error_rms": float(np.sqrt(np.mean(f ** 2))),
                    "force_error_max": float(np.max(np.abs(f))), "track_error_max": float(np.max(e)),
                    "velocity_ratio_max": float(np.max(log.max_velocity_ratio[idx])),
                    "min_clearance": float(np.min(log.min_clearance[idx]))})
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--duration", type=float, default=3600.0, help="simulated seconds (default 3600)")
    ap.add_argument("--log-every", type=int, default=40, help="log one row every n periods (default 40 = 10 Hz)")
    ap.add_argument("--out", type=Path, default=Path("results/long_run"))
    args = ap.parse_args(argv)
    scenario, sim, log, lap_time, laps, setup, wall, rss = run(args.duration, args.log_every)
    desired = scenario.task.desired_force
    per_lap = lap_metrics(log, lap_time, laps, desired)
    a = np.array([[m["lap"], m["force_error_mean"], m["track_error_max"]] for m in per_lap])
    first, last = per_lap[:10], per_lap[-10:]

    def mean(ms, key):
        return float(np.mean([m[key] for m in ms]))

    slope_f = float(np.polyfit(a[:, 0], a[:, 1], 1)[0]) if len(a) > 1 else 0.0
    slope_e = float(np.polyfit(a[:, 0], a[:, 2], 1)[0]) if len(a) > 1 else 0.0
    rss_arr = np.array(rss, dtype=float)
    after_first_minute = rss_arr[rss_arr[:, 0] >= 60.0] if rss_arr[-1, 0] >= 120.0 else rss_arr
    result = {
        "machine": f"{platform.processor() or platform.machine()}, {platform.python_version()}",
        "simulated_s": float(sim.core.time), "laps": laps, "lap_time_s": lap_time, "finished": sim.finished,
        "stopped": sim.stopped, "stop_reason": sim.stop_reason, "wall_s": wall, "setup_s": setup,
        "realtime_factor": float(sim.core.time) / wall if wall > 0 else None,
        "events": len(sim.events), "dropped_events": sim.core.dropped_events,
        "max_velocity_ratio": float(np.max(log.max_velocity_ratio)), "min_clearance": float(np.min(log.min_clearance)),
        "collisions": sum(1 for e in sim.events if e["type"] == "collision" and e["index"] != 3),
        "force_error_mean_first10": mean(first, "force_error_mean"), "force_error_mean_last10": mean(last, "force_error_mean"),
        "force_error_rms_first10": mean(first, "force_error_rms"), "force_error_rms_last10": mean(last, "force_error_rms"),
        "track_error_max_first10": mean(first, "track_error_max"), "track_error_max_last10": mean(last, "track_error_max"),
        "force_error_slope_per_lap": slope_f, "track_error_slope_per_lap": slope_e,
        "rss_kib_start": int(rss_arr[0, 1]), "rss_kib_after_1min": int(after_first_minute[0, 1]),
        "rss_kib_end": int(rss_arr[-1, 1]), "rss_kib_max": int(rss_arr[:, 1].max()),
        "rss_growth_kib_after_1min": int(rss_arr[-1, 1] - after_first_minute[0, 1]),
        "max_rss_kib_getrusage": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss,
    }
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "long_run.json").write_text(json.dumps({"summary": result, "laps": per_lap, "rss": rss}, indent=1))
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(3, 1, figsize=(9, 8), sharex=False)
        ax[0].plot(a[:, 0], a[:, 1], ".", ms=3)
        ax[0].set_ylabel("mean F − F_d per lap (N)")
        ax[1].semilogy(a[:, 0], a[:, 2], ".", ms=3)
        ax[1].set_ylabel("max tracking error per lap (m)")
        ax[1].set_xlabel("lap")
        ax[2].plot(rss_arr[:, 0] / 60.0, rss_arr[:, 1] / 1024.0)
        ax[2].set_ylabel("RSS (MiB)")
        ax[2].set_xlabel("simulated time (min)")
        fig.tight_layout()
        fig.savefig(args.out / "long_run.png", dpi=110)
    except ImportError:
        pass
    for key, v in result.items():
        print(f"{key:32s} {v}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
