// The build of python/surfctl/run/simulation.py in C++, step for step and with its error
// fields: the same spec must give bit-identical objects on both sides, so the order of
// the arithmetic (rpyMatrix, the ellipse's centre) follows the Python code.
#include "surfctl/scenario/scenario_builder.hpp"
#include "surfctl/reference/path_border.hpp"

#include <Eigen/Cholesky>
#include <climits>
#include <cmath>
#include <filesystem>
#include <initializer_list>

#include "surfctl/geometry/body_sphere_covering.hpp"
#include "surfctl/geometry/bspline_surface.hpp"
#include "surfctl/geometry/cylinder.hpp"
#include "surfctl/geometry/ellipsoid.hpp"
#include "surfctl/geometry/plane.hpp"
#include "surfctl/geometry/sphere.hpp"
#include "surfctl/model/format.hpp"
#include "surfctl/reference/lead_in_path.hpp"
#include "surfctl/reference/lift_start.hpp"

namespace surfctl {

namespace {

std::string vec(const Eigen::VectorXd& v) {
  std::string out = "(";
  for (Eigen::Index i = 0; i < v.size(); ++i) out += (i ? ", " : "") + formatNumber(v[i]);
  return out + ")";
}

Eigen::Isometry3d pose(const Eigen::Vector3d& position, const Eigen::Vector3d& rpy) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = rpyMatrix(rpy);
  T.translation() = position;
  return T;
}

/// The largest ω·h of the contact the plant accepts (docs/plant.md): one natural period
/// 2π/ω spans at least 4π ≈ 12.6 sub-steps.
constexpr double kMaxContactOmegaH = 0.5;

/// A step count as a user reads it (an integer when it is one).
std::string count(double steps) {
  return steps < 9e15 ? std::to_string(static_cast<long long>(std::ceil(steps))) : formatNumber(steps);
}

/// A continuous joint has no position limits; the navigation function needs them (its β_b
/// and workspace terms), so the scenario must set finite ones.
std::string continuousJointMessage(const RobotModel& model, int i) {
  const JointInfo& j = model.joints()[static_cast<std::size_t>(i)];
  return "joint " + std::to_string(i) + " ('" + j.name + "')" +
         (j.type == JointType::Continuous ? " is continuous and" : "") +
         " has no finite position limits; the navigation function needs them. Set [robot.position_limits] "
         "lower = [...] and upper = [...] with one finite entry per joint (" + std::to_string(model.dof()) +
         "), e.g. -3.1416 and 3.1416 rad for this joint";
}

[[noreturn]] void fail(const ScenarioSpec& s, const std::string& field, const std::string& message) {
  throw ScenarioError(field, message, s.source);
}

/// setup_checks.check_run_length: the log is pre-allocated, so the run's length is bounded.
void checkRunLength(const ScenarioSpec& s) {
  const double T = s.plant.period;
  const bool has_path = s.task.path.type != "none";
  const std::string bound = ", expected at most 10,000,000";
  if (has_path && s.task.path.min_duration > 3600.0) {
    fail(s, "task.path.min_duration",
         "got " + formatNumber(s.task.path.min_duration) + " s, expected at most 3600 s");
  }
  if (s.simulation.max_duration) {
    const double steps = *s.simulation.max_duration / T;
    if (steps > kMaxRunSteps) {
      fail(s, "simulation.max_duration", "got " + formatNumber(*s.simulation.max_duration) + " s: " +
                                             count(steps) + " control steps of " + formatNumber(T) + " s" +
                                             bound + " (the log is pre-allocated)");
    }
    return;
  }
  std::vector<std::pair<std::string, double>> parts = {{"task.approach_timeout", s.task.approach_timeout},
                                                       {"task.stabilize_duration", s.task.stabilize_duration}};
  if (has_path) {
    parts.emplace_back("task.track_settle", s.task.track_settle);
    parts.emplace_back("task.path.min_duration", s.task.path.min_duration);
  }
  double total = 0.0;
  std::size_t largest = 0;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    total += parts[i].second;
    if (parts[i].second > parts[largest].second) largest = i;
  }
  const double steps = total / T;
  if (steps > kMaxRunSteps) {
    fail(s, parts[largest].first, "got " + formatNumber(parts[largest].second) + " s: the whole task would need " +
                                      count(steps) + " control steps of " + formatNumber(T) + " s" + bound +
                                      " (the log is pre-allocated; set simulation.max_duration to cap the run)");
  }
}

