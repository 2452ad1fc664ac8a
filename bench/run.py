#!/usr/bin/env python3
"""surfctl benchmark driver: one table, measured in one run on this machine.

    python bench/run.py [--build-dir build/bench] [--repetitions 10] [--no-peers] [--quick] [--json FILE]

It builds the Google Benchmark binaries (bench/*.cpp) and the C++ paper example, runs
them (JSON output), times the paper scenario end to end from C++ and from Python, the
per-step overhead of stepping from Python, and — when they can be installed from PyPI
into the running interpreter — the peers Pinocchio (`pin`: rnea, crba,
computeJointJacobians on the same URDF) and MuJoCo (`mujoco`: mj_step of the same arm
compiled from the URDF, with the ellipsoid and a tip sphere in contact). A peer that is
not available is skipped with a message. Needs surfctl installed (`pip install .`).

Each peer is measured in a fresh interpreter (`run.py --peer NAME`, which prints its rows
as JSON): a wheel installed a moment ago by this run — `pin` puts Pinocchio on the path
through a `.pth` file — is importable only in an interpreter started after the install.
`--quick` (under 3 minutes on a 2-core machine once built) takes 3 repetitions of short
Google Benchmark runs and shorter peer batches. `--json FILE` writes the table as JSON too
(rows with what / measured / ours_us / peer_us, plus the machine, its load and the time).
"""
from __future__ import annotations

import argparse
import datetime
import json
import os
import re
import subprocess
import sys
import tempfile
import time
import timeit
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
Q_BENCH = np.array([0.46, 0.57, 0.47, 1.06, 0.90, 1.06, 0.0])  # the configuration of bench_robot_model.cpp


def build(build_dir: Path) -> None:
    subprocess.run(["cmake", "-S", str(ROOT), "-B", str(build_dir), "-DCMAKE_BUILD_TYPE=Release",
                    "-DSURFCTL_BUILD_BENCHMARKS=ON", "-DSURFCTL_BUILD_TESTS=OFF", "-DSURFCTL_BUILD_EXAMPLES=ON"],
                   check=True, stdout=subprocess.DEVNULL)
    subprocess.run(["cmake", "--build", str(build_dir), "-j2", "--target", "bench_robot_model", "bench_controller",
                    "bench_plant", "example_02_paper_scenario"], check=True, stdout=subprocess.DEVNULL)


def google_benchmark(exe: Path, repetitions: int, min_time: str | None) -> dict:
    cmd = [str(exe), "--benchmark_format=json", f"--benchmark_repetitions={repetitions}",
           "--benchmark_report_aggregates_only=true"]
    if min_time is not None:
        cmd.append(f"--benchmark_min_time={min_time}")
    out = subprocess.run(cmd, check=True, capture_output=True, text=True)
    rows = {}
    for b in json.loads(out.stdout)["benchmarks"]:
        if b.get("aggregate_name") == "median":
            scale = {"ns": 1e-3, "us": 1.0, "ms": 1e3}[b["time_unit"]]
            rows[b["run_name"]] = b["real_time"] * scale  # µs
    return rows


BATCH_SCALE = 1.0  # --quick makes the peers' timing batches shorter


def time_us(fn, number=2000, repeat=7) -> float:
    """Median over `repeat` batches of the mean time of one call, in µs."""
    number = max(1, int(number * BATCH_SCALE))
    return float(np.median(timeit.repeat(fn, number=number, repeat=repeat)) / number * 1e6)


def importable(module: str) -> bool:
    """Whether a *new* interpreter can import `module` (a .pth installed by this run counts)."""
    return subprocess.run([sys.executable, "-c", f"import {module}"], capture_output=True).returncode == 0


def ensure(package: str, module: str) -> bool:
    if importable(module):
        return True
    print(f"  installing {package} from PyPI for the peer comparison ...", file=sys.stderr)
    r = subprocess.run([sys.executable, "-m", "pip", "install", "-q", package], capture_output=True, text=True)
    if r.returncode != 0:
        print(f"  skipped: pip could not install {package}: {r.stderr.strip().splitlines()[-1:]}", file=sys.stderr)
        return False
    return importable(module)


