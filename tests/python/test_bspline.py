"""The B-spline patch through Python (docs/geometry.md, "B-spline patch"): the evaluation against
an independent de Boor written here, normals and curvatures against finite differences, the
closest point against brute force on dense samples, the least-squares fit, and the named errors
of bad input (the same messages as the C++ tests, tests/cpp/geometry/test_bspline_surface.cpp)."""
import math

import numpy as np
import pytest

import surfctl
from surfctl import _core


def _knot(i, n, p):
    return 0.0 if i <= p else 1.0 if i >= n else (i - p) / (n - p)


def _basis(i, p, s, n, degree):
    """Cox–de Boor recursion on the clamped uniform knots (s = 1 belongs to the last span)."""
    if p == 0:
        a, b = _knot(i, n, degree), _knot(i + 1, n, degree)
        return float((b >= 1.0 > a) if s >= 1.0 else (a <= s < b))
    out = 0.0
    a, b = _knot(i, n, degree), _knot(i + p, n, degree)
    c, d = _knot(i + 1, n, degree), _knot(i + p + 1, n, degree)
    if b > a:
        out += (s - a) / (b - a) * _basis(i, p - 1, s, n, degree)
    if d > c:
        out += (d - s) / (d - c) * _basis(i + 1, p - 1, s, n, degree)
    return out


def _de_boor(grid, degree, s1, s2):
    rows, cols = grid.shape[:2]
    w1 = np.array([_basis(c, degree, s1, cols, degree) for c in range(cols)])
    w2 = np.array([_basis(r, degree, s2, rows, degree) for r in range(rows)])
    return np.einsum("r,c,rck->k", w2, w1, grid)


def _panel(rows=6, cols=7, bend=1.0):
    rng = np.random.default_rng(7)
    x = np.linspace(-0.3, 0.3, cols)[None, :].repeat(rows, 0)
    y = np.linspace(-0.25, 0.25, rows)[:, None].repeat(cols, 1)
    z = bend * (0.5 * x ** 2 - 0.3 * y ** 2 + 0.2 * x * y) + rng.uniform(-0.01, 0.01, x.shape)
    return np.stack([x, y, z], axis=2)


@pytest.mark.parametrize("degree", [3, 4, 5])
def test_point_matches_de_boor(degree):
    grid = _panel(7, 8)
    s = surfctl.BSplineSurface(grid, degree=degree)
    rng = np.random.default_rng(degree)
    for s1, s2 in [(0.0, 1.0), (1.0, 0.0)] + [tuple(v) for v in rng.uniform(0, 1, (60, 2))]:
        np.testing.assert_allclose(s.point(s1, s2), _de_boor(grid, degree, s1, s2), atol=1e-14)
    assert s.param_bounds().s1_min == 0.0 and s.param_bounds().s2_max == 1.0
    assert s.shape == (7, 8) and s.control_points.shape == (7, 8, 3)


def test_normal_and_curvatures_match_finite_differences():
    s = surfctl.BSplineSurface(_panel(bend=3.0))
    flipped = surfctl.BSplineSurface(_panel(bend=3.0), flip_normal=True)
    h = 1e-6
    for s1, s2 in [(0.1, 0.2), (0.5, 0.5), (0.85, 0.7)]:
        d1 = (s.point(s1 + h, s2) - s.point(s1 - h, s2)) / (2 * h)
        d2 = (s.point(s1, s2 + h) - s.point(s1, s2 - h)) / (2 * h)
        n = np.cross(d1, d2) / np.linalg.norm(np.cross(d1, d2))
        np.testing.assert_allclose(s.normal(s1, s2), n, atol=1e-8)
        np.testing.assert_allclose(flipped.normal(s1, s2), -n, atol=1e-8)
        J = np.column_stack([d1, d2])
        dN = np.column_stack([(s.normal(s1 + h, s2) - s.normal(s1 - h, s2)) / (2 * h),
                              (s.normal(s1, s2 + h) - s.normal(s1, s2 - h)) / (2 * h)])
        shape_op = np.linalg.solve(J.T @ J, J.T @ dN)
        np.testing.assert_allclose(np.sort(np.linalg.eigvals(shape_op).real), s.principal_curvatures(s1, s2),
                                   rtol=1e-5, atol=1e-6)
    kmax = max(np.abs(s.principal_curvatures(a, b)).max() for a in np.linspace(0, 1, 61) for b in np.linspace(0, 1, 61))
    assert s.min_radius_of_curvature() <= 1.0 / kmax + 1e-12
    assert s.min_radius_of_curvature() > 0.999 / kmax


