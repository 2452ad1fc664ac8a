// BSplineSurface: construction, validation, evaluation and curvature. The closest point,
// the border and the solid's σ are in bspline_projection.cpp.
#include "surfctl/geometry/bspline_surface.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "surfctl/model/format.hpp"

namespace surfctl {

namespace {

std::string fmt(double v) { return formatNumber(v); }

std::string fmtVec(const Eigen::Vector3d& v) { return "(" + fmt(v.x()) + ", " + fmt(v.y()) + ", " + fmt(v.z()) + ")"; }

[[noreturn]] void fail(const std::string& what) { throw std::invalid_argument("BSplineSurface: " + what); }

int checkedDegree(int degree) {
  if (degree < BSplineSurface::kMinDegree || degree > BSplineSurface::kMaxDegree) {
    fail("degree = " + std::to_string(degree) + ", expected 3, 4 or 5 (C² across the knots needs degree >= 3)");
  }
  return degree;
}

void checkedRows(const std::vector<std::vector<Eigen::Vector3d>>& grid, int degree) {
  const int need = degree + 1;
  if (static_cast<int>(grid.size()) < need) {
    fail("control_points has " + std::to_string(grid.size()) + " rows, expected at least degree + 1 = " +
         std::to_string(need));
  }
}

// Checks the rows first: the columns are counted on the first row.
int checkedCols(const std::vector<std::vector<Eigen::Vector3d>>& grid, int degree) {
  checkedRows(grid, degree);
  const int need = degree + 1;
  const std::size_t cols = grid.front().size();
  if (static_cast<int>(cols) < need) {
    fail("control_points[0] has " + std::to_string(cols) + " points, expected at least degree + 1 = " +
         std::to_string(need));
  }
  for (std::size_t r = 1; r < grid.size(); ++r) {
    if (grid[r].size() != cols) {
      fail("control_points[" + std::to_string(r) + "] has " + std::to_string(grid[r].size()) + " points, expected " +
           std::to_string(cols) + " (as control_points[0]): the grid must be rectangular");
    }
  }
  return static_cast<int>(cols);
}

// Samples per parameter direction for the checks and ρ_m, and for the projection's seeds.
int denseSamples(int spans) { return std::max(33, 8 * spans + 1); }
// At least 4 per knot interval and 16 over [0, 1] (a patch with few spans may still bend).
int seedSamplesPerSpan(int spans) { return std::max(4, (16 + spans - 1) / spans); }

}  // namespace

BSplineSurface::BSplineSurface(const std::vector<std::vector<Eigen::Vector3d>>& control_points, int degree,
                               bool flip_normal, double thickness)
    : basis1_(checkedCols(control_points, checkedDegree(degree)), degree),
      basis2_(static_cast<int>(control_points.size()), degree),
      flip_(flip_normal),
      thickness_(thickness) {
  cp_.reserve(static_cast<std::size_t>(rows() * cols()));
  for (int r = 0; r < rows(); ++r) {
    for (int c = 0; c < cols(); ++c) {
      const Eigen::Vector3d& q = control_points[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)];
      if (!q.allFinite()) {
        fail("control_points[" + std::to_string(r) + "][" + std::to_string(c) + "] = " + fmtVec(q) +
             ", expected a point with finite coordinates");
      }
      cp_.push_back(q);
    }
  }
  detail::requirePositive("BSplineSurface", "thickness", thickness);
  sampleAndValidate();
}

ParamBounds BSplineSurface::paramBounds() const {
  ParamBounds b;
  b.s1_min = 0.0;
  b.s1_max = 1.0;
  b.s2_min = 0.0;
  b.s2_max = 1.0;
  return b;
}

std::unique_ptr<Surface> BSplineSurface::clone() const { return std::make_unique<BSplineSurface>(*this); }