/// setup_checks.check_contact_resolution: the ODE sub-step must resolve the contact's
/// oscillation (docs/plant.md, "Contact stiffness and the sub-step"). ω = sqrt(K_e / m_eff)
/// with m_eff = 1 / (nᵀ J_v M⁻¹ J_vᵀ n), the arm's effective mass at the tool point along the
/// surface normal n at the target configuration; h = period / substeps.
void checkContactResolution(const ScenarioSpec& s, const RobotModel& model, const Surface& surface,
                            const Eigen::VectorXd& q_target) {
  if (s.plant.type != "ode" || !model.hasDynamics()) return;
  RobotData data(model);
  model.forwardKinematics(data, q_target);
  Eigen::MatrixXd J(6, model.dof()), M(model.dof(), model.dof());
  model.toolJacobian(data, J);
  model.massMatrix(data, q_target, M);
  const Eigen::Vector3d n = surface.project(model.toolPoint(data)).normal;
  const Eigen::VectorXd jn = J.topRows<3>().transpose() * n;
  const double inv_mass = jn.dot(M.ldlt().solve(jn));
  if (!(inv_mass > 0.0)) return;  // the arm cannot move along n here: no contact mode to resolve
  const double m_eff = 1.0 / inv_mass;
  const double K = s.surface.stiffness * s.faults.plant.stiffness_scale;
  const double h = s.plant.period / s.plant.substeps;
  const double wh = std::sqrt(K / m_eff) * h;
  if (!(wh <= kMaxContactOmegaH)) {
    fail(s, "surface.stiffness",
         "got " + formatNumber(s.surface.stiffness) + " N/m: with the tool's effective mass " + formatNumber(m_eff) +
             " kg the contact's natural frequency is " + formatNumber(std::sqrt(K / m_eff)) +
             " rad/s, and omega*h = " + formatNumber(wh) + " for the sub-step h = plant.period/plant.substeps = " +
             formatNumber(h) + " s; expected omega*h <= 0.5 (lower the stiffness or raise plant.substeps)");
  }
}

void checkStartJoints(const ScenarioSpec& s, const RobotModel& model) {
  if (!s.task.start_joints) return;
  const Eigen::VectorXd& q = *s.task.start_joints;
  if (q.size() != model.dof()) {
    fail(s, "task.start_joints", "got " + std::to_string(q.size()) + " entries, expected " +
                                     std::to_string(model.dof()) + " (the robot's joint count)");
  }
  for (int i = 0; i < model.dof(); ++i) {
    const double lo = model.positionLower()[i], hi = model.positionUpper()[i];
    if (!(lo <= q[i] && q[i] <= hi)) {
      fail(s, "task.start_joints[" + std::to_string(i) + "]", "got " + formatNumber(q[i]) +
                                                                  ", expected a value inside the joint limits [" +
                                                                  formatNumber(lo) + ", " + formatNumber(hi) + "]");
    }
  }
}

