#pragma once
// A scenario file (docs/scenario-format.md) as plain values: one struct per TOML table,
// with the same keys and the same defaults as the Python reader (python/surfctl/scenario.py
// and faults.py), so a file means the same thing to both. Nothing here builds a C++
// object; scenario_builder.hpp turns a spec into what a Simulation needs.
//
// An optional field is one the file may leave out and whose meaning then comes from
// elsewhere (a controller gain left out is the C++ default of DynamicControllerParams,
// limits left out are the URDF's).
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "surfctl/simulation/fault_injection.hpp"
#include "surfctl/simulation/simulation.hpp"

namespace surfctl {

/// One [[robot.body_spheres]] entry: a sphere fixed in the named link's frame.
struct BodySphereSpec {
  std::string link;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  ///< m, link frame
  double radius = 0.0;                               ///< m
};

struct RobotSpec {
  std::string urdf = "pa10";  ///< "pa10" (the packaged model, dataDirectory()) or a URDF path
  std::string base_link = "base_link";
  std::string tool_link = "tool_link";
  Eigen::Vector3d base_position = Eigen::Vector3d::Zero();  ///< m, world
  Eigen::Vector3d base_rpy = Eigen::Vector3d::Zero();       ///< rad, R = Rz(yaw) Ry(pitch) Rx(roll)
  Eigen::Vector3d tool_offset = Eigen::Vector3d::Zero();    ///< m, the tip centre in the tool link frame
  double tip_radius = 0.005;                                ///< m
  std::optional<Eigen::VectorXd> position_lower, position_upper;  ///< rad, [robot.position_limits]
  std::optional<Eigen::VectorXd> velocity_limits;                 ///< rad/s
  double body_sphere_spacing = 1.0;  ///< spacing ratio of the covering spheres
  /// Spheres that replace the covering of the links they name (and complete links without
  /// usable geometry), in file order.
  std::vector<BodySphereSpec> body_spheres;
  /// Run with links whose collision geometry is missing or unusable; the reports say so.
  bool allow_missing_collision = false;
  /// Folders searched first for package://NAME/... mesh files (geometry/mesh_path.hpp);
  /// relative entries resolved against the scenario file's folder.
  std::vector<std::string> package_paths;
  /// Where the passive joints (off the chain, e.g. a gripper's fingers) are held, by joint name
  /// in key order; the others at 0 clamped into their limits (docs/body-model.md).
  std::vector<std::pair<std::string, double>> passive_joint_positions;
};

struct SurfaceSpec {
  std::string type = "ellipsoid";  ///< ellipsoid | sphere | plane | cylinder | bspline
  Eigen::Vector3d center = Eigen::Vector3d::Zero();        ///< m (ellipsoid, sphere)
  Eigen::Vector3d semi_axes = Eigen::Vector3d::Ones();     ///< m (ellipsoid)
  double radius = 1.0;                                     ///< m (sphere, cylinder)
  Eigen::Vector3d rotation_rpy = Eigen::Vector3d::Zero();  ///< rad (ellipsoid)
  Eigen::Vector3d position = Eigen::Vector3d::Zero();      ///< m, origin of the pose (plane, cylinder)
  Eigen::Vector3d rpy = Eigen::Vector3d::Zero();           ///< rad, orientation of the pose (plane, cylinder)
  Eigen::Vector2d half_extents = Eigen::Vector2d::Ones();  ///< m (plane)
  double half_length = 1.0;                                ///< m (cylinder)
  int degree = 3;                                          ///< bspline: 3, 4 or 5
  /// bspline: m, control_points[r][c], rows along s2, columns along s1 (read from
  /// control_points_file when one is given).
  std::vector<std::vector<Eigen::Vector3d>> control_points;
  std::string control_points_file;  ///< bspline: the file as the scenario names it ("" when inline)
  bool flip_normal = false;         ///< bspline: the free side is -(dg/ds1 x dg/ds2)
  double thickness = 0.2;           ///< m, bspline: the slab behind the patch
  double stiffness = 100.0;  ///< K_e, N/m
  double damping = 0.0;      ///< c_e, N s/m
  double friction = 0.0;     ///< Coulomb mu
};

struct ObstacleSpec {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d semi_axes = Eigen::Vector3d::Ones();
  Eigen::Vector3d rotation_rpy = Eigen::Vector3d::Zero();
};

struct RegionSpec {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double radius = 0.0;
};

struct PathSpec {
  std::string type = "none";  ///< ellipse | raster | none
  // ellipse
  std::optional<Eigen::Vector2d> center_s1s2;  ///< absent with start_at_target
  std::optional<Eigen::Vector2d> radii_s1s2;
  double start_angle = 0.0;  ///< rad, the ellipse angle of the path's start
  bool reverse = false;
  // raster
  std::optional<Eigen::Vector2d> corner_s1s2;  ///< absent with start_at_target
  std::optional<double> width_s1, height_s2;
  std::optional<int> passes;
  // both
  bool start_at_target = false;  ///< place the path so that it starts at the target's (s1, s2)
  double alpha = 0.5;            ///< |qd_d| <= alpha u_max
  double min_duration = 0.0;     ///< s
  int steps = 1000;              ///< intervals of the lifting grid
  double joint_margin = 0.1;     ///< rad, required along the reference
  double clearance_margin = 0.02;  ///< m, required along the reference
  int laps = 1;                  ///< laps tracked back to back
  /// Share of u over which the destination merges onto a path that starts away from the
  /// target (LeadInPath); in (0, 1].
  double lead_in = 0.3;
  /// "uniform" (u = s(t/T)) or "rate_aware" (the path re-parametrized by its joints' rate
  /// need, RateAwareScaling; docs/reference.md §4).
  std::string time_scaling = "uniform";
};

/// [[task.moves]]: a move in contact to another surface point (docs/navigation.md §4.2).
struct MoveSpec {
  Eigen::Vector2d to_s1s2 = Eigen::Vector2d::Zero();  ///< the surface point, in the surface's (s1, s2); required
  double hold = 1.0;                                  ///< s of point stabilization at the end, >= 0
  double alpha = 0.5;                                 ///< |qd_d| <= alpha u_max along the move, (0, 1]
  double clearance_margin = 0.02;                     ///< m, tip to every region and obstacle along the move
};

struct TaskSpec {
  Eigen::Vector3d target = Eigen::Vector3d::Zero();  ///< world point, projected onto the surface
  double desired_force = 1.0;  ///< F_d, N (eps_d = F_d / K_e); required in a file
  double delta = 1.0;          ///< belt half width, m; required in a file
  /// F_max, N: the largest normal force allowed from first contact on (> F_d); none = 1.5 F_d
  /// (kDefaultMaxForceRatio, docs/force.md §7).
  std::optional<double> max_force;
  std::optional<Eigen::Vector3d> start_tool_position;  ///< exactly one of the two starts is given
  std::optional<Eigen::VectorXd> start_joints;
  double approach_timeout = 30.0;    ///< s
  double stabilize_duration = 4.0;   ///< s
  double track_settle = 1.0;         ///< s
  /// "direct": land at the target; "nearest": land at the surface point nearest the start,
  /// then move in contact to the target (an implicit first move, held stabilize_duration).
  std::string approach = "direct";
  /// "above": a soft touch-down from a hover point above the first contact target
  /// (reference/touchdown.hpp, docs/force.md §7); "direct": touch down where the approach meets
  /// the belt (the paper's method).
  std::string touchdown = "above";
  std::vector<MoveSpec> moves;       ///< after the stabilization, before the path
  PathSpec path;
};

/// Controller options; an absent gain is the C++ default (DynamicControllerParams).
struct ControllerSpec {
  std::string type = "dynamic";        ///< dynamic | kinematic
  std::string nav_form = "rk";         ///< rk (Rimon-Koditschek) | paper
  std::string cross_term = "standard"; ///< standard | paper
  std::string field_rate = "forward";  ///< forward | central: π1's difference along the motion
  std::optional<double> k1, eps_D, belt_entry_fraction, kappa;
  std::optional<bool> log_reshape;
  std::optional<double> w_h, obstacle_influence, joint_limit_influence, workspace_margin;
  std::optional<bool> singularity_avoidance;
  std::optional<double> manipulability_floor, manipulability_range;
  std::optional<double> pi2, cross_gain, cross_epsilon, fd_step;
  std::optional<bool> compensate_contact, rate_guard;
  std::optional<double> rate_guard_margin;
  std::optional<double> rate_guard_change_margin;  ///< e of the guard's change term (docs/navigation.md §3)
  bool force_adaptation = false;       ///< the outer force loop (docs/force.md); needs type = dynamic
};

struct PlantSpec {
  std::string type = "ode";  ///< ode | double_integrator | kinematic
  double period = 0.0025;    ///< control period, s
  int substeps = 5;          ///< ODE steps per period
  bool quick_step = false;
  int quick_step_iterations = 20;
  double joint_damping = 0.0;        ///< N m s/rad
  std::optional<double> joint_erp;   ///< (0, 1]; absent = the C++ default
  std::string gyroscopic = "midpoint";  ///< midpoint | ode_implicit (OdePlantOptions::gyroscopic)
};

struct SensorSpec {
  double force_noise_std = 0.0;  ///< N
  double filter_cutoff = 0.0;    ///< Hz, 0 = no filter
  std::uint32_t seed = 0;
};

struct SimulationSpec {
  std::optional<double> max_duration;  ///< s, cap on the simulated time (absent: the whole task)
  bool stop_on_collision = true;
  int log_every = 1;  ///< log one row every n control periods
};

/// [faults.push]: the link by name, resolved against the robot when the scenario is built.
struct PushSpec {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();  ///< N, world
  std::string link = "tool";                        ///< "tool" (the tool point) or a link of the chain
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  ///< m, in that link's frame
  double start = 0.0;                               ///< s
  double duration = 0.0;                            ///< s, 0 = none
};

/// [faults]: the sensor and plant parts have exactly the fields and defaults of the C++
/// options, so they are those structs.
struct FaultSpec {
  SensorFaults sensor;
  PlantMismatch plant;
  PushSpec push;
};

struct ScenarioSpec {
  std::string name = "scenario";
  std::string description;
  RobotSpec robot;
  SurfaceSpec surface;
  std::vector<ObstacleSpec> obstacles;
  std::vector<RegionSpec> regions;
  TaskSpec task;
  ControllerSpec controller;
  PlantSpec plant;
  SensorSpec sensor;
  SimulationSpec simulation;
  FaultSpec faults;
  ForceMonitorOptions force_monitor;
  std::string source;  ///< the file it was read from ("" for text), prefixes error messages

  /// The desired penetration eps_d = F_d / K_e (m).
  double epsD() const { return task.desired_force / surface.stiffness; }
};

}  // namespace surfctl