def _brute_force_distance(s, samples, grid, p):
    """The nearest of the dense samples, then 20 rounds of a 7 x 7 grid shrinking around the best."""
    k = int(np.argmin(np.linalg.norm(samples - p, axis=1)))
    best = np.array([grid[k % grid.size], grid[k // grid.size]])
    best_d = np.linalg.norm(samples[k] - p)
    h = grid[1] - grid[0]
    for _ in range(20):
        centre = best.copy()
        for a in np.linspace(-h, h, 7):
            for b in np.linspace(-h, h, 7):
                t = np.clip(centre + (a, b), 0.0, 1.0)
                d = np.linalg.norm(s.point(*t) - p)
                if d < best_d:
                    best_d, best = d, t
        h *= 0.5
    return best_d


def test_project_matches_brute_force_near_far_at_the_border_and_behind():
    s = surfctl.BSplineSurface(_panel(bend=3.0))
    grid = np.linspace(0.0, 1.0, 301)
    samples = np.array([[s.point(a, b) for a in grid] for b in grid]).reshape(-1, 3)
    rng = np.random.default_rng(1)
    kinds = {"near": 0, "far": 0, "border": 0, "behind": 0}
    for k in range(80):
        if k % 2:  # near: within 3 cm of a random patch point, either side
            a, b = rng.uniform(-0.05, 1.05, 2).clip(0.0, 1.0)
            p = s.point(a, b) + rng.uniform(-0.03, 0.03) * s.normal(a, b)
        else:
            p = np.array([rng.uniform(-0.45, 0.45), rng.uniform(-0.4, 0.4), 0.2 + rng.uniform(-0.6, 0.6)])
        pr = s.project(p)
        d = np.linalg.norm(s.point(*pr.params) - p)
        brute = _brute_force_distance(s, samples, grid, p)
        assert d <= brute + 1e-12, p  # never worse than the brute force
        assert d > brute - 1e-9, p
        foot = s.point(*pr.params)
        kinds["near" if d < 0.05 else "far"] += 1
        kinds["border"] += bool(np.any((pr.params <= 0.0) | (pr.params >= 1.0)))
        kinds["behind"] += bool(np.dot(p - foot, s.normal(*pr.params)) < 0.0)
    assert min(kinds.values()) >= 10, kinds


def test_slab_border_and_belt():
    s = surfctl.BSplineSurface(_panel(bend=3.0), thickness=0.1)
    x, n = s.point(0.5, 0.5), s.normal(0.5, 0.5)
    assert s.signed_distance(x + 0.03 * n) == pytest.approx(0.03, abs=1e-10)
    assert s.signed_distance(x - 0.03 * n) == pytest.approx(-0.03, abs=1e-10)
    assert s.signed_distance(x - 0.25 * n) == pytest.approx(0.15, abs=1e-10)  # behind the slab: outside
    assert s.solid_half_thickness() == pytest.approx(0.05)
    e, grad = s.border_insets(x + 0.01 * n)
    assert e.shape == (4,) and grad.shape == (4, 3) and np.all(e > 0.1)
    belt = _core.BeltZone(s, 0.02, 0.01, 0.005)
    assert belt.state(x + (0.01 - 0.03 + 0.005) * n).region == _core.BeltRegion.INTERNAL_BELT
    edge = s.point(0.99, 0.5) + (0.01 - 0.03 + 0.005) * s.normal(0.99, 0.5)
    assert belt.state(edge).region == _core.BeltRegion.OUTSIDE  # within the lateral margin of the border
    assert "inside the BSplineSurface's border" in belt.border_problem(s.point(0.99, 0.5))


def test_fit_recovers_a_patch_from_its_own_samples():
    truth = surfctl.BSplineSurface(_panel(6, 7, 1.0))
    s1, s2 = np.linspace(0, 1, 15), np.linspace(0, 1, 12)
    points = np.array([[truth.point(a, b) for a in s1] for b in s2])
    fit = surfctl.BSplineSurface.fit(points, shape=(6, 7))
    assert isinstance(fit, surfctl.BSplineFit)
    assert fit.max_error < 1e-9
    np.testing.assert_allclose(fit.surface.control_points, truth.control_points, atol=1e-9)
    # Noisy measurements: the reported error is the residual, near the noise level.
    rng = np.random.default_rng(2)
    noisy = points + rng.normal(0.0, 1e-3, points.shape)
    nf = surfctl.BSplineSurface.fit(noisy, shape=(6, 7), thickness=0.05)  # noise bends it: smaller rho_m
    fitted = np.array([[nf.surface.point(a, b) for a in s1] for b in s2])
    np.testing.assert_allclose(nf.residuals, np.linalg.norm(fitted - noisy, axis=2), atol=1e-12)
    assert 0.5e-3 < nf.rms_error < 2e-3 and nf.max_error >= nf.rms_error
    chord = surfctl.BSplineSurface.fit(points, shape=(6, 7), parametrization="chord", thickness=0.05)
    assert chord.max_error < 5e-3  # other parameters than the truth's: close, not exact


@pytest.mark.parametrize("call,message", [
    (lambda: surfctl.BSplineSurface.fit(np.zeros((4, 4)), shape=(4, 4)), "points has shape (4, 4), expected (m, k, 3)"),
    (lambda: surfctl.BSplineSurface.fit(np.zeros((5, 5, 3)), shape=(6, 4)), "shape rows = 6, expected degree + 1 = 4"),
    (lambda: surfctl.BSplineSurface.fit(np.full((5, 5, 3), np.nan), shape=(4, 4)), "points[0][0] = (nan, nan, nan)"),
    (lambda: surfctl.BSplineSurface.fit(_panel(5, 5), shape=(4, 4), parametrization="x"), "parametrization = 'x'"),
])
def test_fit_bad_input(call, message):
    with pytest.raises(ValueError) as info:
        call()
    assert message in str(info.value)


def _ragged():
    g = _panel(5, 5).tolist()
    g[2].pop()
    return g


def _collapsed():
    g = _panel(4, 4)
    g[0, :] = g[0, 0]
    return g


def _nan():
    g = _panel(4, 4)
    g[1, 2, 1] = math.nan
    return g


@pytest.mark.parametrize("make,message", [
    (lambda: surfctl.BSplineSurface(_panel(3, 5)), "BSplineSurface: control_points has 3 rows, expected at least "
                                                   "degree + 1 = 4"),
    (lambda: surfctl.BSplineSurface(_ragged()), "control_points[2] has 4 points, expected 5"),
    (lambda: surfctl.BSplineSurface(_nan()), "control_points[1][2] = ("),
    (lambda: surfctl.BSplineSurface(_collapsed()), "control_points: the normal vanishes at (s1, s2) = (0.0, 0.0)"),
    (lambda: surfctl.BSplineSurface(_panel(4, 4), degree=2), "BSplineSurface: degree = 2, expected 3, 4 or 5"),
    (lambda: surfctl.BSplineSurface([[1, 2, 3]]), "control_points[0][0] is not an [x, y, z] point"),
    (lambda: surfctl.BSplineSurface(_panel(6, 7, 12.0)), "thickness = 0.2, expected a value below rho_m = "),
    (lambda: _core.BeltZone(surfctl.BSplineSurface(_panel(6, 7, 12.0), thickness=0.02), 0.05, 0.0, 0.0),
     "(the smallest radius of curvature of the BSplineSurface)"),
])
def test_bad_input_is_a_named_error(make, message):
    with pytest.raises(ValueError) as info:
        make()
    assert message in str(info.value)
