#include "surfctl/control/force_adaptation.hpp"
#include "surfctl/model/format.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace surfctl {

namespace {

// The RLS covariance (of θ in N², per unit measurement variance): the start lets the
// first samples of the landing outweigh the told K_e; the cap stops the windup of a
// regressor that stays constant while the tool holds its depth.
constexpr double kInitialCovariance = 100.0;
constexpr double kMaxCovarianceTrace = 1000.0;
// A sample is a contact sample when its force is above this fraction of F_d.
constexpr double kContactFraction = 0.1;
// With no force at all, the depth still grows once the tool has reached this fraction of
// it by the model (a surface further away than believed).
constexpr double kReachedFraction = 0.8;
// K and b are told apart only by samples at different depths: the full update waits until
// the depth has moved this far from the last one (m). In between, while the tool holds its
// depth, only the intercept follows the force (time constant kInterceptTime, s), so that a
// held depth cannot drag K̂ along the direction the data do not see.
constexpr double kExcitationStep = 2e-4;
constexpr double kInterceptTime = 0.1;

void requireFinitePositive(const char* field, double v) {
  if (!std::isfinite(v) || v <= 0.0) {
    throw std::invalid_argument(std::string("ForceAdaptationParams: ") + field + " = " + formatNumber(v) +
                                ", expected a finite value > 0");
  }
}

}  // namespace

void ForceAdaptationParams::validate() const {
  if (!enabled) return;
  requireFinitePositive("desired_force", desired_force);
  requireFinitePositive("stiffness", stiffness);
  requireFinitePositive("bandwidth", bandwidth);
  requireFinitePositive("max_depth_rate", max_depth_rate);
  requireFinitePositive("forgetting_time", forgetting_time);
  requireFinitePositive("outlier_gate", outlier_gate);
  if (!(depth_margin > 0.0 && depth_margin < 1.0)) {
    throw std::invalid_argument("ForceAdaptationParams: depth_margin = " + formatNumber(depth_margin) +
                                ", expected a value in (0, 1)");
  }
  if (outlier_periods < 0) {
    throw std::invalid_argument("ForceAdaptationParams: outlier_periods = " + std::to_string(outlier_periods) +
                                ", expected >= 0");
  }
  if (!std::isfinite(stiffness_ratio_max) || stiffness_ratio_max < 1.0) {
    throw std::invalid_argument("ForceAdaptationParams: stiffness_ratio_max = " + formatNumber(stiffness_ratio_max) +
                                ", expected a finite value >= 1");
  }
}

ForceAdaptation::ForceAdaptation(const ForceAdaptationParams& params, double eps_d0, double delta, double rho_m,
                                 double period)
    : params_(params), eps_d0_(eps_d0), eps_max_(0.0), period_(period), lambda_(1.0) {
  params_.validate();
  requireFinitePositive("period", period);
  if (params_.enabled) {
    requireFinitePositive("eps_d (F_d / K_e)", eps_d0);
    eps_max_ = params_.depth_margin * rho_m - delta;
    if (!(eps_max_ >= eps_d0)) {
      throw std::invalid_argument("ForceAdaptation: depth_margin * rho_m - delta = " + formatNumber(eps_max_) +
                                  " is below eps_d = " + formatNumber(eps_d0) +
                                  "; the belt zone leaves no room to adapt the depth");
    }
    lambda_ = std::exp(-period / params_.forgetting_time);
  }
  reset();
}

void ForceAdaptation::reset() {
  theta_ << params_.stiffness * eps_d0_, 0.0;
  P_ = kInitialCovariance * Eigen::Matrix2d::Identity();
  have_sample_ = have_excitation_ = false;
  last_excited_ = 0.0;
  outlier_count_ = 0;
  state_ = ForceAdaptationState{};
  state_.eps_d = eps_d0_;
  state_.stiffness = params_.stiffness;
}

void ForceAdaptation::estimate(double penetration, double force) {
  const Eigen::Vector2d phi(penetration / eps_d0_, 1.0);
  if (have_excitation_ && std::abs(penetration - last_excited_) < kExcitationStep) {
    theta_[1] += std::min(period_ / kInterceptTime, 1.0) * (force - phi.dot(theta_));
    state_.offset = theta_[1];
    return;
  }
  have_excitation_ = true;
  last_excited_ = penetration;
  const Eigen::Vector2d Pphi = P_ * phi;
  const double denom = lambda_ + phi.dot(Pphi);
  const Eigen::Vector2d gain = Pphi / denom;
  theta_ += gain * (force - phi.dot(theta_));
  P_ = (P_ - gain * Pphi.transpose()) / lambda_;
  P_ = 0.5 * (P_ + P_.transpose());
  const double trace = P_.trace();
  if (trace > kMaxCovarianceTrace) P_ *= kMaxCovarianceTrace / trace;
  state_.stiffness = theta_[0] / eps_d0_;
  state_.offset = theta_[1];
}

const ForceAdaptationState& ForceAdaptation::update(double penetration, double normal_force, bool sensor_valid) {
  state_.sample_used = false;
  if (!params_.enabled || !sensor_valid || !std::isfinite(normal_force) || !std::isfinite(penetration)) {
    return state_;  // frozen: nothing trustworthy this period
  }
  if (have_sample_ && std::abs(normal_force - state_.force) > params_.outlier_gate) {
    if (++outlier_count_ <= params_.outlier_periods) return state_;  // a spike, held back
  }
  outlier_count_ = 0;
  have_sample_ = true;
  state_.force = normal_force;
  state_.sample_used = true;
  const double F_d = params_.desired_force;
  const bool in_contact = normal_force > kContactFraction * F_d;
  if (in_contact) estimate(penetration, normal_force);
  if (!in_contact && penetration < kReachedFraction * state_.eps_d) return state_;  // not landed yet
  const double K = params_.stiffness, r = params_.stiffness_ratio_max;
  const double K_gain = std::min(std::max(state_.stiffness, K / r), K * r);
  const double rate = std::min(std::max(params_.bandwidth * (F_d - normal_force) / K_gain, -params_.max_depth_rate),
                               params_.max_depth_rate);
  const double eps = state_.eps_d + period_ * rate;
  state_.eps_d = std::min(std::max(eps, 0.0), eps_max_);
  state_.saturated = state_.eps_d != eps;
  return state_;
}

double ForceAdaptation::predictedForce(double penetration) const {
  return std::max(theta_[0] * penetration / eps_d0_ + theta_[1], 0.0);
}

}  // namespace surfctl
