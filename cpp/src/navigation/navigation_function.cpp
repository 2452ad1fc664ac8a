#include "surfctl/navigation/navigation_function.hpp"
#include "surfctl/model/format.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace surfctl {

const char* toString(NavigationFactor factor) {
  switch (factor) {
    case NavigationFactor::None: return "none";
    case NavigationFactor::Workspace: return "workspace (beta_A)";
    case NavigationFactor::JointLimits: return "joint limits (beta_b)";
    case NavigationFactor::Singularity: return "singularity (beta_s)";
    case NavigationFactor::Obstacle: return "obstacle clearance (beta_O)";
    case NavigationFactor::Belt: return "belt zone (beta_B)";
    case NavigationFactor::Border: return "belt zone border (beta_E)";
    case NavigationFactor::Hover: return "hover barrier (beta_H)";
    case NavigationFactor::Denominator: return "gamma^kappa + beta <= 0";
  }
  return "unknown";
}

namespace {

void requirePositiveParam(const char* field, double value) {
  if (!std::isfinite(value) || value <= 0.0) {
    throw std::invalid_argument(std::string("NavigationParams: ") + field + " = " + formatNumber(value) +
                                ", expected a finite value > 0");
  }
}

}  // namespace

void NavigationParams::validate() const {
  requirePositiveParam("kappa", kappa);
  if (!std::isfinite(w_h) || w_h < 0.0) {
    throw std::invalid_argument("NavigationParams: w_h = " + formatNumber(w_h) + ", expected a finite value >= 0");
  }
  requirePositiveParam("obstacle_influence", obstacle_influence);
  requirePositiveParam("joint_limit_influence", joint_limit_influence);
  if (joint_limit_influence > 1.0) {
    throw std::invalid_argument("NavigationParams: joint_limit_influence = " + formatNumber(joint_limit_influence) +
                                ", expected a value in (0, 1] (a fraction of the normalized joint margin)");
  }
  if (!std::isfinite(workspace_margin) || workspace_margin <= 1.0) {
    throw std::invalid_argument("NavigationParams: workspace_margin = " + formatNumber(workspace_margin) +
                                ", expected a finite value > 1 (the workspace ball must contain the joint box)");
  }
  if (!std::isfinite(manipulability_floor) || manipulability_floor < 0.0) {
    throw std::invalid_argument("NavigationParams: manipulability_floor = " + formatNumber(manipulability_floor) +
                                ", expected a finite value >= 0");
  }
  requirePositiveParam("manipulability_range", manipulability_range);
}

NavigationFunction::NavigationFunction(const RobotModel& model, const Scene& scene, std::optional<BeltZone> belt,
                                       const NavigationParams& params)
    : NavigationFunction(std::make_shared<const RobotModel>(model), scene, std::move(belt), params) {}

NavigationFunction::NavigationFunction(std::shared_ptr<const RobotModel> model, const Scene& scene,
                                       std::optional<BeltZone> belt, const NavigationParams& params)
    : model_(std::move(model)),
      main_(requireModel(model_, "NavigationFunction"), scene),
      probe_(*model_, scene),
      belt_(std::move(belt)),
      params_(params) {
  params_.validate();
  const int n = model_->dof();
  if (params_.singularity_avoidance) {
    for (const JointInfo& j : model_->joints()) {
      if (j.type == JointType::Prismatic) {
        throw std::invalid_argument("NavigationFunction: joint '" + j.name +
                                    "' is prismatic; singularity avoidance (beta_s) supports revolute joints only "
                                    "(set singularity_avoidance = false)");
      }
    }
  }
  q0_.resize(n);
  half_range_.resize(n);
  double half_diag_sq = 0.0;
  for (int i = 0; i < n; ++i) {
    const double lo = model_->positionLower()[i], hi = model_->positionUpper()[i];
    if (!std::isfinite(lo) || !std::isfinite(hi)) {
      throw std::invalid_argument("NavigationFunction: joint '" + model_->joints()[static_cast<std::size_t>(i)].name +
                                  "' has no finite position limits (a continuous joint?); the joint-limit and "
                                  "workspace terms need them: set them with RobotModel::setPositionLimits, or "
                                  "in a scenario with [robot.position_limits] lower/upper");
    }
    q0_[i] = 0.5 * (lo + hi);
    half_range_[i] = 0.5 * (hi - lo);
    half_diag_sq += half_range_[i] * half_range_[i];
  }
  r0_sq_ = params_.workspace_margin * params_.workspace_margin * half_diag_sq;

  const int max_factors = 5 + BorderInsets::kMax + main_.clearance.size();
  factor_value_.setZero(max_factors);
  factor_grad_.setZero(n, max_factors);
  factor_kind_.assign(static_cast<std::size_t>(max_factors), NavigationFactor::None);
  factor_index_.assign(static_cast<std::size_t>(max_factors), -1);
  prefix_.setZero(max_factors + 1);
  grad_beta_.setZero(n);
  grad_gamma_.setZero(n);
  tmp_.setZero(n);
  main_.eval.grad.setZero(n);
  probe_.eval.grad.setZero(n);
  J6_.setZero(6, n);
  Jv_.setZero(3, n);
  adjJ_.setZero(3, n);
  jl_value_.setZero(n);
  jl_deriv_.setZero(n);
  jl_suffix_.setZero(n);
  grad_h_.setZero(n);
}

