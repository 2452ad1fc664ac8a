#include "surfctl/reference/touchdown.hpp"

#include <algorithm>
#include <stdexcept>

namespace surfctl {

double hoverGap(const BeltZone& belt) {
  // Outside the belt (g2 lies δ − ε_d above the surface) and above the surface itself: where
  // ε_d > δ, g2 is inside the surface and the surface is the nearer bound.
  return std::max(belt.delta() - belt.epsD(), 0.0) + std::max(belt.delta(), kMinHoverClearance);
}

double hoverInfluence(const BeltZone& belt) { return 0.5 * std::max(belt.delta(), kMinHoverClearance); }

std::string hoverStartProblem(const RobotModel& model, const BeltZone& belt, const Eigen::VectorXd& q0) {
  RobotData data(model);
  model.forwardKinematics(data, q0);
  const double outside = belt.level(model.toolPoint(data)).h - 2.0 * belt.delta();
  if (outside > 0.0) return "";
  return "the start's tip is not outside the belt (" + std::to_string(outside) + " m beyond its outer level)";
}

SurfaceIkResult solveHoverAbove(const RobotModel& model, const Scene& scene, const BeltZone& belt,
                                const SurfaceIkResult& contact, const SurfaceIkOptions& options) {
  if (contact.q.size() != model.dof()) {
    throw std::invalid_argument("solveHoverAbove: the contact target has " + std::to_string(contact.q.size()) +
                                " joints; expected " + std::to_string(model.dof()));
  }
  // The tip centre whose gap to the surface is hoverGap: the level h = gap + δ + ε_d.
  const double level = hoverGap(belt) + belt.delta() + belt.epsD();
  const Eigen::Vector3d tip = belt.tipCenterAt(contact.params.x(), contact.params.y(), level);
  SurfaceIkOptions o = options;
  o.selection = TargetSelection::TravelTime;  // the target's family: the least travel from it
  SurfaceIkResult hover = solveToolTarget(model, scene, tip, contact.axis_target, contact.q, o);
  hover.params = contact.params;
  return hover;
}

}  // namespace surfctl
