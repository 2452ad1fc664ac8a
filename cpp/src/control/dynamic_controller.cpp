#include "surfctl/control/dynamic_controller.hpp"
#include "surfctl/control/contact_speed_bound.hpp"
#include "surfctl/model/format.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace surfctl {

void DynamicControllerParams::validate() const {
  kinematic.validate();
  force_adaptation.validate();
  auto positive = [](const char* field, double v) {
    if (!std::isfinite(v) || v <= 0.0) {
      throw std::invalid_argument(std::string("DynamicControllerParams: ") + field + " = " + formatNumber(v) +
                                  ", expected a finite value > 0");
    }
  };
  positive("pi2", pi2);
  positive("cross_epsilon", cross_epsilon);
  positive("fd_step", fd_step);
  positive("period", period);
  if (!std::isfinite(rate_guard_margin) || rate_guard_margin < 0.0 || rate_guard_margin >= 1.0) {
    throw std::invalid_argument("DynamicControllerParams: rate_guard_margin = " + formatNumber(rate_guard_margin) +
                                ", expected a value in [0, 1)");
  }
  // ρ ≤ 2 after the first clamp, so 1 − m − 2e > 0 keeps the shrunken box non-empty.
  if (!std::isfinite(rate_guard_change_margin) || rate_guard_change_margin < 0.0 ||
      rate_guard_margin + 2.0 * rate_guard_change_margin >= 1.0) {
    throw std::invalid_argument("DynamicControllerParams: rate_guard_change_margin = " +
                                formatNumber(rate_guard_change_margin) +
                                ", expected a value >= 0 with rate_guard_margin + 2 * it < 1");
  }
  for (const auto& [field, v] : {std::pair<const char*, double>{"contact_stiffness", contact_stiffness},
                                 {"contact_damping", contact_damping},
                                 {"contact_force_margin", contact_force_margin}}) {
    if (!std::isfinite(v) || v < 0.0) {
      throw std::invalid_argument(std::string("DynamicControllerParams: ") + field + " = " + formatNumber(v) +
                                  ", expected a finite value >= 0");
    }
  }
  positive("contact_braking", contact_braking);
  if (!std::isfinite(cross_gain) || cross_gain < 0.0) {
    throw std::invalid_argument("DynamicControllerParams: cross_gain = " + formatNumber(cross_gain) +
                                ", expected a finite value >= 0");
  }
}

double generalizedFieldRate(double raw, double bound_rate, int side_now, int side_plus, int side_minus, double xi,
                            bool& at_kink) {
  at_kink = false;
  if (side_now == 0 && side_plus == 0 && side_minus == 0) return raw;
  if (side_now != 0 && side_plus == side_now && side_minus == side_now) return bound_rate;
  at_kink = true;
  return raw * xi <= bound_rate * xi ? raw : bound_rate;
}

DynamicController::DynamicController(const RobotModel& model, const Scene& scene, std::optional<BeltZone> belt,
                                     const DynamicControllerParams& params)
    : DynamicController(std::make_shared<const RobotModel>(model), scene, std::move(belt), params) {}

DynamicController::DynamicController(std::shared_ptr<const RobotModel> model, const Scene& scene,
                                     std::optional<BeltZone> belt, const DynamicControllerParams& params)
    : kin_(std::move(model), scene, std::move(belt), params.kinematic),
      data_(kin_.navigation().model()),
      params_(params) {
  params_.validate();
  if (!this->model().hasDynamics()) {
    throw std::invalid_argument("DynamicController: the robot model has no inertials (computed torque needs M, C, G)");
  }
  const int n = dof();
  for (Eigen::VectorXd* v : {&diag_.xi, &diag_.pi1, &diag_.U, &diag_.y, &diag_.tau, &diag_.f_new, &f0_, &fp_, &fm_,
                             &qp_, &qm_, &qdp_, &qdm_, &qdp_d_, &qdm_d_, &grad_, &c_, &g_, &guard_lo_, &guard_hi_,
                             &normal_q_, &normal_k_, &q_mid_, &qd_mid_}) {
    v->setZero(n);
  }
  diag_.saturated.setZero(n);
  M_.setZero(n, n);
  J6_.setZero(6, n);
  // Size the factorization's storage here, so the per-step compute() allocates nothing. (Not
  // by move-assigning LLT(n): that reads the fresh object's uninitialized info flag — UBSan.)
  llt_.compute(Eigen::MatrixXd::Identity(n, n));
}

