#pragma once
// NavigationFunction: the paper's φ_A (mode A, reach the surface) and φ_B (mode B, move
// on it), with the analytic gradient ∇_z and the partial ∂/∂t for a moving destination
// q_d(t) (docs/design.md §3; docs/navigation.md derives every term).
//
//   z = q − q_d,   γ_A = ‖z‖²,   γ_B = ‖z‖² + w_h (h(q) − δ)²
//   β = β_A · β_b · β_s · ∏ β_O,k · (β_B in mode B)
//   Rimon–Koditschek (default)  φ = γ / (γ^κ + β)^(1/κ)          ∈ [0, 1]
//   paper (as printed)          φ = γ^(κ+1) / (γ^κ + β)^(1/κ)
//   V = −ln(1 − φ) (default for R–K, docs/design.md §3.1) or V = φ.
//
// Factors, each 1 in the open free space, 0 on the boundary it guards:
//   β_A  = 1 − ‖q − q0‖²/r0²   (workspace ball around the centre of the joint box;
//          normalized by r0², a positive scale that only moves the κ threshold)
//   β_b  = ∏_i s_b((q_max,i − q_i)(q_i − q_min,i)/ρ_i²),  ρ_i the half range
//   β_s  = s_1((w − w_min)/w_range), w = det(J_v J_vᵀ) of the tool's linear Jacobian
//   β_O  = s_d(c_k) for each clearance c_k of ClearanceQuery (metres)
//   β_B  = (δ² − (h − δ)²)/δ²
//   β_H  = s_dH(h − 2δ) in mode A while a hover barrier is set (setHoverBarrier): the tip stays
//          outside the belt's outer level g2 on its way to a hover point above the target
// with the C² squashing s_d(c) = 1 − (1 − c/d)³ for c < d, 1 for c ≥ d (so only
// boundaries nearer than d shape φ). ∇β = Σ_j ∇β_j ∏_{i≠j} β_i, with prefix/suffix
// products (never dividing by a factor that may be 0).
//
// Real-time contract: construct once (it shares the model, and owns two workspaces of
// kinematics, clearances and result: evaluate()'s and evaluateNearby()'s); evaluate() allocates nothing and never throws. Outside the valid set (some
// factor ≤ 0, or γ^κ + β ≤ 0) it returns valid = false with the violated factor, V = +inf
// marked by `value_finite = false`, and a zero gradient — never NaN.
#include <Eigen/Core>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "surfctl/geometry/belt_zone.hpp"
#include "surfctl/geometry/clearance_query.hpp"
#include "surfctl/model/robot_model.hpp"
#include "surfctl/geometry/scene.hpp"

