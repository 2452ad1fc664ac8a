#pragma once
// SurfaceTaskController: the embeddable 400 Hz controller of a whole surface task —
// approach (mode A) → stabilize at a target on the surface (mode B) → moves in contact to
// other surface points (mode B) → track a path (mode B) — around the DynamicController (torque robots) or the KinematicController
// (velocity robots).
//
// Real-time contract, in the style of Ruckig's update(input, output): construct once with
// the model, scene, belt zone, task and parameters (everything is validated and
// pre-allocated there, errors thrown); then call step(t, q, q̇, F, τ) once per control
// period. step() allocates nothing and never throws: a problem is a status in the
// returned diagnostics, with the safe torque (gravity held, motion braked).
#include <Eigen/Core>
#include <memory>
#include <vector>

#include "surfctl/control/dynamic_controller.hpp"
#include "surfctl/control/force_adaptation.hpp"
#include "surfctl/reference/joint_trajectory.hpp"
#include "surfctl/reference/surface_path.hpp"

namespace surfctl {

/// The numbers are logged (SimulationLog::phase); Move came later and takes the next one.
enum class TaskPhase { Approach = 0, Stabilize = 1, Track = 2, Done = 3, Move = 4 };
const char* toString(TaskPhase phase);

/// A move in contact (docs/navigation.md §4.2): the tool travels along a route on the surface
/// (planSurfaceRoute) from where the previous stage left it, then holds the route's end.
struct TaskMove {
  std::shared_ptr<const JointTrajectory> path;      ///< the lifted route; starts where the last stage ends
  std::shared_ptr<const SurfacePath> surface_path;  ///< the route in (s1, s2): the task-space target
  double hold = 1.0;                                ///< s of point stabilization at the route's end (>= 0)
  double duration() const { return (path ? path->duration() : 0.0) + hold; }
};

struct TaskPlan {
  Eigen::VectorXd q_target;               ///< destination on g' (e.g. from solveSurfaceTarget)
  /// The hover configuration of a soft touch-down (reference/touchdown.hpp; optional, empty =
  /// touch down wherever the approach meets the belt, the paper's method): the approach first
  /// heads for it — the tool above q_target's contact point, outside the belt, its axis along
  /// −N — and once the tool point is within above_radius of its tool point the destination
  /// becomes q_target, so the tool descends onto its target instead of landing where the
  /// approach crosses the belt (docs/force.md §7).
  Eigen::VectorXd q_above;
  double above_radius = 0.01;             ///< m, > 0
  double approach_timeout = 30.0;         ///< s to enter the belt zone, else the task fails
  double stabilize_duration = 4.0;        ///< s of point stabilization in mode B
  /// Moves in contact after the stabilization, in order (Move phase); each starts where the
  /// previous one (or q_target) ends.
  std::vector<TaskMove> moves;
  /// Tracking reference, starting where the last move ends (or at q_target) (optional).
  std::shared_ptr<const JointTrajectory> path;
  double track_settle = 1.0;              ///< s after the path's end before Done
  /// The surface path that `path` was lifted from (liftPath, time scaling u(t) = s(t/T) over the
  /// path's duration T). With it, the task-space target of Track is the tip centre on g' at
  /// s(u(t)) — the surface point the path asks for, independent of how well q_d was lifted;
  /// without it, the target is the tool point at q_d (optional; unused without `path`, so a
  /// plan whose path is removed in code keeps working).
  std::shared_ptr<const SurfacePath> surface_path;
  /// The path's parameter u at every sample of `path` (LiftedPath::u_samples), for a time
  /// scaling other than the smoothstep (the rate-aware one); empty: u = s(t/T) (optional;
  /// unused without `path`).
  Eigen::VectorXd path_parameter;
  /// Times the path is tracked back to back (≥ 1). A path that ends where it starts in
  /// joint space is repeated; any other is run back and forth (odd laps reversed in time),
  /// so every lap starts at rest where the last one ended.
  int path_laps = 1;
  /// Seconds in the Track phase before the settle: path_laps × the path's duration (0 without a path).
  double trackDuration() const;
  /// Seconds of every move with its hold.
  double movesDuration() const;
  /// The configuration the path starts from: the last move's end, or q_target.
  Eigen::VectorXd pathStart() const;
  void validate(int dof) const;
};

/// s: while the approach heads for its hover point, V that has not fallen by 0.1 % of its best
/// value for this long gives the hover up (the tool then touches down directly).
constexpr double kHoverStallWindow = 1.0;
/// The share of its best value by which V must fall to count as progress towards the hover point.
constexpr double kHoverStallTolerance = 1e-3;

struct TaskDiagnostics {
  TaskPhase phase = TaskPhase::Approach;
  NavigationMode mode = NavigationMode::A;
  ModeSwitch::Transition transition = ModeSwitch::Transition::None;
  bool phase_changed = false;
  bool approach_timed_out = false;
  double phase_time = 0.0;     ///< s since the phase began
  double h = 0.0;              ///< belt level of the tip at this step
  Eigen::VectorXd q_d, qd_d, qdd_d;
  /// The task-space target (world, m): the tool point at q_target during Approach and
  /// Stabilize; during Move the tip centre on g' at the route's point, then its end; during Track the tip centre on g' at s(u(t)) (TaskPlan::surface_path), the
  /// end held in Done.
  Eigen::Vector3d x_d = Eigen::Vector3d::Zero();
  double path_u = 0.0;         ///< the path parameter u(t) of the reference (0 before Track)
  int move = -1;               ///< the move under way (index into TaskPlan::moves), -1 outside Move
  /// The approach heads for the hover configuration (TaskPlan::q_above) and has not reached it.
  bool above = false;
  /// The approach gave the hover point up (V held still for kHoverStallWindow: a minimum of
  /// the field with the hover barrier) and heads for q_target directly since this step.
  bool hover_abandoned = false;
  double path_progress = 0.0;  ///< arc length of g' from u = 0 to path_u over the path's length
  ControlStatus status = ControlStatus::Ok;
};

class SurfaceTaskController {
 public:
  /// Shares `model` (see robot_model.hpp) with its dynamic and kinematic controllers.
  SurfaceTaskController(std::shared_ptr<const RobotModel> model, const Scene& scene, const BeltZone& belt,
                        const TaskPlan& task, const DynamicControllerParams& params = {});
  /// Convenience: a copy of `model` becomes the shared model.
  SurfaceTaskController(const RobotModel& model, const Scene& scene, const BeltZone& belt, const TaskPlan& task,
                        const DynamicControllerParams& params = {});

