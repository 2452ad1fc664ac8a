#include "surfctl/reference/spline_path.hpp"
#include "surfctl/model/format.hpp"

#include <algorithm>
#include <stdexcept>

namespace surfctl {

SplinePath::SplinePath(std::vector<Eigen::Vector2d> waypoints) : points_(std::move(waypoints)) {
  const std::size_t n = points_.size();
  if (n < 2) {
    throw std::invalid_argument("SplinePath: " + std::to_string(n) + " waypoints, expected at least 2");
  }
  knots_.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    if (!points_[i].allFinite()) {
      throw std::invalid_argument("SplinePath: waypoint " + std::to_string(i) + " is not finite");
    }
    if (i == 0) continue;
    const double chord = (points_[i] - points_[i - 1]).norm();
    if (!(chord > 1e-12)) {
      throw std::invalid_argument("SplinePath: waypoints " + std::to_string(i - 1) + " and " + std::to_string(i) +
                                  " coincide at (" + formatNumber(points_[i].x()) + ", " +
                                  formatNumber(points_[i].y()) + ")");
    }
    knots_[i] = knots_[i - 1] + chord;
  }
  const double length = knots_.back();
  for (double& k : knots_) k /= length;
  knots_.back() = 1.0;
  // The natural spline's second derivatives M_i: the tridiagonal system
  //   h_{i-1} M_{i-1} + 2 (h_{i-1} + h_i) M_i + h_i M_{i+1} = 6 (Δ_i − Δ_{i-1}),  M_0 = M_{n-1} = 0,
  // with h_i = u_{i+1} − u_i and Δ_i = (p_{i+1} − p_i) / h_i, solved by the Thomas algorithm
  // (diagonally dominant, so stable).
  second_.assign(n, Eigen::Vector2d::Zero());
  if (n == 2) return;
  std::vector<double> diag(n, 1.0), upper(n, 0.0);
  std::vector<Eigen::Vector2d> rhs(n, Eigen::Vector2d::Zero());
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double h0 = knots_[i] - knots_[i - 1], h1 = knots_[i + 1] - knots_[i];
    const Eigen::Vector2d d = (points_[i + 1] - points_[i]) / h1 - (points_[i] - points_[i - 1]) / h0;
    diag[i] = 2.0 * (h0 + h1) - (i > 1 ? h0 * upper[i - 1] : 0.0);
    upper[i] = h1 / diag[i];
    rhs[i] = (6.0 * d - (i > 1 ? Eigen::Vector2d(h0 * rhs[i - 1]) : Eigen::Vector2d::Zero())) / diag[i];
  }
  for (int i = static_cast<int>(n) - 2; i >= 1; --i) second_[i] = rhs[i] - upper[i] * second_[i + 1];
}

int SplinePath::interval(double u) const {
  const auto it = std::upper_bound(knots_.begin(), knots_.end(), u);
  const int k = static_cast<int>(it - knots_.begin()) - 1;
  return std::min(std::max(k, 0), static_cast<int>(knots_.size()) - 2);
}

// On [u_k, u_k+1] with h = u_k+1 − u_k, a = (u_k+1 − u)/h, b = (u − u_k)/h:
//   s = a p_k + b p_k+1 + ((a³ − a) M_k + (b³ − b) M_k+1) h² / 6.
Eigen::Vector2d SplinePath::paramsAt(double u) const {
  const int k = interval(u);
  const double h = knots_[k + 1] - knots_[k], a = (knots_[k + 1] - u) / h, b = 1.0 - a;
  return a * points_[k] + b * points_[k + 1] +
         ((a * a * a - a) * second_[k] + (b * b * b - b) * second_[k + 1]) * (h * h / 6.0);
}

Eigen::Vector2d SplinePath::derivativeAt(double u) const {
  const int k = interval(u);
  const double h = knots_[k + 1] - knots_[k], a = (knots_[k + 1] - u) / h, b = 1.0 - a;
  return (points_[k + 1] - points_[k]) / h +
         (-(3.0 * a * a - 1.0) * second_[k] + (3.0 * b * b - 1.0) * second_[k + 1]) * (h / 6.0);
}

Eigen::Vector2d SplinePath::secondDerivativeAt(double u) const {
  const int k = interval(u);
  const double h = knots_[k + 1] - knots_[k], a = (knots_[k + 1] - u) / h, b = 1.0 - a;
  return a * second_[k] + b * second_[k + 1];
}

std::string SplinePath::describe() const {
  const Eigen::Vector2d& a = points_.front();
  const Eigen::Vector2d& b = points_.back();
  return "SplinePath(" + std::to_string(points_.size()) + " waypoints from (" + formatNumber(a.x()) + ", " +
         formatNumber(a.y()) + ") to (" + formatNumber(b.x()) + ", " + formatNumber(b.y()) + "))";
}

}  // namespace surfctl
