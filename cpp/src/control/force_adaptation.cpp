#include "surfctl/control/force_adaptation.hpp"
#include "surfctl/model/format.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace surfctl {

namespace {

// A sample is a contact sample when its force is above this fraction of F_d.
constexpr double kContactFraction = 0.1;
// With no force at all, the depth still grows once the tool has reached this fraction of
// it by the model (a surface further away than believed).
constexpr double kReachedFraction = 0.8;
// The fit's slope is trusted when its standard error is at most this fraction of it, and
// the depth and its rate explain at least kTrustedExplained of the force's variance in the
// window. The second test catches closed-loop data that are precise but say nothing: on a
// surface whose offset along the normal changes along the path, the loop holds f at F_d
// while ε⊥ moves by the offset's change, and the fitted slope goes to 0 with a small error.
constexpr double kTrustedRelativeError = 0.1;
constexpr double kTrustedExplained = 0.8;
// N: the residual's floor in the standard error, a force sensor's resolution. Without it a
// noise-free contact would make a fit over a few micrometres of depth look exact.
constexpr double kForceResolution = 0.05;
// The unreachable flag: the force short of F_d by more than this fraction (the settling
// band of the summary's force_settling_time) with ε_d on its bound, for kReachTime s.
constexpr double kReachBand = 0.05;
constexpr double kReachTime = 0.25;

void requireFinitePositive(const char* field, double v) {
  if (!std::isfinite(v) || v <= 0.0) {
    throw std::invalid_argument(std::string("ForceAdaptationParams: ") + field + " = " + formatNumber(v) +
                                ", expected a finite value > 0");
  }
}

}  // namespace

const char* toString(DepthLimit limit) {
  switch (limit) {
    case DepthLimit::BeltZone: return "belt zone: eps_d + delta <= depth_margin * the surface's reach where the tool is";
    case DepthLimit::BodyClearance: return "body clearance: a link other than the tool would near the surface";
  }
  return "unknown";
}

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
  if (!std::isfinite(body_clearance_margin) || body_clearance_margin < 0.0) {
    throw std::invalid_argument("ForceAdaptationParams: body_clearance_margin = " + formatNumber(body_clearance_margin) +
                                ", expected a finite value >= 0");
  }
  if (!std::isfinite(work_region_allowance) || work_region_allowance < 0.0) {
    throw std::invalid_argument("ForceAdaptationParams: work_region_allowance = " + formatNumber(work_region_allowance) +
                                ", expected a finite value >= 0");
  }
  if (!std::isfinite(stiffness_ratio_max) || stiffness_ratio_max < 1.0) {
    throw std::invalid_argument("ForceAdaptationParams: stiffness_ratio_max = " + formatNumber(stiffness_ratio_max) +
                                ", expected a finite value >= 1");
  }
}

ForceAdaptation::ForceAdaptation(const ForceAdaptationParams& params, double eps_d0, double delta,
                                 double depth_bound, double period)
    : params_(params), eps_d0_(eps_d0), eps_max_(0.0), period_(period), lambda_(1.0) {
  params_.validate();
  requireFinitePositive("period", period);
  if (params_.enabled) {
    requireFinitePositive("eps_d (F_d / K_e)", eps_d0);
    if (!(depth_bound > 0.0)) requireFinitePositive("depth_bound", depth_bound);
    eps_max_ = params_.depth_margin * depth_bound - delta;
    if (!(eps_max_ >= eps_d0)) {
      throw std::invalid_argument("ForceAdaptation: depth_margin * depth_bound - delta = " + formatNumber(eps_max_) +
                                  " (depth_bound = " + formatNumber(depth_bound) + ")" +
                                  " is below eps_d = " + formatNumber(eps_d0) +
                                  "; the belt zone leaves no room to adapt the depth");
    }
    lambda_ = std::exp(-period / params_.forgetting_time);
    region_reach_ = depth_bound;
    region_eps_max_ = eps_max_;
  }
  delta_ = delta;
  reset();
}

void ForceAdaptation::setWorkRegionReach(double reach) {
  if (!params_.enabled) return;
  const double bound = params_.depth_margin * reach - delta_;
  if (!(reach > 0.0) || !(bound >= eps_d0_)) {
    throw std::invalid_argument("ForceAdaptation: reach = " + formatNumber(reach) + " (the work region's) gives " +
                                "depth_margin * reach - delta = " + formatNumber(bound) + ", below eps_d = " +
                                formatNumber(eps_d0_) + "; the belt zone leaves no room to adapt the depth there");
  }
  region_reach_ = reach;
  region_eps_max_ = bound;
  state_.depth_limit = region_eps_max_;
}

void ForceAdaptation::reset() {
  body_limit_ = std::numeric_limits<double>::infinity();
  weight_ = 0.0;
  mean_.setZero();
  comoment_.setZero();
  last_penetration_ = depth_rate_ = 0.0;
  have_penetration_ = false;
  have_sample_ = false;
  outlier_count_ = 0;
  reach_time_ = 0.0;
  state_ = ForceAdaptationState{};
  state_.eps_d = eps_d0_;
  state_.stiffness = params_.stiffness;
  state_.stiffness_std_error = std::numeric_limits<double>::infinity();
  state_.depth_limit = region_eps_max_;
  in_region_ = false;
  state_.needed_depth = eps_d0_;
}