  /// Start (or restart) the task at time t0 in the approach phase. Throws
  /// std::logic_error if the shared model was changed after construction.
  void reset(double t0 = 0.0);

  /// Torque-controlled robot: τ for the measured state and force (world, N). With
  /// params.force_adaptation enabled, the outer force loop runs here (docs/force.md).
  const TaskDiagnostics& step(double t, const Eigen::Ref<const Eigen::VectorXd>& q,
                              const Eigen::Ref<const Eigen::VectorXd>& qd, const Eigen::Vector3d& force,
                              Eigen::Ref<Eigen::VectorXd> tau);
  /// Velocity-controlled robot: the joint-rate command of Proposition 1.
  const TaskDiagnostics& stepKinematic(double t, const Eigen::Ref<const Eigen::VectorXd>& q,
                                       Eigen::Ref<Eigen::VectorXd> qd_cmd);

  const TaskDiagnostics& diagnostics() const { return diag_; }
  const DynamicController& dynamic() const { return dyn_; }
  const KinematicController& kinematic() const { return dyn_.kinematic(); }
  const NavigationEvaluation& navigation() const { return dyn_.kinematic().navigation().last(); }
  /// The navigation function's clearance minima (NavigationFunction::MinimaPolicy): with each
  /// step (the default), or on demand, for a loop that logs them outside the timed step and
  /// calls completeClearanceMinima() before it reads navigation() or the clearances.
  void setClearanceMinimaOnDemand(bool on_demand) {
    dyn_.kinematic().navigation().setMinimaPolicy(on_demand ? NavigationFunction::MinimaPolicy::OnDemand
                                                            : NavigationFunction::MinimaPolicy::WithEvaluation);
  }
  /// NavigationFunction::completeMinima of the last step's evaluation. Allocation-free.
  const NavigationEvaluation& completeClearanceMinima() { return dyn_.kinematic().navigation().completeMinima(); }
  const KinematicOutput& kinematicOutput() const { return dyn_.kinematic().last(); }
  const TaskPlan& task() const { return task_; }
  /// The tool point at TaskPlan::q_above (zero without one).
  const Eigen::Vector3d& hoverToolPoint() const { return x_above_; }
  const BeltZone& belt() const { return belt_; }
  const RobotModel& model() const { return *model_; }
  int dof() const { return model_->dof(); }
  int switchesToB() const { return modes_.switchesToB(); }
  int switchesToA() const { return modes_.switchesToA(); }
  /// The outer force loop (disabled unless params.force_adaptation.enabled).
  const ForceAdaptation& forceAdaptation() const { return force_; }

