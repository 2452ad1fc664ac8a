#include "surfctl/geometry/ellipsoid_obstacle.hpp"

namespace surfctl {

namespace {

// Validates under this class's name before the member Ellipsoid would report its own.
Ellipsoid validatedShape(const Eigen::Vector3d& center, const Eigen::Vector3d& semi_axes,
                         const Eigen::Matrix3d& rotation) {
  detail::requireFinite("EllipsoidObstacle", "center", center);
  detail::requirePositive("EllipsoidObstacle", "semi_axes", semi_axes);
  detail::requireRotation("EllipsoidObstacle", "rotation", rotation);
  return Ellipsoid(center, semi_axes, rotation);
}

}  // namespace

EllipsoidObstacle::EllipsoidObstacle(const Eigen::Vector3d& center, const Eigen::Vector3d& semi_axes,
                                     const Eigen::Matrix3d& rotation)
    : shape_(validatedShape(center, semi_axes, rotation)) {}

Clearance EllipsoidObstacle::clearance(const Eigen::Vector3d& p, double r) const {
  detail::requireFinite("EllipsoidObstacle", "p", p);
  detail::requireNonNegative("EllipsoidObstacle", "r", r);
  const SurfaceDistance sd = shape_.distance(p);
  Clearance c;
  c.value = sd.signed_distance - r;
  c.gradient = sd.gradient;
  return c;
}

}  // namespace surfctl
