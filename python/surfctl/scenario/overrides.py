"""Overrides of a scenario's fields by dotted key: ``--set task.desired_force=3`` (docs/sweeps.md).

An override replaces one value of the parsed TOML document *before* the scenario reader
runs, so an overridden value is checked exactly like the same value written in the file and
a bad one gives the same :class:`ScenarioError` naming the field (``task.desired_force: got
-1, expected a number > 0``). A key the reader does not know is refused by the reader, with
its list of allowed keys, as in a file.

Keys are TOML dotted keys; an element of an array of tables is addressed by its index:
``surface.stiffness``, ``task.path.radii_s1s2``, ``obstacles[1].center``. Values are TOML
values (``3``, ``2.5``, ``true``, ``[0.4, -0.1, 0.1]``, ``"ode"``); a bare word that is not
a TOML value is taken as a string, so ``plant.type=kinematic`` works unquoted.

The Python API (``load_scenario``, ``parse_scenario``, ``surfctl.sweep``) takes overrides as
:data:`Overrides`: a mapping of dotted keys to Python values, ``{"task.desired_force": 2.5}``,
or the same as (key, value) pairs; :func:`as_overrides` turns either into the pairs.
"""
from __future__ import annotations

import copy
import json
import re
import sys
from typing import Any, Dict, Iterable, List, Mapping, Optional, Sequence, Tuple, Union

from .. import _format
from ..errors import ScenarioError
from .toml_values import type_name

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python < 3.11
    import tomli as tomllib  # type: ignore[no-redef]

__all__ = ["Override", "Overrides", "as_overrides", "parse_key", "parse_value", "parse_assignment", "apply_overrides", "override_text",
           "assignment_argument"]

#: One override: the dotted key and its value (a TOML value as Python: int, float, bool, str, list, dict).
Override = Tuple[str, Any]
#: Overrides as the Python API takes them: ``{key: value}``, or ``[(key, value), ...]``.
Overrides = Union[Mapping[str, Any], Iterable[Override], None]

_SEGMENT = re.compile(r"^([A-Za-z0-9_-]+)((?:\[\d+\])*)$")
_INDEX = re.compile(r"\[(\d+)\]")
#: A value starting with one of these is meant as TOML: when it does not parse, it is an error, not a string.
_TOML_OPENERS = ("[", "{", '"', "'")


def parse_key(key: str) -> List[Any]:
    """``obstacles[1].center`` -> ``["obstacles", 1, "center"]``; a ValueError names a malformed key."""
    if not key:
        raise ValueError("an override needs a key: KEY=VALUE with a dotted key such as task.desired_force")
    path: List[Any] = []
    for segment in key.split("."):
        m = _SEGMENT.match(segment)
        if not m:
            raise ValueError(f"override key {key!r}: {segment!r} is not a key (expected names such as "
                             "task.desired_force or obstacles[0].center)")
        path.append(m.group(1))
        path.extend(int(i) for i in _INDEX.findall(m.group(2)))
    return path


def parse_value(key: str, text: str) -> Any:
    """The TOML value of `text` (``3``, ``[1, 2]``, ``"x"``); a bare word that is not TOML is a string."""
    text = text.strip()
    try:
        return tomllib.loads(f"v = {text}")["v"]
    except tomllib.TOMLDecodeError as exc:
        if not text or text.startswith(_TOML_OPENERS):
            raise ValueError(f"override {key}={text}: not a TOML value ({exc})") from None
        return text


def parse_assignment(text: str) -> Override:
    """``"task.desired_force=3"`` -> ``("task.desired_force", 3)``; a ValueError names what is malformed."""
    key, sep, value = text.partition("=")
    if not sep:
        raise ValueError(f"override {text!r}: expected KEY=VALUE (e.g. task.desired_force=3)")
    key = key.strip()
    parse_key(key)
    return key, parse_value(key, value)


