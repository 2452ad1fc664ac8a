"""Runs the acceptance matrix (tests/python/surface_matrix.py) and prints, per case, the claims'
status and the key numbers with the wall time — the numbers test_surface_matrix.py's
regression bounds come from. Usage: python bench/surface_matrix.py [case-id-substring ...]"""
import pathlib
import sys
import time

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "tests" / "python"))

import surfctl  # noqa: E402
from surfctl.scenario.loading import scenario_from_dict  # noqa: E402

if sys.version_info >= (3, 11):
    import tomllib  # noqa: E402
else:  # pragma: no cover
    import tomli as tomllib  # noqa: E402

from surface_matrix import CASES, case_id, scenario_dict  # noqa: E402


def main(filters):
    with open(surfctl.data_path("paper.toml"), "rb") as fh:
        paper = tomllib.load(fh)
    total = 0.0
    print(f"{'case':<28} {'ratio':>7} {'|F-Fd| N':>9} {'pos err m':>10} {'track m':>10} {'cover':>6} "
          f"{'wall s':>7}  result")
    for case in CASES:
        cid = case_id(case)
        if filters and not any(f in cid for f in filters):
            continue
        t0 = time.perf_counter()
        try:
            scenario = scenario_from_dict(scenario_dict(paper, *case), source=f"{cid}.toml")
            sim = surfctl.Simulation(scenario)
            sim.run(progress=False)
        except Exception as exc:  # a refused set-up is a result too
            print(f"{cid:<28} set-up/run error: {exc}")
            continue
        s = surfctl.summarize(sim.log, scenario)
        wall = time.perf_counter() - t0
        total += wall
        F_d = scenario.task.desired_force

        def num(key, fmt):
            v = s.get(key)
            return format(v, fmt) if isinstance(v, (int, float)) else "-"

        force = abs(s["stabilize_force_mean"] - F_d) if s.get("stabilize_force_mean") is not None else None
        failed = [c["name"] for c in s["claims"] if c["status"] == "fail"]
        stop = sim.log.meta.get("stop_reason", "") if hasattr(sim.log, "meta") else ""
        print(f"{cid:<28} {num('max_joint_velocity_ratio', '.4f'):>7} "
              f"{format(force, '.2e') if force is not None else '-':>9} "
              f"{num('stabilize_final_position_error', '.2e'):>10} {num('track_error_max_second_half', '.2e'):>10} "
              f"{num('track_path_coverage', '.3f'):>6} {wall:7.1f}  "
              f"{'PASS' if s['passed'] else 'FAIL ' + ','.join(failed)} {stop}")
    print(f"total wall time {total:.1f} s")


if __name__ == "__main__":
    main(sys.argv[1:])