void ForceAdaptation::estimate(double penetration, double force) {
  // Weighted (West) update of the window: the old weights shrink by λ, the new sample has 1.
  const double weight = lambda_ * weight_ + 1.0;
  const Eigen::Vector3d d = Eigen::Vector3d(penetration, depth_rate_, force) - mean_;
  comoment_ = lambda_ * comoment_ + (lambda_ * weight_ / weight) * (d * d.transpose());
  mean_ += d / weight;
  weight_ = weight;
  ForceAdaptationState& s = state_;
  // The slope and damping of the fit: C θ = r, C the co-moments of (ε⊥, ε̇⊥), r theirs with f.
  const Eigen::Matrix2d C = comoment_.topLeftCorner<2, 2>();
  const Eigen::Vector2d r = comoment_.block<2, 1>(0, 2);
  const double det = C(0, 0) * C(1, 1) - C(0, 1) * C(0, 1);
  Eigen::Vector2d theta = Eigen::Vector2d::Zero();
  if (det > 1e-12 * C(0, 0) * C(1, 1) && C(0, 0) > 0.0) {
    theta = Eigen::Vector2d(C(1, 1) * r[0] - C(0, 1) * r[1], C(0, 0) * r[1] - C(0, 1) * r[0]) / det;
    s.stiffness_fit = theta[0];
    const double residual = std::max(comoment_(2, 2) - theta.dot(r), 0.0);
    s.stiffness_std_error = std::max(std::sqrt(residual / weight_), kForceResolution) * std::sqrt(C(1, 1) / det);
    s.force_explained = comoment_(2, 2) > 0.0 ? 1.0 - residual / comoment_(2, 2) : 0.0;
  } else {
    s.stiffness_fit = 0.0;
    s.stiffness_std_error = std::numeric_limits<double>::infinity();
    s.force_explained = 0.0;
  }
  s.stiffness_trusted = s.stiffness_fit > 0.0 && s.stiffness_std_error <= kTrustedRelativeError * s.stiffness_fit &&
                        s.force_explained >= kTrustedExplained;
  if (s.stiffness_trusted) {
    s.stiffness = s.stiffness_fit;
    s.damping = theta[1];
  }
  // The static answer passes through the window's mean point with the slope in use, so at a
  // held depth (where the mean rate is 0) the prediction is right whatever the slope.
  s.offset = mean_[2] - s.stiffness * mean_[0] - s.damping * mean_[1];
}

void ForceAdaptation::checkReach(bool short_of_fd) {
  if (short_of_fd == state_.unreachable) {
    reach_time_ = 0.0;
    return;
  }
  reach_time_ += period_;
  if (reach_time_ >= kReachTime - 1e-12) {
    state_.unreachable = short_of_fd;
    reach_time_ = 0.0;
  }
}

const ForceAdaptationState& ForceAdaptation::update(double penetration, double normal_force, bool sensor_valid) {
  ForceAdaptationState& s = state_;
  s.sample_used = false;
  if (std::isfinite(penetration)) {  // the depth's rate for the damping term, whatever the force reads
    depth_rate_ = have_penetration_ ? (penetration - last_penetration_) / period_ : 0.0;
    last_penetration_ = penetration;
    have_penetration_ = true;
  }
  if (!params_.enabled || !sensor_valid || !std::isfinite(normal_force) || !std::isfinite(penetration)) {
    return s;  // frozen: nothing trustworthy this period
  }
  if (have_sample_ && std::abs(normal_force - s.force) > params_.outlier_gate) {
    if (++outlier_count_ <= params_.outlier_periods) return s;  // a spike, held back
  }
  outlier_count_ = 0;
  have_sample_ = true;
  s.force = normal_force;
  s.sample_used = true;
  // The bound of this period: a body that nears the surface pulls it in at once (safety
  // first; the clearance, and so the bound, changes continuously with q).
  const double belt_limit = in_region_ ? region_eps_max_ : eps_max_;
  s.limit = body_limit_ < belt_limit ? DepthLimit::BodyClearance : DepthLimit::BeltZone;
  s.depth_limit = std::max(std::min(body_limit_, belt_limit), 0.0);
  const double F_d = params_.desired_force;
  const bool in_contact = normal_force > kContactFraction * F_d;
  if (in_contact) estimate(penetration, normal_force);
  if (!in_contact && penetration < kReachedFraction * s.eps_d) {  // not landed yet
    s.eps_d = std::min(s.eps_d, s.depth_limit);
    return s;
  }
  const double K = params_.stiffness, r = params_.stiffness_ratio_max;
  const double K_gain = std::min(std::max(s.stiffness, K / r), K * r);
  const double rate = std::min(std::max(params_.bandwidth * (F_d - normal_force) / K_gain, -params_.max_depth_rate),
                               params_.max_depth_rate);
  const double eps = s.eps_d + period_ * rate;
  s.eps_d = std::min(std::max(eps, 0.0), s.depth_limit);
  s.saturated = s.eps_d != eps;
  if (in_contact) s.needed_depth = s.eps_d + (F_d - normal_force) / K_gain;
  checkReach(eps > s.depth_limit && F_d - normal_force > kReachBand * F_d);
  return s;
}

double ForceAdaptation::predictedForce(double penetration) const {
  return std::max(state_.stiffness * penetration + state_.offset, 0.0);
}

}  // namespace surfctl
