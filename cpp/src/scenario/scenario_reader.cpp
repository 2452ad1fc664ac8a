// The TOML reader: one parse function per table, in the order and with the messages of
// python/surfctl/scenario.py (_parse_robot, _parse_surface, ...) and faults.py
// (parse_faults, parse_force_monitor), so both readers accept and refuse the same files.
#include "surfctl/scenario/scenario_reader.hpp"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "surfctl/control/dynamic_controller.hpp"
#include "surfctl/model/format.hpp"
#include "control_points.hpp"
#include "toml_fields.hpp"

namespace surfctl {

using scenario_detail::Context;
using scenario_detail::Range;
using scenario_detail::Table;

ScenarioError::ScenarioError(const std::string& field, const std::string& message, const std::string& source)
    : std::invalid_argument((source.empty() ? "" : source + ": ") + field + ": " + message),
      field_(field),
      source_(source) {}

namespace {

namespace fs = std::filesystem;

std::string indexed(const std::string& path, int i) { return path + "[" + std::to_string(i) + "]"; }

const toml::array* arrayOfTables(const Context& c, const std::string& path, const toml::node* node);

std::vector<BodySphereSpec> parseBodySpheres(const Context& c, const toml::node* node) {
  std::vector<BodySphereSpec> out;
  const toml::array* a = arrayOfTables(c, "robot.body_spheres", node);
  for (std::size_t i = 0; a && i < a->size(); ++i) {
    const Table t(c, indexed("robot.body_spheres", static_cast<int>(i)), &(*a)[i], {"link", "center", "radius"});
    BodySphereSpec b;
    t.need("link");
    b.link = t.string("link", "");
    b.center = t.vector3Need("center");
    b.radius = t.numNeed("radius", Range::Positive);
    out.push_back(b);
  }
  return out;
}

RobotSpec parseRobot(const Context& c, const toml::node* node) {
  const Table t(c, "robot", node,
                {"urdf", "base_link", "tool_link", "base_position", "base_rpy", "tool_offset", "tip_radius",
                 "position_limits", "velocity_limits", "body_sphere_spacing", "body_spheres",
                 "allow_missing_collision", "package_paths", "passive_joint_positions"});
  const RobotSpec d;
  RobotSpec r;
  if (const toml::node* pl_node = t.find("position_limits")) {
    const Table pl(c, "robot.position_limits", pl_node, {"lower", "upper"});
    const Eigen::VectorXd lower = scenario_detail::vector(c, pl.field("lower"), pl.need("lower"));
    const Eigen::VectorXd upper = scenario_detail::vector(c, pl.field("upper"), pl.need("upper"));
    if (lower.size() != upper.size()) {
      c.fail("robot.position_limits", "lower has " + std::to_string(lower.size()) + " entries and upper " +
                                          std::to_string(upper.size()) + ", expected the same length");
    }
    for (Eigen::Index i = 0; i < lower.size(); ++i) {
      if (lower[i] >= upper[i]) {
        c.fail("robot.position_limits", "joint " + std::to_string(i) + ": lower = " + formatNumber(lower[i]) +
                                            " >= upper = " + formatNumber(upper[i]) + ", expected lower < upper");
      }
    }
    r.position_lower = lower;
    r.position_upper = upper;
  }
  r.velocity_limits = t.vectorOpt("velocity_limits");
  if (r.velocity_limits) {
    for (Eigen::Index i = 0; i < r.velocity_limits->size(); ++i) {
      const double v = (*r.velocity_limits)[i];
      if (v <= 0.0) c.fail(indexed("robot.velocity_limits", static_cast<int>(i)), "got " + formatNumber(v) +
                                                                                     ", expected a number > 0");
    }
  }
  r.urdf = t.string("urdf", d.urdf);
  r.base_link = t.string("base_link", d.base_link);
  r.tool_link = t.string("tool_link", d.tool_link);
  r.base_position = t.vector3("base_position", d.base_position);
  r.base_rpy = t.vector3("base_rpy", d.base_rpy);
  r.tool_offset = t.vector3("tool_offset", d.tool_offset);
  r.tip_radius = t.num("tip_radius", Range::Positive, d.tip_radius);
  r.body_sphere_spacing = t.num("body_sphere_spacing", Range::Positive, d.body_sphere_spacing);
  r.body_spheres = parseBodySpheres(c, t.find("body_spheres"));
  r.allow_missing_collision = t.boolean("allow_missing_collision", d.allow_missing_collision);
  if (const toml::node* pp = t.find("package_paths")) {
    const toml::array* entries = pp->as_array();
    if (entries == nullptr) {
      c.fail("robot.package_paths", "got " + scenario_detail::describe(*pp) + " (" + scenario_detail::typeName(*pp) +
                                        "), expected an array of folder paths");
    }
    for (std::size_t i = 0; i < entries->size(); ++i) {
      r.package_paths.push_back(
          scenario_detail::string(c, indexed("robot.package_paths", static_cast<int>(i)), *entries->get(i)));
    }
  }
  if (const toml::node* pj = t.find("passive_joint_positions")) {
    const toml::table* table = pj->as_table();
    if (table == nullptr) {
      c.fail("robot.passive_joint_positions", "got " + scenario_detail::describe(*pj) + " (" +
                                                  scenario_detail::typeName(*pj) +
                                                  "), expected a table of joint name = position");
    }
    std::vector<std::string> names;
    for (const auto& kv : *table) names.emplace_back(kv.first.str());
    std::sort(names.begin(), names.end());
    for (const std::string& name : names) {
      r.passive_joint_positions.emplace_back(
          name, scenario_detail::number(c, "robot.passive_joint_positions." + name, *table->get(name)));
    }
  }
  return r;
}

void requireEach(const Context& c, const std::string& path, const Eigen::VectorXd& v) {
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (v[i] <= 0.0) c.fail(indexed(path, static_cast<int>(i)), "got " + formatNumber(v[i]) + ", expected a number > 0");
  }
}

/// [surface] type = "bspline": the grid inline or from a file (relative to the scenario's
/// folder), the degree the surface supports, the free side and the slab.
void parseBSpline(const Context& c, const Table& t, const std::string& base_dir, SurfaceSpec& s) {
  const SurfaceSpec d;
  s.degree = t.integer("degree", d.degree, 1);
  if (s.degree < 3 || s.degree > 5) {
    c.fail("surface.degree", "got " + std::to_string(s.degree) + ", expected 3, 4 or 5");
  }
  if (t.has("control_points") == t.has("control_points_file")) {
    c.fail("surface.control_points", t.has("control_points")
                                         ? "given with control_points_file, expected one of the two"
                                         : "missing required field (or control_points_file)");
  }
  if (t.has("control_points")) {
    s.control_points = scenario_detail::controlPointsFromToml(c, *t.find("control_points"));
  } else {
    s.control_points_file = t.string("control_points_file", "");
    fs::path file(s.control_points_file);
    if (!base_dir.empty() && !file.is_absolute()) file = fs::path(base_dir) / file;
    s.control_points = scenario_detail::controlPointsFromFile(c, file.string(), s.control_points_file);
  }
  s.flip_normal = t.boolean("flip_normal", d.flip_normal);
  s.thickness = t.num("thickness", Range::Positive, d.thickness);
}

SurfaceSpec parseSurface(const Context& c, const toml::node* node, const std::string& base_dir) {
  if (!node->is_table()) {
    c.fail("surface", "got " + scenario_detail::describe(*node) + " (" + scenario_detail::typeName(*node) +
                          "), expected a table");
  }
  const toml::node* type = node->as_table()->get("type");
  if (type == nullptr) {
    c.fail("surface.type", "missing required field; expected one of \"ellipsoid\", \"sphere\", \"plane\", \"cylinder\", \"bspline\"");
  }
  const std::string kind = scenario_detail::choice(c, "surface.type", *type, {"ellipsoid", "sphere", "plane", "cylinder", "bspline"});
  static const std::map<std::string, std::vector<std::string>> kKeys = {
      {"ellipsoid", {"center", "semi_axes", "rotation_rpy"}},
      {"sphere", {"center", "radius"}},
      {"plane", {"position", "rpy", "half_extents", "thickness"}},
      {"cylinder", {"position", "rpy", "radius", "half_length"}},
      {"bspline", {"degree", "control_points", "control_points_file", "flip_normal", "thickness"}}};
  std::vector<std::string> allowed = {"type"};
  allowed.insert(allowed.end(), kKeys.at(kind).begin(), kKeys.at(kind).end());
  allowed.insert(allowed.end(), {"stiffness", "damping", "friction"});
  const Table t(c, "surface", node, allowed);
  const SurfaceSpec d;
  SurfaceSpec s;
  s.type = kind;
  s.stiffness = t.numNeed("stiffness", Range::Positive);
  // read_scenario.MAX_STIFFNESS: steel on steel; the builder bounds it further for the ODE sub-step.
  if (s.stiffness > 1e9) c.fail("surface.stiffness", "got " + formatNumber(s.stiffness) + ", expected a number in (0, 1e9] N/m");
  s.damping = t.num("damping", Range::NonNegative, d.damping);
  s.friction = t.num("friction", Range::NonNegative, d.friction);
  if (kind == "ellipsoid") {
    s.center = t.vector3("center", d.center);
    s.semi_axes = t.vector3Need("semi_axes");
    requireEach(c, "surface.semi_axes", s.semi_axes);
    s.rotation_rpy = t.vector3("rotation_rpy", d.rotation_rpy);
  } else if (kind == "sphere") {
    s.center = t.vector3("center", d.center);
    s.radius = t.numNeed("radius", Range::Positive);
  } else if (kind == "plane") {
    s.position = t.vector3("position", d.position);
    s.rpy = t.vector3("rpy", d.rpy);
    s.half_extents = t.vector2Need("half_extents");
    requireEach(c, "surface.half_extents", s.half_extents);
    s.thickness = t.num("thickness", Range::Positive, d.thickness);
  } else if (kind == "bspline") {
    parseBSpline(c, t, base_dir, s);
  } else {
    s.position = t.vector3("position", d.position);
    s.rpy = t.vector3("rpy", d.rpy);
    s.radius = t.numNeed("radius", Range::Positive);
    s.half_length = t.numNeed("half_length", Range::Positive);
  }
  return s;
}

const toml::array* arrayOfTables(const Context& c, const std::string& path, const toml::node* node) {
  if (node == nullptr) return nullptr;
  const toml::array* a = node->as_array();
  if (a == nullptr) {
    c.fail(path, "got " + scenario_detail::typeName(*node) + ", expected an array of tables ([[" + path + "]])");
  }
  return a;
}

std::vector<ObstacleSpec> parseObstacles(const Context& c, const toml::node* node) {
  std::vector<ObstacleSpec> out;
  const toml::array* a = arrayOfTables(c, "obstacles", node);
  for (std::size_t i = 0; a && i < a->size(); ++i) {
    const std::string path = indexed("obstacles", static_cast<int>(i));
    const Table t(c, path, &(*a)[i], {"center", "semi_axes", "rotation_rpy"});
    ObstacleSpec o;
    o.semi_axes = t.vector3Need("semi_axes");
    requireEach(c, path + ".semi_axes", o.semi_axes);
    o.center = t.vector3Need("center");
    o.rotation_rpy = t.vector3("rotation_rpy", Eigen::Vector3d::Zero());
    out.push_back(o);
  }
  return out;
}

std::vector<RegionSpec> parseRegions(const Context& c, const toml::node* node) {
  std::vector<RegionSpec> out;
  const toml::array* a = arrayOfTables(c, "regions", node);
  for (std::size_t i = 0; a && i < a->size(); ++i) {
    const Table t(c, indexed("regions", static_cast<int>(i)), &(*a)[i], {"center", "radius"});
    RegionSpec r;
    r.center = t.vector3Need("center");
    r.radius = t.numNeed("radius", Range::Positive);
    out.push_back(r);
  }
  return out;
}

PathSpec parsePath(const Context& c, const toml::node* node) {
  if (!node->is_table()) {
    c.fail("task.path", "got " + scenario_detail::describe(*node) + " (" + scenario_detail::typeName(*node) +
                            "), expected a table");
  }
  const toml::node* type = node->as_table()->get("type");
  const std::string kind = type ? scenario_detail::choice(c, "task.path.type", *type, {"ellipse", "raster", "none"})
                                : std::string("none");
  std::vector<std::string> allowed = {"type"};
  if (kind == "ellipse") allowed.insert(allowed.end(), {"center_s1s2", "radii_s1s2", "start_angle", "reverse", "start_at_target"});
  if (kind == "raster") allowed.insert(allowed.end(), {"corner_s1s2", "width_s1", "height_s2", "passes", "start_at_target"});
  if (kind != "none") {
    allowed.insert(allowed.end(), {"alpha", "min_duration", "steps", "joint_margin", "clearance_margin", "laps", "lead_in",
                                   "time_scaling"});
  }
  const Table t(c, "task.path", node, allowed);
  const PathSpec d;
  PathSpec p;
  p.type = kind;
  if (kind == "none") return p;
  p.start_at_target = t.boolean("start_at_target", false);
  p.alpha = t.num("alpha", Range::Positive, d.alpha);
  p.min_duration = t.num("min_duration", Range::NonNegative, d.min_duration);
  p.steps = t.integer("steps", d.steps, 10);
  p.joint_margin = t.num("joint_margin", Range::NonNegative, d.joint_margin);
  p.clearance_margin = t.num("clearance_margin", Range::NonNegative, d.clearance_margin);
  p.laps = t.integer("laps", d.laps, 1);
  p.lead_in = t.num("lead_in", Range::Positive, d.lead_in);
  p.time_scaling = t.choice("time_scaling", d.time_scaling, {"uniform", "rate_aware"});
  if (p.alpha > 1.0) c.fail("task.path.alpha", "got " + formatNumber(p.alpha) + ", expected a number in (0, 1]");
  if (p.lead_in > 1.0) c.fail("task.path.lead_in", "got " + formatNumber(p.lead_in) + ", expected a number in (0, 1]");
  if (kind == "ellipse") {
    p.radii_s1s2 = t.vector2Need("radii_s1s2");
    requireEach(c, "task.path.radii_s1s2", *p.radii_s1s2);
    p.start_angle = t.num("start_angle", Range::Any, 0.0);
    p.reverse = t.boolean("reverse", false);
    if (p.start_at_target) {
      if (t.has("center_s1s2")) {
        c.fail("task.path.center_s1s2", "given together with start_at_target = true; expected one of the two "
                                        "(start_at_target places the centre)");
      }
    } else {
      p.center_s1s2 = t.vector2Need("center_s1s2");
    }
  } else {
    p.width_s1 = t.numNeed("width_s1", Range::Positive);
    p.height_s2 = t.numNeed("height_s2", Range::Positive);
    p.passes = t.integerNeed("passes", 2);
    if (p.start_at_target) {
      if (t.has("corner_s1s2")) {
        c.fail("task.path.corner_s1s2", "given together with start_at_target = true; expected one of the two "
                                        "(start_at_target puts the corner at the target)");
      }
    } else {
      p.corner_s1s2 = t.vector2Need("corner_s1s2");
    }
  }
  return p;
}

std::vector<MoveSpec> parseMoves(const Context& c, const toml::node* node) {
  std::vector<MoveSpec> out;
  const toml::array* a = arrayOfTables(c, "task.moves", node);
  for (std::size_t i = 0; a && i < a->size(); ++i) {
    const std::string path = indexed("task.moves", static_cast<int>(i));
    const Table t(c, path, &(*a)[i], {"to_s1s2", "hold", "alpha", "clearance_margin"});
    const MoveSpec d;
    MoveSpec m;
    m.to_s1s2 = t.vector2Need("to_s1s2");
    m.hold = t.num("hold", Range::NonNegative, d.hold);
    m.alpha = t.num("alpha", Range::Positive, d.alpha);
    m.clearance_margin = t.num("clearance_margin", Range::NonNegative, d.clearance_margin);
    if (m.hold > 3600.0) c.fail(path + ".hold", "got " + formatNumber(m.hold) + " s, expected at most 3600 s");
    if (m.alpha > 1.0) c.fail(path + ".alpha", "got " + formatNumber(m.alpha) + ", expected a number in (0, 1]");
    out.push_back(m);
  }
  return out;
}

TaskSpec parseTask(const Context& c, const toml::node* node) {
  const Table t(c, "task", node,
                {"start_tool_position", "start_joints", "target", "desired_force", "max_force", "delta", "approach_timeout",
                 "stabilize_duration", "track_settle", "approach", "touchdown", "moves", "path"});
  TaskSpec s;
  if (t.has("start_tool_position")) s.start_tool_position = t.vector3Need("start_tool_position");
  s.start_joints = t.vectorOpt("start_joints");
  if (!s.start_tool_position && !s.start_joints) {
    c.fail("task.start_tool_position", "missing: give task.start_tool_position (a world point) or task.start_joints "
                                       "(joint angles, rad)");
  }
  if (s.start_tool_position && s.start_joints) {
    c.fail("task.start_joints", "given together with task.start_tool_position; expected one of the two");
  }
  const TaskSpec d;
  s.target = t.vector3Need("target");
  s.desired_force = t.numNeed("desired_force", Range::Positive);
  s.max_force = t.numOpt("max_force", Range::Positive);
  if (s.max_force && !(*s.max_force > s.desired_force)) {
    c.fail("task.max_force", "got " + formatNumber(*s.max_force) + ", expected > task.desired_force = " +
                                 formatNumber(s.desired_force) + " N");
  }
  s.delta = t.numNeed("delta", Range::Positive);
  s.approach_timeout = t.num("approach_timeout", Range::Positive, d.approach_timeout);
  s.stabilize_duration = t.num("stabilize_duration", Range::Positive, d.stabilize_duration);
  s.track_settle = t.num("track_settle", Range::NonNegative, d.track_settle);
  s.approach = t.choice("approach", d.approach, {"direct", "nearest"});
  s.touchdown = t.choice("touchdown", d.touchdown, {"above", "direct"});
  s.moves = parseMoves(c, t.find("moves"));
  if (const toml::node* path = t.find("path")) s.path = parsePath(c, path);
  return s;
}

ControllerSpec parseController(const Context& c, const toml::node* node) {
  const Table t(c, "controller", node,
                {"type", "nav_form", "cross_term", "field_rate", "belt_entry_fraction", "workspace_margin", "k1", "eps_D", "kappa",
                 "obstacle_influence", "joint_limit_influence", "manipulability_range", "pi2", "cross_epsilon",
                 "fd_step", "w_h", "manipulability_floor", "cross_gain", "rate_guard_margin", "rate_guard_change_margin", "log_reshape",
                 "singularity_avoidance", "compensate_contact", "rate_guard", "force_adaptation"});
  ControllerSpec s;
  s.type = t.choice("type", "dynamic", {"dynamic", "kinematic"});
  s.nav_form = t.choice("nav_form", "rk", {"rk", "paper"});
  s.cross_term = t.choice("cross_term", "standard", {"standard", "paper"});
  s.field_rate = t.choice("field_rate", "forward", {"forward", "central"});
  s.k1 = t.numOpt("k1", Range::Positive);
  s.eps_D = t.numOpt("eps_D", Range::Positive);
  s.kappa = t.numOpt("kappa", Range::Positive);
  s.obstacle_influence = t.numOpt("obstacle_influence", Range::Positive);
  s.joint_limit_influence = t.numOpt("joint_limit_influence", Range::Positive);
  s.manipulability_range = t.numOpt("manipulability_range", Range::Positive);
  s.pi2 = t.numOpt("pi2", Range::Positive);
  s.cross_epsilon = t.numOpt("cross_epsilon", Range::Positive);
  s.fd_step = t.numOpt("fd_step", Range::Positive);
  s.w_h = t.numOpt("w_h", Range::NonNegative);
  s.manipulability_floor = t.numOpt("manipulability_floor", Range::NonNegative);
  s.cross_gain = t.numOpt("cross_gain", Range::NonNegative);
  s.rate_guard_margin = t.numOpt("rate_guard_margin", Range::NonNegative);
  s.rate_guard_change_margin = t.numOpt("rate_guard_change_margin", Range::NonNegative);
  s.log_reshape = t.booleanOpt("log_reshape");
  s.singularity_avoidance = t.booleanOpt("singularity_avoidance");
  s.compensate_contact = t.booleanOpt("compensate_contact");
  s.rate_guard = t.booleanOpt("rate_guard");
  s.force_adaptation = t.booleanOpt("force_adaptation").value_or(false);
  if (s.force_adaptation && s.type != "dynamic") {
    c.fail("controller.force_adaptation", "got true with controller.type = \"" + s.type +
                                              "\", expected controller.type = \"dynamic\" (the loop reads the force sensor)");
  }
  s.belt_entry_fraction = t.numOpt("belt_entry_fraction", Range::Any);
  if (s.belt_entry_fraction && !(*s.belt_entry_fraction > 0.5 && *s.belt_entry_fraction < 1.0)) {
    c.fail("controller.belt_entry_fraction", "got " + formatNumber(*s.belt_entry_fraction) +
                                                 ", expected a number in (0.5, 1)");
  }
  s.workspace_margin = t.numOpt("workspace_margin", Range::Any);
  if (s.workspace_margin && *s.workspace_margin <= 1.0) {
    c.fail("controller.workspace_margin", "got " + formatNumber(*s.workspace_margin) + ", expected a number > 1");
  }
  if (s.joint_limit_influence && *s.joint_limit_influence > 1.0) {
    c.fail("controller.joint_limit_influence", "got " + formatNumber(*s.joint_limit_influence) +
                                                   ", expected a number in (0, 1]");
  }
  if (s.rate_guard_margin && *s.rate_guard_margin >= 1.0) {
    c.fail("controller.rate_guard_margin", "got " + formatNumber(*s.rate_guard_margin) +
                                               ", expected a number in [0, 1)");
  }
  if (s.rate_guard_change_margin &&
      s.rate_guard_margin.value_or(DynamicControllerParams{}.rate_guard_margin) + 2.0 * *s.rate_guard_change_margin >= 1.0) {
    c.fail("controller.rate_guard_change_margin", "got " + formatNumber(*s.rate_guard_change_margin) +
                                                      ", expected a number >= 0 with rate_guard_margin + 2 * it < 1");
  }
  // read_scenario._CONTROLLER_GAIN_MAX: beyond these the 400 Hz loop cannot realize the law.
  const auto at_most = [&](const char* key, const std::optional<double>& v, double top, const char* interval) {
    if (v && *v > top) c.fail(std::string("controller.") + key, "got " + formatNumber(*v) + ", expected a number " + interval);
  };
  at_most("k1", s.k1, 1000.0, "in (0, 1000]");
  at_most("pi2", s.pi2, 1000.0, "in (0, 1000]");
  at_most("kappa", s.kappa, 20.0, "in (0, 20]");
  return s;
}

PlantSpec parsePlant(const Context& c, const toml::node* node) {
  const Table t(c, "plant", node,
                {"type", "period", "substeps", "quick_step", "quick_step_iterations", "joint_damping", "joint_erp",
                 "gyroscopic"});
  const PlantSpec d;
  PlantSpec s;
  s.joint_erp = t.numOpt("joint_erp", Range::Positive);
  if (s.joint_erp && *s.joint_erp > 1.0) {
    c.fail("plant.joint_erp", "got " + formatNumber(*s.joint_erp) + ", expected a number in (0, 1]");
  }
  s.type = t.choice("type", d.type, {"ode", "double_integrator", "kinematic"});
  s.period = t.num("period", Range::Positive, d.period);
  // read_scenario._read_plant: 10 kHz to 10 Hz, at most 1000 ODE steps per period.
  if (s.period < 1e-4 || s.period > 0.1) {
    c.fail("plant.period", "got " + formatNumber(s.period) + ", expected a number in [0.0001, 0.1]");
  }
  s.substeps = t.integer("substeps", d.substeps, 1);
  if (s.substeps > 1000) c.fail("plant.substeps", "got " + std::to_string(s.substeps) + ", expected an integer in [1, 1000]");
  s.quick_step = t.boolean("quick_step", d.quick_step);
  s.gyroscopic = t.choice("gyroscopic", d.gyroscopic, {"midpoint", "ode_implicit"});
  s.quick_step_iterations = t.integer("quick_step_iterations", d.quick_step_iterations, 1);
  if (s.quick_step_iterations > 1000) {
    c.fail("plant.quick_step_iterations",
           "got " + std::to_string(s.quick_step_iterations) + ", expected an integer in [1, 1000]");
  }
  s.joint_damping = t.num("joint_damping", Range::NonNegative, d.joint_damping);
  return s;
}

/// A seed: an integer in [0, 2^32) (std::mt19937's seed type).
std::uint32_t seed(const Context& c, const Table& t, const std::string& key, std::uint32_t fallback) {
  const toml::node* n = t.find(key);
  if (n == nullptr) return fallback;
  const long long v = scenario_detail::integer(c, t.field(key), *n, 0);
  if (v >= (1LL << 32)) c.fail(t.field(key), "got " + std::to_string(v) + ", expected an integer in [0, 2^32)");
  return static_cast<std::uint32_t>(v);
}

SensorSpec parseSensor(const Context& c, const toml::node* node) {
  const Table t(c, "sensor", node, {"force_noise_std", "filter_cutoff", "seed"});
  SensorSpec s;
  s.seed = seed(c, t, "seed", 0);
  s.force_noise_std = t.num("force_noise_std", Range::NonNegative, 0.0);
  s.filter_cutoff = t.num("filter_cutoff", Range::NonNegative, 0.0);
  return s;
}

SimulationSpec parseSimulation(const Context& c, const toml::node* node) {
  const Table t(c, "simulation", node, {"max_duration", "stop_on_collision", "log_every"});
  SimulationSpec s;
  s.max_duration = t.numOpt("max_duration", Range::Positive);
  s.stop_on_collision = t.boolean("stop_on_collision", true);
  s.log_every = t.integer("log_every", 1, 1);
  return s;
}

FaultSpec parseFaults(const Context& c, const toml::node* node) {
  const Table t(c, "faults", node, {"sensor", "plant", "push"});
  FaultSpec f;
  const Table s(c, "faults.sensor", t.find("sensor"),
                {"q_noise_std", "qd_noise_std", "force_noise_std", "seed", "force_dropout_start",
                 "force_dropout_duration", "force_spike_start", "force_spike_interval", "force_spike"});
  SensorFaults& sf = f.sensor;
  sf.seed = seed(c, s, "seed", sf.seed);
  sf.q_noise_std = s.num("q_noise_std", Range::NonNegative, sf.q_noise_std);
  sf.qd_noise_std = s.num("qd_noise_std", Range::NonNegative, sf.qd_noise_std);
  sf.force_noise_std = s.num("force_noise_std", Range::NonNegative, sf.force_noise_std);
  sf.force_dropout_start = s.num("force_dropout_start", Range::NonNegative, sf.force_dropout_start);
  sf.force_dropout_duration = s.num("force_dropout_duration", Range::NonNegative, sf.force_dropout_duration);
  sf.force_spike_start = s.num("force_spike_start", Range::NonNegative, sf.force_spike_start);
  sf.force_spike_interval = s.num("force_spike_interval", Range::NonNegative, sf.force_spike_interval);
  sf.force_spike = s.vector3("force_spike", sf.force_spike);
  const Table p(c, "faults.plant", t.find("plant"), {"mass_scale", "stiffness_scale", "surface_offset"});
  f.plant.mass_scale = p.num("mass_scale", Range::Positive, 1.0);
  f.plant.stiffness_scale = p.num("stiffness_scale", Range::Positive, 1.0);
  f.plant.surface_offset = p.vector3("surface_offset", Eigen::Vector3d::Zero());
  const Table u(c, "faults.push", t.find("push"), {"force", "link", "point", "start", "duration"});
  f.push.force = u.vector3("force", Eigen::Vector3d::Zero());
  f.push.link = u.string("link", "tool");
  f.push.point = u.vector3("point", Eigen::Vector3d::Zero());
  f.push.start = u.num("start", Range::NonNegative, 0.0);
  f.push.duration = u.num("duration", Range::NonNegative, 0.0);
  return f;
}

ForceMonitorOptions parseForceMonitor(const Context& c, const toml::node* node) {
  const Table t(c, "force_monitor", node, {"enabled", "tolerance", "relative_tolerance", "duration", "stop"});
  const ForceMonitorOptions d;
  ForceMonitorOptions m;
  m.enabled = t.boolean("enabled", d.enabled);
  m.tolerance = t.num("tolerance", Range::NonNegative, d.tolerance);
  m.relative_tolerance = t.num("relative_tolerance", Range::NonNegative, d.relative_tolerance);
  m.duration = t.num("duration", Range::NonNegative, d.duration);
  m.stop = t.boolean("stop", d.stop);
  return m;
}

const char* const kTopKeys[] = {"name", "description", "robot", "surface", "obstacles", "regions", "task",
                                "controller", "plant", "sensor", "simulation", "faults", "force_monitor"};

}  // namespace

