"""Robot models shipped with surfctl."""
from __future__ import annotations

import sysconfig
from importlib import resources
from pathlib import Path
from typing import List, Sequence

from .._core import RobotModel


def data_path(name: str) -> Path:
    """Path of a file in the package's data directory (robot models, scenarios)."""
    path = Path(str(resources.files("surfctl") / "data" / name))
    if not path.exists():
        available = sorted(p.name for p in path.parent.iterdir())
        raise FileNotFoundError(f"surfctl has no data file {name!r}; available: {available}")
    return path


#: The robot names ``robot.urdf`` and ``surfctl model`` take besides a URDF file's path.
SHIPPED_ROBOTS = ("pa10",)


def shipped_scenarios() -> List[str]:
    """The names of the scenarios shipped in the data directory ("paper", ...), sorted."""
    return sorted(p.stem for p in Path(str(resources.files("surfctl") / "data")).glob("*.toml"))


def example_robot_urdfs(name: str) -> List[Path]:
    """The URDF files of the example-robot-data package whose file name starts with `name`, if it is installed.

    surfctl does not resolve these by name; a message about a missing ``robot.urdf`` lists them so
    that a bare robot name ("ur10") leads to the file to give instead.
    """
    robots = Path(sysconfig.get_paths()["purelib"]) / "cmeel.prefix" / "share" / "example-robot-data" / "robots"
    stem = Path(name).name.lower()
    if not stem or not robots.is_dir():
        return []
    return sorted(p for p in robots.glob("*/urdf/*.urdf") if p.name.lower().startswith(stem))


def pa10(tool_offset: Sequence[float] = (0.0, 0.0, 0.0)) -> RobotModel:
    """The Mitsubishi PA10-7C (docs/pa10.md), chain base_link -> tool_link.

    ``tool_offset`` is the tool tip in the tool (flange) frame, in metres.
    """
    return RobotModel.from_urdf(str(data_path("pa10.urdf")), "base_link", "tool_link", tool_offset)
