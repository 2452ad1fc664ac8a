#include "surfctl/navigation/navigation_function.hpp"

#include <cmath>

#include "navigation/squashing.hpp"

// β_O (paper §III.B, "a measure of proximity of the robot to the obstacles"): one squashed
// factor s_d(c_k) per clearance pair nearer than the influence distance d — body spheres
// against obstacles and the surface, the tip against obstacles and surface regions — with
// ∇_q c_k from the clearance query (geometry/clearance_query.cpp; docs/navigation.md §1).
namespace surfctl {

using navigation_detail::squash;

void NavigationFunction::obstacleFactors(Workspace& ws, ClearancePass pass) {
  NavigationEvaluation& e = ws.eval;
  ClearanceQuery& cq = ws.clearance;
  const double d = params_.obstacle_influence;
  switch (pass) {
    case ClearancePass::WithMinima:
      cq.evaluateNearWithMinima(*model_, ws.data, d);  // the log's minima, at evaluateNear's cost
      break;
    case ClearancePass::Near:
      cq.evaluateNear(*model_, ws.data, d);  // its minima stay pending (completeMinima)
      break;
    case ClearancePass::AroundLast:
      cq.evaluateAround(*model_, ws.data, d, main_.clearance);
      break;
  }
  recordClearanceMinimum(ws);
  e.beta_obstacle_min = 1.0;
  e.beta_obstacle_argmin = -1;
  // Only the pairs below d have a factor other than 1; nearPair() lists them in index
  // order, so the factors enter β in the same order whichever pass found them.
  for (int n = 0; n < cq.nearCount(); ++n) {
    const int k = cq.nearPair(n);
    double ds = 0.0;
    const double s = squash(cq.value(k), d, ds);
    tmp_ = ds * cq.gradient(k);
    addFactor(s, tmp_, NavigationFactor::Obstacle, k);
    if (s < e.beta_obstacle_min) {
      e.beta_obstacle_min = s;
      e.beta_obstacle_argmin = k;
    }
  }
}

void NavigationFunction::recordClearanceMinimum(Workspace& ws) const {
  ws.eval.min_clearance = ws.clearance.minValue();
  ws.eval.min_clearance_pair = ws.clearance.argmin();
}

double NavigationFunction::obstacleFactor(int k) const {
  const double c = main_.clearance.value(k);
  const double d = params_.obstacle_influence;
  if (c >= d) return 1.0;
  double ds = 0.0;
  return squash(c, d, ds);
}

}  // namespace surfctl
