#pragma once
// Cylinder: a finite cylindrical wall, axis = the pose's z axis:
//
//   g(s1, s2) = o + R·(r cos s1, r sin s1, s2),   s1 ∈ [−π, π) periodic, s2 ∈ [−L, L]
//
// with r = radius, L = half_length. Outward normal radial, R·(cos s1, sin s1, 0). No
// poles. ρ_m = r (the other principal radius is infinite).
//
// The wall is the side of a solid capped cylinder, ρ ≤ r and |z| ≤ L in the pose frame
// (docs/geometry.md, "Open surfaces"), so σ is the exact signed distance to that solid: continuous
// everywhere, C¹ outside it, equal to ρ − r wherever |z| ≤ L and the wall is nearer than
// a cap. Beyond an end, σ is the distance to the rim (ρ > r) or to the cap (ρ ≤ r), both
// positive; an open wall's sign (negative within the radius) made σ jump there
// (0.16 m to −0.08 m in one step of a wall scenario).
//
// Projection: `params` = (azimuth of p, height clamped to [−L, L]), `normal` the radial
// N there, `point` the closest point of the solid (= g(params) when the wall is
// closest), `gradient` = ∇σ. Points on the axis are equidistant from a whole circle:
// project() takes azimuth s1 = 0. Inside, the wall wins ties with a cap.
// Border insets: L − z, L + z.

#include "surfctl/geometry/surface.hpp"

namespace surfctl {

class Cylinder final : public Surface {
 public:
  /// Throws std::invalid_argument: pose a proper rigid transform (tolerance 1e-9),
  /// radius and half_length finite > 0.
  Cylinder(const Eigen::Isometry3d& pose, double radius, double half_length);

  const Eigen::Isometry3d& pose() const { return pose_; }
  double radius() const { return radius_; }
  double halfLength() const { return half_length_; }

  double minRadiusOfCurvature() const override { return radius_; }
  double solidHalfThickness() const override { return radius_; }
  ParamBounds paramBounds() const override;
  std::unique_ptr<Surface> clone() const override;
  std::string typeName() const override { return "Cylinder"; }

 protected:
  Eigen::Vector3d pointAt(double s1, double s2) const override;
  SurfaceTangents tangentsAt(double s1, double s2) const override;
  Eigen::Vector3d normalAt(double s1, double s2) const override;
  Projection projectPoint(const Eigen::Vector3d& p) const override;
  BorderInsets borderInsetsAt(const Eigen::Vector3d& p) const override;
  double distanceToBorderAt(const Eigen::Vector3d& p) const override;

 private:
  Eigen::Isometry3d pose_;
  double radius_, half_length_;
};

}  // namespace surfctl
