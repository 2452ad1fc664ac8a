"""The C++ enumerations that the log and the events store as integers, as Python IntEnums.

``log.phase == TaskPhase.TRACK`` works on numpy arrays (the bound ``_core`` enums do not
compare with integers); the members and their values are taken from ``_core``, so the two
cannot disagree.
"""
from __future__ import annotations

import enum

from .. import _core

__all__ = ["TaskPhase", "NavigationMode", "PlantEventType", "phase_name", "collision_name"]


def _int_enum(core_enum) -> type:
    members = {name: int(member) for name, member in core_enum.__members__.items()}
    return enum.IntEnum(core_enum.__name__, members, module=__name__)


#: log.phase: APPROACH, STABILIZE, TRACK, DONE, MOVE (4: the moves in contact, between STABILIZE and TRACK).
TaskPhase = _int_enum(_core.TaskPhase)
#: log.mode: A (free space), B (in the belt zone).
NavigationMode = _int_enum(_core.NavigationMode)
#: The index of a collision event: which pair collided.
PlantEventType = _int_enum(_core.PlantEventType)

_COLLISION_NAMES = {
    PlantEventType.LINK_OBSTACLE_COLLISION: "link-obstacle",
    PlantEventType.LINK_SURFACE_COLLISION: "link-surface",
    PlantEventType.TIP_OBSTACLE_COLLISION: "tip-obstacle",
    PlantEventType.LINK_LINK_COLLISION: "link-link",
    PlantEventType.NON_FINITE_STATE: "non-finite",
}


def phase_name(value: int) -> str:
    """"approach", "stabilize", "track", "done", "move"; the number itself for a value that is no phase."""
    try:
        return TaskPhase(int(value)).name.lower()
    except ValueError:
        return str(value)


def collision_name(value: int) -> str:
    """What collided, by a collision event's index: "link-obstacle", ..., "non-finite"."""
    try:
        return _COLLISION_NAMES[PlantEventType(int(value))]
    except (ValueError, KeyError):
        return str(value)
