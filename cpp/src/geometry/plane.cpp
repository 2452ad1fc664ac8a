#include "surfctl/geometry/plane.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace surfctl {

Plane::Plane(const Eigen::Isometry3d& pose, double half_extent_u, double half_extent_v, double thickness)
    : pose_(pose), half_u_(half_extent_u), half_v_(half_extent_v), thickness_(thickness) {
  detail::requirePose("Plane", "pose", pose);
  detail::requirePositive("Plane", "half_extent_u", half_extent_u);
  detail::requirePositive("Plane", "half_extent_v", half_extent_v);
  detail::requirePositive("Plane", "thickness", thickness);
}

double Plane::minRadiusOfCurvature() const { return std::numeric_limits<double>::infinity(); }

ParamBounds Plane::paramBounds() const {
  ParamBounds b;
  b.s1_min = -half_u_;
  b.s1_max = half_u_;
  b.s2_min = -half_v_;
  b.s2_max = half_v_;
  return b;
}

std::unique_ptr<Surface> Plane::clone() const { return std::make_unique<Plane>(*this); }

Eigen::Vector3d Plane::pointAt(double s1, double s2) const {
  return pose_.translation() + pose_.linear().col(0) * s1 + pose_.linear().col(1) * s2;
}

SurfaceTangents Plane::tangentsAt(double, double) const {
  SurfaceTangents t;
  t.d_s1 = pose_.linear().col(0);
  t.d_s2 = pose_.linear().col(1);
  return t;
}

Eigen::Vector3d Plane::normalAt(double, double) const { return pose_.linear().col(2); }

Projection Plane::projectPoint(const Eigen::Vector3d& p) const {
  const Eigen::Matrix3d& R = pose_.linear();
  const Eigen::Vector3d q = R.transpose() * (p - pose_.translation());
  // The slab as a box: centre c, half sizes b (patch frame).
  const Eigen::Vector3d c(0.0, 0.0, -0.5 * thickness_);
  const Eigen::Vector3d b(half_u_, half_v_, 0.5 * thickness_);
  const Eigen::Vector3d lo = c - b, hi = c + b;
  const Eigen::Vector3d clamped = q.cwiseMax(lo).cwiseMin(hi);

  Projection out;
  out.params = Eigen::Vector2d(clamped.x(), clamped.y());
  out.normal = R.col(2);
  Eigen::Vector3d closest = clamped;
  Eigen::Vector3d grad_local = Eigen::Vector3d::UnitZ();
  if (clamped != q) {
    const Eigen::Vector3d diff = q - clamped;
    const double dist = diff.stableNorm();  // > 0: p is outside the slab
    out.signed_distance = dist;
    grad_local = diff / dist;
  } else {
    // Inside (or on) the slab: the nearest face; the top face wins ties, so the patch
    // itself is where σ = 0 and ∇σ = N.
    const Eigen::Vector3d rel = q - c;
    const Eigen::Vector3d depth = rel.cwiseAbs() - b;  // ≤ 0 per axis
    int axis = 2;
    double best = depth.z();
    for (int a : {0, 1}) {
      if (depth[a] > best) {
        best = depth[a];
        axis = a;
      }
    }
    const double side = rel[axis] >= 0.0 ? 1.0 : -1.0;
    closest[axis] = c[axis] + side * b[axis];
    out.signed_distance = best;
    grad_local = Eigen::Vector3d::Unit(axis) * side;
  }
  out.point = pose_.translation() + R * closest;
  out.gradient = R * grad_local;
  return out;
}

BorderInsets Plane::borderInsetsAt(const Eigen::Vector3d& p) const {
  const Eigen::Matrix3d& R = pose_.linear();
  const Eigen::Vector3d q = R.transpose() * (p - pose_.translation());
  BorderInsets e;
  e.count = 4;
  e.value = {half_u_ - q.x(), half_u_ + q.x(), half_v_ - q.y(), half_v_ + q.y()};
  e.gradient = {Eigen::Vector3d(-R.col(0)), Eigen::Vector3d(R.col(0)), Eigen::Vector3d(-R.col(1)),
                Eigen::Vector3d(R.col(1))};
  return e;
}

double Plane::distanceToBorderAt(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d q = pose_.linear().transpose() * (p - pose_.translation());
  const double ex = std::abs(q.x()) - half_u_, ey = std::abs(q.y()) - half_v_;
  // In-plane distance to the rectangle's outline, then the height above it.
  const double in_plane = (ex <= 0.0 && ey <= 0.0) ? std::min(-ex, -ey)
                                                   : std::hypot(std::max(ex, 0.0), std::max(ey, 0.0));
  return std::hypot(in_plane, q.z());
}

}  // namespace surfctl