 private:
  void advance(double t, const Eigen::Ref<const Eigen::VectorXd>& q);
  // surface_task_force_loop.cpp: adapt the depth, then move the reference to it.
  void adaptForce(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Vector3d& force);
  // The deepest ε_d the body's clearance to the surface allows (ForceAdaptation::setBodyDepthLimit);
  // reads the kinematics at the measured q that adaptForce has just put in data_.
  double bodyDepthLimit(double penetration, const Eigen::Vector3d& normal);
  // Set-up: the reach (geometry/normal_reach.hpp) of the surface around every point the contact
  // phases' references visit, within the tip radius and ForceAdaptationParams::work_region_allowance.
  double workRegionReach();

  std::shared_ptr<const RobotModel> model_;
  RobotData data_;  // set-up's tool points and the force loop's kinematics (the step's own come from dyn_)
  BeltZone belt_;
  TaskPlan task_;
  DynamicController dyn_;
  ModeSwitch modes_;
  ForceAdaptation force_;
  Eigen::MatrixXd J6_;                           // the force loop's tool Jacobian
  Eigen::Matrix<double, 3, Eigen::Dynamic> Jv_;  // its linear rows
  TaskDiagnostics diag_;
  double phase_start_ = 0.0;
  bool path_closed_ = false;  // the path ends where it starts (joint space): laps repeat it
  Eigen::Vector3d x_target_ = Eigen::Vector3d::Zero();  // the tool point at q_target
  Eigen::Vector3d x_above_ = Eigen::Vector3d::Zero();   // the tool point at q_above (when given)
  double hover_best_V_ = 0.0, hover_best_t_ = 0.0;       // the hover stage's progress (kHoverStallWindow)
  bool hover_started_ = false;                           // a step towards the hover point has been evaluated
  double hover_influence_ = 0.0;                         // d_H of the hover barrier (hoverInfluence of the belt)
  // Cumulative arc length of the target curve on a uniform grid of u (built at construction,
  // read by interpolation per step: allocation-free).
  Eigen::VectorXd arc_;
  void trackTarget(double u);
  /// u of the path at `local` seconds into a lap: TaskPlan::path_parameter, else the smoothstep.
  double pathParameterAtTime(double local) const;
  void moveReference(double local);  // the Move phase's q_d and x_d, `local` s into the move
  /// The configuration and target held after the last move (or q_target when there is none).
  void holdAfterMoves();
  Eigen::Vector3d targetOnPath(double u) const;
};

}  // namespace surfctl