PEERS = {"pinocchio": ("pin", "pinocchio"), "mujoco": ("mujoco", "mujoco")}


def peer_rows(name: str, ours: dict, quick: bool) -> list:
    """Install the peer if needed, then measure it in a fresh interpreter; rows with our ratios."""
    package, module = PEERS[name]
    if not ensure(package, module):
        return [(name, f"skipped: `{package}` not installable here", None, None)]
    cmd = [sys.executable, str(Path(__file__).resolve()), "--peer", name] + (["--quick"] if quick else [])
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        tail = r.stderr.strip().splitlines()[-1:] or ["no output"]
        return [(name, f"failed: {tail[0]}", None, None)]
    return [(what, measured, ours.get(our_key) if our_key else None, peer)
            for what, measured, our_key, peer in json.loads(r.stdout)]


def pinocchio_peer(urdf: str) -> list:
    import pinocchio as pin

    model = pin.buildModelFromUrdf(urdf)
    data = model.createData()
    q = np.zeros(model.nq)
    q[:7] = Q_BENCH
    v = np.full(model.nv, 0.3)
    rows = []
    for name, fn, our_key in (
            ("inverse dynamics (rnea)", lambda: pin.rnea(model, data, q, v, v), "BM_InverseDynamics"),
            ("mass matrix (crba)", lambda: pin.crba(model, data, q), "BM_MassMatrix"),
            ("FK + all joint Jacobians (computeJointJacobians) vs our FK + tool Jacobian",
             lambda: pin.computeJointJacobians(model, data, q), "BM_ToolJacobian"),
    ):
        peer = time_us(fn)
        rows.append((f"Pinocchio {name}", f"{peer:.2f} µs", our_key, peer))
    return rows


def mujoco_peer(urdf: str) -> list:
    import mujoco

    # MuJoCo compiles URDF itself; save it as MJCF, then add the paper's ellipsoid, a
    # 5 mm tip sphere 0.1 m beyond the flange, the base placement and 0.5 ms steps.
    with tempfile.TemporaryDirectory() as tmp:
        base = mujoco.MjModel.from_xml_path(urdf)
        mjcf = Path(tmp) / "pa10.xml"
        mujoco.mj_saveLastXML(str(mjcf), base)
        tree = ET.parse(mjcf)
        root = tree.getroot()
        opt = root.find("option") or ET.SubElement(root, "option")
        opt.set("timestep", "0.0005")
        world = root.find("worldbody")
        for child in list(world):
            if child.tag == "body":
                child.set("pos", "0 -0.8 -0.5")
        ET.SubElement(world, "geom", type="ellipsoid", size="0.75 0.25 0.35", pos="0 0 0", contype="1",
                      conaffinity="1")
        link7 = next((b for b in root.iter("body") if b.get("name") == "link7"), None)
        if link7 is None:
            return [("MuJoCo", "skipped: link7 not found in the compiled URDF", None, None)]
        ET.SubElement(link7, "geom", type="sphere", size="0.005", pos="0 0 0.1", contype="1", conaffinity="1",
                      solref="-100 -2")
        tree.write(mjcf)
        model = mujoco.MjModel.from_xml_path(str(mjcf))
    data = mujoco.MjData(model)
    data.qpos[:7] = Q_BENCH

    def period():
        for _ in range(5):
            mujoco.mj_step(model, data)

    peer = time_us(period, number=500)
    return [("MuJoCo 5 × mj_step (0.5 ms) = one period", f"{peer:.1f} µs", "BM_OdePlantPeriodContact", peer)]


