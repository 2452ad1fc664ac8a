"""The control grid of a ``[surface] type = "bspline"`` (docs/scenario-format.md): inline
(``control_points``, an array of rows of [x, y, z]) or from a file (``control_points_file``,
.npy or .csv). The messages are those of the C++ reader (cpp/src/scenario/control_points.cpp),
so both refuse the same files alike. The grid's shape (rows, counts, ragged rows) is checked by
the surface itself (``BSplineSurface``), in both languages.
"""
from __future__ import annotations

from pathlib import Path
from typing import Any, Optional, Tuple

import numpy as np

from .. import _format
from ..errors import ScenarioError
from .toml_values import type_name, vector

__all__ = ["control_points_from_toml", "control_points_from_file"]

Grid = Tuple[Tuple[Tuple[float, float, float], ...], ...]
_FIELD = "surface.control_points_file"


def control_points_from_toml(data: Any, source: Optional[str]) -> Grid:
    path = "surface.control_points"
    if not isinstance(data, list):
        raise ScenarioError(path, f"got {_format.value(data)} ({type_name(data)}), expected an array of rows of "
                            "[x, y, z] points", source)
    rows = []
    for r, row in enumerate(data):
        if not isinstance(row, list):
            raise ScenarioError(f"{path}[{r}]", f"got {_format.value(row)} ({type_name(row)}), expected an array of "
                                "[x, y, z] points", source)
        rows.append(tuple(vector(f"{path}[{r}][{k}]", q, source, 3) for k, q in enumerate(row)))
    return tuple(rows)


def _from_flat_rows(rows) -> Grid:
    return tuple(tuple(tuple(float(v) for v in r[k:k + 3]) for k in range(0, len(r) - 2, 3)) for r in rows)


def _read_npy(path: Path, shown: str, source: Optional[str]) -> Grid:
    bad = f'got "{shown}": '
    with open(path, "rb") as f:
        try:
            version = np.lib.format.read_magic(f)
            header = (np.lib.format.read_array_header_1_0 if version[0] == 1 else np.lib.format.read_array_header_2_0)
            shape, fortran, dtype = header(f)
        except ValueError:
            raise ScenarioError(_FIELD, bad + "not a .npy file", source) from None
        if dtype.str != "<f8" or fortran or len(shape) != 3 or shape[2] != 3:
            raise ScenarioError(_FIELD, bad + f"an array of dtype '{dtype.str}' and shape {tuple(shape)}"
                                + (" (Fortran order)" if fortran else "")
                                + ", expected a C-order float64 ('<f8') array of shape (rows, cols, 3)", source)
        count = shape[0] * shape[1] * 3
        data = np.frombuffer(f.read(), dtype="<f8")
    if data.size < count:
        raise ScenarioError(_FIELD, bad + "the file is shorter than its header says", source)
    return _from_flat_rows(data[:count].reshape(shape[0], shape[1] * 3).tolist())


def _read_csv(path: Path, shown: str, source: Optional[str]) -> Grid:
    rows = []
    for number, line in enumerate(path.read_text().splitlines(), start=1):
        if not line.strip(" \t") or line.strip(" \t").startswith("#"):
            continue
        row = []
        for cell in line.split(","):
            text = cell.strip(" \t")
            try:
                row.append(float(text))
            except ValueError:
                raise ScenarioError(_FIELD, f"got \"{shown}\": line {number}: '{text}' is not a number",
                                    source) from None
        if len(row) % 3:
            raise ScenarioError(_FIELD, f"got \"{shown}\": line {number} has {len(row)} numbers, expected x, y, z for "
                                "each point of the row (a multiple of 3)", source)
        rows.append(row)
    return _from_flat_rows(rows)


def control_points_from_file(path: Path, shown: str, source: Optional[str]) -> Grid:
    if not path.is_file():
        raise ScenarioError(_FIELD, f'got "{shown}": no such file', source)
    if path.suffix == ".npy":
        return _read_npy(path, shown, source)
    if path.suffix == ".csv":
        return _read_csv(path, shown, source)
    raise ScenarioError(_FIELD, f'got "{shown}": expected a .npy or .csv file', source)
