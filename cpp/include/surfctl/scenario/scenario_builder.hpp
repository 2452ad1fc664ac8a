#pragma once
// From a ScenarioSpec to what a Simulation needs, by the steps of the Python build
// (python/surfctl/run/simulation.py: build_model, build_surface, build_scene, build_params,
// build_options, Simulation.__init__; faults.py: apply_faults): the robot placed, the
// scene, the belt zone, the inverse kinematics of the start and the target, the lifted
// path, the task plan, the controller parameters and the simulation options. A failure
// is a ScenarioError naming the scenario field it comes from.
//
//   surfctl::BuiltScenario s = surfctl::loadScenario("paper");  // or a .toml path
//   surfctl::Simulation sim(s.model, s.scene, s.belt, s.plan, s.params, s.options, s.q0);
//
// Of the Python set-up checks (setup_checks.py) this runs the run-length bounds, the
// target's distance to the surface and a given start configuration's size and limits;
// the obstacle/base overlap, start-collision and time-scaling probes stay Python-only.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "surfctl/geometry/belt_zone.hpp"
#include "surfctl/geometry/body_sphere_covering.hpp"
#include "surfctl/geometry/scene.hpp"
#include "surfctl/model/robot_model.hpp"
#include "surfctl/reference/path_lifting.hpp"
#include "surfctl/reference/surface_ik.hpp"
#include "surfctl/reference/surface_path.hpp"
#include "surfctl/reference/surface_route.hpp"
#include "surfctl/reference/touchdown.hpp"
#include "surfctl/scenario/scenario_reader.hpp"
#include "surfctl/scenario/scenario_spec.hpp"
#include "surfctl/simulation/run_summary.hpp"
#include "surfctl/simulation/simulation.hpp"

namespace surfctl {

/// One move in contact as the builder planned it (docs/navigation.md §4.2).
struct PlannedMove {
  std::string field;         ///< what the scenario calls it: "task.moves[i]", or "task.approach" (nearest)
  Eigen::Vector2d from, to;  ///< (s1, s2)
  SurfaceRoute route;
  LiftedPath lifted;
  double hold = 0.0;         ///< s
  int replans = 0;           ///< re-plans around the arm's body (planContactMove)
  std::vector<RouteKeepOut> keep_outs;  ///< what they kept the tip out of
};

/// task.approach and [[task.moves]]: the landing of the nearest approach (none for "direct")
/// and every move, planned around the regions and lifted from where the previous one ended
/// (the first from `target.q`, or the landing). Errors are ScenarioErrors naming the field.
struct PlannedMoves {
  std::optional<SurfaceIkResult> landing;
  std::vector<PlannedMove> moves;
  Eigen::Vector2d end_params = Eigen::Vector2d::Zero();  ///< where the last stage leaves the tool: the path starts here
  Eigen::VectorXd end_q;
};
PlannedMoves planMoves(const ScenarioSpec& spec, const RobotModel& model, const Scene& scene, const BeltZone& belt,
                       const Eigen::VectorXd& q0, const SurfaceIkResult& target);

struct BuiltScenario {
  RobotModel model;
  Scene scene;
  BeltZone belt;
  TaskPlan plan;
  Eigen::VectorXd q0;  ///< start configuration (given, or the IK of task.start_tool_position)
  DynamicControllerParams params;
  SimulationOptions options;
  double desired_force = 0.0;  ///< F_d, N
  ScenarioSpec spec;           ///< what it was built from
  /// The IK of task.target; plan.q_target = target.q, or the start the path is lifted from when
  /// chooseLiftStart took another of its candidates or a 2π-equivalent (lift_start.hpp).
  SurfaceIkResult target;
  BodyModel body;              ///< where scene.body_spheres come from, link by link
  std::optional<SurfaceIkResult> start;  ///< the IK of task.start_tool_position (none with start_joints)
  std::shared_ptr<const SurfacePath> path;  ///< null without [task.path]
  std::optional<LiftedPath> lifted;         ///< the path lifted to the joint reference plan.path
  /// task.approach = "nearest": the IK at the surface point nearest the start; plan.q_target = landing.q.
  std::optional<SurfaceIkResult> landing;
  /// The moves of plan.moves, planned and lifted (the nearest approach's move to the target first).
  std::vector<PlannedMove> moves;
  /// task.touchdown = "above": the hover configuration (plan.q_above = hover->q); none with
  /// "direct", or when no feasible hover configuration exists (hover_problem says why: the
  /// run then touches down directly).
  std::optional<SurfaceIkResult> hover;
  std::string hover_problem;
  /// The bounds of the run's claims: F_d, task.max_force (or its default) and the body model's status.
  SummaryOptions summaryOptions() const;
};

/// The longest run whose log may be pre-allocated, in control steps (setup_checks.MAX_RUN_STEPS).
constexpr double kMaxRunSteps = 10'000'000;
/// The farthest a target may lie from the surface, m (setup_checks.TARGET_TOLERANCE).
constexpr double kTargetTolerance = 0.1;

/// R = Rz(yaw) Ry(pitch) Rx(roll) for rpy = (roll, pitch, yaw), rad (URDF's convention).
Eigen::Matrix3d rpyMatrix(const Eigen::Vector3d& rpy);

/// The robot of the spec: URDF chain ("pa10" = dataDirectory()/pa10.urdf), tool offset,
/// base placement, limit overrides.
RobotModel buildRobotModel(const ScenarioSpec& spec);
std::shared_ptr<const Surface> buildSurface(const ScenarioSpec& spec);
/// The body spheres of the spec: robot.body_spheres for the links they name, the covering of
/// the others. A hole (docs/bad-input.md) is a ScenarioError on `robot` unless
/// robot.allow_missing_collision is set.
BodyModel buildBodyModel(const ScenarioSpec& spec, const RobotModel& model);
Scene buildScene(const ScenarioSpec& spec, const RobotModel& model, std::shared_ptr<const Surface> surface);
DynamicControllerParams buildControllerParams(const ScenarioSpec& spec);
/// Plant, controller, run length and logging options, with the faults and the force monitor.
SimulationOptions buildSimulationOptions(const ScenarioSpec& spec, const RobotModel& model);
/// The path in (s1, s2) of [task.path] for a target at `target_params`; null for type "none".
std::shared_ptr<const SurfacePath> buildSurfacePath(const ScenarioSpec& spec, const Eigen::Vector2d& target_params);

/// Everything: the builders above, the start and target IK, the lifted path, the plan.
BuiltScenario buildScenario(const ScenarioSpec& spec);
/// readScenario(name_or_path) then buildScenario: loadScenario("paper"), loadScenario("task.toml").
BuiltScenario loadScenario(const std::string& name_or_path);
/// The Simulation of a built scenario (not movable, hence the pointer).
std::unique_ptr<Simulation> makeSimulation(const BuiltScenario& s);

}  // namespace surfctl
