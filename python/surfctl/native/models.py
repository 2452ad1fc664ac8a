"""Robot models shipped with surfctl."""
from __future__ import annotations

from importlib import resources
from pathlib import Path
from typing import Sequence

from .._core import RobotModel


def data_path(name: str) -> Path:
    """Path of a file in the package's data directory (robot models, scenarios)."""
    path = Path(str(resources.files("surfctl") / "data" / name))
    if not path.exists():
        available = sorted(p.name for p in path.parent.iterdir())
        raise FileNotFoundError(f"surfctl has no data file {name!r}; available: {available}")
    return path


def pa10(tool_offset: Sequence[float] = (0.0, 0.0, 0.0)) -> RobotModel:
    """The Mitsubishi PA10-7C (docs/pa10.md), chain base_link -> tool_link.

    ``tool_offset`` is the tool tip in the tool (flange) frame, in metres.
    """
    return RobotModel.from_urdf(str(data_path("pa10.urdf")), "base_link", "tool_link", tool_offset)
