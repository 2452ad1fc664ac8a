"""The ``surfctl`` command line (docs/cli.md).

    surfctl model [pa10 | URDF BASE TOOL]   print a robot model summary
    surfctl run SCENARIO --out DIR          run a scenario ("paper" or a TOML file): summary.json,
                                            log.npz, log.csv, timing.npz, the figures and replay.html
                                            in DIR, the claims table
    surfctl check SCENARIO                  validate a scenario and print what it resolves to
    surfctl sweep SCENARIO --vary KEY=V1,V2 many variants in parallel: DIR/results.csv, sweep.png
                                            (docs/sweeps.md)
    surfctl replay LOG [--out FILE]         the animated 3-D replay of a saved run (one HTML file);
                                            LOG is a log.npz or the run's directory
    surfctl summary LOG                     the claims table of a saved run, judged again from its log

run, check and sweep take --set KEY=VALUE (repeatable): a dotted key of the scenario file and a
TOML value, checked like the file's own values (task.desired_force=3, plant.type=kinematic).

SCENARIO is the name of a shipped scenario (paper, panel) or the path of a TOML file; the name
wins over a file or folder of the same name in the current directory (./paper is the path), and
a directory is never a scenario.

Exit codes:
  0  the command ran and every applicable claim holds (a sweep: every variant ran and passed)
  1  it ran and a claim failed (a sweep: a variant failed, crashed or was refused); --no-fail: 0
  2  a usage or input error, found before anything ran; nothing is written (the message names
     the argument or the scenario field)
  3  an internal error: a short message on stderr and the file that holds the traceback
130  interrupted (a sweep keeps the rows done: the same command resumes)

Every argument is checked before any work: --out of run must not be an existing file nor a
directory that holds results already (summary.json, log.npz, sweep.json) unless --force;
replay's LOG must be a log.npz by its content, or a run's directory that holds one.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

from .. import _format
from .._core import JointType, RobotModel, body_model
from ..errors import ScenarioError
from ..native.models import SHIPPED_ROBOTS, data_path, pa10
from ..run.log import log_file
from ..run.simulation import describe_body_model
from ..scenario.build import body_model_report, example_robot_hint, missing_urdf_message
from ..scenario.overrides import assignment_argument
from ..sweeps.run_sweep import SweepDependencyError
from .arguments import (
    EXIT_FAILED, EXIT_INPUT, EXIT_INTERNAL, EXIT_INTERRUPTED, EXIT_OK, InputError, check_replay_out, check_run_out,
    positive_float, reading_input, report_internal_error,
)
from .sweep_command import add_sweep_arguments, sweep_command


def _model_summary(model: RobotModel, urdf: str) -> str:
    lower, upper = model.position_limits
    name_width = max([len("joint")] + [len(j.name) for j in model.joints]) + 2  # long URDF names keep a gap
    lines = [
        f"robot {model.name!r}: {model.dof} joints, chain {model.base_link} -> {model.tool_link}",
        f"moving mass {model.moving_mass:.3f} kg, dynamics {'available' if model.has_dynamics else 'unavailable'}",
        f"{'joint':<{name_width}}{'type':<12}{'lower':>9}{'upper':>9}{'vel max':>10}{'effort':>9}",
    ]
    continuous = []
    for j, lo, hi, v in zip(model.joints, lower, upper, model.velocity_limits):
        mark = ""
        if j.type == JointType.CONTINUOUS:
            continuous.append(j.name)
            mark = "  continuous"
        lines.append(f"{j.name:<{name_width}}{j.type.name.lower():<12}{lo:>9.3f}{hi:>9.3f}{v:>10.3f}{j.effort:>9.1f}{mark}")
    if continuous:
        lines.append(f"continuous joints ({', '.join(continuous)}) have no position limits: a scenario must set "
                     "finite ones in [robot.position_limits] (docs/bad-input.md)")
    for j in model.passive_joints:
        held = f"follows {j.mimics}" if j.mimics else "held"
        lines.append(f"passive joint {j.name} (off the chain, {j.type.name.lower()}, [{j.lower:.3f}, {j.upper:.3f}]): "
                     f"{held} at {j.position:.4g} (robot.passive_joint_positions)")
    q0 = np.zeros(model.dof)
    tip = model.forward_kinematics(q0)[:3, 3]
    lines.append(f"tool point at q = 0 (world): {np.array2string(tip, precision=4)}")
    lines += describe_body_model(body_model_report(body_model(model, urdf_path=urdf), allowed=False))
    return "\n".join(lines)


def _add_overrides(p: argparse.ArgumentParser) -> None:
    p.add_argument("--set", action="append", default=[], type=assignment_argument, metavar="KEY=VALUE",
                   dest="overrides", help="override a scenario field by its dotted key (TOML value); repeatable")
    p.add_argument("--plant", choices=["ode", "double_integrator", "kinematic"], help="override plant.type")
    p.add_argument("--controller", choices=["dynamic", "kinematic"], help="override controller.type")
    p.add_argument("--nav-form", choices=["rk", "paper"], help="override controller.nav_form")
    p.add_argument("--cross-term", choices=["standard", "paper"], help="override controller.cross_term")
    p.add_argument("--max-duration", type=positive_float, default=None, metavar="SECONDS",
                   help="override simulation.max_duration (cap on the simulated time)")


def _load(args):
    from ..scenario.loading import load_scenario

    scenario = load_scenario(args.scenario, overrides=args.overrides)
    return scenario.with_overrides(plant=args.plant, controller=args.controller, nav_form=args.nav_form,
                                   cross_term=args.cross_term, max_duration=args.max_duration)


def _check(args) -> int:
    from ..run.simulation import Simulation

    with reading_input():
        sim = Simulation(_load(args))
    print(sim.describe_setup())
    print("scenario OK")
    return EXIT_OK


def _run(args) -> int:
    from ..report.plots import plot_all
    from ..run.log import to_jsonable
    from ..run.simulation import Simulation
    from ..run.summary import format_summary, summarize

    with reading_input():  # everything about the input before any work: the scenario, --out, the set-up
        scenario = _load(args)
        out = Path(args.out) if args.out else Path(f"surfctl-{scenario.name}")
        check_run_out(out, args.force)
        print(f"scenario {scenario.name!r}: plant {scenario.plant.type}, controller {scenario.controller.type} "
              f"(nav_form {scenario.controller.nav_form}, cross_term {scenario.controller.cross_term})", flush=True)
        sim = Simulation(scenario)
    out.mkdir(parents=True, exist_ok=True)
    args.out_dir = out  # where an internal error's traceback goes
    print(f"set-up {sim.setup_time:.2f} s (start and target IK, path lifting); running up to {sim.capacity} steps",
          flush=True)
    log = sim.run(progress=not args.no_progress)
    state = "finished" if sim.finished else ("stopped: " + sim.stop_reason if sim.stopped else "ended")
    print(f"run {state} after {len(log)} steps ({len(log) * scenario.plant.period:.2f} s simulated, "
          f"{sim.wall_time:.2f} s wall)")
    fatal = [e for e in sim.events if e["fatal"]]
    for e in fatal:
        print(f"  fatal event at step {e['step']}: {e['type']} {e['description']} "
              f"(value {_format.number(e['value'], 4)})")
    summary = summarize(log, scenario)
    (out / "summary.json").write_text(json.dumps(to_jsonable(summary), indent=2) + "\n", encoding="utf-8")
    (out / "scenario.json").write_text(json.dumps(to_jsonable(scenario.to_dict()), indent=2) + "\n",
                                       encoding="utf-8")
    (out / "events.json").write_text(json.dumps(to_jsonable(sim.events), indent=2) + "\n", encoding="utf-8")
    log.to_npz(out / "log.npz")  # deterministic: no wall-clock fields
    np.savez(out / "timing.npz", controller_us=log.controller_us, wall_time=np.array(sim.wall_time))
    log.to_csv(out / "log.csv")
    print()
    print(format_summary(summary))
    print()
    print(f"wrote {out / 'summary.json'}, {out / 'log.npz'}, {out / 'log.csv'}, timing.npz, events.json, scenario.json")
    if not args.no_plots:
        files = plot_all(log, out, sim=sim)
        print(f"figures ({len(files)}) in {out}/: " + ", ".join(Path(p).name for p in files.values()))
    if not args.no_replay:
        _write_run_replay(out / "replay.html", log, sim)
    if not summary["passed"] and not args.no_fail:
        failed = [c["name"] for c in summary["claims"] if c["status"] == "fail"]
        print(f"surfctl: claims failed: {', '.join(failed)} (exit 1; --no-fail exits 0)", file=sys.stderr)
        return EXIT_FAILED
    return EXIT_OK


# ---------------------------------------------------------------- the replay (surfctl/replay/page.py)
def _write_run_replay(path: Path, log, sim) -> None:
    from ..scenario.build import urdf_file
    from ..replay.page import write_replay

    write_replay(path, log, sim.model, sim.scene, sim.belt, urdf_path=urdf_file(sim.scenario),
                 package_paths=sim.scenario.robot.package_paths)
    print(f"replay: {path} (open it in a browser; add #t=SECONDS to open it paused at that time)")


def _add_replay_parser(sub) -> None:
    p = sub.add_parser("replay", help="write the animated 3-D replay (one HTML file) of a saved log")
    p.add_argument("log", help="a log.npz written by `surfctl run` (it carries its scenario), or the run's "
                               "directory that holds it")
    p.add_argument("--out", default=None, help="the .html file to write (default: replay.html beside the log)")
    p.add_argument("--rate", type=positive_float, default=50.0, metavar="HZ",
                   help="frames per simulated second (default 50)")


def _replay(args) -> int:
    from ..replay.page import write_replay_from_log

    with reading_input(prefix="replay "):
        log = log_file(args.log)
        out = Path(args.out) if args.out else log.parent / "replay.html"
        check_replay_out(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    path = write_replay_from_log(log, out, rate_hz=args.rate)
    print(f"replay: {path} ({path.stat().st_size / 1e6:.1f} MB)")
    return EXIT_OK


def _summary(args) -> int:
    """The claims of a saved run, computed again from its log.npz (and timing.npz beside it)."""
    from ..run.log import Log
    from ..run.summary import format_summary, summarize
    from ..scenario.spec import Scenario

    with reading_input(prefix="summary "):
        path = log_file(args.log)
        log = Log.from_npz(path)
        spec = log.meta.get("scenario_spec")
        if spec is None:
            raise InputError(f"summary {str(path)!r}: the log carries no scenario (scenario_spec); expected a log.npz "
                             "written by surfctl run")
        scenario = Scenario.from_dict(spec)
        timing = path.parent / "timing.npz"
        if timing.is_file():  # the wall-clock figures, kept out of the deterministic log
            with np.load(str(timing), allow_pickle=False) as t:
                if "controller_us" in t.files and len(t["controller_us"]) == len(log):
                    log.arrays["controller_us"] = t["controller_us"]
                if "wall_time" in t.files:
                    log.meta["wall_time"] = float(t["wall_time"])
    summary = summarize(log, scenario)
    print(f"run {str(path.parent)!r}: scenario {scenario.name!r}, {len(log)} rows")
    print(format_summary(summary))
    saved = path.parent / "summary.json"
    if saved.is_file():
        before = json.loads(saved.read_text(encoding="utf-8")).get("passed")
        if before is not None and bool(before) != bool(summary["passed"]):
            print(f"note: summary.json beside the log says passed = {before}; the log judged again says "
                  f"{summary['passed']} (the claims' definitions have changed since it was written)")
    if not summary["passed"] and not args.no_fail:
        return EXIT_FAILED
    return EXIT_OK


def _model(args) -> int:
    robot = args.robot
    with reading_input(prefix="model: "):
        if robot == ["pa10"]:
            model, urdf = pa10(), str(data_path("pa10.urdf"))
        elif len(robot) == 3:
            if not Path(robot[0]).is_file():
                raise InputError(f"model {robot[0]!r}: {missing_urdf_message(robot[0], 'the current directory')}")
            model, urdf = RobotModel.from_urdf(*robot), robot[0]
        else:
            hint = example_robot_hint(robot[0]) + " (give it with its base and tool links)" if len(robot) == 1 else ""
            raise InputError(f"model: got {' '.join(robot)!r}, expected a shipped robot's name "
                             f"({', '.join(SHIPPED_ROBOTS)}) or URDF_PATH BASE_LINK TOOL_LINK{hint}")
    print(_model_summary(model, urdf))
    return EXIT_OK


COMMANDS = {"model": _model, "check": _check, "run": _run, "sweep": sweep_command, "replay": _replay,
            "summary": _summary}


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="surfctl", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True)
    p_model = sub.add_parser("model", help="print a robot model summary")
    p_model.add_argument("robot", nargs="*", default=["pa10"],
                         help="'pa10' (default) or: URDF_PATH BASE_LINK TOOL_LINK")
    p_run = sub.add_parser("run", help="run a scenario and write the log, summary and figures")
    p_run.add_argument("scenario", help="a shipped scenario's name ('paper') or a scenario TOML file")
    p_run.add_argument("--out", default=None, help="output directory (default: ./surfctl-<scenario name>); one "
                       "that holds results already is refused without --force")
    p_run.add_argument("--force", action="store_true", help="write over the results already in --out")
    _add_overrides(p_run)
    p_run.add_argument("--no-plots", action="store_true", help="skip the figures")
    p_run.add_argument("--no-replay", action="store_true", help="skip replay.html (the 3-D replay)")
    p_run.add_argument("--no-progress", action="store_true", help="no progress bar")
    p_run.add_argument("--no-fail", action="store_true",
                       help="exit 0 even when a claim fails (the claims table still says which)")
    p_check = sub.add_parser("check", help="validate a scenario and print what it resolves to")
    p_check.add_argument("scenario", help="a shipped scenario's name ('paper') or a scenario TOML file")
    _add_overrides(p_check)
    add_sweep_arguments(sub.add_parser("sweep", help="run many variants of a scenario in parallel, one results "
                                                     "table (docs/sweeps.md)"))
    _add_replay_parser(sub)
    p_summary = sub.add_parser("summary", help="print the claims table of a saved run, judged again from its log")
    p_summary.add_argument("log", help="a log.npz written by `surfctl run`, or the run's directory that holds it")
    p_summary.add_argument("--no-fail", action="store_true", help="exit 0 even when a claim fails")
    return parser


def main(argv: list[str] | None = None) -> int:
    """Run one command and return its exit code (the module's docstring); never raises but SystemExit.

    argparse exits 2 itself on a malformed command line. After that every exception is caught
    here: an input error is one line on stderr; anything else is a bug, whose traceback goes to
    a file (:func:`~surfctl.cli.arguments.report_internal_error`) rather than to the terminal.
    """
    args = build_parser().parse_args(argv)
    try:
        return COMMANDS[args.command](args)
    except (InputError, ScenarioError, SweepDependencyError) as exc:
        print(f"surfctl: error: {exc}", file=sys.stderr)
        return EXIT_INPUT
    except KeyboardInterrupt:
        print(f"surfctl: {args.command} interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except Exception as exc:  # noqa: BLE001 - the contract: no traceback on the terminal, exit 3
        report_internal_error(exc, getattr(args, "out_dir", None), argv)
        return EXIT_INTERNAL


if __name__ == "__main__":
    sys.exit(main())
