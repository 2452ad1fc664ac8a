#pragma once
// Simulation: the 400 Hz loop in C++ — sense → control → monitor → actuate (the plant's
// period) → log — for a TaskPlan, with a selectable plant (one Plant) and controller:
//   plant `Ode` (default) or `DoubleIntegrator` with the dynamic controller;
//   plant `Kinematic` with the kinematic controller (velocity-controlled robot).
//
// Every buffer (the log, the events) is allocated at construction for the whole run, so
// step() allocates nothing. A fatal event (collision, a clearance or joint limit crossed,
// the state leaving the navigation function's valid set, NaN, the approach timing out)
// stops the run with a stated reason; everything logged until then is kept.
#include <Eigen/Core>
#include <functional>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <type_traits>
#include <vector>

#include "surfctl/plant/ode_plant.hpp"
#include "surfctl/plant/plant.hpp"
#include "surfctl/simulation/fault_injection.hpp"
#include "surfctl/simulation/log_fields.hpp"
#include "surfctl/control/surface_task_controller.hpp"

namespace surfctl {

enum class PlantKind { Ode, DoubleIntegrator, Kinematic };
enum class ControllerKind { Dynamic, Kinematic };

/// A supervisor of the contact: in contact (Stabilize and Track), the force the sensor
/// reports along the surface normal should be what the controller's model predicts,
/// K_e · ε⊥(q) with K_e = SimulationOptions::ode.stiffness and ε⊥ from the controller's
/// surface. When |sensed − predicted| > tolerance + relative_tolerance · predicted for
/// `duration` s in a row, it raises a ForceMismatch event (fatal when `stop`). It catches
/// a wrong stiffness, a moved surface and a dead force sensor — faults that break the
/// force claim without breaking any limit (docs/robustness.md).
struct ForceMonitorOptions {
  bool enabled = true;
  double tolerance = 0.25;           ///< N, ≥ 0
  double relative_tolerance = 0.1;   ///< of the predicted force, ≥ 0
  double duration = 0.05;            ///< s, ≥ 0
  bool stop = false;                 ///< stop the run on a mismatch (else: event and carry on)
};

struct SimulationOptions {
  PlantKind plant = PlantKind::Ode;
  ControllerKind controller = ControllerKind::Dynamic;
  /// The plant's options; ode.period is the control period for every plant and
  /// ode.stiffness the K_e the controller assumes (the plant's is faults.plant.stiffness_scale × it).
  OdePlantOptions ode;
  bool stop_on_collision = true;
  /// Steps to run at most; 0 = enough for the task's phases (approach timeout + stabilize +
  /// laps × path + settle).
  int max_steps = 0;
  /// Log every n-th step (≥ 1); events are still per step. For long runs: memory is
  /// allocated at construction for max_steps / log_every rows.
  int log_every = 1;
  FaultOptions faults;                ///< all off by default
  ForceMonitorOptions force_monitor;
  void validate() const;
};

enum class SimEventType {
  PhaseChange,          ///< index = the new TaskPhase
  ModeToB,              ///< the tip entered the belt zone
  ModeToA,              ///< the tip left the belt zone (outward)
  FirstContact,         ///< the tip touched the surface for the first time
  Collision,            ///< plant contact of a body sphere / the tip with an obstacle or the surface (index = PlantEventType)
  VelocityLimit,        ///< |q̇_i| > u_max,i (index = joint, value = ratio)
  JointLimit,           ///< q_i outside its limits (index = joint)
  ClearanceViolation,   ///< a clearance < 0 (index = pair, value = clearance)
  ControllerFault,      ///< the controller reported a status (index = ControlStatus)
  ApproachTimeout,      ///< mode A did not reach the belt zone in time
  NonFinite,            ///< NaN/inf state
  Saturation,           ///< the set of saturated joints changed (index = bitmask of joints, value = count)
  ForceMismatch,        ///< the sensed force left the model's prediction (value = sensed − predicted, N)
  ForceMismatchCleared, ///< it came back within tolerance (value = sensed − predicted, N)
  /// The force loop cannot reach F_d (ForceAdaptationState::unreachable): value = the depth
  /// the estimate says F_d needs, bound = the depth limit (m), index = the DepthLimit.
  ForceUnreachable,
  /// The approach has made no progress: V has not fallen by 0.1 % of its best value for 2 s
  /// (value = V, bound = the tool's distance to the destination's tool point, m). Not fatal
  /// (approach_timeout still ends the run): it says why — a local minimum of the navigation
  /// function, or a saddle the dynamics hold (docs/navigation.md §5).
  ApproachStalled,
  /// The approach gave its hover point up (TaskDiagnostics::hover_abandoned; value = the tool's
  /// distance to the hover point, m): the tool touches down directly from where it is.
  HoverAbandoned,
};
const char* toString(SimEventType type);

struct SimEvent {
  SimEventType type = SimEventType::PhaseChange;
  int step = 0;
  int index = -1;
  double value = 0.0;
  bool fatal = false;
  /// Collision events: the plant event's body sphere (−1: the tool tip) and what it touched
  /// (the other body sphere of a self contact, an obstacle index, −1 for the surface), so the
  /// event can name the links (Simulation::collisionDescription).
  int body_sphere = -1;
  int other = -1;
  double bound = 0.0;  ///< ForceUnreachable: the depth limit, m
};

/// Column k of every array is logged row k (arrays are dof × capacity etc., column-major, so
/// a field is contiguous per row — numpy sees them as (rows, n) without copying); row k is
/// step k · log_every. The fields, their units and meaning: log_fields.hpp (a width-One
/// field is an Eigen vector of capacity entries, the others rows × capacity matrices).
struct SimulationLog {
  template <typename T, LogWidth W>
  using Field = std::conditional_t<W == LogWidth::One, Eigen::Matrix<T, Eigen::Dynamic, 1>,
                                   Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>>;

