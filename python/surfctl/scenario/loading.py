"""Loading a scenario: a TOML description of a whole surface task (docs/scenario-format.md).

    scenario = load_scenario("paper")            # the shipped paper scenario
    scenario = load_scenario("my_task.toml")     # a file
    scenario = parse_scenario(toml_text)         # a string
    scenario = load_scenario("paper", overrides={"task.desired_force": 3.0})  # as --set does

Overrides (:mod:`surfctl.scenario.overrides`) replace values of the parsed document before it is
read, so they are checked like the file's own values; they are a mapping of dotted keys to
values, or (key, value) pairs.

A scenario argument names a file by one rule (:func:`scenario_path`): a word that is the name of
a shipped scenario ("paper", "panel") is that scenario, whatever the current directory holds;
anything else is the path of a TOML file, and a directory is never a scenario.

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
from typing import Any, Dict, Optional, Tuple

from ..errors import ScenarioError
from ..native.models import data_path, shipped_scenarios
from .overrides import Overrides, apply_overrides, as_overrides
from .read_scenario import read_scenario
from .setup_checks import check_geometry
from .spec import Scenario

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python < 3.11
    import tomli as tomllib  # type: ignore[no-redef]

__all__ = ["load_scenario", "parse_scenario", "scenario_from_dict", "scenario_path", "read_scenario_file",
           "parse_document"]


def scenario_from_dict(data: Dict[str, Any], *, source: Optional[str] = None, name: str = "scenario",
                       base_dir: Optional[Path] = None, overrides: Overrides = None) -> Scenario:
    """Validate a scenario given as the dict a TOML file parses to (for programmatic use and tests)."""
    pairs = as_overrides(overrides)
    if pairs:
        data = apply_overrides(data, pairs, source)
    scenario = read_scenario(data, source, name, base_dir)
    check_geometry(scenario)
    return scenario


def parse_scenario(text: str, *, source: Optional[str] = None, name: str = "scenario",
                   base_dir: Optional[Path] = None, overrides: Overrides = None) -> Scenario:
    """Parse and validate a scenario from TOML text (relative URDF paths resolve against base_dir)."""
    return scenario_from_dict(parse_document(text, source), source=source, name=name, base_dir=base_dir,
                              overrides=overrides)


def parse_document(text: str, source: Optional[str] = None) -> Dict[str, Any]:
    """The TOML document of a scenario's text, not yet read; invalid TOML is a ScenarioError of ``(toml)``."""
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ScenarioError("(toml)", f"not valid TOML: {exc}", source) from None


def scenario_path(name_or_path) -> Path:
    """The file of a scenario argument: a shipped scenario's name ("paper"), else a TOML file's path.

    The name comes first so that a folder or file called ``paper`` in the current directory
    (a run's output, say) does not shadow the shipped scenario; ``./paper`` is the path. A
    directory is never a scenario. Errors are a :class:`ScenarioError` of the field ``scenario``.
    """
    text = str(name_or_path)
    p = Path(text)
    shipped = shipped_scenarios()
    if text in shipped:
        return data_path(f"{text}.toml")
    names = ", ".join(shipped)
    if p.is_dir():
        raise ScenarioError("scenario", f"got {text!r}, which is a directory; expected a scenario TOML file or a "
                            f"shipped scenario's name ({names})")
    if not p.is_file():
        what = "no such file" if p.suffix or len(p.parts) > 1 else "no shipped scenario of that name and no such file"
        raise ScenarioError("scenario", f"got {text!r}: {what}; expected a scenario TOML file or a shipped "
                            f"scenario's name ({names})")
    return p


def read_scenario_file(name_or_path) -> Tuple[Path, str]:
    """The scenario's file (:func:`scenario_path`) and its text; an unreadable file is a ScenarioError."""
    p = scenario_path(name_or_path)
    try:
        return p, p.read_text(encoding="utf-8")
    except UnicodeDecodeError:
        raise ScenarioError("scenario", f"got {str(name_or_path)!r}: not a text file (not UTF-8); expected a "
                            "scenario TOML file") from None
    except OSError as exc:
        raise ScenarioError("scenario", f"got {str(name_or_path)!r}: cannot be read ({exc.strerror or exc})") from None


def load_scenario(name_or_path, overrides: Overrides = None) -> Scenario:
    """Load a scenario: a shipped one by name ("paper") or a TOML file path, with overrides
    (``{"task.desired_force": 2.5}``, or (key, value) pairs)."""
    p, text = read_scenario_file(name_or_path)
    return parse_scenario(text, source=str(p), name=p.stem, base_dir=p.parent, overrides=overrides)