def python_rows() -> list:
    import surfctl

    rows = []
    scenario = surfctl.load_scenario("paper")
    sim = surfctl.Simulation(scenario)
    t = time.perf_counter()
    log = sim.run()
    wall = time.perf_counter() - t
    sim_time = float(log.time[-1]) + scenario.plant.period
    us = np.asarray(log.controller_us)
    rows.append(("paper scenario from Python, Simulation.run()", f"{wall:.2f} s wall, {sim_time / wall:.0f}× real time",
                 None, None))
    rows.append(("controller step inside the run: median / p99 / max",
                 f"{np.median(us):.1f} / {np.percentile(us, 99):.1f} / {us.max():.1f} µs", None, None))
    # Python stepping overhead: the same kinematic run, once in C++ (run) and once from a
    # Python loop of step(); the difference per step is the cost of crossing into C++.
    kin = surfctl.load_scenario("paper").with_overrides(plant="kinematic", controller="kinematic")
    a = surfctl.Simulation(kin)
    t = time.perf_counter()
    a.run()
    t_run = time.perf_counter() - t
    b = surfctl.Simulation(kin)
    t = time.perf_counter()
    steps = 0
    while b.step():
        steps += 1
    t_loop = time.perf_counter() - t
    rows.append(("Python step() overhead per step (kinematic run, loop − run)",
                 f"{(t_loop - t_run) / max(steps, 1) * 1e6:.2f} µs", None, None))
    return rows


def machine() -> dict:
    cpuinfo = Path("/proc/cpuinfo").read_text().splitlines()
    cpu = next((line.split(":", 1)[1].strip() for line in cpuinfo if line.startswith("model name")), "unknown CPU")
    return {"cpu": cpu, "cores": sum(1 for line in cpuinfo if line.startswith("processor")),
            "load_average": list(os.getloadavg()),
            "utc": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M:%S")}


def main() -> int:
    global BATCH_SCALE
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--build-dir", default=str(ROOT / "build" / "bench"))
    parser.add_argument("--repetitions", type=int, default=None, help="default 10 (3 with --quick)")
    parser.add_argument("--no-peers", action="store_true")
    parser.add_argument("--quick", action="store_true", help="short runs: under 3 minutes once built")
    parser.add_argument("--json", type=Path, default=None, help="also write the table to this JSON file")
    parser.add_argument("--peer", choices=sorted(PEERS), help=argparse.SUPPRESS)  # internal: one peer, JSON rows
    args = parser.parse_args()
    if args.quick:
        BATCH_SCALE = 0.25
    urdf = str(ROOT / "python" / "surfctl" / "data" / "pa10.urdf")
    if args.peer:
        rows = pinocchio_peer(urdf) if args.peer == "pinocchio" else mujoco_peer(urdf)
        print(json.dumps(rows))
        return 0
    repetitions = args.repetitions or (3 if args.quick else 10)
    min_time = "0.05" if args.quick else None
    build_dir = Path(args.build_dir)
    build(build_dir)

    ours = {}
    for exe in ("bench_robot_model", "bench_controller", "bench_plant"):
        ours.update(google_benchmark(build_dir / "bench" / exe, repetitions, min_time))
    table = [(name.removeprefix("BM_"), f"{value:.2f} µs", None, None) for name, value in ours.items()]

    out = subprocess.run([str(build_dir / "examples" / "example_02_paper_scenario")], capture_output=True, text=True)
    m = re.search(r"([\d.]+) s wall, (\d+)x real time", out.stdout)
    table.append(("paper scenario from C++ (example_02)", f"{m.group(1)} s wall, {m.group(2)}× real time" if m
                  else "failed", None, None))
    table += python_rows()
    if not args.no_peers:
        for name in ("pinocchio", "mujoco"):
            table += peer_rows(name, ours, args.quick)

    info = machine()
    print(f"surfctl benchmarks — {info['cpu']}, {info['cores']} cores, load average "
          f"{' '.join(f'{x:.2f}' for x in info['load_average'])}, {info['utc']} UTC")
    print(f"{'what':<62} {'measured':<34} {'surfctl/peer':>12}")
    for name, value, our_us, peer_us in table:
        ratio = f"{our_us / peer_us:.2f}" if our_us is not None and peer_us else ""
        print(f"{name:<62} {value:<34} {ratio:>12}")
    if args.json is not None:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        rows = [{"what": name, "measured": value, "ours_us": our_us, "peer_us": peer_us,
                 "ratio": our_us / peer_us if our_us is not None and peer_us else None}
                for name, value, our_us, peer_us in table]
        args.json.write_text(json.dumps({"machine": info, "quick": args.quick, "repetitions": repetitions,
                                         "benchmarks_us": ours, "rows": rows}, indent=1, ensure_ascii=False))
        print(f"wrote {args.json}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