namespace surfctl {

enum class NavigationMode { A, B };
enum class NavigationForm { RimonKoditschek, Paper };

/// Which factor of β (for logs and for the reason of an invalid evaluation).
enum class NavigationFactor { None, Workspace, JointLimits, Singularity, Obstacle, Belt, Border, Hover, Denominator };
const char* toString(NavigationFactor factor);

struct NavigationParams {
  NavigationForm form = NavigationForm::RimonKoditschek;
  double kappa = 2.0;               ///< κ > 0
  bool log_reshape = true;          ///< V = −ln(1 − φ) (R–K form only; the paper form uses V = φ)
  double w_h = 4.0;                 ///< weight of (h − δ)² in γ_B, 1/m² (h in m, z in rad)
  double obstacle_influence = 0.08; ///< d of the β_O squashing, m
  double joint_limit_influence = 0.35;  ///< d of the β_b squashing, on the normalized margin
  double workspace_margin = 1.05;   ///< r0 = margin × half-diagonal of the joint box
  bool singularity_avoidance = true;
  double manipulability_floor = 1e-4;   ///< w_min = det(J_v J_vᵀ) at which β_s = 0, m⁶
  double manipulability_range = 4e-3;   ///< w − w_min beyond which β_s = 1, m⁶
  /// Validate every field; throws std::invalid_argument naming it.
  void validate() const;
};

/// Everything one evaluation computed; a view into the NavigationFunction's buffers,
/// valid until the next evaluate().
struct NavigationEvaluation {
  bool valid = false;
  NavigationFactor violated = NavigationFactor::None;  ///< why !valid
  int violated_index = -1;   ///< clearance pair index when violated == Obstacle
  bool value_finite = false;
  double V = 0.0;            ///< the Lyapunov function the controller descends
  double phi = 0.0;          ///< the navigation function
  double gamma = 0.0, beta = 0.0;
  double dV_dt = 0.0;        ///< ∂V/∂t at fixed z
  Eigen::VectorXd grad;      ///< ∇_z V (dof)
  // Factors, for logging (Obstacle: the smallest squashed factor and its pair).
  double beta_workspace = 1.0, beta_joint_limits = 1.0, beta_singularity = 1.0, beta_belt = 1.0;
  double beta_obstacle_min = 1.0;
  int beta_obstacle_argmin = -1;
  double manipulability = 0.0;
  double h = 0.0;            ///< belt level of the tip (mode B, and mode A when a belt is set)
  double min_clearance = std::numeric_limits<double>::infinity();
  int min_clearance_pair = -1;
};

class NavigationFunction {
 public:
  /// `belt` is needed for mode B (and gives h in mode A for logging). Throws
  /// std::invalid_argument for bad parameters or scene, or a prismatic joint with
  /// singularity avoidance on (β_s's Jacobian derivative assumes revolute joints).
  NavigationFunction(std::shared_ptr<const RobotModel> model, const Scene& scene, std::optional<BeltZone> belt,
                     const NavigationParams& params = {});
  /// Convenience: a copy of `model` becomes the shared model.
  NavigationFunction(const RobotModel& model, const Scene& scene, std::optional<BeltZone> belt,
                     const NavigationParams& params = {});

  /// Evaluate V, ∇_z V and ∂V/∂t at q for the destination q_d moving at qd_d.
  /// Sizes must be dof (checked by assertion only: hot path). Allocation-free.
  /// `field_only`: the caller needs the field (V, ∇V, ∂V/∂t, φ, the factors, validity)
  /// but not the clearance bookkeeping: the clearance query skips body-sphere groups
  /// that are certainly beyond the obstacle influence distance
  /// (ClearanceQuery::evaluateNear), which leaves every factor and so the field bit for
  /// bit as it is, while min_clearance then covers only the evaluated pairs (+inf if
  /// none was within reach) and clearances() reports +inf for the skipped ones.
  /// Without it the field is the same and the clearances' minima (min_clearance,
  /// clearances().minValue(kind), argmin) are those of a full ClearanceQuery::evaluate,
  /// found at about evaluateNear's cost (ClearanceQuery::evaluateNearWithMinima); a pair
  /// that cannot be a minimum may then report +inf.
  const NavigationEvaluation& evaluate(NavigationMode mode, const Eigen::Ref<const Eigen::VectorXd>& q,
                                       const Eigen::Ref<const Eigen::VectorXd>& q_d,
                                       const Eigen::Ref<const Eigen::VectorXd>& qd_d, bool field_only = false);
  /// The field at a configuration near the last evaluate()'s (π1's shifted points, ε q̇
  /// away), in a second workspace: last(), kinematics() and clearances() keep describing
  /// the last evaluate(). Its clearances reuse that evaluation as their broad phase
  /// (ClearanceQuery::evaluateAround: only the pairs that can be within the influence
  /// distance after the distance each body sphere has moved are evaluated), so V, ∇V,
  /// ∂V/∂t, φ, the factors and the validity are bit for bit evaluate(…, true)'s at this q,
  /// at any distance from the last one (the farther, the fewer pairs it can rule out);
  /// min_clearance covers the evaluated pairs only. The returned evaluation is valid until
  /// the next evaluateNearby(). Allocation-free.
  const NavigationEvaluation& evaluateNearby(NavigationMode mode, const Eigen::Ref<const Eigen::VectorXd>& q,
                                             const Eigen::Ref<const Eigen::VectorXd>& q_d,
                                             const Eigen::Ref<const Eigen::VectorXd>& qd_d);