ScenarioSpec parseScenario(const std::string& text, const std::string& source, const std::string& base_dir,
                           const std::string& default_name) {
  const Context c{source};
  toml::table data;
  try {
    data = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    std::ostringstream what;
    what << "not valid TOML: " << e.description() << " (line " << e.source().begin.line << ", column "
         << e.source().begin.column << ")";
    c.fail("(toml)", what.str());
  }
  const std::vector<std::string> top_keys(std::begin(kTopKeys), std::end(kTopKeys));
  if (const std::string unknown = scenario_detail::firstUnknownKey(data, top_keys); !unknown.empty()) {
    std::string list;
    for (const std::string& a : top_keys) list += (list.empty() ? "" : ", ") + a;
    c.fail(unknown, "unknown key; allowed top-level keys: " + list);
  }
  for (const char* required : {"robot", "surface", "task"}) {
    if (!data.contains(required)) c.fail(required, "missing required table [" + std::string(required) + "]");
  }
  ScenarioSpec s;
  s.source = source;
  s.robot = parseRobot(c, data.get("robot"));
  if (s.robot.urdf != "pa10" && !base_dir.empty() && !fs::path(s.robot.urdf).is_absolute()) {
    s.robot.urdf = fs::weakly_canonical(fs::absolute(fs::path(base_dir) / s.robot.urdf)).string();
  }
  for (std::string& p : s.robot.package_paths) {
    if (!base_dir.empty() && !fs::path(p).is_absolute()) {
      p = fs::weakly_canonical(fs::absolute(fs::path(base_dir) / p)).string();
    }
  }
  s.name = data.contains("name") ? scenario_detail::string(c, "name", *data.get("name")) : default_name;
  if (const toml::node* d = data.get("description")) {
    if (!d->is_string()) {
      c.fail("description", "got " + scenario_detail::describe(*d) + " (" + scenario_detail::typeName(*d) +
                                "), expected a string");
    }
    s.description = d->as_string()->get();
  }
  s.surface = parseSurface(c, data.get("surface"), base_dir);
  s.obstacles = parseObstacles(c, data.get("obstacles"));
  s.regions = parseRegions(c, data.get("regions"));
  s.task = parseTask(c, data.get("task"));
  s.controller = parseController(c, data.get("controller"));
  s.plant = parsePlant(c, data.get("plant"));
  s.sensor = parseSensor(c, data.get("sensor"));
  s.simulation = parseSimulation(c, data.get("simulation"));
  s.faults = parseFaults(c, data.get("faults"));
  s.force_monitor = parseForceMonitor(c, data.get("force_monitor"));
  if ((s.controller.type == "kinematic") != (s.plant.type == "kinematic")) {
    c.fail("controller.type", "got \"" + s.controller.type + "\" with plant.type = \"" + s.plant.type +
                                  "\"; expected controller \"kinematic\" with plant \"kinematic\" (a velocity-"
                                  "controlled robot), controller \"dynamic\" with plant \"ode\" or "
                                  "\"double_integrator\"");
  }
  return s;
}

