// SurfaceTaskController's outer force loop (docs/force.md): the ForceAdaptation update in
// the contact phases, the belt zones moved to the adapted depth, and the joint reference
// moved with them.
#include "surfctl/control/surface_task_controller.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>

namespace surfctl {

namespace {
// Newton steps that move the reference's tool point along the surface normal: the shift
// changes slowly (at most max_depth_rate · T per period) and each step is started from the
// path's own q_d, so three steps leave a residual far below a micrometre.
constexpr int kShiftIterations = 3;
}  // namespace

double SurfaceTaskController::bodyDepthLimit(double penetration, const Eigen::Vector3d& normal) {
  // The body-to-surface clearances of the navigation function's last evaluation (one period
  // old; pairs beyond its influence distance are +inf, and so is the bound then). Pressing
  // deeper by Δ moves q by J_v⁺ (−N) Δ, so a clearance c falls by s Δ, s = ∇_q c · J_v⁺ N;
  // s is taken ≥ 1 (a body that moves with the tool): the bound converges to the
  // clearance margin from above without relying on a small s.
  const ClearanceQuery& cq = dyn_.kinematic().navigation().clearances();
  int nearest = -1;
  for (int i = 0; i < cq.size(); ++i) {
    if (cq.pair(i).kind == ClearanceKind::BodySurface && (nearest < 0 || cq.value(i) < cq.value(nearest))) nearest = i;
  }
  if (nearest < 0 || !std::isfinite(cq.value(nearest))) return std::numeric_limits<double>::infinity();
  double sensitivity = 1.0;
  if (cq.exact(nearest)) {
    model_->toolJacobian(data_, J6_);  // data_ holds the kinematics at q (adaptForce)
    Jv_ = J6_.topRows<3>();
    const Eigen::Matrix3d JJt = Jv_ * Jv_.transpose();
    const Eigen::Vector3d w = JJt.ldlt().solve(normal);
    const Eigen::Vector3d Jg = Jv_ * cq.gradient(nearest);
    sensitivity = std::max(Jg.dot(w), 1.0);
  }
  return penetration + (cq.value(nearest) - force_.params().body_clearance_margin) / sensitivity;
}

void SurfaceTaskController::adaptForce(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Vector3d& force) {
  TaskDiagnostics& d = diag_;
  const double eps_before = belt_.epsD();
  bool have_reference = false;  // data_ holds the kinematics at the reference q_d, `reference` its foot
  Projection reference;
  if (d.phase == TaskPhase::Stabilize || d.phase == TaskPhase::Move || d.phase == TaskPhase::Track) {
    model_->forwardKinematics(data_, q);
    const BeltState bs = belt_.state(model_->toolPoint(data_));
    // An exact zero is a dropped-out sensor (docs/force.md §3); the loop freezes on it.
    const bool valid = force.allFinite() && !(force.array() == 0.0).all();
    const double f = -force.dot(bs.projection.normal);  // the sensed pressing force along N
    force_.setBodyDepthLimit(bodyDepthLimit(bs.penetration, bs.projection.normal));
    // The work region's reach holds where the tool's foot is within the allowance of its
    // reference's (the region was sampled that far around the references' feet).
    model_->forwardKinematics(data_, d.q_d);
    reference = belt_.surface().project(model_->toolPoint(data_));
    have_reference = true;
    force_.setInWorkRegion((bs.projection.point - reference.point).norm() <= force_.params().work_region_allowance);
    const double eps = force_.update(bs.penetration, f, valid).eps_d;
    if (belt_.setEpsD(eps)) dyn_.kinematic().navigation().setBeltDepth(eps);
  }
  const double shift = belt_.epsD() - force_.nominalDepth();
  if (shift == 0.0) return;
  // The reference (q_d on g' of the told depth) moves its tool point by −shift·N, so the
  // destination of γ_B's ‖z‖² and its level term agree again.
  if (!have_reference) {
    model_->forwardKinematics(data_, d.q_d);
    reference = belt_.surface().project(model_->toolPoint(data_));
  }
  const Eigen::Vector3d p_nominal = model_->toolPoint(data_);
  const Eigen::Vector3d normal = reference.normal;
  const Eigen::Vector3d p_target = p_nominal - shift * normal;
  Eigen::Matrix3d JJt;
  for (int it = 0; it < kShiftIterations; ++it) {
    model_->toolJacobian(data_, J6_);
    Jv_ = J6_.topRows<3>();
    JJt.noalias() = Jv_ * Jv_.transpose();
    const Eigen::Vector3d w = JJt.ldlt().solve(p_target - model_->toolPoint(data_));
    d.q_d.noalias() += Jv_.transpose() * w;
    model_->forwardKinematics(data_, d.q_d);
  }
  // The depth's own rate, through the same minimal-norm inverse, joins the reference's rate
  // (the D term of Proposition 1 compensates a moving destination).
  const double depth_rate = (belt_.epsD() - eps_before) / dyn_.params().period;
  if (depth_rate != 0.0) {
    model_->toolJacobian(data_, J6_);
    Jv_ = J6_.topRows<3>();
    JJt.noalias() = Jv_ * Jv_.transpose();
    const Eigen::Vector3d w = JJt.ldlt().solve(-depth_rate * normal);
    d.qd_d.noalias() += Jv_.transpose() * w;
  }
  if (d.phase == TaskPhase::Stabilize || arc_.size() == 0) d.x_d = p_target;
}

}  // namespace surfctl