  /// When evaluate() (without field_only) finds the clearances' minima — min_clearance, its
  /// pair, clearances().minima(), the values a log reports beyond the influence distance:
  /// with the evaluation (the default), or on demand: evaluate() then finds only what the
  /// field needs (evaluate(…, true)'s cost) and completeMinima() the rest, so a loop that
  /// logs them pays for them outside its control step. Set-up only.
  enum class MinimaPolicy { WithEvaluation, OnDemand };
  void setMinimaPolicy(MinimaPolicy policy) { minima_policy_ = policy; }
  /// After an evaluate() that left the minima out (OnDemand, or field_only): last() and
  /// clearances() become what evaluate() without field_only gives under WithEvaluation, bit
  /// for bit (the field's values were already). Nothing to do when they are complete (a
  /// second call; WithEvaluation without field_only). Allocation-free.
  const NavigationEvaluation& completeMinima();
  /// The forward kinematics at q in evaluate()'s workspace (computed unless they are at
  /// exactly this q already), so a caller that needs them before evaluate(…, q, …) — a task
  /// controller's tool point — and the evaluation share one computation. Completes pending
  /// minima first: they belong to the kinematics they were evaluated at. Allocation-free.
  const RobotData& kinematicsAt(const Eigen::Ref<const Eigen::VectorXd>& q);

  const NavigationEvaluation& last() const { return main_.eval; }
  /// The forward kinematics of the last evaluate()'s q, or of a kinematicsAt() since
  /// (read-only: a caller needing the tool Jacobian or point at that q reads them here
  /// instead of computing them again; RobotData::hasKinematicsAt says which q).
  const RobotData& kinematics() const { return main_.data; }
  const NavigationParams& params() const { return params_; }
  const ClearanceQuery& clearances() const { return main_.clearance; }
  const RobotModel& model() const { return *model_; }
  const std::shared_ptr<const RobotModel>& sharedModel() const { return model_; }
  const std::optional<BeltZone>& belt() const { return belt_; }
  /// BeltZone::setEpsD on this function's belt (false without one). Allocation-free.
  bool setBeltDepth(double eps_d) noexcept { return belt_ && belt_->setEpsD(eps_d); }
  /// The hover barrier β_H of mode A (docs/navigation.md §1): with influence d_H > 0 the tip is
  /// kept outside the belt's outer level g2 (β_H = s_dH(h − 2δ)); 0 removes it. A task controller
  /// sets it while the approach heads for a hover point outside the belt (TaskPlan::q_above),
  /// where β_H = 1, so removing it there leaves φ unchanged. No effect without a belt or in
  /// mode B. Allocation-free.
  void setHoverBarrier(double influence) noexcept { hover_influence_ = influence > 0.0 ? influence : 0.0; }
  double hoverBarrier() const { return hover_influence_; }
  /// BeltZone::setDepthBound on this function's belt (nothing without one; set-up only).
  void setBeltDepthBound(double bound) {
    if (belt_) belt_->setDepthBound(bound);
  }
  int dof() const { return model_->dof(); }
  /// The squashed obstacle factor s_d(c_k) of clearance pair k at the last evaluate().
  double obstacleFactor(int k) const;

