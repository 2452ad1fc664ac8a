#include "surfctl/control/kinematic_controller.hpp"
#include "surfctl/model/format.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace surfctl {

const char* toString(ControlStatus status) {
  switch (status) {
    case ControlStatus::Ok: return "ok";
    case ControlStatus::InvalidState: return "invalid state (outside the navigation function's valid set)";
    case ControlStatus::ReferenceTooFast: return "reference too fast (|qd_d| >= u_max)";
    case ControlStatus::NonFiniteInput: return "non-finite input";
    case ControlStatus::NotInitialized: return "not initialized";
    case ControlStatus::WrongInputSize: return "wrong input size (a vector does not have dof entries)";
  }
  return "unknown";
}

void KinematicControllerParams::validate() const {
  if (!std::isfinite(k1) || k1 <= 0.0) {
    throw std::invalid_argument("KinematicControllerParams: k1 = " + formatNumber(k1) + ", expected a finite value > 0");
  }
  if (!std::isfinite(destination_regularization) || destination_regularization <= 0.0) {
    throw std::invalid_argument("KinematicControllerParams: destination_regularization = " +
                                formatNumber(destination_regularization) +
                                ", expected a finite value > 0");
  }
  if (!std::isfinite(belt_entry_fraction) || belt_entry_fraction <= 0.5 || belt_entry_fraction >= 1.0) {
    throw std::invalid_argument("KinematicControllerParams: belt_entry_fraction = " + formatNumber(belt_entry_fraction) +
                                ", expected a value in (0.5, 1): the switch must happen inside the external belt");
  }
  navigation.validate();
}

ModeSwitch::ModeSwitch(double delta, double entry_fraction)
    : two_delta_(2.0 * delta), entry_level_(entry_fraction * 2.0 * delta) {}

ModeSwitch::Transition ModeSwitch::update(double h) {
  if (mode_ == NavigationMode::A && h <= entry_level_) {
    mode_ = NavigationMode::B;
    ++to_b_;
    return Transition::EnteredBelt;
  }
  if (mode_ == NavigationMode::B && h > two_delta_) {
    mode_ = NavigationMode::A;
    ++to_a_;
    return Transition::LeftBelt;
  }
  return Transition::None;
}

KinematicController::KinematicController(const RobotModel& model, const Scene& scene, std::optional<BeltZone> belt,
                                         const KinematicControllerParams& params)
    : KinematicController(std::make_shared<const RobotModel>(model), scene, std::move(belt), params) {}

KinematicController::KinematicController(std::shared_ptr<const RobotModel> model_ptr, const Scene& scene,
                                         std::optional<BeltZone> belt, const KinematicControllerParams& params)
    : nav_(std::move(model_ptr), scene, std::move(belt), params.navigation),
      params_(params),
      u_max_(nav_.model().velocityLimit()) {
  const RobotModel& model = nav_.model();
  params_.validate();
  const int n = model.dof();
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(u_max_[i]) || u_max_[i] <= 0.0) {
      throw std::invalid_argument("KinematicController: velocity limit of joint '" +
                                  model.joints()[static_cast<std::size_t>(i)].name + "' is " +
                                  formatNumber(u_max_[i]) + "; a finite limit > 0 is required for the saturation");
    }
  }
  out_.f.setZero(n);
  out_.f_new.setZero(n);
  out_.qd_cmd.setZero(n);
  out_.saturated.setZero(n);
}

void KinematicController::validateReference(const Eigen::Ref<const Eigen::VectorXd>& qd_d) const {
  if (qd_d.size() != dof()) {
    throw std::invalid_argument("reference qd_d has " + std::to_string(qd_d.size()) + " entries; expected " +
                                std::to_string(dof()));
  }
  for (int i = 0; i < dof(); ++i) {
    if (!(std::abs(qd_d[i]) < u_max_[i])) {
      throw std::invalid_argument("reference qd_d[" + std::to_string(i) + "] = " + formatNumber(qd_d[i]) +
                                  " rad/s reaches the joint's velocity limit " + formatNumber(u_max_[i]) +
                                  " rad/s; the saturation needs |qd_d| < u_max");
    }
  }
}

bool KinematicController::field(NavigationMode mode, const Eigen::Ref<const Eigen::VectorXd>& q,
                                const Eigen::Ref<const Eigen::VectorXd>& q_d,
                                const Eigen::Ref<const Eigen::VectorXd>& qd_d, Eigen::Ref<Eigen::VectorXd> f,
                                bool field_only) {
  return fieldFrom(nav_.evaluate(mode, q, q_d, qd_d, field_only), f);
}

bool KinematicController::fieldNearby(NavigationMode mode, const Eigen::Ref<const Eigen::VectorXd>& q,
                                      const Eigen::Ref<const Eigen::VectorXd>& q_d,
                                      const Eigen::Ref<const Eigen::VectorXd>& qd_d, Eigen::Ref<Eigen::VectorXd> f) {
  return fieldFrom(nav_.evaluateNearby(mode, q, q_d, qd_d), f);
}

bool KinematicController::fieldFrom(const NavigationEvaluation& e, Eigen::Ref<Eigen::VectorXd> f) const {
  if (!e.valid) {
    f.setZero();
    return false;
  }
  const double m = static_cast<double>(dof());
  for (int i = 0; i < dof(); ++i) {
    const double g = e.grad[i];
    f[i] = -params_.k1 * g - (e.dV_dt / m) * g / (g * g + params_.destination_regularization);
  }
  return true;
}

const KinematicOutput& KinematicController::compute(NavigationMode mode, const Eigen::Ref<const Eigen::VectorXd>& q,
                                                    const Eigen::Ref<const Eigen::VectorXd>& q_d,
                                                    const Eigen::Ref<const Eigen::VectorXd>& qd_d) {
  KinematicOutput& o = out_;
  o.status = ControlStatus::Ok;
  o.bad_joint = -1;
  o.n_saturated = 0;
  o.saturated.setZero();
  if (!q.allFinite() || !q_d.allFinite() || !qd_d.allFinite()) {
    o.status = ControlStatus::NonFiniteInput;
    o.f.setZero();
    o.f_new.setZero();
    o.qd_cmd.setZero();
    return o;
  }
  for (int i = 0; i < dof(); ++i) {
    if (!(std::abs(qd_d[i]) < u_max_[i])) {
      o.status = ControlStatus::ReferenceTooFast;
      o.bad_joint = i;
      o.f.setZero();
      o.f_new.setZero();
      o.qd_cmd.setZero();
      return o;
    }
  }
  if (!field(mode, q, q_d, qd_d, o.f)) {
    o.status = ControlStatus::InvalidState;
    o.f_new.setZero();
    o.qd_cmd.setZero();  // stop: the safe command when the state left the valid set
    return o;
  }
  for (int i = 0; i < dof(); ++i) {
    const double lo = -u_max_[i] - qd_d[i], hi = u_max_[i] - qd_d[i];
    double v = o.f[i];
    if (v < lo) {
      v = lo;
      o.saturated[i] = -1;
      ++o.n_saturated;
    } else if (v > hi) {
      v = hi;
      o.saturated[i] = 1;
      ++o.n_saturated;
    }
    o.f_new[i] = v;
    o.qd_cmd[i] = qd_d[i] + v;
  }
  return o;
}

}  // namespace surfctl