/// The choices and their pairing again: a spec changed in code has not been through the
/// reader (the numbers are checked by the objects built from them).
void checkChoices(const ScenarioSpec& s) {
  const auto one_of = [&](const char* field, const std::string& v, std::initializer_list<const char*> choices) {
    std::string allowed;
    for (const char* c : choices) {
      if (v == c) return;
      allowed += (allowed.empty() ? "\"" : ", \"") + std::string(c) + "\"";
    }
    fail(s, field, "got '" + v + "', expected one of " + allowed);
  };
  one_of("surface.type", s.surface.type, {"ellipsoid", "sphere", "plane", "cylinder", "bspline"});
  one_of("task.path.type", s.task.path.type, {"ellipse", "raster", "none"});
  one_of("task.approach", s.task.approach, {"direct", "nearest"});
  one_of("task.path.time_scaling", s.task.path.time_scaling, {"uniform", "rate_aware"});
  one_of("controller.type", s.controller.type, {"dynamic", "kinematic"});
  one_of("controller.nav_form", s.controller.nav_form, {"rk", "paper"});
  one_of("controller.cross_term", s.controller.cross_term, {"standard", "paper"});
  one_of("controller.field_rate", s.controller.field_rate, {"forward", "central"});
  one_of("plant.type", s.plant.type, {"ode", "double_integrator", "kinematic"});
  one_of("plant.gyroscopic", s.plant.gyroscopic, {"midpoint", "ode_implicit"});
  if ((s.controller.type == "kinematic") != (s.plant.type == "kinematic")) {
    fail(s, "controller.type", "got \"" + s.controller.type + "\" with plant.type = \"" + s.plant.type +
                                   "\"; expected controller \"kinematic\" with plant \"kinematic\", controller "
                                   "\"dynamic\" with plant \"ode\" or \"double_integrator\"");
  }
  const PathSpec& p = s.task.path;
  if (p.type == "ellipse" && (!p.radii_s1s2 || (!p.start_at_target && !p.center_s1s2))) {
    fail(s, "task.path", "an ellipse needs radii_s1s2 and center_s1s2 (or start_at_target = true)");
  }
  if (p.type == "raster" && (!p.width_s1 || !p.height_s2 || !p.passes || (!p.start_at_target && !p.corner_s1s2))) {
    fail(s, "task.path", "a raster needs width_s1, height_s2, passes and corner_s1s2 (or start_at_target = true)");
  }
  if (s.task.start_joints.has_value() == s.task.start_tool_position.has_value()) {
    fail(s, "task.start_tool_position", "expected exactly one of task.start_tool_position and task.start_joints");
  }
}

}  // namespace

Eigen::Matrix3d rpyMatrix(const Eigen::Vector3d& rpy) {
  const double cr = std::cos(rpy[0]), sr = std::sin(rpy[0]), cp = std::cos(rpy[1]), sp = std::sin(rpy[1]),
               cy = std::cos(rpy[2]), sy = std::sin(rpy[2]);
  Eigen::Matrix3d R;
  R << cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,  //
      sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,   //
      -sp, cp * sr, cp * cr;
  return R;
}

namespace {

// The URDF file of robot.urdf ("pa10": the shipped one); its meshes resolve against it.
std::string urdfFile(const ScenarioSpec& s) {
  if (s.robot.urdf != "pa10") return s.robot.urdf;
  try {
    return (std::filesystem::path(dataDirectory()) / "pa10.urdf").string();
  } catch (const std::runtime_error& e) {
    fail(s, "robot.urdf", "got 'pa10': " + std::string(e.what()));
  }
}

}  // namespace

RobotModel buildRobotModel(const ScenarioSpec& s) {
  const RobotSpec& r = s.robot;
  const std::string path = urdfFile(s);
  if (r.urdf != "pa10") {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) {
      fail(s, "robot.urdf", "got '" + r.urdf + "': URDF file '" + path + "' does not exist");
    }
  }
  std::optional<RobotModel> model;
  try {
    model.emplace(RobotModel::fromUrdfFile(path, r.base_link, r.tool_link, r.tool_offset));
  } catch (const std::invalid_argument& e) {
    const std::string text = e.what();
    const char* where = text.find("tool link") != std::string::npos   ? "robot.tool_link"
                        : text.find("base link") != std::string::npos ? "robot.base_link"
                                                                      : "robot.urdf";
    fail(s, where, text);
  }
  model->setBasePlacement(pose(r.base_position, r.base_rpy));
  const int n = model->dof();
  if (r.position_lower) {
    if (r.position_lower->size() != n) {
      fail(s, "robot.position_limits", "got " + std::to_string(r.position_lower->size()) + " entries per bound, "
                                       "expected " + std::to_string(n) + " (the robot's joint count)");
    }
    model->setPositionLimits(*r.position_lower, *r.position_upper);
  }
  if (r.velocity_limits) {
    if (r.velocity_limits->size() != n) {
      fail(s, "robot.velocity_limits", "got " + std::to_string(r.velocity_limits->size()) + " entries, expected " +
                                           std::to_string(n) + " (the robot's joint count)");
    }
    model->setVelocityLimits(*r.velocity_limits);
  }
  try {
    model->setPassiveJointPositions(r.passive_joint_positions);
  } catch (const std::invalid_argument& e) {
    fail(s, "robot.passive_joint_positions", e.what());
  }
  // The navigation function's joint-limit and workspace terms need finite limits; a
  // continuous joint has none (docs/bad-input.md, "Continuous joints").
  const auto [lower, upper] = std::make_pair(model->positionLower(), model->positionUpper());
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(lower[i]) || !std::isfinite(upper[i])) {
      fail(s, "robot.position_limits", continuousJointMessage(*model, i));
    }
  }
  return std::move(*model);
}

