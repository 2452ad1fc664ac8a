#include "surfctl/navigation/navigation_function.hpp"

#include <cmath>

// β_A = 1 − ‖q − q0‖²/r0² (paper §III.B, normalized by r0² so that it is 1 at the centre):
// the workspace ball around the centre q0 of the joint box, r0 just larger than the box's
// half-diagonal (the constructor sets both; docs/navigation.md §1).
namespace surfctl {

void NavigationFunction::workspaceFactor(Workspace& ws, const Eigen::Ref<const Eigen::VectorXd>& q) {
  NavigationEvaluation& e = ws.eval;
  {
    const double bA = 1.0 - (q - q0_).squaredNorm() / r0_sq_;
    tmp_ = (-2.0 / r0_sq_) * (q - q0_);
    e.beta_workspace = bA;
    addFactor(bA, tmp_, NavigationFactor::Workspace, -1);
  }
}

}  // namespace surfctl
