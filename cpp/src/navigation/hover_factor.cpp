#include "surfctl/navigation/navigation_function.hpp"

#include "navigation/squashing.hpp"

// β_H = s_dH(c), c = h − 2δ, the hover barrier of mode A (ours; docs/navigation.md §1): c is how
// far the tip lies outside the belt's outer level g2. While the approach heads for a hover
// point above the target (TaskPlan::q_above) the surface is one more obstacle of the tip, so
// the tool cannot meet the belt — and touch down — anywhere but where it then descends.
// Zero on g2, one from d_H outside it; absent in mode B and without a belt.
namespace surfctl {

void NavigationFunction::hoverFactor(Workspace& ws, NavigationMode mode) {
  if (mode != NavigationMode::A || !(hover_influence_ > 0.0) || !belt_) return;
  const Eigen::Vector3d tip = model_->toolPoint(ws.data);
  if (!tip.allFinite()) return;  // distanceToGoal has left h = 0; the state is reported invalid elsewhere
  const BeltLevel level = belt_->level(tip);
  double ds = 0.0;
  const double s = navigation_detail::squash(level.h - 2.0 * belt_->delta(), hover_influence_, ds);
  gradThroughTip(ws.data, level.grad_h * ds, tmp_);
  addFactor(s, tmp_, NavigationFactor::Hover, -1);
}

}  // namespace surfctl
