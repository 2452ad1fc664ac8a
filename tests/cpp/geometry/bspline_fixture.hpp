#pragma once
// A curved test panel for the B-spline tests and an independent de Boor evaluation
// (Cox–de Boor recursion on the clamped uniform knots, written here, not the library's).
#include <cmath>
#include <random>
#include <vector>

#include "surfctl/geometry/bspline_surface.hpp"

namespace surfctl::test {

using Grid = std::vector<std::vector<Eigen::Vector3d>>;

/// rows × cols control points of a doubly curved panel 0.6 m × 0.5 m with a saddle-like
/// bend and a fixed random ripple, so nothing about it is symmetric.
inline Grid curvedPanelGrid(int rows = 6, int cols = 7, double bend = 1.0) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ripple(-0.01, 0.01);
  Grid g(static_cast<std::size_t>(rows));
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const double x = 0.6 * c / (cols - 1) - 0.3, y = 0.5 * r / (rows - 1) - 0.25;
      g[static_cast<std::size_t>(r)].emplace_back(x, y, bend * (0.5 * x * x - 0.3 * y * y + 0.2 * x * y) + ripple(rng));
    }
  }
  return g;
}

inline double knotAt(int i, int count, int degree) {
  if (i <= degree) return 0.0;
  if (i >= count) return 1.0;
  return static_cast<double>(i - degree) / (count - degree);
}

/// N_{i,p}(s) by the Cox–de Boor recursion (0/0 = 0; s = 1 in the last span).
inline double coxDeBoor(int i, int p, double s, int count, int degree) {
  if (p == 0) {
    const double a = knotAt(i, count, degree), b = knotAt(i + 1, count, degree);
    if (s >= 1.0) return (b >= 1.0 && a < 1.0) ? 1.0 : 0.0;
    return (s >= a && s < b) ? 1.0 : 0.0;
  }
  double out = 0.0;
  const double a = knotAt(i, count, degree), b = knotAt(i + p, count, degree);
  const double c = knotAt(i + 1, count, degree), d = knotAt(i + p + 1, count, degree);
  if (b > a) out += (s - a) / (b - a) * coxDeBoor(i, p - 1, s, count, degree);
  if (d > c) out += (d - s) / (d - c) * coxDeBoor(i + 1, p - 1, s, count, degree);
  return out;
}

inline Eigen::Vector3d deBoorPoint(const Grid& g, int degree, double s1, double s2) {
  const int rows = static_cast<int>(g.size()), cols = static_cast<int>(g[0].size());
  Eigen::Vector3d out = Eigen::Vector3d::Zero();
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c)
      out += coxDeBoor(c, degree, s1, cols, degree) * coxDeBoor(r, degree, s2, rows, degree) *
             g[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)];
  return out;
}

}  // namespace surfctl::test
