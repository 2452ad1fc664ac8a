#pragma once
// Ellipsoid: the paper's surface of interest, and the shape of the workspace obstacles.
//
//   g(s1, s2) = c + R · (a cos s2 cos s1, b cos s2 sin s1, c₃ sin s2)
//
// with (a, b, c₃) = semi_axes along the rotation's columns. s1 is the longitude,
// periodic, reported in [−π, π); s2 the latitude in [−π/2, π/2].
//
// Poles: s2 = ±π/2 (the ends of the third semi-axis). There ∂g/∂s1 = 0 and s1 is
// arbitrary; isPole() is true for |s2| ≥ π/2 − kPoleTolerance. normal() is computed
// from the implicit gradient ∇(Σ xᵢ²/aᵢ²) and is exact at the poles. project() reports
// s1 = 0 for a closest point on a pole.
//
// Closest point: the method of D. Eberly, "Distance from a Point to an Ellipse, an
// Ellipsoid, or a Hyperellipsoid" — the Lagrange conditions reduce the problem to one
// monotone scalar equation in the multiplier, solved by bisection with the axes sorted
// and the points on the planes of symmetry handled separately (docs/geometry.md).
// Robust at the centre, on the axes, on the surface, far away and for axis ratios of
// 100:1 and more.
//
// Non-unique closest points (inside, on the medial disk in the plane of the two longest
// semi-axes): project() returns the one on the positive side of the shortest axis
// (the +R·e_k side, e_k the column of the shortest semi-axis). For a spheroid or a
// sphere given as an Ellipsoid, ties between equal axes are broken by axis order
// (earlier axis counts as longer).

#include "surfctl/geometry/surface.hpp"

namespace surfctl {

class Ellipsoid final : public Surface {
 public:
  static constexpr double kPoleTolerance = 1e-9;  ///< rad, in the latitude s2

  /// Throws std::invalid_argument naming the field: center finite; every semi-axis
  /// finite > 0; rotation orthonormal with det +1 (tolerance 1e-9).
  Ellipsoid(const Eigen::Vector3d& center, const Eigen::Vector3d& semi_axes,
            const Eigen::Matrix3d& rotation = Eigen::Matrix3d::Identity());

  const Eigen::Vector3d& center() const { return center_; }
  const Eigen::Vector3d& semiAxes() const { return semi_axes_; }
  const Eigen::Matrix3d& rotation() const { return rotation_; }

  /// Σ (xᵢ/aᵢ)² − 1 of p in the ellipsoid frame: < 0 inside, 0 on, > 0 outside. Not a
  /// distance (it scales differently along each axis); used for the inside test.
  double implicitValue(const Eigen::Vector3d& p) const;

  /// c₃²/a for sorted semi-axes a ≥ b ≥ c₃ (derivation in ellipsoid.cpp).
  double minRadiusOfCurvature() const override;
  /// Outside (ρ = ‖A⁻¹Rᵀ(p − c)‖ ≥ 1), p lies on ρE = E + (ρ − 1)E ⊇ E + (ρ − 1) a_min B, so
  /// σ ≥ (ρ − 1) a_min; also σ ≥ ‖p − c‖ − a_max (the bounding sphere). Inside: −inf.
  double signedDistanceLowerBound(const Eigen::Vector3d& p) const override;
  ParamBounds paramBounds() const override;
  std::unique_ptr<Surface> clone() const override;
  std::string typeName() const override { return "Ellipsoid"; }

 protected:
  Eigen::Vector3d pointAt(double s1, double s2) const override;
  SurfaceTangents tangentsAt(double s1, double s2) const override;
  Eigen::Vector3d normalAt(double s1, double s2) const override;
  bool poleAt(double s1, double s2) const override;
  Projection projectPoint(const Eigen::Vector3d& p) const override;
  SurfaceDistance distanceAt(const Eigen::Vector3d& p) const override;

 private:
  /// The closest point to p in the ellipsoid frame, it divided by the semi-axes (the unit
  /// sphere's point of its parameters), and σ(p), ∇σ(p): what projectPoint() and distanceAt() share.
  struct Closest {
    Eigen::Vector3d x_local, scaled;
    SurfaceDistance distance;
  };
  Closest closest(const Eigen::Vector3d& p) const;

  Eigen::Vector3d center_;
  Eigen::Vector3d semi_axes_;
  Eigen::Matrix3d rotation_;
  // The closest-point solver works with the axes sorted longest first.
  int order_[3];        ///< order_[k] = index of the k-th longest semi-axis
  double sorted_[3];    ///< semi-axes, longest first
  double gap_sq_[3];    ///< sorted_[k]² − sorted_[2]², computed without cancellation
};

}  // namespace surfctl
