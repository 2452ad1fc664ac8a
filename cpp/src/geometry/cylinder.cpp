#include "surfctl/geometry/cylinder.hpp"

#include <algorithm>
#include <cmath>

namespace surfctl {

Cylinder::Cylinder(const Eigen::Isometry3d& pose, double radius, double half_length)
    : pose_(pose), radius_(radius), half_length_(half_length) {
  detail::requirePose("Cylinder", "pose", pose);
  detail::requirePositive("Cylinder", "radius", radius);
  detail::requirePositive("Cylinder", "half_length", half_length);
}

ParamBounds Cylinder::paramBounds() const {
  ParamBounds b;
  b.s1_min = -M_PI;
  b.s1_max = M_PI;
  b.s1_periodic = true;
  b.s2_min = -half_length_;
  b.s2_max = half_length_;
  return b;
}

std::unique_ptr<Surface> Cylinder::clone() const { return std::make_unique<Cylinder>(*this); }

Eigen::Vector3d Cylinder::pointAt(double s1, double s2) const {
  return pose_ * Eigen::Vector3d(radius_ * std::cos(s1), radius_ * std::sin(s1), s2);
}

SurfaceTangents Cylinder::tangentsAt(double s1, double) const {
  SurfaceTangents t;
  t.d_s1 = pose_.linear() * Eigen::Vector3d(-radius_ * std::sin(s1), radius_ * std::cos(s1), 0.0);
  t.d_s2 = pose_.linear().col(2);
  return t;
}

Eigen::Vector3d Cylinder::normalAt(double s1, double) const {
  return pose_.linear() * Eigen::Vector3d(std::cos(s1), std::sin(s1), 0.0);
}

Projection Cylinder::projectPoint(const Eigen::Vector3d& p) const {
  const Eigen::Matrix3d& R = pose_.linear();
  const Eigen::Vector3d q = R.transpose() * (p - pose_.translation());
  const double rho = std::hypot(q.x(), q.y());
  const double cu = rho > 0.0 ? q.x() / rho : 1.0;
  const double su = rho > 0.0 ? q.y() / rho : 0.0;
  const double z = std::clamp(q.z(), -half_length_, half_length_);
  const double end = q.z() >= 0.0 ? 1.0 : -1.0;
  const Eigen::Vector3d radial(cu, su, 0.0);
  const double dr = rho - radius_;                   // > 0 outside the wall's radius
  const double dz = std::abs(q.z()) - half_length_;  // > 0 beyond an end

  Projection out;
  out.params = Eigen::Vector2d(rho > 0.0 ? detail::wrapAngle(std::atan2(su, cu)) : 0.0, z);
  out.normal = R * radial;
  Eigen::Vector3d closest;
  Eigen::Vector3d grad_local;
  if (dr > 0.0 && dz > 0.0) {  // beyond an end, outside the radius: the rim
    closest = Eigen::Vector3d(radius_ * cu, radius_ * su, end * half_length_);
    const Eigen::Vector3d diff = q - closest;
    out.signed_distance = diff.stableNorm();
    grad_local = diff / out.signed_distance;
  } else if (dz > 0.0) {  // beyond an end, within the radius: the cap
    closest = Eigen::Vector3d(q.x(), q.y(), end * half_length_);
    out.signed_distance = dz;
    grad_local = Eigen::Vector3d(0.0, 0.0, end);
  } else if (dr > 0.0 || dr >= dz) {  // the wall, outside or nearest from inside
    closest = Eigen::Vector3d(radius_ * cu, radius_ * su, q.z());
    out.signed_distance = dr;
    grad_local = radial;
  } else {  // inside, a cap nearer than the wall
    closest = Eigen::Vector3d(q.x(), q.y(), end * half_length_);
    out.signed_distance = dz;
    grad_local = Eigen::Vector3d(0.0, 0.0, end);
  }
  out.point = pose_.translation() + R * closest;
  out.gradient = R * grad_local;
  return out;
}

BorderInsets Cylinder::borderInsetsAt(const Eigen::Vector3d& p) const {
  const Eigen::Matrix3d& R = pose_.linear();
  const double z = R.col(2).dot(p - pose_.translation());
  BorderInsets e;
  e.count = 2;
  e.value[0] = half_length_ - z;
  e.value[1] = half_length_ + z;
  e.gradient[0] = -R.col(2);
  e.gradient[1] = R.col(2);
  return e;
}

double Cylinder::distanceToBorderAt(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d q = pose_.linear().transpose() * (p - pose_.translation());
  // The nearer rim is the one on p's side of the mid-plane.
  return std::hypot(std::hypot(q.x(), q.y()) - radius_, std::abs(q.z()) - half_length_);
}

}  // namespace surfctl