BSplineDerivatives BSplineSurface::evaluate(double s1, double s2, int order) const {
  ClampedUniformBasis::Values b1, b2;
  const int c0 = basis1_.evaluate(s1, order, b1);
  const int r0 = basis2_.evaluate(s2, order, b2);
  const int p = degree();
  BSplineDerivatives d;
  d.point = d.d1 = d.d2 = d.d11 = d.d12 = d.d22 = Eigen::Vector3d::Zero();
  for (int j = 0; j <= p; ++j) {
    // The row's curve and its s1-derivatives, then weighted by the s2 basis.
    Eigen::Vector3d c = Eigen::Vector3d::Zero(), c1 = Eigen::Vector3d::Zero(), c11 = Eigen::Vector3d::Zero();
    for (int i = 0; i <= p; ++i) {
      const Eigen::Vector3d& q = cp_[index(r0 + j, c0 + i)];
      c += b1[0][i] * q;
      if (order >= 1) c1 += b1[1][i] * q;
      if (order >= 2) c11 += b1[2][i] * q;
    }
    d.point += b2[0][j] * c;
    if (order >= 1) {
      d.d1 += b2[0][j] * c1;
      d.d2 += b2[1][j] * c;
    }
    if (order >= 2) {
      d.d11 += b2[0][j] * c11;
      d.d12 += b2[1][j] * c1;
      d.d22 += b2[2][j] * c;
    }
  }
  return d;
}

Eigen::Vector3d BSplineSurface::unitNormal(const BSplineDerivatives& d) const {
  const Eigen::Vector3d n = d.d1.cross(d.d2).normalized();  // never zero: checked at construction
  return flip_ ? Eigen::Vector3d(-n) : n;
}

BSplineDerivatives BSplineSurface::derivatives(double s1, double s2) const {
  point(s1, s2);  // validates the parameters
  return evaluate(s1, s2, 2);
}

Eigen::Vector3d BSplineSurface::pointAt(double s1, double s2) const { return evaluate(s1, s2, 0).point; }

SurfaceTangents BSplineSurface::tangentsAt(double s1, double s2) const {
  const BSplineDerivatives d = evaluate(s1, s2, 1);
  SurfaceTangents t;
  t.d_s1 = d.d1;
  t.d_s2 = d.d2;
  return t;
}

Eigen::Vector3d BSplineSurface::normalAt(double s1, double s2) const { return unitNormal(evaluate(s1, s2, 1)); }

Eigen::Vector2d BSplineSurface::principalCurvatures(double s1, double s2) const {
  point(s1, s2);
  const BSplineDerivatives d = evaluate(s1, s2, 2);
  const Eigen::Vector3d n = unitNormal(d);
  // First and second fundamental forms; the shape operator's eigenvalues from H and K.
  // Sign: κ > 0 where the patch bends away from N (a sphere with outward N: +1/r).
  const double E = d.d1.dot(d.d1), F = d.d1.dot(d.d2), G = d.d2.dot(d.d2);
  const double L = -d.d11.dot(n), M = -d.d12.dot(n), N = -d.d22.dot(n);
  const double det = E * G - F * F;
  const double H = (L * G - 2.0 * M * F + N * E) / (2.0 * det);
  const double K = (L * N - M * M) / det;
  const double root = std::sqrt(std::max(0.0, H * H - K));
  return Eigen::Vector2d(H - root, H + root);
}

double BSplineSurface::largestCurvature(double s1, double s2) const {
  return principalCurvatures(s1, s2).cwiseAbs().maxCoeff();
}