def as_overrides(overrides: Overrides, what: str = "overrides") -> List[Override]:
    """`overrides` as (key, value) pairs in their order: from a mapping, from pairs, or none for None.

    `what` names the argument in the TypeError of anything else (a string, a pair of three), so
    that a call with the wrong shape says what was expected rather than failing to unpack later.
    """
    if overrides is None:
        return []
    if isinstance(overrides, Mapping):
        pairs = list(overrides.items())
    elif isinstance(overrides, (str, bytes)):
        raise TypeError(f"{what}: got the string {overrides!r}, expected a mapping of dotted keys to values "
                        "(e.g. {'task.desired_force': 2.5}) or (key, value) pairs")
    else:
        try:
            pairs = [(p,) if isinstance(p, (str, bytes)) else tuple(p) for p in overrides]
        except TypeError:
            raise TypeError(f"{what}: got {type(overrides).__name__}, expected a mapping of dotted keys to "
                            "values or (key, value) pairs") from None
    for pair in pairs:
        if len(pair) != 2 or not isinstance(pair[0], str):
            raise TypeError(f"{what}: got the item {pair!r}, expected a (dotted key, value) pair such as "
                            "('task.desired_force', 2.5)")
    return [(k, v) for k, v in pairs]


def _field(path: Sequence[Any]) -> str:
    out = ""
    for p in path:
        out += f"[{p}]" if isinstance(p, int) else (f".{p}" if out else p)
    return out


def apply_overrides(document: Dict[str, Any], overrides: Sequence[Override], source: Optional[str] = None) -> Dict[str, Any]:
    """A deep copy of a parsed TOML document with each override's value put at its key.

    Missing tables on the way are created (``sensor.seed`` in a file without ``[sensor]``);
    walking through a value that is not a table, or an array index past the end, is a
    :class:`ScenarioError` naming the field, like the reader's own errors.
    """
    doc = copy.deepcopy(document)
    for key, value in overrides:
        path = parse_key(key)
        node: Any = doc
        for depth, part in enumerate(path[:-1]):
            here = _field(path[:depth + 1])
            nxt = path[depth + 1]
            if isinstance(part, int):
                if not isinstance(node, list) or part >= len(node):
                    size = len(node) if isinstance(node, list) else 0
                    raise ScenarioError(here, f"no element {part} to set {key} in: the array has {size} "
                                        f"element(s)", source)
                child = node[part]
            else:
                if part not in node:
                    node[part] = [] if isinstance(nxt, int) else {}
                child = node[part]
            want_list = isinstance(nxt, int)
            if want_list and not isinstance(child, list):
                raise ScenarioError(here, f"got {_format.value(child)} ({type_name(child)}), expected an array "
                                    f"of tables to set {key}", source)
            if not want_list and not isinstance(child, dict):
                raise ScenarioError(here, f"got {_format.value(child)} ({type_name(child)}), expected a table "
                                    f"to set {key}", source)
            node = child
        last = path[-1]
        if isinstance(last, int):
            if not isinstance(node, list) or last >= len(node):
                raise ScenarioError(_field(path), f"no element {last} to set: the array has "
                                    f"{len(node) if isinstance(node, list) else 0} element(s)", source)
        node[last] = copy.deepcopy(value)
    return doc


def override_text(override: Override) -> str:
    """``KEY=VALUE`` as one would type it after ``--set`` (the value as JSON, which TOML reads back the same)."""
    key, value = override
    if isinstance(value, str):
        return f"{key}={json.dumps(value)}"
    return f"{key}={_toml_text(value)}"


def _toml_text(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value)  # the shortest text that reads back to the same float
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_toml_text(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{k} = {_toml_text(v)}" for k, v in value.items()) + "}"
    if isinstance(value, str):
        return json.dumps(value)
    return str(value)


def assignment_argument(text: str) -> Override:
    """:func:`parse_assignment` as an argparse ``type``: a malformed override is a usage error (exit 2)."""
    import argparse

    try:
        return parse_assignment(text)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None