std::shared_ptr<const Surface> buildSurface(const ScenarioSpec& s) {
  const SurfaceSpec& f = s.surface;
  try {
    if (f.type == "ellipsoid") return std::make_shared<Ellipsoid>(f.center, f.semi_axes, rpyMatrix(f.rotation_rpy));
    if (f.type == "sphere") return std::make_shared<Sphere>(f.center, f.radius);
    if (f.type == "plane") {
      return std::make_shared<Plane>(pose(f.position, f.rpy), f.half_extents[0], f.half_extents[1], f.thickness);
    }
    if (f.type == "cylinder") return std::make_shared<Cylinder>(pose(f.position, f.rpy), f.radius, f.half_length);
    if (f.type == "bspline") return std::make_shared<BSplineSurface>(f.control_points, f.degree, f.flip_normal, f.thickness);
  } catch (const std::invalid_argument& e) {
    fail(s, "surface", e.what());
  }
  fail(s, "surface.type", "got \"" + f.type + "\", expected one of \"ellipsoid\", \"sphere\", \"plane\", \"cylinder\", \"bspline\"");
}

BodyModel buildBodyModel(const ScenarioSpec& s, const RobotModel& model) {
  std::vector<BodySphere> given;
  for (std::size_t i = 0; i < s.robot.body_spheres.size(); ++i) {
    const BodySphereSpec& b = s.robot.body_spheres[i];
    const std::string field = "robot.body_spheres[" + std::to_string(i) + "]";
    int link = -1;
    for (std::size_t k = 0; k < model.links().size(); ++k) {
      if (model.links()[k].name == b.link) link = static_cast<int>(k);
    }
    if (link < 0) {
      std::string names;
      for (const LinkInfo& l : model.links()) names += (names.empty() ? "" : ", ") + l.name;
      fail(s, field + ".link", "got \"" + b.link + "\", expected a link of the chain (" + names + ")");
    }
    given.push_back(BodySphere{link, b.center, b.radius, b.link + "/given/" + std::to_string(i)});
  }
  BodyModel body;
  try {
    body = bodyModel(model, s.robot.body_sphere_spacing, given, MeshSearch{urdfFile(s), s.robot.package_paths});
  } catch (const std::invalid_argument& e) {
    fail(s, "robot.body_spheres", e.what());
  }
  if (!body.complete() && !s.robot.allow_missing_collision) {
    fail(s, "robot", "the body model has holes: " + body.missingDescription(s.robot.urdf) +
                         ". Give spheres for these links in [[robot.body_spheres]] (link, center, radius), or set "
                         "robot.allow_missing_collision = true to run with clearances that cover only the modelled "
                         "links");
  }
  return body;
}

Scene buildScene(const ScenarioSpec& s, const RobotModel& model, std::shared_ptr<const Surface> surface) {
  Scene scene;
  scene.surface = std::move(surface);
  for (std::size_t i = 0; i < s.obstacles.size(); ++i) {
    const ObstacleSpec& o = s.obstacles[i];
    try {
      scene.obstacles.emplace_back(o.center, o.semi_axes, rpyMatrix(o.rotation_rpy));
    } catch (const std::invalid_argument& e) {
      fail(s, "obstacles[" + std::to_string(i) + "]", e.what());
    }
  }
  for (std::size_t i = 0; i < s.regions.size(); ++i) {
    try {
      scene.regions.emplace_back(s.regions[i].center, s.regions[i].radius);
    } catch (const std::invalid_argument& e) {
      fail(s, "regions[" + std::to_string(i) + "]", e.what());
    }
  }
  scene.body_spheres = buildBodyModel(s, model).spheres;
  scene.tip_radius = s.robot.tip_radius;
  return scene;
}

