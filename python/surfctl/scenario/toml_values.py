"""Reading TOML values: typed, validated getters for the table readers of a scenario file.

Each check takes the field's dotted path, the value found and the file it came from, and
returns the value converted (floats, tuples) or raises a :class:`ScenarioError` naming
the path, the value and what was expected. :class:`Table` reads one table and refuses
the keys it does not know, listing the allowed ones.
"""
from __future__ import annotations

import math
from typing import Any, Callable, Optional, Sequence, Tuple

from .. import _format
from ..errors import ScenarioError

__all__ = ["Table", "type_name", "number", "positive", "non_negative", "integer", "boolean", "string", "choice",
           "vector", "positive_vector", "check_interval"]


def type_name(value: Any) -> str:
    if isinstance(value, bool):
        return "a boolean"
    if isinstance(value, int):
        return "an integer"
    if isinstance(value, float):
        return "a float"
    if isinstance(value, str):
        return "a string"
    if isinstance(value, list):
        return "an array"
    if isinstance(value, dict):
        return "a table"
    return type(value).__name__


def number(path: str, value: Any, source: Optional[str]) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ScenarioError(path, f"got {_format.value(value)} ({type_name(value)}), expected a number", source)
    v = float(value)
    if not math.isfinite(v):
        raise ScenarioError(path, f"got {_format.value(value)}, expected a finite number (no NaN or infinity)", source)
    return v


def positive(path: str, value: Any, source: Optional[str]) -> float:
    v = number(path, value, source)
    if v <= 0.0:
        raise ScenarioError(path, f"got {_format.value(value)}, expected a number > 0", source)
    return v


def non_negative(path: str, value: Any, source: Optional[str]) -> float:
    v = number(path, value, source)
    if v < 0.0:
        raise ScenarioError(path, f"got {_format.value(value)}, expected a number >= 0", source)
    return v


def integer(path: str, value: Any, source: Optional[str], minimum: Optional[int] = None) -> int:
    if isinstance(value, bool) or not isinstance(value, int):
        raise ScenarioError(path, f"got {_format.value(value)} ({type_name(value)}), expected an integer", source)
    if minimum is not None and value < minimum:
        raise ScenarioError(path, f"got {_format.number(value)}, expected an integer >= {minimum}", source)
    return int(value)


def boolean(path: str, value: Any, source: Optional[str]) -> bool:
    if not isinstance(value, bool):
        raise ScenarioError(path, f"got {_format.value(value)} ({type_name(value)}), expected true or false", source)
    return value


def string(path: str, value: Any, source: Optional[str]) -> str:
    if not isinstance(value, str):
        raise ScenarioError(path, f"got {_format.value(value)} ({type_name(value)}), expected a string", source)
    if not value:
        raise ScenarioError(path, "got an empty string, expected a non-empty string", source)
    return value


def choice(path: str, value: Any, source: Optional[str], choices: Sequence[str]) -> str:
    if not isinstance(value, str) or value not in choices:
        raise ScenarioError(path, f"got {_format.value(value)}, expected one of {_format.choices(choices)}", source)
    return value


def vector(path: str, value: Any, source: Optional[str], length: Optional[int] = None) -> Tuple[float, ...]:
    if not isinstance(value, list):
        what = f"an array of {length} numbers" if length else "an array of numbers"
        raise ScenarioError(path, f"got {_format.value(value)} ({type_name(value)}), expected {what}", source)
    if length is not None and len(value) != length:
        raise ScenarioError(path, f"got {_format.value(value)} ({len(value)} entries), expected an array of {length} "
                            "numbers", source)
    if length is None and not value:
        raise ScenarioError(path, "got an empty array, expected an array of numbers", source)
    return tuple(number(f"{path}[{i}]", v, source) for i, v in enumerate(value))


def positive_vector(path: str, value: Any, source: Optional[str], length: Optional[int] = None) -> Tuple[float, ...]:
    """A :func:`vector` whose entries are all > 0 (an entry that is not names itself: ``path[i]``)."""
    v = vector(path, value, source, length)
    for i, x in enumerate(v):
        if x <= 0.0:
            raise ScenarioError(f"{path}[{i}]", f"got {_format.number(x)}, expected a number > 0", source)
    return v


def check_interval(path: str, value: Optional[float], source: Optional[str], ok: Callable[[float], bool],
                   interval: str) -> None:
    """Refuse a number already read (None: not given) unless ``ok(value)``; `interval` is what was expected."""
    if value is not None and not ok(value):
        raise ScenarioError(path, f"got {_format.number(value)}, expected a number {interval}", source)


class Table:
    """Reads one TOML table: typed getters that record the keys used, then `finish()` rejects the rest."""

    def __init__(self, path: str, data: Any, source: Optional[str], allowed: Sequence[str]):
        if not isinstance(data, dict):
            raise ScenarioError(path, f"got {_format.value(data)} ({type_name(data)}), expected a table", source)
        self.path, self.data, self.source, self.allowed = path, data, source, tuple(allowed)
        unknown = [k for k in data if k not in self.allowed]
        if unknown:
            key = unknown[0]
            allowed_list = ", ".join(self.allowed)
            raise ScenarioError(self.field(key), f"unknown key; allowed keys in [{path}]: {allowed_list}", source)

    def field(self, key: str) -> str:
        return f"{self.path}.{key}" if self.path else key

    def has(self, key: str) -> bool:
        return key in self.data

    def required(self, key: str) -> Any:
        if key not in self.data:
            raise ScenarioError(self.field(key), "missing required field", self.source)
        return self.data[key]

    def get(self, key: str, check, default: Any = None, *args) -> Any:
        if key not in self.data:
            return default
        return check(self.field(key), self.data[key], self.source, *args)

    def need(self, key: str, check, *args) -> Any:
        return check(self.field(key), self.required(key), self.source, *args)