 private:
  /// What one evaluation writes and a caller may read afterwards: the kinematics at its q,
  /// its clearances and its result. evaluate() uses main_, evaluateNearby() probe_.
  struct Workspace {
    Workspace(const RobotModel& model, const Scene& scene);
    RobotData data;
    ClearanceQuery clearance;
    NavigationEvaluation eval;
  };
  /// How an evaluation finds its clearances: with the log's minima, the near pairs only,
  /// or the near pairs with main_'s last evaluation as the broad phase.
  enum class ClearancePass { WithMinima, Near, AroundLast };
  void recordClearanceMinimum(Workspace& ws) const;

  const NavigationEvaluation& evaluateIn(Workspace& ws, ClearancePass pass, NavigationMode mode,
                                         const Eigen::Ref<const Eigen::VectorXd>& q,
                                         const Eigen::Ref<const Eigen::VectorXd>& q_d,
                                         const Eigen::Ref<const Eigen::VectorXd>& qd_d);
  void addFactor(double value, const Eigen::Ref<const Eigen::VectorXd>& grad, NavigationFactor kind, int index);
  // The terms of evaluate(), one formula family per source file (docs/architecture.md §2).
  void distanceToGoal(Workspace& ws, NavigationMode mode, const Eigen::Ref<const Eigen::VectorXd>& q,
                      const Eigen::Ref<const Eigen::VectorXd>& q_d, const Eigen::Ref<const Eigen::VectorXd>& qd_d,
                      double& h, double& gamma, double& dgamma_dt);       // distance_to_goal.cpp: γ_A, γ_B
  void beltFactor(Workspace& ws, NavigationMode mode, double h);       // belt_factor.cpp: β_B
  void borderFactor(Workspace& ws, NavigationMode mode);               // border_factor.cpp: β_E
  void hoverFactor(Workspace& ws, NavigationMode mode);                // hover_factor.cpp: β_H
  /// ∇_q of a function of the tip centre from its gradient g_p there: J_vᵀ g_p.
  void gradThroughTip(const RobotData& data, const Eigen::Vector3d& g_p, Eigen::VectorXd& out) const;
  void workspaceFactor(Workspace& ws, const Eigen::Ref<const Eigen::VectorXd>& q);   // workspace_factor.cpp: β_A
  void jointLimitFactor(Workspace& ws, const Eigen::Ref<const Eigen::VectorXd>& q);  // joint_limit_factor.cpp: β_b
  void singularityFactor(Workspace& ws);                               // singularity_factor.cpp: β_s
  void obstacleFactors(Workspace& ws, ClearancePass pass);             // obstacle_factor.cpp: β_O
  void navigationValue(Workspace& ws, double gamma, double beta, double gk, double S, double dgamma_dt,
                       double dbeta_dt);                               // navigation_form.cpp: φ, V

  std::shared_ptr<const RobotModel> model_;
  Workspace main_, probe_;
  MinimaPolicy minima_policy_ = MinimaPolicy::WithEvaluation;
  std::optional<BeltZone> belt_;
  double hover_influence_ = 0.0;  // d_H of β_H; 0: no hover barrier
  NavigationParams params_;
  Eigen::VectorXd q0_;
  double r0_sq_ = 1.0;
  Eigen::VectorXd half_range_;

  // Pre-allocated scratch of one evaluation (either workspace's).
  Eigen::VectorXd factor_value_;          // all factors of this evaluation
  Eigen::MatrixXd factor_grad_;           // their gradients (columns)
  std::vector<NavigationFactor> factor_kind_;
  std::vector<int> factor_index_;
  int n_factors_ = 0;
  Eigen::VectorXd prefix_, grad_beta_, grad_gamma_, tmp_;
  Eigen::VectorXd grad_h_;                // ∇_q h of the tip (mode B)
  Eigen::MatrixXd J6_;                                  // tool Jacobian
  Eigen::Matrix<double, 3, Eigen::Dynamic> Jv_, adjJ_;  // its linear part J_v; adj(J_v J_vᵀ) J_v
  Eigen::VectorXd jl_value_, jl_deriv_, jl_suffix_;  // per-joint squashed margins
};

}  // namespace surfctl
