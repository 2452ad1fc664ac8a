"""Loading a scenario: a TOML description of a whole surface task (docs/scenario-format.md).

    scenario = load_scenario("paper")            # the shipped paper scenario
    scenario = load_scenario("my_task.toml")     # a file
    scenario = parse_scenario(toml_text)         # a string
    scenario = load_scenario("paper", overrides=[("task.desired_force", 3.0)])  # --set

Overrides (:mod:`surfctl.scenario.overrides`) replace values of the parsed document before it is
read, so they are checked like the file's own values.

Every field is checked when the file is read (:mod:`surfctl.scenario.read_scenario`), and then what
needs the C++ objects one at a time (:func:`surfctl.scenario.setup_checks.check_geometry`: the belt
zone against the surface's curvature, the limit overrides against the robot's joint
count), so a scenario that loads is one that :class:`surfctl.Simulation` can build (the
inverse kinematics of the start and the target and the checks of the robot and the scene
together — obstacles against the surface and the base, a start configuration in
collision, a target off the surface, a path that cannot be time-scaled — can still fail
there). Errors are :class:`ScenarioError` naming the field.
"""
from __future__ import annotations

import sys
from pathlib import Path
from typing import Any, Dict, Optional, Sequence

from ..errors import ScenarioError
from ..native.models import data_path
from .overrides import Override, apply_overrides
from .read_scenario import read_scenario
from .setup_checks import check_geometry
from .spec import Scenario

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python < 3.11
    import tomli as tomllib  # type: ignore[no-redef]

__all__ = ["load_scenario", "parse_scenario", "scenario_from_dict", "scenario_path"]


def scenario_from_dict(data: Dict[str, Any], *, source: Optional[str] = None, name: str = "scenario",
                       base_dir: Optional[Path] = None, overrides: Sequence[Override] = ()) -> Scenario:
    """Validate a scenario given as the dict a TOML file parses to (for programmatic use and tests)."""
    if overrides:
        data = apply_overrides(data, overrides, source)
    scenario = read_scenario(data, source, name, base_dir)
    check_geometry(scenario)
    return scenario


def parse_scenario(text: str, *, source: Optional[str] = None, name: str = "scenario",
                   base_dir: Optional[Path] = None, overrides: Sequence[Override] = ()) -> Scenario:
    """Parse and validate a scenario from TOML text (relative URDF paths resolve against base_dir)."""
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ScenarioError("(toml)", f"not valid TOML: {exc}", source) from None
    return scenario_from_dict(data, source=source, name=name, base_dir=base_dir, overrides=overrides)


def scenario_path(name_or_path) -> Path:
    """The file of a scenario given as a shipped name ("paper") or a TOML file path."""
    p = Path(str(name_or_path))
    if not p.suffix and not p.exists():
        try:
            p = data_path(f"{p.name}.toml")
        except FileNotFoundError:
            raise ScenarioError("(file)", f"no scenario named {str(name_or_path)!r}: give a shipped scenario name "
                                "(e.g. 'paper') or a path to a .toml file") from None
    if not p.exists():
        raise ScenarioError("(file)", f"scenario file {str(p)!r} does not exist")
    return p


def load_scenario(name_or_path, overrides: Sequence[Override] = ()) -> Scenario:
    """Load a scenario: a shipped one by name ("paper") or a TOML file path, with overrides (KEY, value)."""
    p = scenario_path(name_or_path)
    return parse_scenario(p.read_text(encoding="utf-8"), source=str(p), name=p.stem, base_dir=p.parent,
                          overrides=overrides)