void DynamicController::safeTorque(const Eigen::Ref<const Eigen::VectorXd>& q,
                                   const Eigen::Ref<const Eigen::VectorXd>& qd, Eigen::Ref<Eigen::VectorXd> tau) {
  if (!q.allFinite()) {
    tau.setZero();  // nothing sensible can be computed from a NaN configuration
    diag_.tau = tau;
    return;
  }
  const RobotModel& m = model();
  m.gravityTorque(data_, q, g_);
  if (qd.allFinite()) {
    m.massMatrix(data_, q, M_);
    diag_.y = -params_.pi2 * qd;
    tau.noalias() = M_ * diag_.y;
    tau += g_;
  } else {
    tau = g_;
  }
  diag_.tau = tau;
}

void DynamicController::toolKinematics() {
  if (tool_kinematics_ready_) return;
  model().toolJacobian(kin_.navigation().kinematics(), J6_);
  tool_kinematics_ready_ = true;
}

// The tool's speed along the surface normal at the end of the period, n_qᵀ(q̇ + T y) with
// n_q = J_vᵀ N, is kept within the braking profile toward the surface and within ±v_c in
// contact (contact_speed_bound.hpp), inside the guard's box. Far from the surface the profile
// cannot bind and M is not needed.
int DynamicController::clampToRateBox(const Eigen::Ref<const Eigen::VectorXd>& qd, double fraction,
                                      Eigen::VectorXd& y) {
  const Eigen::VectorXd& u_max = kin_.velocityLimit();
  const double T = params_.period;
  int clamped = 0;
  for (int i = 0; i < dof(); ++i) {
    const double limit = fraction * u_max[i];
    guard_lo_[i] = (-limit - qd[i]) / T;
    guard_hi_[i] = (limit - qd[i]) / T;
    if (y[i] < guard_lo_[i] || y[i] > guard_hi_[i]) {
      y[i] = std::min(std::max(y[i], guard_lo_[i]), guard_hi_[i]);
      ++clamped;
    }
  }
  return clamped;
}

void DynamicController::boundContactSpeed(const Eigen::Ref<const Eigen::VectorXd>& qd) {
  const std::optional<BeltZone>& belt = kin_.navigation().belt();
  if (!belt) return;
  DynamicDiagnostics& d = diag_;
  const RobotModel& m = model();
  const double T = params_.period, a_b = params_.contact_braking;
  toolKinematics();
  const BeltLevel contact = belt->level(m.toolPoint(kin_.navigation().kinematics()));
  normal_q_.noalias() = J6_.topRows(3).transpose() * contact.grad_h;
  const double outward_now = normal_q_.dot(qd);
  const double outward_next = outward_now + T * normal_q_.dot(d.y);
  // The gap one period from now at the present approach speed: the profile's distance left.
  const double gap_next = std::max(0.0, contact.gap - T * std::max(0.0, -outward_now));
  const bool touching = contact.gap <= 0.0;
  if (!touching && gap_next > 0.0 && -outward_next <= std::sqrt(2.0 * a_b * gap_next)) return;

  m.massMatrixAtKinematics(kin_.navigation().kinematics(), data_, M_);  // the nominal evaluation's FK, at q
  llt_.compute(M_);
  if (llt_.info() != Eigen::Success) return;  // M is positive definite for a physical model
  normal_k_ = normal_q_;
  llt_.solveInPlace(normal_k_);
  const double v_c = contactSpeedLimit(normal_k_, kin_.velocityLimit(), 0.5 * params_.rate_guard_margin, T,
                                       params_.contact_stiffness, params_.contact_damping);
  d.contact_speed_limit = v_c;
  // The speed at which the tool may meet the surface: v_c, and v_F for the force it adds.
  double v_meet = v_c;
  const double inverse_mass = normal_q_.dot(normal_k_);  // n_qᵀ M⁻¹ n_q = 1/m_N
  if (params_.contact_force_margin > 0.0 && params_.contact_stiffness > 0.0 && inverse_mass > 0.0) {
    v_meet = std::min(v_meet, params_.contact_force_margin * std::sqrt(inverse_mass / params_.contact_stiffness));
  }
  // Pressing in once touching is the rate bound's business (±v_c), arriving is v_meet's.
  const double v_approach = touching ? v_c : std::sqrt(v_meet * v_meet + 2.0 * a_b * gap_next);
  const double inf = std::numeric_limits<double>::infinity();
  // On y: aᵀy with a = n_q, between (−v_approach − n_qᵀq̇)/T and, touching, (v_c − n_qᵀq̇)/T.
  const double s_lo = (-v_approach - outward_now) / T;
  const double s_hi = touching ? (v_c - outward_now) / T : inf;
  d.contact_limited = projectOntoBoxAndSlab(d.y, guard_lo_, guard_hi_, normal_q_, s_lo, s_hi);
}

