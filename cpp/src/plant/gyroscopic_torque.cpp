#include "surfctl/plant/gyroscopic_torque.hpp"

#include <Eigen/Geometry>
#include <Eigen/LU>

namespace surfctl {

Eigen::Vector3d midpointGyroscopicTorque(const Eigen::Matrix3d& inertia_world, const Eigen::Vector3d& omega, double h) {
  const Eigen::Vector3d L = inertia_world * omega;
  // ω' × L = −[L]× ω', so  I ω' + (h/2) ω' × L = (I − (h/2)[L]×) ω' = L − (h/2) ω × L.
  Eigen::Matrix3d L_cross;
  L_cross << 0.0, -L.z(), L.y(), L.z(), 0.0, -L.x(), -L.y(), L.x(), 0.0;
  const Eigen::Matrix3d A = inertia_world - (0.5 * h) * L_cross;
  const Eigen::Vector3d omega_next = A.partialPivLu().solve(L - (0.5 * h) * omega.cross(L));
  return inertia_world * (omega_next - omega) / h;
}

}  // namespace surfctl
