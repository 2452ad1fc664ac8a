#pragma once
// Plane: a bounded rectangular patch in the x–y plane of `pose` (world_T_patch),
// outward normal = the pose's z axis:
//
//   g(s1, s2) = o + s1·x̂ + s2·ŷ,   (s1, s2) ∈ [−half_extent_u, half_extent_u] × [−half_extent_v, half_extent_v]
//
// No poles, no periodic parameter; ρ_m = +inf.
//
// The patch is the top face of a slab, [−u, u] × [−v, v] × [−thickness, 0] in the patch
// frame (docs/geometry.md, "Open surfaces"): a patch on its own has no inside, and the sign an infinite
// plane would give beyond the border made σ jump there (+0.32 m to −0.23 m in one step
// of a wall scenario). σ is the exact signed distance to the slab: continuous (and
// 1-Lipschitz) everywhere, C¹ outside the slab, equal to the height above the patch
// wherever the foot of p is on the patch and p is not deeper than thickness/2 nor
// nearer a side than the top. Beyond the border above the patch's plane it is the
// distance to the border; behind the patch it is the distance to the slab's back.
//
// Projection: `params` is the foot of p clamped to the rectangle, `normal` = ẑ, `point`
// the closest point of the slab (= g(params) whenever the top face is closest),
// `gradient` = ∇σ (ẑ over the patch, (p − point)/σ outside the slab, the nearest face's
// normal inside it; ties go to the top face).
// Border insets: u − x, u + x, v − y, v + y (x, y the patch-frame coordinates of p).

#include "surfctl/geometry/surface.hpp"

namespace surfctl {

class Plane final : public Surface {
 public:
  /// The slab behind the patch when no thickness is given, m: deep enough for any belt
  /// with δ + ε_d − r_tip < 0.1 m (BeltZone checks that bound).
  static constexpr double kDefaultThickness = 0.2;

  /// Throws std::invalid_argument: pose a proper rigid transform (rotation orthonormal,
  /// det +1, tolerance 1e-9; translation finite); half extents and thickness finite > 0.
  Plane(const Eigen::Isometry3d& pose, double half_extent_u, double half_extent_v,
        double thickness = kDefaultThickness);

  const Eigen::Isometry3d& pose() const { return pose_; }
  double halfExtentU() const { return half_u_; }
  double halfExtentV() const { return half_v_; }
  double thickness() const { return thickness_; }

  double minRadiusOfCurvature() const override;
  double solidHalfThickness() const override { return 0.5 * thickness_; }
  ParamBounds paramBounds() const override;
  std::unique_ptr<Surface> clone() const override;
  std::string typeName() const override { return "Plane"; }

 protected:
  Eigen::Vector3d pointAt(double s1, double s2) const override;
  SurfaceTangents tangentsAt(double s1, double s2) const override;
  Eigen::Vector3d normalAt(double s1, double s2) const override;
  Projection projectPoint(const Eigen::Vector3d& p) const override;
  BorderInsets borderInsetsAt(const Eigen::Vector3d& p) const override;
  double distanceToBorderAt(const Eigen::Vector3d& p) const override;

 private:
  Eigen::Isometry3d pose_;
  double half_u_, half_v_, thickness_;
};

}  // namespace surfctl