const DynamicDiagnostics& DynamicController::step(NavigationMode mode, const Eigen::Ref<const Eigen::VectorXd>& q,
                                                  const Eigen::Ref<const Eigen::VectorXd>& qd,
                                                  const Eigen::Ref<const Eigen::VectorXd>& q_d,
                                                  const Eigen::Ref<const Eigen::VectorXd>& qd_d,
                                                  const Eigen::Ref<const Eigen::VectorXd>& qdd_d,
                                                  const Eigen::Vector3d& force, Eigen::Ref<Eigen::VectorXd> tau) {
  DynamicDiagnostics& d = diag_;
  const int n = dof();
  tool_kinematics_ready_ = false;
  d.kinks = 0;
  d.guarded = 0;
  d.violated = NavigationFactor::None;
  d.violated_index = -1;
  if (!q.allFinite() || !qd.allFinite() || !q_d.allFinite() || !qd_d.allFinite() || !qdd_d.allFinite() ||
      !force.allFinite()) {
    d.status = ControlStatus::NonFiniteInput;
    safeTorque(q, qd, tau);
    return d;
  }

  // Nominal field, saturation and navigation values at (z, t).
  const KinematicOutput& k = kin_.compute(mode, q, q_d, qd_d);
  d.status = k.status;
  d.f_new = k.f_new;
  d.saturated = k.saturated;
  d.n_saturated = k.n_saturated;
  const NavigationEvaluation& nominal = kin_.navigation().last();
  d.V = nominal.V;
  d.phi = nominal.phi;
  d.dV_dt = nominal.dV_dt;
  if (k.status != ControlStatus::Ok) {
    d.violated = nominal.violated;
    d.violated_index = nominal.violated_index;
    safeTorque(q, qd, tau);
    return d;
  }

  // π1: f along the motion, (z + ε ż, t + ε) ⇒ q + ε q̇ + ½ε² q̈_d with the reference
  // Taylor-shifted to t + ε; the central difference, and the forward one whose shifted
  // point is invalid, also at (z − ε ż, t − ε). The shifted points are ε q̇ from q: their
  // clearances take the nominal evaluation's as the broad phase (fieldNearby), which
  // leaves f bit for bit what a full evaluation gives, and the nominal evaluation what
  // callers log.
  const double eps = params_.fd_step;
  const bool central = params_.field_rate == FieldRate::Central;
  qp_ = q + eps * qd + (0.5 * eps * eps) * qdd_d;
  qdp_ = q_d + eps * qd_d + (0.5 * eps * eps) * qdd_d;  // q_d(t + ε)
  qdp_d_ = qd_d + eps * qdd_d;
  const bool ok_p = kin_.fieldNearby(mode, qp_, qdp_, qdp_d_, fp_);
  bool ok_m = false;
  if (central || !ok_p) {
    qm_ = q - eps * qd + (0.5 * eps * eps) * qdd_d;
    qdm_ = q_d - eps * qd_d + (0.5 * eps * eps) * qdd_d;  // q_d(t − ε)
    qdm_d_ = qd_d - eps * qdd_d;
    ok_m = kin_.fieldNearby(mode, qm_, qdm_, qdm_d_, fm_);
  }
  grad_ = nominal.grad;
  f0_ = k.f;
  d.xi = (qd - qd_d) - k.f_new;
  d.xi_norm = d.xi.norm();

  // The difference's ends: the shifted points that were evaluated and are valid, the
  // nominal point in place of the others (forward: the minus end is the nominal point).
  if (!ok_p) fp_ = f0_;
  if (!ok_m) fm_ = f0_;
  const double span = (ok_p ? eps : 0.0) + (ok_m ? eps : 0.0);
  const Eigen::VectorXd& u_max = kin_.velocityLimit();
  auto satSide = [](double f, double lo, double hi) { return f < lo ? -1 : (f > hi ? 1 : 0); };
  for (int i = 0; i < n; ++i) {
    const double raw = span > 0.0 ? (fp_[i] - fm_[i]) / span : 0.0;
    const double bound = -qdd_d[i];  // d/dt of ±u_max − q̇_d,i
    const int sp = ok_p ? satSide(fp_[i], -u_max[i] - qdp_d_[i], u_max[i] - qdp_d_[i]) : k.saturated[i];
    const int sm = ok_m ? satSide(fm_[i], -u_max[i] - qdm_d_[i], u_max[i] - qdm_d_[i]) : k.saturated[i];
    bool at_kink = false;
    d.pi1[i] = generalizedFieldRate(raw, bound, k.saturated[i], sp, sm, d.xi[i], at_kink);
    if (at_kink) ++d.kinks;
  }

  // U = π1 − π2 ξ − cross term; y = U + q̈_d.
  d.U = d.pi1 - params_.pi2 * d.xi;
  if (params_.cross_term == CrossTerm::Standard) {
    d.U -= params_.cross_gain * grad_;
  } else {
    const double scale = grad_.dot(d.xi) / (d.xi.squaredNorm() + params_.cross_epsilon);
    d.U -= scale * d.xi;
  }
  d.y = d.U + qdd_d;
  d.guarded = 0;
  d.contact_limited = false;
  d.contact_speed_limit = std::numeric_limits<double>::infinity();
  if (params_.rate_guard) {
    const double T = params_.period;
    d.guarded = clampToRateBox(qd, 1.0 - params_.rate_guard_margin, d.y);
    if (params_.rate_guard_change_margin > 0.0) {
      // ρ from the already clamped y (≤ 2): the shrink follows the change the guard lets through.
      double rho = 0.0;
      for (int i = 0; i < n; ++i) rho = std::max(rho, std::abs(T * d.y[i]) / u_max[i]);
      if (rho > 0.0) {
        const double fraction = 1.0 - params_.rate_guard_margin - params_.rate_guard_change_margin * rho;
        d.guarded = std::max(d.guarded, clampToRateBox(qd, fraction, d.y));
      }
    }
    if (params_.contact_speed_guard && (params_.contact_stiffness > 0.0 || params_.contact_damping > 0.0) &&
        params_.rate_guard_margin > 0.0) {
      boundContactSpeed(qd);
    }
  }

  // Computed torque with the measured contact force. M(q) y + C(q, q̇) q̇ + G(q) is
  // exactly the inverse dynamics at (q, q̇, q̈ = y): one recursive Newton–Euler pass
  // instead of three (KDL's JntToMass, JntToCoriolis and JntToGravity); the same
  // quantity, different rounding (tests/cpp/model/test_robot_model.cpp checks the identity).
  // The plant holds τ over the period while the state moves along q̈ = y; evaluated at that
  // motion's midpoint, the mean acceleration over the period is y up to O(T²) instead of
  // O(T) (the midpoint rule), so q̇ + T y — what the rate guard bounds — is what the arm does.
  const RobotModel& m = model();
  if (params_.midpoint_torque) {
    const double T = params_.period;
    q_mid_ = q + (0.5 * T) * qd + (0.125 * T * T) * d.y;
    qd_mid_ = qd + (0.5 * T) * d.y;
    m.inverseDynamics(data_, q_mid_, qd_mid_, d.y, tau);
  } else {
    m.inverseDynamics(data_, q, qd, d.y, tau);
  }
  if (params_.compensate_contact) {
    toolKinematics();
    tau.noalias() += J6_.topRows(3).transpose() * force;
  }
  if (!tau.allFinite()) {
    d.status = ControlStatus::InvalidState;
    d.violated = NavigationFactor::Denominator;
    safeTorque(q, qd, tau);
    return d;
  }
  d.tau = tau;
  return d;
}

}  // namespace surfctl