DynamicControllerParams buildControllerParams(const ScenarioSpec& s) {
  const ControllerSpec& c = s.controller;
  DynamicControllerParams p;
  KinematicControllerParams& kin = p.kinematic;
  NavigationParams& nav = kin.navigation;
  nav.form = c.nav_form == "paper" ? NavigationForm::Paper : NavigationForm::RimonKoditschek;
  // An absent field keeps the C++ default.
  const auto set = [](auto& field, const auto& value) {
    if (value) field = *value;
  };
  set(nav.kappa, c.kappa);
  set(nav.log_reshape, c.log_reshape);
  set(nav.w_h, c.w_h);
  set(nav.obstacle_influence, c.obstacle_influence);
  set(nav.joint_limit_influence, c.joint_limit_influence);
  set(nav.workspace_margin, c.workspace_margin);
  set(nav.singularity_avoidance, c.singularity_avoidance);
  set(nav.manipulability_floor, c.manipulability_floor);
  set(nav.manipulability_range, c.manipulability_range);
  set(kin.k1, c.k1);
  set(kin.destination_regularization, c.eps_D);  // the scenario key keeps the paper-era name
  set(kin.belt_entry_fraction, c.belt_entry_fraction);
  p.cross_term = c.cross_term == "paper" ? CrossTerm::Paper : CrossTerm::Standard;
  p.field_rate = c.field_rate == "central" ? FieldRate::Central : FieldRate::Forward;
  set(p.pi2, c.pi2);
  set(p.cross_gain, c.cross_gain);
  set(p.cross_epsilon, c.cross_epsilon);
  set(p.fd_step, c.fd_step);
  set(p.compensate_contact, c.compensate_contact);
  set(p.rate_guard, c.rate_guard);
  set(p.rate_guard_margin, c.rate_guard_margin);
  set(p.rate_guard_change_margin, c.rate_guard_change_margin);
  p.period = s.plant.period;
  p.contact_force_margin = s.task.max_force.value_or(kDefaultMaxForceRatio * s.task.desired_force) - s.task.desired_force;
  if (c.force_adaptation) {
    p.force_adaptation.enabled = true;
    p.force_adaptation.desired_force = s.task.desired_force;
    p.force_adaptation.stiffness = s.surface.stiffness;
  }
  try {
    p.validate();
  } catch (const std::invalid_argument& e) {
    fail(s, "controller", e.what());
  }
  return p;
}

