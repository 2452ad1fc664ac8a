#include "surfctl/navigation/navigation_function.hpp"

#include <cmath>

// The distance to the destination (paper §III.B): γ_A = ‖z‖² in mode A and, in mode B,
// γ_B = ‖z‖² + w_h (h(q) − δ)², which also attracts the tip to the middle of the belt zone
// (docs/navigation.md §1). ∂γ/∂t is the change through the moving destination q_d(t).
namespace surfctl {

void NavigationFunction::distanceToGoal(Workspace& ws, NavigationMode mode, const Eigen::Ref<const Eigen::VectorXd>& q,
                                        const Eigen::Ref<const Eigen::VectorXd>& q_d,
                                        const Eigen::Ref<const Eigen::VectorXd>& qd_d, double& h, double& gamma,
                                        double& dgamma_dt) {
  NavigationEvaluation& e = ws.eval;
  const bool mode_b = mode == NavigationMode::B;
  Eigen::Vector3d grad_h_p = Eigen::Vector3d::Zero();
  h = 0.0;
  if (belt_) {
    const Eigen::Vector3d tip = model_->toolPoint(ws.data);
    if (tip.allFinite()) {
      const BeltLevel bl = belt_->level(tip);
      h = bl.h;
      grad_h_p = bl.grad_h;
    }
  }
  e.h = h;
  grad_gamma_ = 2.0 * (q - q_d);
  gamma = (q - q_d).squaredNorm();
  dgamma_dt = 0.0;
  if (mode_b) {
    const double delta = belt_->delta();
    gradThroughTip(ws.data, grad_h_p, grad_h_);  // ∇_q h = J_tipᵀ ∇_p h
    const double eh = h - delta;
    gamma += params_.w_h * eh * eh;
    grad_gamma_ += 2.0 * params_.w_h * eh * grad_h_;
    dgamma_dt = 2.0 * params_.w_h * eh * grad_h_.dot(qd_d);
  }
}

void NavigationFunction::gradThroughTip(const RobotData& data, const Eigen::Vector3d& g_p, Eigen::VectorXd& out) const {
  // Column by column, no Jacobian matrix needed.
  const Eigen::Vector3d tip = model_->toolPoint(data);
  for (int j = 0; j < model_->dof(); ++j) {
    out[j] = g_p.dot(model_->jointAxisWorld(data, j).cross(tip - model_->jointOriginWorld(data, j)));
  }
}

}  // namespace surfctl
