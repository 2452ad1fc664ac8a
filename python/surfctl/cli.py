"""The ``surfctl`` command line.

    surfctl model [pa10 | URDF BASE TOOL]   print a robot model summary
"""
from __future__ import annotations

import argparse
import sys

import numpy as np

from . import RobotModel, pa10


def _model_summary(model: RobotModel) -> str:
    lower, upper = model.position_limits
    lines = [
        f"robot {model.name!r}: {model.dof} joints, chain {model.base_link} -> {model.tool_link}",
        f"moving mass {model.moving_mass:.3f} kg, dynamics {'available' if model.has_dynamics else 'unavailable'}",
        f"{'joint':<6}{'type':<12}{'lower':>9}{'upper':>9}{'vel max':>10}{'effort':>9}",
    ]
    for j, lo, hi, v in zip(model.joints, lower, upper, model.velocity_limits):
        lines.append(f"{j.name:<6}{j.type.name.lower():<12}{lo:>9.3f}{hi:>9.3f}{v:>10.3f}{j.effort:>9.1f}")
    q0 = np.zeros(model.dof)
    tip = model.forward_kinematics(q0)[:3, 3]
    lines.append(f"tool point at q = 0 (world): {np.array2string(tip, precision=4)}")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="surfctl", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True)
    p_model = sub.add_parser("model", help="print a robot model summary")
    p_model.add_argument("robot", nargs="*", default=["pa10"],
                         help="'pa10' (default) or: URDF_PATH BASE_LINK TOOL_LINK")
    args = parser.parse_args(argv)

    try:
        if args.command == "model":
            if args.robot == ["pa10"]:
                model = pa10()
            elif len(args.robot) == 3:
                model = RobotModel.from_urdf(*args.robot)
            else:
                parser.error("model: give 'pa10' or URDF_PATH BASE_LINK TOOL_LINK")
            print(_model_summary(model))
    except (ValueError, FileNotFoundError) as exc:
        print(f"surfctl: error: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