ScenarioSpec readScenarioFile(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw ScenarioError("(file)", "scenario file '" + path + "' does not exist");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ScenarioError("(file)", "scenario file '" + path + "' cannot be read");
  std::ostringstream text;
  text << in.rdbuf();
  const fs::path p(path);
  return parseScenario(text.str(), path, p.parent_path().string(), p.stem().string());
}

std::string dataDirectory() {
  // The environment first (a relocated install, tests of a copy); then the source tree,
  // which holds the current data in a build tree; then the installed copy.
  std::vector<std::string> candidates;
  if (const char* env = std::getenv("SURFCTL_DATA_DIR"); env != nullptr && *env != '\0') candidates.emplace_back(env);
  candidates.emplace_back(SURFCTL_SOURCE_DATA_DIR);
  candidates.emplace_back(SURFCTL_INSTALL_DATA_DIR);
  std::error_code ec;
  for (const std::string& dir : candidates) {
    if (fs::is_regular_file(fs::path(dir) / "pa10.urdf", ec)) return dir;
  }
  std::string looked;
  for (const std::string& dir : candidates) looked += (looked.empty() ? "" : ", ") + dir;
  throw std::runtime_error("surfctl: no data directory (pa10.urdf, paper.toml) found; looked in " + looked +
                           "; set SURFCTL_DATA_DIR");
}

ScenarioSpec readScenario(const std::string& name_or_path) {
  const fs::path p(name_or_path);
  std::error_code ec;
  if (p.has_extension() || fs::exists(p, ec)) return readScenarioFile(name_or_path);
  const fs::path packaged = fs::path(dataDirectory()) / (name_or_path + ".toml");
  if (!fs::is_regular_file(packaged, ec)) {
    throw ScenarioError("(file)", "no scenario named '" + name_or_path + "': give a shipped scenario name (e.g. "
                                  "'paper') or a path to a .toml file");
  }
  return readScenarioFile(packaged.string());
}

}  // namespace surfctl
