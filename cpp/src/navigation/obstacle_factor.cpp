#include "surfctl/navigation/navigation_function.hpp"

#include <cmath>

#include "navigation/squashing.hpp"

// β_O (paper §III.B, "a measure of proximity of the robot to the obstacles"): one squashed
// factor s_d(c_k) per clearance pair nearer than the influence distance d — body spheres
// against obstacles and the surface, the tip against obstacles and surface regions — with
// ∇_q c_k from the clearance query (geometry/clearance_query.cpp; docs/navigation.md §1).
namespace surfctl {

using navigation_detail::squash;

void NavigationFunction::obstacleFactors(bool field_only) {
  NavigationEvaluation& e = eval_;
  const double d = params_.obstacle_influence;
  if (field_only) {
    clearance_.evaluateNear(*model_, data_, d);
  } else {
    clearance_.evaluateNearWithMinima(*model_, data_, d);  // the log's minima, at evaluateNear's cost
  }
  e.min_clearance = clearance_.minValue();
  e.min_clearance_pair = clearance_.argmin();
  e.beta_obstacle_min = 1.0;
  e.beta_obstacle_argmin = -1;
  for (int k = 0; k < clearance_.size(); ++k) {
    const double c = clearance_.value(k);
    if (c >= d) {
      obstacle_factor_[k] = 1.0;
      continue;
    }
    double ds = 0.0;
    const double s = squash(c, d, ds);
    obstacle_factor_[k] = s;
    tmp_ = ds * clearance_.gradient(k);
    addFactor(s, tmp_, NavigationFactor::Obstacle, k);
    if (s < e.beta_obstacle_min) {
      e.beta_obstacle_min = s;
      e.beta_obstacle_argmin = k;
    }
  }
}

}  // namespace surfctl