SimulationOptions buildSimulationOptions(const ScenarioSpec& s, const RobotModel& model) {
  SimulationOptions o;
  OdePlantOptions& ode = o.ode;
  ode.stiffness = s.surface.stiffness;
  ode.damping = s.surface.damping;
  ode.friction = s.surface.friction;
  ode.tip_radius = s.robot.tip_radius;
  ode.period = s.plant.period;
  ode.substeps = s.plant.substeps;
  ode.quick_step = s.plant.quick_step;
  ode.quick_step_iterations = s.plant.quick_step_iterations;
  ode.joint_damping = s.plant.joint_damping;
  if (s.plant.joint_erp) ode.joint_erp = *s.plant.joint_erp;
  ode.gyroscopic = s.plant.gyroscopic == "ode_implicit" ? GyroscopicTerm::OdeImplicit : GyroscopicTerm::Midpoint;
  ode.noise_seed = s.sensor.seed;
  ode.force_filter_cutoff = s.sensor.filter_cutoff;
  o.plant = s.plant.type == "kinematic"           ? PlantKind::Kinematic
            : s.plant.type == "double_integrator" ? PlantKind::DoubleIntegrator
                                                  : PlantKind::Ode;
  o.controller = s.controller.type == "kinematic" ? ControllerKind::Kinematic : ControllerKind::Dynamic;
  o.stop_on_collision = s.simulation.stop_on_collision;
  if (s.simulation.max_duration) {
    // 1e-9: a duration that is a whole number of periods up to rounding is that number.
    const double steps = std::ceil(*s.simulation.max_duration / s.plant.period - 1e-9);
    o.max_steps = steps >= INT_MAX ? INT_MAX : std::max(1, static_cast<int>(steps));  // checkRunLength bounds it
  }
  o.log_every = s.simulation.log_every;
  // The faults (as python/surfctl/scenario/build.py builds them).
  o.faults.sensor = s.faults.sensor;
  if (s.sensor.force_noise_std > 0.0) {
    // One force-noise model, the faults' (docs/plant.md §3): [sensor] noise adds to it.
    o.faults.sensor.force_noise_std = std::hypot(o.faults.sensor.force_noise_std, s.sensor.force_noise_std);
  }
  o.faults.plant = s.faults.plant;
  ExternalPush& push = o.faults.push;
  push.force = s.faults.push.force;
  push.point = s.faults.push.point;
  push.start = s.faults.push.start;
  push.duration = s.faults.push.duration;
  push.link = -1;
  if (s.faults.push.link != "tool") {
    try {
      push.link = model.linkIndex(s.faults.push.link);
    } catch (const std::invalid_argument&) {
      std::string names;
      for (const LinkInfo& l : model.links()) names += (names.empty() ? "" : ", ") + l.name;
      fail(s, "faults.push.link", "got \"" + s.faults.push.link + "\", expected \"tool\" or a link of the chain: " +
                                      names);
    }
  }
  o.force_monitor = s.force_monitor;
  return o;
}

std::shared_ptr<const SurfacePath> buildSurfacePath(const ScenarioSpec& s, const Eigen::Vector2d& target_params) {
  const PathSpec& p = s.task.path;
  if (p.type == "ellipse") {
    const Eigen::Vector2d radii = *p.radii_s1s2;
    const Eigen::Vector2d center =
        p.start_at_target
            ? Eigen::Vector2d(target_params - radii.cwiseProduct(Eigen::Vector2d(std::cos(p.start_angle),
                                                                                 std::sin(p.start_angle))))
            : *p.center_s1s2;
    return std::make_shared<EllipsePath>(center, radii, p.start_angle, p.reverse);
  }
  if (p.type == "raster") {
    const Eigen::Vector2d corner = p.start_at_target ? target_params : *p.corner_s1s2;
    return std::make_shared<RasterPath>(corner, *p.width_s1, *p.height_s2, *p.passes);
  }
  return nullptr;
}