void NavigationFunction::addFactor(double value, const Eigen::Ref<const Eigen::VectorXd>& grad, NavigationFactor kind,
                                   int index) {
  factor_value_[n_factors_] = value;
  factor_grad_.col(n_factors_) = grad;
  factor_kind_[static_cast<std::size_t>(n_factors_)] = kind;
  factor_index_[static_cast<std::size_t>(n_factors_)] = index;
  ++n_factors_;
}

NavigationFunction::Workspace::Workspace(const RobotModel& model, const Scene& scene)
    : data(model), clearance(model, scene) {}

const NavigationEvaluation& NavigationFunction::evaluate(NavigationMode mode, const Eigen::Ref<const Eigen::VectorXd>& q,
                                                         const Eigen::Ref<const Eigen::VectorXd>& q_d,
                                                         const Eigen::Ref<const Eigen::VectorXd>& qd_d,
                                                         bool field_only) {
  const bool with_minima = !field_only && minima_policy_ == MinimaPolicy::WithEvaluation;
  return evaluateIn(main_, with_minima ? ClearancePass::WithMinima : ClearancePass::Near, mode, q, q_d, qd_d);
}

const NavigationEvaluation& NavigationFunction::completeMinima() {
  if (main_.clearance.minimaPending()) {
    main_.clearance.completeMinima(*model_, main_.data);
    recordClearanceMinimum(main_);
  }
  return main_.eval;
}

const RobotData& NavigationFunction::kinematicsAt(const Eigen::Ref<const Eigen::VectorXd>& q) {
  if (!main_.data.hasKinematicsAt(q)) {
    completeMinima();
    model_->forwardKinematics(main_.data, q);
  }
  return main_.data;
}

const NavigationEvaluation& NavigationFunction::evaluateNearby(NavigationMode mode,
                                                               const Eigen::Ref<const Eigen::VectorXd>& q,
                                                               const Eigen::Ref<const Eigen::VectorXd>& q_d,
                                                               const Eigen::Ref<const Eigen::VectorXd>& qd_d) {
  return evaluateIn(probe_, ClearancePass::AroundLast, mode, q, q_d, qd_d);
}

const NavigationEvaluation& NavigationFunction::evaluateIn(Workspace& ws, ClearancePass pass, NavigationMode mode,
                                                           const Eigen::Ref<const Eigen::VectorXd>& q,
                                                           const Eigen::Ref<const Eigen::VectorXd>& q_d,
                                                           const Eigen::Ref<const Eigen::VectorXd>& qd_d) {
  NavigationEvaluation& e = ws.eval;
  e.valid = true;
  e.violated = NavigationFactor::None;
  e.violated_index = -1;
  n_factors_ = 0;
  if (!ws.data.hasKinematicsAt(q)) model_->forwardKinematics(ws.data, q);

  // Each factor of β in its own file, named after it (docs/architecture.md §2).
  double h = 0.0, gamma = 0.0, dgamma_dt = 0.0;
  distanceToGoal(ws, mode, q, q_d, qd_d, h, gamma, dgamma_dt);
  beltFactor(ws, mode, h);
  borderFactor(ws, mode);
  hoverFactor(ws, mode);
  workspaceFactor(ws, q);
  jointLimitFactor(ws, q);
  if (params_.singularity_avoidance) {
    singularityFactor(ws);
  } else {
    e.beta_singularity = 1.0;
    e.manipulability = 0.0;
  }

  obstacleFactors(ws, pass);

  // ---- validity: every factor must be > 0 (the first one ≤ 0, in order, is reported).
  for (int f = 0; f < n_factors_; ++f) {
    if (!(factor_value_[f] > 0.0)) {
      e.valid = false;
      e.violated = factor_kind_[static_cast<std::size_t>(f)];
      e.violated_index = factor_index_[static_cast<std::size_t>(f)];
      break;
    }
  }

  // ---- β and ∇β with prefix/suffix products.
  prefix_[0] = 1.0;
  for (int f = 0; f < n_factors_; ++f) prefix_[f + 1] = prefix_[f] * factor_value_[f];
  const double beta = prefix_[n_factors_];
  grad_beta_.setZero();
  double suffix = 1.0;
  for (int f = n_factors_ - 1; f >= 0; --f) {
    grad_beta_.noalias() += (prefix_[f] * suffix) * factor_grad_.col(f);
    suffix *= factor_value_[f];
  }
  const double dbeta_dt = grad_beta_.dot(qd_d);
  e.gamma = gamma;
  e.beta = beta;

  const double kappa = params_.kappa;
  const double gk = std::pow(gamma, kappa);
  const double S = gk + beta;
  if (!e.valid || !(S > 0.0) || !std::isfinite(S)) {
    if (e.valid) {
      e.valid = false;
      e.violated = NavigationFactor::Denominator;
    }
    e.value_finite = false;
    e.phi = 1.0;
    e.V = std::numeric_limits<double>::infinity();
    e.dV_dt = 0.0;
    e.grad.setZero();
    return e;
  }

  navigationValue(ws, gamma, beta, gk, S, dgamma_dt, dbeta_dt);
  return e;
}

}  // namespace surfctl
