"""Least-squares fit of a B-spline patch to a measured point grid: ``BSplineSurface.fit``.

The measured points form a grid ``points[i][j]`` (m rows along s2, k columns along s1), as a
scanner or a probe gives them; each point gets parameters (s1_j, s2_i) -- evenly spaced by
default, or by averaged chord length (L. Piegl and W. Tiller, "The NURBS Book", §9.2.1) -- and
the control grid of ``shape = (rows, cols)`` minimizes the sum of squared distances
Σ |g(s1_j, s2_i) − points[i][j]|². The design matrix of a tensor-product patch on a grid is
the Kronecker product B2 ⊗ B1 of the two basis matrices, so the least-squares solution is
P = B2⁺ X B1⁺ᵀ per coordinate (one small pseudo-inverse per direction). The basis is the
library's (``_core.bspline_basis_matrix``), the same one the surface evaluates.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Optional, Sequence, Tuple

import numpy as np

from .. import _core

__all__ = ["BSplineFit", "fit"]


@dataclass(frozen=True)
class BSplineFit:
    """A fitted patch and how well it fits: residuals[i, j] = |g(s1_j, s2_i) − points[i][j]| (m)."""
    surface: _core.BSplineSurface
    residuals: np.ndarray
    params_s1: np.ndarray
    params_s2: np.ndarray

    @property
    def max_error(self) -> float:
        return float(self.residuals.max())

    @property
    def rms_error(self) -> float:
        return float(np.sqrt(np.mean(self.residuals ** 2)))


def _chord_params(points: np.ndarray, axis: int) -> np.ndarray:
    """Averaged chord-length parameters along `axis` (1: along s1, the columns; 0: along s2)."""
    steps = np.linalg.norm(np.diff(points, axis=axis), axis=2)
    lengths = steps.sum(axis=axis)
    if np.any(lengths <= 0.0):
        raise ValueError("BSplineSurface.fit: a row or column of points has zero length; chord-length "
                         "parameters need distinct points (use parametrization='uniform')")
    cum = np.cumsum(steps, axis=axis) / np.expand_dims(lengths, axis)
    mean = cum.mean(axis=1 - axis)
    return np.concatenate([[0.0], mean])


def fit(points, shape: Tuple[int, int], degree: int = 3, parametrization: str = "uniform",
        params: Optional[Tuple[Sequence[float], Sequence[float]]] = None, flip_normal: bool = False,
        thickness: float = 0.2) -> BSplineFit:
    """Fit a (rows, cols) control grid to the (m, k, 3) point grid `points` (m >= rows, k >= cols).

    `parametrization` is "uniform" (evenly spaced) or "chord" (averaged chord length); `params`
    = (s1 values for the k columns, s2 values for the m rows) overrides it. Returns a
    :class:`BSplineFit`; the surface itself validates the result like any other
    (``BSplineSurface(...)``). Bad input is a ValueError naming the argument.
    """
    x = np.asarray(points, dtype=float)
    if x.ndim != 3 or x.shape[2] != 3:
        raise ValueError(f"BSplineSurface.fit: points has shape {x.shape}, expected (m, k, 3): a grid of m rows "
                         "(along s2) of k points (along s1)")
    if not np.all(np.isfinite(x)):
        i, j, _ = np.argwhere(~np.isfinite(x))[0]
        raise ValueError(f"BSplineSurface.fit: points[{i}][{j}] = {tuple(float(v) for v in x[i, j])}, expected finite coordinates")
    try:
        rows, cols = (int(v) for v in shape)
    except (TypeError, ValueError):
        raise ValueError(f"BSplineSurface.fit: shape = {shape!r}, expected (rows, cols)") from None
    for name, n, count in (("rows", rows, x.shape[0]), ("cols", cols, x.shape[1])):
        if not degree + 1 <= n <= count:
            raise ValueError(f"BSplineSurface.fit: shape {name} = {n}, expected degree + 1 = {degree + 1} <= {name} "
                             f"<= {count} (the measured grid's {'rows' if name == 'rows' else 'columns'})")
    if params is not None:
        s1, s2 = (np.asarray(p, dtype=float) for p in params)
        if s1.shape != (x.shape[1],) or s2.shape != (x.shape[0],):
            raise ValueError(f"BSplineSurface.fit: params has lengths ({s1.size}, {s2.size}), expected "
                             f"({x.shape[1]}, {x.shape[0]}) (one s1 per column, one s2 per row)")
    elif parametrization == "uniform":
        s1, s2 = np.linspace(0.0, 1.0, x.shape[1]), np.linspace(0.0, 1.0, x.shape[0])
    elif parametrization == "chord":
        s1, s2 = _chord_params(x, 1), _chord_params(x, 0)
    else:
        raise ValueError(f"BSplineSurface.fit: parametrization = {parametrization!r}, expected 'uniform' or 'chord'")
    b1 = _core.bspline_basis_matrix(cols, degree, s1)
    b2 = _core.bspline_basis_matrix(rows, degree, s2)
    for name, b, n in (("s1", b1, cols), ("s2", b2, rows)):
        if np.linalg.matrix_rank(b) < n:
            raise ValueError(f"BSplineSurface.fit: the {name} parameters leave some of the {n} basis functions without "
                             "enough points (rank-deficient least squares); use more points or fewer control points")
    p1, p2 = np.linalg.pinv(b1), np.linalg.pinv(b2)
    control = np.einsum("ri,ijk,cj->rck", p2, x, p1)
    surface = _core.BSplineSurface(control, degree, flip_normal, thickness)
    fitted = np.einsum("ir,rck,jc->ijk", b2, control, b1)
    return BSplineFit(surface=surface, residuals=np.linalg.norm(fitted - x, axis=2), params_s1=s1, params_s2=s2)