BuiltScenario buildScenario(const ScenarioSpec& s) {
  checkChoices(s);
  // What the Python reader checks on load (_check_geometry) ...
  RobotModel model = buildRobotModel(s);
  checkStartJoints(s, model);
  std::shared_ptr<const Surface> surface = buildSurface(s);
  Scene scene = buildScene(s, model, surface);
  std::optional<BeltZone> belt;
  try {
    belt.emplace(*surface, s.task.delta, s.epsD(), s.robot.tip_radius);
  } catch (const std::invalid_argument& e) {
    fail(s, "task.delta", "got " + formatNumber(s.task.delta) + " (with eps_d = F_d/K_e = " + formatNumber(s.epsD()) +
                              " m, rho_m = " + formatNumber(surface->minRadiusOfCurvature()) + " m): " + e.what());
  }
  checkRunLength(s);
  // ... then Simulation.__init__.
  try {
    scene.validate(model);
  } catch (const std::invalid_argument& e) {
    fail(s, "robot", std::string("the scene does not fit the robot: ") + e.what());
  }
  DynamicControllerParams params = buildControllerParams(s);
  SimulationOptions options = buildSimulationOptions(s, model);
  const Projection target_proj = surface->project(s.task.target);
  if (!(std::abs(target_proj.signed_distance) <= kTargetTolerance)) {
    fail(s, "task.target", "got " + vec(s.task.target) + ", which is " +
                               formatNumber(std::abs(target_proj.signed_distance)) +
                               " m from the surface (closest surface point " + vec(target_proj.point) +
                               "); expected a point within 0.1 m of the surface (its closest surface point is the "
                               "target)");
  }
  // A bounded surface's belt ends before its border (docs/geometry.md, "Open surfaces").
  if (const std::string why = belt->borderProblem(target_proj.point); !why.empty()) {
    fail(s, "task.target", "got " + vec(s.task.target) + ": " + why);
  }
  {
    const bool given = s.task.start_joints.has_value();
    Eigen::Vector3d tip;
    if (given) {
      RobotData data(model);
      model.forwardKinematics(data, *s.task.start_joints);
      tip = model.toolPoint(data);
    } else {
      tip = *s.task.start_tool_position;
    }
    if (const std::string why = belt->startBorderProblem(tip); !why.empty()) {
      fail(s, given ? "task.start_joints" : "task.start_tool_position",
           "got " + vec(given ? Eigen::VectorXd(*s.task.start_joints) : Eigen::VectorXd(tip)) + ": " + why);
    }
  }

  // The start: given, or the IK of the start tool point with the tool pointing at the
  // surface (the paper's start Euler angles use an unstated convention).
  std::optional<SurfaceIkResult> start;
  Eigen::VectorXd q0;
  if (s.task.start_joints) {
    q0 = *s.task.start_joints;
  } else {
    const Eigen::Vector3d p = *s.task.start_tool_position;
    const Eigen::Vector3d axis = -surface->project(p).normal;
    try {
      start = solveToolTarget(model, scene, p, axis);
    } catch (const std::exception& e) {
      fail(s, "task.start_tool_position", "got " + vec(p) + ": no feasible start configuration: " + e.what());
    }
    q0 = start->q;
  }
  std::optional<SurfaceIkResult> target;
  try {
    target = solveSurfaceTarget(model, scene, *belt, s.task.target, q0);
  } catch (const std::exception& e) {
    fail(s, "task.target", "got " + vec(s.task.target) + ": no feasible target configuration: " + e.what());
  }

  checkContactResolution(s, model, *surface, target->q);
  // The nearest approach's landing and the moves in contact; the path starts where they end.
  PlannedMoves planned = planMoves(s, model, scene, *belt, q0, *target);

  // The approach's goal: the landing's, else the target's, or the start the path is lifted from.
  Eigen::VectorXd q_target = planned.landing ? planned.landing->q : target->q;
  std::shared_ptr<const SurfacePath> path;
  std::optional<LiftedPath> lifted;
  const PathSpec& ps = s.task.path;
  if (ps.type != "none") {
    try {
      path = buildSurfacePath(s, target->params);
      // A path that starts elsewhere is reached by a lead-in: the destination merges onto it.
      const std::shared_ptr<const SurfacePath> destination = destinationPath(path, planned.end_params, ps.lead_in);
      if (destination != path && ps.laps > 1) {
        fail(s, "task.path.laps", "got " + std::to_string(ps.laps) + " with a path that starts away from the target "
                                  "(its start (s1, s2) = " + vec(path->params(0.0)) + ", the target's " +
                                  vec(planned.end_params) + "); expected 1 (the lead-in onto the path is run once)");
      }
      if (const std::string why = pathBorderProblem(*belt, *path); !why.empty()) throw std::invalid_argument(why);
      if (destination != path) {
        if (const std::string why = pathBorderProblem(*belt, *destination); !why.empty())
          throw std::invalid_argument("its lead-in: " + why);
      }
      PathLiftingOptions lifting;
      lifting.alpha = ps.alpha;
      lifting.sample_period = s.plant.period;
      lifting.min_duration = ps.min_duration;
      lifting.steps = ps.steps;
      lifting.joint_margin = ps.joint_margin;
      lifting.clearance_margin = ps.clearance_margin;
      lifting.time_scaling = ps.time_scaling == "rate_aware" ? TimeScaling::RateAware : TimeScaling::Uniform;
      // From the target, the lifting may start from another of its IK candidates or a 2π-
      // equivalent (lift_start.hpp); after a landing or moves it continues where they end.
      const bool from_target = !planned.landing && planned.moves.empty();
      LiftStartOptions start_options;
      start_options.windings = from_target;
      const LiftStart chosen =
          chooseLiftStart(model, scene, *belt, *destination,
                          from_target ? liftStartCandidates(*target) : std::vector<Eigen::VectorXd>{planned.end_q},
                          q0, lifting, start_options);
      if (from_target) q_target = chosen.q0;
      lifted = chosen.lifted;
    } catch (const ScenarioError&) {
      throw;
    } catch (const std::exception& e) {
      fail(s, "task.path", std::string("the path cannot be tracked: ") + e.what());
    }
  }

  // The soft touch-down: hover above the first contact target (the landing of a nearest approach).
  std::optional<SurfaceIkResult> hover;
  std::string hover_problem;
  if (s.task.touchdown == "above") {
    hover_problem = hoverStartProblem(model, *belt, q0);
    try {
      // The contact configuration the task uses (the lift's chosen start may be another winding of the IK's).
      SurfaceIkResult contact = planned.landing ? *planned.landing : *target;
      contact.q = q_target;
      if (hover_problem.empty()) hover = solveHoverAbove(model, scene, *belt, contact);
    } catch (const std::exception& e) {
      hover_problem = e.what();
    }
  }
  TaskPlan plan;
  plan.q_target = q_target;
  if (hover) plan.q_above = hover->q;
  for (const PlannedMove& m : planned.moves) {
    plan.moves.push_back(TaskMove{std::make_shared<JointTrajectory>(m.lifted.trajectory), m.route.path, m.hold});
  }
  if (lifted && lifted->time_scaling == TimeScaling::RateAware) plan.path_parameter = lifted->u_samples;
  plan.approach_timeout = s.task.approach_timeout;
  plan.stabilize_duration = s.task.stabilize_duration;
  plan.track_settle = s.task.track_settle;
  plan.path_laps = ps.laps;
  if (lifted) {
    plan.path = std::make_shared<JointTrajectory>(lifted->trajectory);
    plan.surface_path = path;  // the task-space target of Track (the log's `target`)
    if (!s.simulation.max_duration) {  // setup_checks.check_laps_run_length
      const double run = s.task.approach_timeout + s.task.stabilize_duration + s.task.track_settle +
                         ps.laps * lifted->duration;
      const double steps = run / s.plant.period;
      if (steps > kMaxRunSteps) {
        fail(s, "task.path.laps", "got " + std::to_string(ps.laps) + ": " + std::to_string(ps.laps) + " laps of " +
                                      formatNumber(lifted->duration) + " s need " + count(steps) +
                                      " control steps, expected at most 10,000,000 (the log is pre-allocated; set "
                                      "simulation.max_duration)");
      }
    }
  }
  BodyModel body = buildBodyModel(s, model);
  BuiltScenario built{std::move(model),   std::move(scene),          std::move(*belt),         std::move(plan),
                      std::move(q0),      params,                    options,                  s.task.desired_force,
                      s,                  std::move(*target),        std::move(body),          std::move(start),
                      std::move(path),    std::move(lifted),         std::move(planned.landing), std::move(planned.moves),
                      std::move(hover),   std::move(hover_problem)};
  return built;
}

SummaryOptions BuiltScenario::summaryOptions() const {
  SummaryOptions o;
  o.desired_force = desired_force;
  o.max_force = spec.task.max_force.value_or(0.0);
  o.body_model = body.complete() ? BodyModelStatus::Complete : BodyModelStatus::Incomplete;
  return o;
}

BuiltScenario loadScenario(const std::string& name_or_path) { return buildScenario(readScenario(name_or_path)); }

std::unique_ptr<Simulation> makeSimulation(const BuiltScenario& s) {
  try {
    return std::make_unique<Simulation>(s.model, s.scene, s.belt, s.plan, s.params, s.options, s.q0);
  } catch (const std::invalid_argument& e) {
    throw ScenarioError("scenario", e.what(), s.spec.source);
  }
}

}  // namespace surfctl