  int capacity = 0;
  int size = 0;
#define SURFCTL_LOG_MEMBER(name, type, width, unit, doc) Field<type, LogWidth::width> name;
  SURFCTL_SIMULATION_LOG_FIELDS(SURFCTL_LOG_MEMBER)
#undef SURFCTL_LOG_MEMBER
  void allocate(int dof, int capacity);
};

class Simulation {
 public:
  /// Validates everything and allocates the whole run. q0: the start configuration (at rest).
  /// The controller, its clearances and the run's own checks share `model`; the ODE plant
  /// shares it too unless faults.plant.mass_scale asks for a heavier arm (see robot_model.hpp).
  Simulation(std::shared_ptr<const RobotModel> model, const Scene& scene, const BeltZone& belt, const TaskPlan& task,
             const DynamicControllerParams& params, const SimulationOptions& options,
             const Eigen::VectorXd& q0);
  /// Convenience: a copy of `model` becomes the shared model.
  Simulation(const RobotModel& model, const Scene& scene, const BeltZone& belt, const TaskPlan& task,
             const DynamicControllerParams& params, const SimulationOptions& options,
             const Eigen::VectorXd& q0);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  /// One control period. Returns false once the run is over (finished or stopped).
  bool step();
  /// Step until the end; `progress(step, capacity)` is called every 400 steps when given.
  void run(const std::function<void(int, int)>& progress = {});

