#pragma once
// DynamicController: the paper's Proposition 2, backstepping on the kinematic field of
// Proposition 1, then computed torque (docs/design.md §4; docs/navigation.md).
//
//   ξ  = (q̇ − q̇_d) − f_new(z, t)
//   π1 = d/dt f_new along the motion: a forward difference of f along (ż, 1) in (z, t)
//        from the nominal point (one extra evaluation of f; `FieldRate::Central`: a central
//        difference, two); per joint, the raw derivative where f_i is inside its bounds,
//        the bound's own derivative −q̈_d,i where it is saturated, and at the kink (the
//        difference's points disagree) the candidate with the smaller ζ_i ξ_i (the
//        paper's argmin)
//   U  = π1 − π2 ξ − cross,   cross = k_V ∇_z V (standard backstepping, default) or the
//        paper's (∇Vᵀξ / (‖ξ‖² + ε)) ξ (`CrossTerm::Paper`)
//   y  = U + q̈_d
//   τ  = M(q) y + C(q, q̇) q̇ + G(q) + J_v(q)ᵀ F
// with F the measured force the tool applies to the surface (world frame) and J_v the
// tool point's linear Jacobian; M, C q̇ and G are evaluated at the period's predicted
// midpoint state, since τ is held over the period (`midpoint_torque`).
//
// Real-time contract: construct once; step() allocates nothing and never throws. When
// the input is not finite or the state leaves the valid set it reports a status and
// returns the safe torque τ = G(q) − M(q) π2 q̇ (gravity held, motion braked).
#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "surfctl/control/force_adaptation.hpp"
#include "surfctl/control/kinematic_controller.hpp"

namespace surfctl {

enum class CrossTerm { Standard, Paper };
/// How π1 differentiates f along the motion (docs/navigation.md §3, "π1").
/// Forward: (f(z + ε ż, t + ε) − f(z, t)) / ε, the right derivative the coming period
/// follows, O(ε) truncation, one evaluation of f besides the nominal one. Central:
/// (f(z + ε ż, t + ε) − f(z − ε ż, t − ε)) / 2ε, O(ε²), two.
enum class FieldRate { Forward, Central };

struct DynamicControllerParams {
  KinematicControllerParams kinematic;
  double pi2 = 25.0;           ///< π2 = pi2 · I, 1/s
  double cross_gain = 1.0;     ///< k_V of the standard cross term
  CrossTerm cross_term = CrossTerm::Standard;
  double cross_epsilon = 1e-6; ///< regularization of the paper's cross term, (rad/s)²
  FieldRate field_rate = FieldRate::Forward;
  double fd_step = 1e-6;       ///< ε of π1's difference along the motion, s (docs/navigation.md §3)
  bool compensate_contact = true;  ///< include J_vᵀ F
  /// Evaluate τ's M, C q̇ and G at the period's midpoint (q + ½T q̇ + ⅛T² y, q̇ + ½T y) instead
  /// of at its start. The plant holds τ for the whole period while q and q̇ move (by up to the
  /// rate range in one period when the saturated set changes), and the start-point torque then
  /// misses T y by a fraction of T y that grows with the rates — 2.7 % of u_max measured on the
  /// PA10; the midpoint makes the mean acceleration over the period y to second order, which is
  /// what the rate guard's q̇ + T y assumes (docs/navigation.md §3, "The held torque").
  bool midpoint_torque = true;
  /// Rate guard: clamp y so that q̇ + T y stays inside ±u_max over the next period T.
  /// Backstepping drives ξ → 0 only asymptotically, so in a transient (starting at rest
  /// with f_new on its bound, say) q̇ can overshoot u_max by a few percent; the guard makes
  /// the hard limit hold in discrete time. It is inactive whenever the backstepping law
  /// already respects the limit (docs/navigation.md).
  bool rate_guard = true;
  /// The guard aims at (1 − margin)·u_max: within one period the plant's q̈ departs from y
  /// (the torque is held while M, C and G change: ≈ 1 % of y on the ODE plant, see
  /// tests/cpp/plant/test_ode_plant.cpp), and that must not carry q̇ over the limit. 0.5 % was
  /// measured to be too little (a 1.0002 ratio found by tests/python/test_property_runs.py);
  /// 1 % held there with 0.5 % to spare; 2 % is the default.
  double rate_guard_margin = 0.02;
  /// e: the guard's box shrinks further by e·ρ·u_max, ρ = max_j |T y_j| / u_max,j the
  /// period's largest commanded rate change. The midpoint torque leaves a second-order miss
  /// that grows with the change (2.5 % of u_max measured where every joint reverses at once,
  /// ρ ≈ 2: bench/held_torque.py); in steady saturated motion ρ ≈ 0 and this costs nothing
  /// (docs/navigation.md §3, "The held torque"). 0 turns it off.
  double rate_guard_change_margin = 0.02;
  double period = 0.0025;          ///< T, s (the control period the guard looks ahead)
  /// The contact part of the guard (contact_speed_bound.hpp), on with the guard: it bounds the
  /// tool's normal speed near and in contact so that the contact force's change within a period
  /// takes at most half of the margin. It needs the surface's K_e (N/m) and c_e (N·s/m) —
  /// Simulation sets them from the ODE plant's options; both 0 (the default, and for a plant
  /// without contact physics) leave it off, as do rate_guard = false and rate_guard_margin = 0.
  bool contact_speed_guard = true;
  double contact_stiffness = 0.0;
  double contact_damping = 0.0;
  double contact_braking = 2.0;    ///< a_b (m/s², > 0): the deceleration of the approach profile
  /// ΔF (N, ≥ 0; 0 = none): the force the touch-down may add to F_d, F_max − F_d (task.max_force).
  /// With K_e set it bounds the speed at which the tool meets the surface (the end of the
  /// braking profile) by v_F = ΔF / √(K_e m_N), m_N = 1/(n_qᵀ M⁻¹ n_q) the arm's mass along the
  /// normal at the tip: a mass m_N meeting a spring K_e at v_F overshoots by ΔF (docs/force.md §7).
  double contact_force_margin = 0.0;
  /// The outer force loop of SurfaceTaskController (docs/force.md); off by default.
  ForceAdaptationParams force_adaptation;
  void validate() const;
};

struct DynamicDiagnostics {
  ControlStatus status = ControlStatus::Ok;
  Eigen::VectorXd xi, pi1, U, y, tau;
  Eigen::VectorXd f_new;
  Eigen::VectorXi saturated;
  int n_saturated = 0;
  int kinks = 0;               ///< joints where the argmin rule picked π1_i
  int guarded = 0;             ///< joints whose y the rate guard clamped
  bool contact_limited = false;   ///< the contact bound moved y (the tool's normal speed)
  double contact_speed_limit = 0.0;  ///< v_c (m/s) when the contact bound was evaluated, else +inf
  double xi_norm = 0.0;
  double V = 0.0, phi = 0.0, dV_dt = 0.0;
  NavigationFactor violated = NavigationFactor::None;
  int violated_index = -1;
};

/// One joint's π1 from the generalized time derivative of f_new,i = sat(f_i): `raw` is the
/// difference of the unsaturated f_i along the motion, `bound_rate` the derivative of the
/// active bound (−q̈_d,i), and side_now / side_plus / side_minus tell where f_i lies at t
/// and at the difference's two ends (−1 below the lower bound, +1 above the upper, 0
/// inside); for the forward difference the minus end is the nominal point itself
/// (side_minus = side_now). Inside on all three: raw. Saturated on the same side on all
/// three: the bound's rate. Otherwise the difference straddles a kink, where the
/// generalized derivative holds both candidates, and the paper's π1 = argmin ζᵀξ takes the
/// one with the smaller ζ_i ξ_i. `at_kink` reports the last case.
double generalizedFieldRate(double raw, double bound_rate, int side_now, int side_plus, int side_minus, double xi,
                            bool& at_kink);

class DynamicController {
 public:
  /// Shares `model` (see robot_model.hpp) with its kinematic controller; the controller
  /// owns only its workspaces (one RobotData for the dynamics).
  DynamicController(std::shared_ptr<const RobotModel> model, const Scene& scene, std::optional<BeltZone> belt,
                    const DynamicControllerParams& params = {});
  /// Convenience: a copy of `model` becomes the shared model.
  DynamicController(const RobotModel& model, const Scene& scene, std::optional<BeltZone> belt,
                    const DynamicControllerParams& params = {});

