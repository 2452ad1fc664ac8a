#include "surfctl/navigation/navigation_function.hpp"

#include <cmath>

#include "navigation/squashing.hpp"

// β_s, the singularities (paper §III.B, after its ref. [11]): the tool Jacobian's
// manipulability w = det(J_v J_vᵀ), squashed above the floor w_min over the range Δw, with
// an analytic ∂w/∂q through ∂J_v/∂q_i of a revolute chain (docs/navigation.md §1).
namespace surfctl {

using navigation_detail::squash;

void NavigationFunction::singularityFactor(Workspace& ws) {
  // w = det(A), A = J_v J_vᵀ. ∂w/∂q_i = tr(adj(A) ∂A/∂q_i) = 2 tr(adj(A) J_v ∂J_vᵀ/∂q_i) =
  // 2 Σ_j a_j · ∂J_j/∂q_i with a_j the columns of adj(A) J_v: the adjugate instead of w·A⁻¹
  // keeps it finite at w = 0. For a revolute chain (Jacobi's identity on the derivative of
  // J_j = z_j × (p − o_j)) ∂J_j/∂q_i = z_i × J_j for i ≤ j (joint i moves joint j's axis,
  // origin and the tool point rigidly) and z_j × J_i for i > j (only the tool point moves),
  // so with the triple product
  //   ∂w/∂q_i = 2 (z_i · Σ_{j≥i} J_j × a_j + J_i · Σ_{j<i} a_j × z_j),
  // a suffix and a prefix sum: O(n) instead of the O(n²) columns of every ∂J/∂q_i.
  const int n = model_->dof();
  model_->toolJacobian(ws.data, J6_);
  Jv_ = J6_.topRows(3);
  const Eigen::Matrix3d A = Jv_ * Jv_.transpose();
  const double w = A.determinant();
  Eigen::Matrix3d adj;
  adj.col(0) = A.col(1).cross(A.col(2));
  adj.col(1) = A.col(2).cross(A.col(0));
  adj.col(2) = A.col(0).cross(A.col(1));
  adj.transposeInPlace();  // rows of adj(A) are the cross products of A's columns (A symmetric anyway)
  adjJ_.noalias() = adj * Jv_;
  Eigen::Vector3d suffix = Eigen::Vector3d::Zero();
  for (int i = n - 1; i >= 0; --i) {
    suffix += Jv_.col(i).cross(adjJ_.col(i));
    tmp_[i] = model_->jointAxisWorld(ws.data, i).dot(suffix);
  }
  Eigen::Vector3d prefix = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) {
    tmp_[i] = 2.0 * (tmp_[i] + Jv_.col(i).dot(prefix));
    prefix += adjJ_.col(i).cross(model_->jointAxisWorld(ws.data, i));
  }
  ws.eval.manipulability = w;
  double ds = 0.0;
  const double s = squash((w - params_.manipulability_floor) / params_.manipulability_range, 1.0, ds);
  tmp_ *= ds / params_.manipulability_range;
  ws.eval.beta_singularity = s;
  addFactor(s, tmp_, NavigationFactor::Singularity, -1);
}

}  // namespace surfctl