  bool finished() const { return finished_; }
  bool stopped() const { return stopped_; }
  const std::string& stopReason() const { return stop_reason_; }
  double time() const;
  const SimulationLog& log() const { return log_; }
  const std::vector<SimEvent>& events() const { return events_; }
  long long droppedEvents() const { return dropped_events_; }
  /// Human-readable name of clearance pair i (for the log's min_clearance_pair).
  std::string clearancePairName(int i) const;
  /// What a Collision event touched, in words: "link 'link2' and link 'link5'" for a self
  /// contact, "link 'link4' and obstacle 0", "the tool tip and the surface"; "" for others.
  std::string collisionDescription(const SimEvent& e) const;
  int clearancePairCount() const;
  const SurfaceTaskController& controller() const { return *controller_; }
  const SimulationOptions& options() const { return options_; }
  const Scene& scene() const { return scene_; }
  int contactStep() const { return contact_step_; }
  int maxSteps() const { return max_steps_; }
  int stepCount() const { return step_; }
  int modeSwitchStep() const { return mode_switch_step_; }

 private:
  struct Period;  // what the stages of one step() hand each other (simulation.cpp)

  // The stages of step(), in order.
  void sense(double t);                         // the plant's truth and what the controller reads
  const TaskDiagnostics& control(double t, double& controller_us);
  void monitor(Period& p);                      // force monitor, clearances at the truth, events, limits
  void actuate(Period& p);                      // hold the command for one period on the plant
  void logRow(const Period& p);                 // one log row every log_every steps

  void readPlant();
  void readToolPoint();
  void applySensorFaults(double t);
  void monitorForce(const TaskDiagnostics& diag, const Eigen::Vector3d& tool_point);
  void checkEvents(const Period& p);
  void checkApproachProgress(const Period& p);  // the ApproachStalled event
  void reportPlantEvents(double t);
  void checkPlantRates(Period& p);              // the joint rates at the physics rate
  const Eigen::VectorXd& torqueWithPush(double t);
  void addEvent(SimEventType type, int index, double value, bool fatal, int body_sphere = -1, int other = -1);
  void stop(const char* reason);
  std::unique_ptr<Plant> makePlant(const Eigen::VectorXd& q0);
  Eigen::Vector3d toolPointAt(const Eigen::VectorXd& q);  // through data_

  std::shared_ptr<const RobotModel> model_;
  RobotData data_;  // the run's own kinematics: the true tool point, the target, the push
  Scene scene_;
  SimulationOptions options_;
  std::unique_ptr<SurfaceTaskController> controller_;
  std::unique_ptr<Plant> plant_;
  SimulationLog log_;
  std::vector<SimEvent> events_;
  long long dropped_events_ = 0;
  Eigen::VectorXd q_, qd_, cmd_;             // what the controller reads, and its command
  Eigen::Vector3d force_ = Eigen::Vector3d::Zero();
  double normal_force_ = 0.0, penetration_ = 0.0;
  bool finished_ = false, stopped_ = false;
  std::string stop_reason_;
  int step_ = 0;
  int contact_step_ = -1, mode_switch_step_ = -1;
  std::vector<char> velocity_flagged_;
  int last_status_ = 0;
  bool self_contact_reported_ = false;
  int last_saturated_mask_ = 0;
  std::shared_ptr<const RobotModel> plant_model_;  // model_, or a heavier copy (faults.plant.mass_scale)
  std::unique_ptr<ClearanceQuery> truth_clearances_;  // at the true q when q is measured with noise
  std::mt19937 rng_;
  std::normal_distribution<double> gauss_{0.0, 1.0};
  Eigen::VectorXd q_true_, qd_true_, tau_plant_;
  Eigen::MatrixXd J_push_;
  Eigen::Vector3d force_true_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d tool_true_ = Eigen::Vector3d::Zero();  // the tool point at q_true_ (sense())
  double force_error_ = 0.0, mismatch_time_ = 0.0;
  bool mismatch_active_ = false;
  bool force_unreachable_ = false;  // the force loop's last unreachable flag (ForceUnreachable events)
  double stall_best_V_ = std::numeric_limits<double>::infinity(), stall_best_t_ = 0.0;  // ApproachStalled
  bool stall_reported_ = false;
  bool stall_above_ = false;  // the destination V was measured against: the hover point (TaskPlan::q_above)
  int max_steps_ = 0;
};

}  // namespace surfctl