  /// One control period. q, qd: measured state; (q_d, qd_d, qdd_d): the reference at t;
  /// force: the measured force the tool applies to the surface (world, N). Writes τ into
  /// `tau` (size dof) and returns the diagnostics. Allocation-free, no throw.
  const DynamicDiagnostics& step(NavigationMode mode, const Eigen::Ref<const Eigen::VectorXd>& q,
                                 const Eigen::Ref<const Eigen::VectorXd>& qd,
                                 const Eigen::Ref<const Eigen::VectorXd>& q_d,
                                 const Eigen::Ref<const Eigen::VectorXd>& qd_d,
                                 const Eigen::Ref<const Eigen::VectorXd>& qdd_d, const Eigen::Vector3d& force,
                                 Eigen::Ref<Eigen::VectorXd> tau);

  const DynamicDiagnostics& diagnostics() const { return diag_; }
  KinematicController& kinematic() { return kin_; }
  const KinematicController& kinematic() const { return kin_; }
  const DynamicControllerParams& params() const { return params_; }
  const RobotModel& model() const { return kin_.navigation().model(); }
  int dof() const { return model().dof(); }

 private:
  /// Sets the guard's box to q̇ + T y ∈ ±fraction·u_max, clamps y into it, returns how many
  /// components it moved.
  int clampToRateBox(const Eigen::Ref<const Eigen::VectorXd>& qd, double fraction, Eigen::VectorXd& y);
  /// The contact-speed bound on y (dynamic_controller.cpp); its M is taken from the nominal
  /// evaluation's forward kinematics, which are at q.
  void boundContactSpeed(const Eigen::Ref<const Eigen::VectorXd>& qd);
  /// The tool Jacobian J6_ at q, computed at most once per step (the contact-speed bound and
  /// the contact compensation both need it), from the forward kinematics of the nominal
  /// navigation evaluation at q — the navigation function's last one in step().
  void toolKinematics();
  void safeTorque(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qd,
                  Eigen::Ref<Eigen::VectorXd> tau);

  KinematicController kin_;
  RobotData data_;  // the dynamics' workspace, on the kinematic controller's model
  DynamicControllerParams params_;
  DynamicDiagnostics diag_;
  Eigen::VectorXd f0_, fp_, fm_, qp_, qm_, qdp_, qdm_, qdp_d_, qdm_d_, grad_, c_, g_;
  Eigen::VectorXd guard_lo_, guard_hi_, normal_q_, normal_k_;  // the rate guard's box; J_vᵀN, M⁻¹J_vᵀN
  Eigen::VectorXd q_mid_, qd_mid_;  // the period's predicted midpoint state, where τ is evaluated
  Eigen::MatrixXd M_, J6_;
  bool tool_kinematics_ready_ = false;  // J6_ is this step's q's
  Eigen::LLT<Eigen::MatrixXd> llt_;
};

}  // namespace surfctl
