#pragma once
// KinematicController: the paper's Proposition 1 at the velocity level (q̇ = u).
//
//   f     = −k1 ∇_z V − D,   D_i = (1/m) (∂V/∂t) g_i / (g_i² + ε),  g = ∇_z V
//   f_new = sat(f) into [−u_max − q̇_d, u_max − q̇_d] per joint
//   q̇_cmd = q̇_d + f_new            (so |q̇_cmd,i| ≤ u_max,i for either sign)
//
// D is the paper's time-varying-destination term, regularized by
// ε = destination_regularization where a gradient component vanishes
// (docs/navigation.md). The saturation is two-sided, which needs |q̇_d,i| < u_max,i:
// the reference must guarantee it (validateReference throws; on the hot path compute()
// reports ReferenceTooFast and commands zero rate).
//
// Real-time contract: construct once; compute() allocates nothing and never throws.
#include <Eigen/Core>
#include <optional>

#include "surfctl/navigation/navigation_function.hpp"

namespace surfctl {

struct KinematicControllerParams {
  double k1 = 20.0;      ///< gain on ∇V, rad²/s
  /// ε in the destination term D_i = (1/m)(∂V/∂t) g_i / (g_i² + ε): keeps D finite where
  /// a gradient component g_i vanishes ("eps_D" in scenario files). Not the belt zone's
  /// force depth BeltZone::epsD().
  double destination_regularization = 1e-4;
  NavigationParams navigation;
  /// The switch A → B happens when the tip's level h drops to this fraction of 2δ (just
  /// inside g2), so mode B starts strictly inside its valid set (β_B > 0).
  double belt_entry_fraction = 0.9;
  void validate() const;
};

enum class ControlStatus {
  Ok,
  InvalidState,       ///< outside the navigation function's valid set (see violated factor)
  ReferenceTooFast,   ///< |q̇_d,i| ≥ u_max,i: the saturation bounds would be empty
  NonFiniteInput,     ///< NaN/inf in q, q̇, the reference or the force
  NotInitialized,     ///< step() before initialize()
  WrongInputSize,     ///< a vector argument of step() does not have dof entries
};
const char* toString(ControlStatus status);

struct KinematicOutput {
  ControlStatus status = ControlStatus::Ok;
  Eigen::VectorXd f;        ///< the unsaturated field
  Eigen::VectorXd f_new;    ///< after the saturation
  Eigen::VectorXd qd_cmd;   ///< joint-rate command
  Eigen::VectorXi saturated;  ///< −1 at the lower bound, +1 at the upper bound, 0 inside
  int n_saturated = 0;
  int bad_joint = -1;       ///< the joint that made the status (ReferenceTooFast)
};

/// The A/B mode logic of the paper §III.C with the entry hysteresis above.
class ModeSwitch {
 public:
  enum class Transition { None, EnteredBelt, LeftBelt };
  explicit ModeSwitch(double delta, double entry_fraction = 0.9);
  /// Update with the tip's current belt level h; returns what happened.
  Transition update(double h);
  NavigationMode mode() const { return mode_; }
  void reset(NavigationMode mode) { mode_ = mode; }
  int switchesToB() const { return to_b_; }
  int switchesToA() const { return to_a_; }

 private:
  double two_delta_, entry_level_;
  NavigationMode mode_ = NavigationMode::A;
  int to_b_ = 0, to_a_ = 0;
};

class KinematicController {
 public:
  /// Shares `model` (see robot_model.hpp); the controller owns only its workspaces.
  KinematicController(std::shared_ptr<const RobotModel> model, const Scene& scene, std::optional<BeltZone> belt,
                      const KinematicControllerParams& params = {});
  /// Convenience: a copy of `model` becomes the shared model.
  KinematicController(const RobotModel& model, const Scene& scene, std::optional<BeltZone> belt,
                      const KinematicControllerParams& params = {});

  /// Throws std::invalid_argument naming the joint when |q̇_d,i| ≥ u_max,i or a size is wrong.
  void validateReference(const Eigen::Ref<const Eigen::VectorXd>& qd_d) const;

  /// f, f_new and q̇_cmd at q for the destination (q_d, q̇_d). Allocation-free, no throw.
  const KinematicOutput& compute(NavigationMode mode, const Eigen::Ref<const Eigen::VectorXd>& q,
                                 const Eigen::Ref<const Eigen::VectorXd>& q_d,
                                 const Eigen::Ref<const Eigen::VectorXd>& qd_d);

  /// The unsaturated field f(z, t) only, into `f` (and the navigation evaluation behind it).
  /// Returns false when the state is invalid (f is then zero). Allocation-free.
  /// `field_only`: see NavigationFunction::evaluate (same f, cheaper clearances, the
  /// evaluation's min_clearance covers only the pairs within reach).
  bool field(NavigationMode mode, const Eigen::Ref<const Eigen::VectorXd>& q,
             const Eigen::Ref<const Eigen::VectorXd>& q_d, const Eigen::Ref<const Eigen::VectorXd>& qd_d,
             Eigen::Ref<Eigen::VectorXd> f, bool field_only = false);
  /// field() at a configuration near the last compute()'s, by NavigationFunction::evaluateNearby:
  /// the same f bit for bit, at a fraction of the clearances' cost, and navigation().last()
  /// still describes the last compute(). Allocation-free.
  bool fieldNearby(NavigationMode mode, const Eigen::Ref<const Eigen::VectorXd>& q,
                   const Eigen::Ref<const Eigen::VectorXd>& q_d, const Eigen::Ref<const Eigen::VectorXd>& qd_d,
                   Eigen::Ref<Eigen::VectorXd> f);

  /// The output of the last compute().
  const KinematicOutput& last() const { return out_; }
  NavigationFunction& navigation() { return nav_; }
  const NavigationFunction& navigation() const { return nav_; }
  const KinematicControllerParams& params() const { return params_; }
  const Eigen::VectorXd& velocityLimit() const { return u_max_; }
  int dof() const { return nav_.dof(); }

 private:
  NavigationFunction nav_;
  KinematicControllerParams params_;
  Eigen::VectorXd u_max_;
  KinematicOutput out_;
  /// f from an evaluation: −k1 ∇V − (∂V/∂t / n) ∇V/(∇V² + reg), zero when invalid.
  bool fieldFrom(const NavigationEvaluation& e, Eigen::Ref<Eigen::VectorXd> f) const;
};

}  // namespace surfctl
