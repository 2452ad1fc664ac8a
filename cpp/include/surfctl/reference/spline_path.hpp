#pragma once
// SplinePath: the C² curve in (s1, s2) through a list of waypoints — a natural cubic spline
// per parameter, with knots at the waypoints' cumulative chord length normalized to u ∈ [0, 1]
// (docs/reference.md §5). A move in contact (surface_route.hpp) is one: the route a planner
// found around the surface regions, smoothed so that the lifted reference is C² (q̈_d
// continuous). Natural end conditions (s'' = 0 at both ends) and the lifting's smoothstep
// time scaling start and end the motion at rest.
//
// Between waypoints the spline may bulge off the polyline; whoever plans with it checks the
// curve itself (pathTipClearance), not the polyline.
//
// Immutable; queries allocate nothing.
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "surfctl/reference/surface_path.hpp"

namespace surfctl {

class SplinePath final : public SurfacePath {
 public:
  /// Throws std::invalid_argument naming the waypoint: at least 2, all finite, consecutive
  /// ones distinct (more than 1e-12 apart in parameter units).
  explicit SplinePath(std::vector<Eigen::Vector2d> waypoints);

  const std::vector<Eigen::Vector2d>& waypoints() const { return points_; }
  /// The knots u_i of the waypoints (u_0 = 0, u_last = 1).
  const std::vector<double>& knots() const { return knots_; }

  bool closed() const override { return false; }
  std::unique_ptr<SurfacePath> clone() const override { return std::make_unique<SplinePath>(*this); }
  std::string describe() const override;

 protected:
  Eigen::Vector2d paramsAt(double u) const override;
  Eigen::Vector2d derivativeAt(double u) const override;
  Eigen::Vector2d secondDerivativeAt(double u) const override;

 private:
  /// The interval [knots_[k], knots_[k + 1]] holding u.
  int interval(double u) const;
  std::vector<Eigen::Vector2d> points_;
  std::vector<Eigen::Vector2d> second_;  // s'' at the knots
  std::vector<double> knots_;
};

}  // namespace surfctl