void BSplineSurface::sampleAndValidate() {
  Eigen::Vector3d lo = cp_.front(), hi = cp_.front();
  for (const Eigen::Vector3d& q : cp_) {
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  const double diag = (hi - lo).norm();

  // The normal must exist everywhere: |∂g/∂s1 × ∂g/∂s2| checked on a dense grid (a
  // collapsed row or column of control points makes it vanish along an edge).
  const int n1 = denseSamples(basis1_.spans()), n2 = denseSamples(basis2_.spans());
  const double area_tol = 1e-8 * diag * diag;
  speed1_ = speed2_ = std::numeric_limits<double>::infinity();
  double kappa = 0.0;
  std::vector<std::pair<double, Eigen::Vector2d>> peaks;
  for (int j = 0; j < n2; ++j) {
    for (int i = 0; i < n1; ++i) {
      const double s1 = static_cast<double>(i) / (n1 - 1), s2 = static_cast<double>(j) / (n2 - 1);
      const BSplineDerivatives d = evaluate(s1, s2, 1);
      const double area = d.d1.cross(d.d2).norm();
      if (!(area > area_tol)) {
        fail("control_points: the normal vanishes at (s1, s2) = (" + fmt(s1) + ", " + fmt(s2) +
             ") (|dg/ds1 x dg/ds2| = " + fmt(area) + "), expected independent tangents everywhere; are control "
             "points coincident?");
      }
      speed1_ = std::min(speed1_, d.d1.norm());
      speed2_ = std::min(speed2_, d.d2.norm());
      const double k = largestCurvature(s1, s2);
      peaks.emplace_back(k, Eigen::Vector2d(s1, s2));
      kappa = std::max(kappa, k);
    }
  }
  // Refine the largest curvature around the four highest samples by a compass search
  // (κ is continuous but only piecewise smooth across the knots, so no derivatives).
  std::partial_sort(peaks.begin(), peaks.begin() + 4, peaks.end(),
                    [](const auto& a, const auto& b) { return a.first > b.first; });
  for (int k = 0; k < 4; ++k) {
    Eigen::Vector2d s = peaks[static_cast<std::size_t>(k)].second;
    double best = peaks[static_cast<std::size_t>(k)].first;
    for (double h = 1.0 / (n1 - 1); h > 1e-10;) {
      bool moved = false;
      for (const Eigen::Vector2d& dir : {Eigen::Vector2d(1, 0), Eigen::Vector2d(-1, 0), Eigen::Vector2d(0, 1),
                                        Eigen::Vector2d(0, -1), Eigen::Vector2d(1, 1), Eigen::Vector2d(-1, -1),
                                        Eigen::Vector2d(1, -1), Eigen::Vector2d(-1, 1)}) {
        const Eigen::Vector2d t = (s + h * dir).cwiseMax(0.0).cwiseMin(1.0);
        const double v = largestCurvature(t.x(), t.y());
        if (v > best) {
          best = v;
          s = t;
          moved = true;
        }
      }
      if (!moved) h *= 0.5;
    }
    kappa = std::max(kappa, best);
  }
  rho_m_ = kappa > 0.0 ? 1.0 / kappa : std::numeric_limits<double>::infinity();
  if (!(thickness_ < rho_m_)) {
    fail("thickness = " + fmt(thickness_) + ", expected a value below rho_m = " + fmt(rho_m_) +
         " (the smallest radius of curvature), so every point of the slab behind the patch has one foot on it");
  }

  const int spans1 = basis1_.spans(), spans2 = basis2_.spans();
  per_span1_ = seedSamplesPerSpan(spans1);
  per_span2_ = seedSamplesPerSpan(spans2);
  grid_n1_ = per_span1_ * spans1 + 1;
  grid_n2_ = per_span2_ * spans2 + 1;
  grid_points_.clear();
  grid_points_.reserve(static_cast<std::size_t>(grid_n1_ * grid_n2_));
  for (int j = 0; j < grid_n2_; ++j)
    for (int i = 0; i < grid_n1_; ++i)
      grid_points_.push_back(
          evaluate(static_cast<double>(i) / (grid_n1_ - 1), static_cast<double>(j) / (grid_n2_ - 1), 0).point);
  span_lo_.clear();
  span_hi_.clear();
  for (int b = 0; b < spans2; ++b) {
    for (int a = 0; a < spans1; ++a) {
      Eigen::Vector3d slo = controlPoint(b, a), shi = slo;
      for (int r = b; r <= b + degree(); ++r)
        for (int c = a; c <= a + degree(); ++c) {
          slo = slo.cwiseMin(controlPoint(r, c));
          shi = shi.cwiseMax(controlPoint(r, c));
        }
      span_lo_.push_back(slo);
      span_hi_.push_back(shi);
    }
  }
}

}  // namespace surfctl
