#include "surfctl/navigation/navigation_function.hpp"

#include "navigation/squashing.hpp"

// β_E = ∏_i s_δ(c_i), the belt zone's border factor of mode B (ours; docs/navigation.md §1):
// c_i = e_i − (δ + ε_d) is how far inside the belt's lateral margin the tip's foot lies
// for border edge i of a bounded surface (BeltZone::borderClearances). Each factor is 1
// once the foot is δ inside the margin and 0 on the margin, so the valid set of mode B
// ends before the part of the belt where the closed solid's side, not the surface,
// would be nearest (there ∇h jumps). Closed surfaces have no edges: no factor.
namespace surfctl {

void NavigationFunction::borderFactor(Workspace& ws, NavigationMode mode) {
  if (mode != NavigationMode::B) return;
  const Eigen::Vector3d tip = model_->toolPoint(ws.data);
  if (!tip.allFinite()) return;  // distanceToGoal has left h = 0; the belt factor reports it
  const BorderInsets c = belt_->borderClearances(tip);
  for (int i = 0; i < c.count; ++i) {
    const auto k = static_cast<std::size_t>(i);
    double ds = 0.0;
    const double s = navigation_detail::squash(c.value[k], belt_->delta(), ds);
    gradThroughTip(ws.data, c.gradient[k] * ds, tmp_);
    addFactor(s, tmp_, NavigationFactor::Border, i);
  }
}

}  // namespace surfctl
