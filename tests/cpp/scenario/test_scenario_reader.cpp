// The scenario reader: the packaged paper.toml as values, the errors (each names the
// dotted field and the value), and the builder's field-naming errors. Variants of the
// paper file are made by replacing one line of its text, so every test starts from a
// file that is valid except for the one thing it checks.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "surfctl/model/format.hpp"
#include "surfctl/scenario/paper_scenario.hpp"
#include "test_support.hpp"

namespace surfctl {
namespace {

using test::buildError;

std::string paperText() {
  std::ifstream in(test::dataPath("paper.toml"));
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// paper.toml with the first occurrence of `from` replaced by `to` (which must exist).
std::string paperWith(const std::string& from, const std::string& to) {
  std::string text = paperText();
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "paper.toml has no '" << from << "'";
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

/// The message of the ScenarioError that parsing `text` raises ("" if none), and its field.
std::string parseError(const std::string& text, std::string* field = nullptr) {
  try {
    parseScenario(text, "variant.toml");
  } catch (const ScenarioError& e) {
    if (field) *field = e.field();
    return e.what();
  }
  return "";
}

TEST(FormatNumber, ShortestRoundTrip) {
  EXPECT_EQ(formatNumber(1e-9), "1e-09");
  EXPECT_EQ(formatNumber(0.25), "0.25");
  EXPECT_EQ(formatNumber(-0.25), "-0.25");
  EXPECT_EQ(formatNumber(100.0), "100.0");  // as Python's repr: the readers agree
  EXPECT_EQ(formatNumber(1e16), "1e+16");
  EXPECT_EQ(formatNumber(0.0001), "0.0001");
  EXPECT_EQ(formatNumber(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(formatNumber(std::nan("")), "nan");
  EXPECT_EQ(formatNumber(-HUGE_VAL), "-inf");
  EXPECT_EQ(formatVector(Eigen::Vector2d(-2.384, 0.25)), "(-2.384, 0.25)");
  EXPECT_EQ(formatVector(Eigen::Vector3d(1.0, 1e-9, 0.0)), "(1.0, 1e-09, 0.0)");
}

TEST(ScenarioReader, PaperSpecValues) {
  const ScenarioSpec s = paperScenarioSpec();
  EXPECT_EQ(s.name, "paper");
  EXPECT_EQ(s.source, (std::filesystem::path(dataDirectory()) / "paper.toml").string());
  EXPECT_EQ(s.robot.urdf, "pa10");
  EXPECT_EQ(s.robot.tool_link, "tool_link");
  EXPECT_EQ(s.robot.base_position, Eigen::Vector3d(0.0, -0.8, -0.5));
  EXPECT_EQ(s.robot.tool_offset, Eigen::Vector3d(0.0, 0.0, 0.10));
  EXPECT_EQ(s.robot.tip_radius, 0.005);
  EXPECT_FALSE(s.robot.position_lower || s.robot.velocity_limits);  // the URDF's limits are the paper's
  EXPECT_EQ(s.surface.type, "ellipsoid");
  EXPECT_EQ(s.surface.semi_axes, Eigen::Vector3d(0.75, 0.25, 0.35));
  EXPECT_EQ(s.surface.stiffness, 100.0);
  EXPECT_EQ(s.surface.damping, 2.0);
  ASSERT_EQ(s.obstacles.size(), 2u);
  EXPECT_EQ(s.obstacles[0].center, Eigen::Vector3d(-0.3, -0.4, 0.1));
  EXPECT_EQ(s.obstacles[1].center, Eigen::Vector3d(0.35, -0.3, -0.5));
  EXPECT_EQ(s.obstacles[1].semi_axes, Eigen::Vector3d(0.05, 0.10, 0.20));
  ASSERT_EQ(s.regions.size(), 3u);
  EXPECT_EQ(s.regions[2].center, Eigen::Vector3d(-0.33, -0.08, -0.18));
  EXPECT_EQ(s.regions[2].radius, 0.12);
  ASSERT_TRUE(s.task.start_tool_position);
  EXPECT_EQ(*s.task.start_tool_position, Eigen::Vector3d(-0.61, -0.39, -0.13));
  EXPECT_FALSE(s.task.start_joints);
  EXPECT_EQ(s.task.target, Eigen::Vector3d(0.49, -0.16, 0.13));
  EXPECT_EQ(s.task.desired_force, 2.0);
  EXPECT_EQ(s.task.delta, 0.03);
  EXPECT_DOUBLE_EQ(s.epsD(), 0.02);
  EXPECT_EQ(s.task.approach_timeout, 20.0);
  EXPECT_EQ(s.task.stabilize_duration, 4.0);
  EXPECT_EQ(s.task.track_settle, 1.0);
  EXPECT_EQ(s.task.path.type, "ellipse");
  EXPECT_FALSE(s.task.path.start_at_target);  // the path starts 0.19 m from the target (a lead-in)
  EXPECT_EQ(*s.task.path.center_s1s2, Eigen::Vector2d(-1.35, 0.3));
  EXPECT_EQ(s.task.path.start_angle, 5.32);
  EXPECT_EQ(s.task.path.lead_in, 0.3);
  EXPECT_EQ(*s.task.path.radii_s1s2, Eigen::Vector2d(0.4, 0.15));
  EXPECT_EQ(s.task.path.time_scaling, "rate_aware");
  EXPECT_EQ(s.task.path.alpha, 0.5);
  EXPECT_EQ(s.task.path.steps, 1000);  // defaults of what the file leaves out
  EXPECT_EQ(s.task.path.laps, 1);
  EXPECT_EQ(s.controller.type, "dynamic");
  EXPECT_EQ(s.controller.nav_form, "rk");
  EXPECT_EQ(s.controller.cross_term, "standard");
  EXPECT_EQ(s.controller.field_rate, "forward");
  EXPECT_FALSE(s.controller.k1 || s.controller.pi2 || s.controller.rate_guard);
  EXPECT_EQ(s.plant.type, "ode");
  EXPECT_EQ(s.plant.period, 0.0025);
  EXPECT_EQ(s.plant.substeps, 1);
  EXPECT_FALSE(s.plant.joint_erp);
  EXPECT_EQ(s.sensor.force_noise_std, 0.0);
  EXPECT_EQ(s.sensor.seed, 0u);
  EXPECT_FALSE(s.simulation.max_duration);
  EXPECT_EQ(s.simulation.log_every, 1);
  EXPECT_FALSE(s.faults.sensor.any() || s.faults.plant.any());
  EXPECT_EQ(s.faults.push.link, "tool");
  EXPECT_TRUE(s.force_monitor.enabled);
  EXPECT_EQ(s.force_monitor.tolerance, 0.25);
}

TEST(ScenarioReader, MissingFieldIsNamed) {
  std::string field;
  const std::string e = parseError(paperWith("desired_force = 2.0", ""), &field);
  EXPECT_EQ(field, "task.desired_force");
  EXPECT_EQ(e, "variant.toml: task.desired_force: missing required field");
  EXPECT_NE(parseError(paperWith("[robot]", "[robo]")).find("robo: unknown key; allowed top-level keys: name, "),
            std::string::npos);
  const std::string no_start = parseError(paperWith("start_tool_position = [-0.61, -0.39, -0.13]", ""));
  EXPECT_NE(no_start.find("task.start_tool_position: missing"), std::string::npos) << no_start;
  const std::string no_type = parseError(paperWith("type = \"ellipsoid\"", ""));
  EXPECT_NE(no_type.find("surface.type: missing required field; expected one of \"ellipsoid\""), std::string::npos)
      << no_type;
}

TEST(ScenarioReader, WrongTypeIsNamedWithTheValue) {
  EXPECT_EQ(parseError(paperWith("stiffness = 100.0", "stiffness = \"hard\"")),
            "variant.toml: surface.stiffness: got 'hard' (a string), expected a number");
  EXPECT_EQ(parseError(paperWith("substeps = 1 ", "substeps = 5.0")),
            "variant.toml: plant.substeps: got 5.0 (a float), expected an integer");
  EXPECT_EQ(parseError(paperWith("lead_in = 0.3", "lead_in = 0.3\nstart_at_target = 1")),
            "variant.toml: task.path.start_at_target: got 1 (an integer), expected true or false");
  EXPECT_EQ(parseError(paperWith("semi_axes = [0.75, 0.25, 0.35]", "semi_axes = [0.75, 0.25]")),
            "variant.toml: surface.semi_axes: got [0.75, 0.25] (2 entries), expected an array of 3 numbers");
  EXPECT_EQ(parseError(paperWith("center = [-0.3, -0.4, 0.1]", "center = [-0.3, \"x\", 0.1]")),
            "variant.toml: obstacles[0].center[1]: got 'x' (a string), expected a number");
  EXPECT_EQ(parseError(paperWith("nav_form = \"rk\"", "nav_form = \"RK\"")),
            "variant.toml: controller.nav_form: got 'RK', expected one of \"rk\", \"paper\"");
  EXPECT_EQ(parseError(paperWith("nav_form = \"rk\"", "nav_form = \"rk\"\nfield_rate = \"centered\"")),
            "variant.toml: controller.field_rate: got 'centered', expected one of \"forward\", \"central\"");
  EXPECT_EQ(parseError(paperWith("name = \"paper\"", "name = \"paper\"\nsimulation = 3")),
            "variant.toml: simulation: got 3 (an integer), expected a table");
  const std::string bad_toml = parseError(paperWith("[plant]", "[plant"));
  EXPECT_NE(bad_toml.find("variant.toml: (toml): not valid TOML: "), std::string::npos) << bad_toml;
}

TEST(ScenarioReader, OutOfRangeValueIsNamedWithTheValue) {
  std::string field;
  EXPECT_EQ(parseError(paperWith("semi_axes = [0.75, 0.25, 0.35]", "semi_axes = [0.75, -0.25, 0.35]"), &field),
            "variant.toml: surface.semi_axes[1]: got -0.25, expected a number > 0");
  EXPECT_EQ(field, "surface.semi_axes[1]");
  // The bug formatNumber fixes: std::to_string(-1e-9) is "-0.000000".
  EXPECT_EQ(parseError(paperWith("period = 0.0025", "period = -1e-9")),
            "variant.toml: plant.period: got -1e-09, expected a number > 0");
  EXPECT_EQ(parseError(paperWith("alpha = 0.5", "alpha = 1.5")),
            "variant.toml: task.path.alpha: got 1.5, expected a number in (0, 1]");
  EXPECT_EQ(parseError(paperWith("lead_in = 0.3", "lead_in = 1.5")),
            "variant.toml: task.path.lead_in: got 1.5, expected a number in (0, 1]");
  EXPECT_EQ(parseError(paperWith("lead_in = 0.3", "lead_in = -0.5")),
            "variant.toml: task.path.lead_in: got -0.5, expected a number > 0");
  // tests/python/test_scenario.py::test_value_ranges checks the same message.
  EXPECT_EQ(parseError(paperWith("time_scaling = \"rate_aware\"", "time_scaling = \"fast\"")),
            "variant.toml: task.path.time_scaling: got 'fast', expected one of \"uniform\", \"rate_aware\"");
  EXPECT_EQ(parseScenario(paperWith("time_scaling = \"rate_aware\"", "time_scaling = \"uniform\""), "v.toml")
                .task.path.time_scaling,
            "uniform");
  EXPECT_EQ(parseError(paperWith("substeps = 1 ", "substeps = 0")),
            "variant.toml: plant.substeps: got 0, expected an integer >= 1");
  EXPECT_EQ(parseError(paperWith("seed = 0", "seed = 4294967296")),
            "variant.toml: sensor.seed: got 4294967296, expected an integer in [0, 2^32)");
  EXPECT_EQ(parseError(paperWith("damping = 2.0", "damping = nan")),
            "variant.toml: surface.damping: got nan, expected a finite number (no NaN or infinity)");
  EXPECT_EQ(parseError(paperWith("[controller]", "[controller]\nworkspace_margin = 1.0")),
            "variant.toml: controller.workspace_margin: got 1.0, expected a number > 1");
  EXPECT_EQ(parseError(paperWith("[plant]", "[faults.plant]\nmass_scale = 0\n[plant]")),
            "variant.toml: faults.plant.mass_scale: got 0, expected a number > 0");
}

TEST(ScenarioReader, UnknownKeyIsNamedWithTheAllowedKeys) {
  std::string field;
  EXPECT_EQ(parseError(paperWith("friction = 0.0", "friction = 0.0\ncolour = \"red\""), &field),
            "variant.toml: surface.colour: unknown key; allowed keys in [surface]: type, center, semi_axes, "
            "rotation_rpy, stiffness, damping, friction");
  EXPECT_EQ(field, "surface.colour");
  // A key of another surface type is unknown for this one.
  EXPECT_NE(parseError(paperWith("friction = 0.0", "half_length = 1.0")).find("surface.half_length: unknown key"),
            std::string::npos);
  EXPECT_NE(parseError(paperWith("radius = 0.12", "radius = 0.12\nheight = 1")).find("regions[0].height: unknown key"),
            std::string::npos);
  EXPECT_NE(parseError(paperWith("alpha = 0.5", "alpha = 0.5\nspeed = 1")).find("task.path.speed: unknown key"),
            std::string::npos);
  EXPECT_NE(parseError(paperWith("[plant]", "[faults.push]\nlnk = \"x\"\n[plant]")).find("faults.push.lnk: unknown key"),
            std::string::npos);
}

TEST(ScenarioReader, ConsistencyAndExclusiveFields) {
  EXPECT_NE(parseError(paperWith("type = \"ode\"", "type = \"kinematic\"")).find("controller.type: got \"dynamic\" "
                                                                                 "with plant.type = \"kinematic\""),
            std::string::npos);
  EXPECT_NE(parseError(paperWith("lead_in = 0.3", "lead_in = 0.3\nstart_at_target = true"))
                .find("task.path.center_s1s2: given together with start_at_target = true"),
            std::string::npos);
  EXPECT_NE(parseError(paperWith("[task]\n", "[task]\nstart_joints = [0, 0, 0, 0, 0, 0, 0]\n"))
                .find("task.start_joints: given together with task.start_tool_position"),
            std::string::npos);
}

TEST(ScenarioReader, ForceAdaptationKeyNeedsTheDynamicController) {
  EXPECT_FALSE(paperScenarioSpec().controller.force_adaptation);
  EXPECT_FALSE(buildControllerParams(paperScenarioSpec()).force_adaptation.enabled);
  const ScenarioSpec on =
      parseScenario(paperWith("cross_term = \"standard\"", "cross_term = \"standard\"\nforce_adaptation = true"),
                    "variant.toml");
  const ForceAdaptationParams p = buildControllerParams(on).force_adaptation;
  EXPECT_TRUE(p.enabled);
  EXPECT_EQ(p.desired_force, on.task.desired_force);
  EXPECT_EQ(p.stiffness, on.surface.stiffness);
  std::string text = paperWith("type = \"dynamic\"", "type = \"kinematic\"\nforce_adaptation = true");
  text.replace(text.find("type = \"ode\""), 12, "type = \"kinematic\"");
  std::string field;
  EXPECT_NE(parseError(text, &field).find("controller.force_adaptation: got true with controller.type = "
                                          "\"kinematic\", expected controller.type = \"dynamic\" (the loop reads "
                                          "the force sensor)"),
            std::string::npos)
      << parseError(text);
  EXPECT_EQ(field, "controller.force_adaptation");
}

TEST(ScenarioReader, FilesAndNames) {
  EXPECT_EQ(readScenario("paper").source, paperScenarioSpec().source);
  EXPECT_EQ(parseError(paperText()), "");
  EXPECT_EQ(parseScenario(paperWith("name = \"paper\"", "")).name, "scenario");
  try {
    readScenario("no_such_scenario");
    FAIL() << "expected a ScenarioError";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.field(), "(file)");
    EXPECT_NE(std::string(e.what()).find("no scenario named 'no_such_scenario'"), std::string::npos);
  }
  EXPECT_THROW(readScenarioFile("/nonexistent/x.toml"), ScenarioError);
  // A relative URDF path resolves against the scenario file's directory.
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "surfctl_test_scenario_reader";
  std::filesystem::create_directories(dir / "robots");
  std::filesystem::copy_file(test::dataPath("pa10.urdf"), dir / "robots" / "arm.urdf",
                             std::filesystem::copy_options::overwrite_existing);
  {
    std::ofstream(dir / "task.toml") << paperWith("urdf = \"pa10\"", "urdf = \"robots/arm.urdf\"");
  }
  const ScenarioSpec s = readScenarioFile((dir / "task.toml").string());
  EXPECT_EQ(s.name, "paper");
  EXPECT_EQ(std::filesystem::path(s.robot.urdf), std::filesystem::weakly_canonical(dir / "robots" / "arm.urdf"));
  EXPECT_EQ(buildRobotModel(s).dof(), 7);
  std::filesystem::remove_all(dir);
}

/// paper.toml with its [surface] table replaced by `table` (the lines after the header).
std::string paperWithSurface(const std::string& table) {
  std::string text = paperText();
  const std::size_t begin = text.find("[surface]"), end = text.find("[[obstacles]]");
  text.replace(begin, end - begin, "[surface]\n" + table + "\n");
  return text;
}

TEST(ScenarioReader, OtherSurfaceTypesAndPaths) {
  const ScenarioSpec sphere = parseScenario(paperWithSurface("type = \"sphere\"\nradius = 0.3\nstiffness = 100"));
  EXPECT_EQ(sphere.surface.radius, 0.3);
  EXPECT_EQ(buildSurface(sphere)->typeName(), "Sphere");
  const ScenarioSpec plane = parseScenario(paperWithSurface(
      "type = \"plane\"\nposition = [0, 0, 0.1]\nrpy = [0, 0, 0.5]\nhalf_extents = [0.5, 0.4]\nstiffness = 50"));
  EXPECT_EQ(plane.surface.half_extents, Eigen::Vector2d(0.5, 0.4));
  EXPECT_EQ(plane.epsD(), 2.0 / 50.0);
  const std::shared_ptr<const Surface> p = buildSurface(plane);
  EXPECT_EQ(p->typeName(), "Plane");
  EXPECT_NEAR(p->signedDistance(Eigen::Vector3d(0.0, 0.0, 0.3)), 0.2, 1e-12);
  EXPECT_EQ(p->solidHalfThickness(), 0.1);  // the 0.2 m slab by default
  // The slab's thickness: 0.4 m, so a point 0.15 m below the patch is still nearest its top face.
  const ScenarioSpec thick = parseScenario(paperWithSurface(
      "type = \"plane\"\nposition = [0, 0, 0.1]\nhalf_extents = [0.5, 0.4]\nthickness = 0.4\nstiffness = 50"));
  EXPECT_EQ(thick.surface.thickness, 0.4);
  EXPECT_EQ(buildSurface(thick)->solidHalfThickness(), 0.2);
  EXPECT_NE(parseError(paperWithSurface("type = \"plane\"\nhalf_extents = [0.5, 0.4]\nthickness = -1\nstiffness = 50"))
                .find("surface.thickness"),
            std::string::npos);
  EXPECT_EQ(parseError(paperWithSurface("type = \"cylinder\"\nradius = 0.3\nstiffness = 100")),
            "variant.toml: surface.half_length: missing required field");

  const std::string raster = paperWith("type = \"ellipse\"", "type = \"raster\"\nwidth_s1 = 0.2\nheight_s2 = 0.1\npasses = 3");
  // The unknown key reported is the first in the file, as in Python.
  EXPECT_NE(parseError(raster).find("task.path.center_s1s2: unknown key"), std::string::npos) << parseError(raster);
  std::string ok = raster;
  for (const char* line : {"center_s1s2 = [-1.35, 0.3]", "start_angle = 5.32", "radii_s1s2 = [0.4, 0.15]"}) {
    ok.erase(ok.find(line), std::string(line).size());
  }
  ok.replace(ok.find("lead_in = 0.3"), std::string("lead_in = 0.3").size(), "lead_in = 0.3\nstart_at_target = true");
  const ScenarioSpec r = parseScenario(ok);
  EXPECT_EQ(r.task.path.type, "raster");
  EXPECT_EQ(*r.task.path.passes, 3);
  const std::shared_ptr<const SurfacePath> path = buildSurfacePath(r, Eigen::Vector2d(0.1, 0.2));
  EXPECT_EQ((path->params(0.0) - Eigen::Vector2d(0.1, 0.2)).norm(), 0.0);  // start_at_target: the corner
}

TEST(ScenarioBuilder, OptionsFollowTheSpec) {
  ScenarioSpec s = paperScenarioSpec();
  const RobotModel model = buildRobotModel(s);
  s.plant.type = "kinematic";
  s.controller.type = "kinematic";
  s.simulation.max_duration = 1.0;
  s.simulation.log_every = 4;
  s.faults.push.link = model.links().back().name;
  s.controller.k1 = 7.0;
  s.controller.nav_form = "paper";
  const SimulationOptions o = buildSimulationOptions(s, model);
  EXPECT_EQ(o.plant, PlantKind::Kinematic);
  EXPECT_EQ(o.controller, ControllerKind::Kinematic);
  EXPECT_EQ(o.max_steps, 400);  // 1 s of 2.5 ms periods, not 401 from rounding
  EXPECT_EQ(o.log_every, 4);
  EXPECT_EQ(o.ode.stiffness, s.surface.stiffness);
  EXPECT_EQ(o.ode.damping, s.surface.damping);
  EXPECT_EQ(o.faults.push.link, static_cast<int>(model.links().size()) - 1);
  const DynamicControllerParams p = buildControllerParams(s);
  EXPECT_EQ(p.kinematic.k1, 7.0);
  EXPECT_EQ(p.kinematic.navigation.form, NavigationForm::Paper);
  EXPECT_EQ(p.pi2, DynamicControllerParams().pi2);  // absent: the C++ default
  EXPECT_EQ(p.period, s.plant.period);
}

TEST(ScenarioReader, DataDirectoryFromTheEnvironment) {
  // $SURFCTL_DATA_DIR comes first when it holds pa10.urdf (a relocated install), and a
  // packaged name resolves there; without pa10.urdf it is skipped.
  const std::string packaged = dataDirectory();
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "surfctl_test_data_dir";
  std::filesystem::create_directories(dir);
  ::setenv("SURFCTL_DATA_DIR", dir.c_str(), 1);
  EXPECT_EQ(dataDirectory(), packaged);
  std::filesystem::copy_file(test::dataPath("pa10.urdf"), dir / "pa10.urdf",
                             std::filesystem::copy_options::overwrite_existing);
  std::ofstream(dir / "mine.toml") << paperWith("name = \"paper\"", "name = \"mine\"");
  EXPECT_EQ(dataDirectory(), dir.string());
  const ScenarioSpec mine = readScenario("mine");
  EXPECT_EQ(mine.name, "mine");
  EXPECT_EQ(buildRobotModel(mine).dof(), 7);  // "pa10" = the copy in $SURFCTL_DATA_DIR
  ::unsetenv("SURFCTL_DATA_DIR");
  std::filesystem::remove_all(dir);
  EXPECT_EQ(dataDirectory(), packaged);
}

TEST(ScenarioBuilder, ErrorsNameTheField) {
  const ScenarioSpec paper = paperScenarioSpec();
  ScenarioSpec s = paper;
  // Choices changed in code, past the reader (tests/python/test_bounds.py has the twin).
  s.controller.field_rate = "bogus";
  EXPECT_NE(buildError(s).find("controller.field_rate: got 'bogus', expected one of \"forward\", \"central\""),
            std::string::npos)
      << buildError(s);
  s = paper;
  s.plant.gyroscopic = "bogus";
  EXPECT_NE(buildError(s).find("plant.gyroscopic: got 'bogus', expected one of \"midpoint\", \"ode_implicit\""),
            std::string::npos)
      << buildError(s);
  s = paper;
  s.faults.push.link = "no_link";
  EXPECT_NE(buildError(s).find("faults.push.link: got \"no_link\", expected \"tool\" or a link of the chain: "),
            std::string::npos)
      << buildError(s);
  s = paper;
  s.robot.tool_link = "no_link";
  EXPECT_NE(buildError(s).find("paper.toml: robot.tool_link: "), std::string::npos) << buildError(s);
  s = paper;
  s.robot.urdf = "/nonexistent/robot.urdf";
  EXPECT_NE(buildError(s).find("robot.urdf: got '/nonexistent/robot.urdf': URDF file"), std::string::npos) << buildError(s);
  s = paper;
  s.task.target = Eigen::Vector3d(2.0, 0.0, 0.0);
  EXPECT_NE(buildError(s).find("task.target: got (2.0, 0.0, 0.0), which is "), std::string::npos) << buildError(s);
  s = paper;
  s.task.start_tool_position.reset();
  s.task.start_joints = Eigen::VectorXd::Zero(6);
  EXPECT_NE(buildError(s).find("task.start_joints: got 6 entries, expected 7"), std::string::npos) << buildError(s);
  s.task.start_joints = Eigen::VectorXd::Zero(7);
  (*s.task.start_joints)[1] = 2.0;
  EXPECT_NE(buildError(s).find("task.start_joints[1]: got 2.0, expected a value inside the joint limits [-1.6, 1.6]"),
            std::string::npos)
      << buildError(s);
  s = paper;
  s.robot.velocity_limits = Eigen::VectorXd::Ones(3);
  EXPECT_NE(buildError(s).find("robot.velocity_limits: got 3 entries, expected 7"), std::string::npos);
  s = paper;
  s.plant.type = "kinematic";  // a spec changed in code is checked again
  EXPECT_NE(buildError(s).find("controller.type: got \"dynamic\" with plant.type = \"kinematic\""),
            std::string::npos);
  s = paper;
  s.controller.nav_form = "RK";
  EXPECT_NE(buildError(s).find("controller.nav_form: got 'RK', expected one of \"rk\", \"paper\""), std::string::npos);
  s.controller.nav_form = "rk";
  s.controller.field_rate = "backward";
  EXPECT_NE(buildError(s).find("controller.field_rate: got 'backward', expected one of \"forward\", \"central\""),
            std::string::npos);
  s = paper;
  s.task.path.radii_s1s2.reset();
  EXPECT_NE(buildError(s).find("task.path: an ellipse needs radii_s1s2"), std::string::npos);
  s = paper;
  s.task.delta = 0.5;  // wider than the belt zone the curvature allows
  EXPECT_NE(buildError(s).find("task.delta: got 0.5 (with eps_d = F_d/K_e = 0.02 m, rho_m = "), std::string::npos)
      << buildError(s);
  s = paper;
  s.task.approach_timeout = 1e6;
  EXPECT_NE(buildError(s).find("task.approach_timeout: got 1000000.0 s: the whole task would need 400002000 control steps"),
            std::string::npos)
      << buildError(s);
}

TEST(ScenarioReader, BoundsOnEveryNumber) {
  // The same keys and messages as read_scenario.py (tests/python/test_bounds.py).
  EXPECT_EQ(parseError(paperWith("substeps = 1 ", "substeps = 100000000")),
            "variant.toml: plant.substeps: got 100000000, expected an integer in [1, 1000]");
  EXPECT_EQ(parseError(paperWith("substeps = 1 ", "substeps = 5\nquick_step_iterations = 5000")),
            "variant.toml: plant.quick_step_iterations: got 5000, expected an integer in [1, 1000]");
  EXPECT_EQ(parseError(paperWith("period = 0.0025", "period = 1.0")),
            "variant.toml: plant.period: got 1.0, expected a number in [0.0001, 0.1]");
  EXPECT_EQ(parseError(paperWith("period = 0.0025", "period = 1e-5")),
            "variant.toml: plant.period: got 1e-05, expected a number in [0.0001, 0.1]");
  EXPECT_EQ(parseError(paperWith("period = 0.0025", "period = 0.0025\ngyroscopic = \"explicit\"")),
            "variant.toml: plant.gyroscopic: got 'explicit', expected one of \"midpoint\", \"ode_implicit\"");
  EXPECT_EQ(parseError(paperWith("[controller]", "[controller]\nk1 = 5000.0")),
            "variant.toml: controller.k1: got 5000.0, expected a number in (0, 1000]");
  EXPECT_EQ(parseError(paperWith("[controller]", "[controller]\npi2 = 2000.0")),
            "variant.toml: controller.pi2: got 2000.0, expected a number in (0, 1000]");
  EXPECT_EQ(parseError(paperWith("[controller]", "[controller]\nkappa = 50.0")),
            "variant.toml: controller.kappa: got 50.0, expected a number in (0, 20]");
  EXPECT_EQ(parseError(paperWith("stiffness = 100.0", "stiffness = 1e12")),
            "variant.toml: surface.stiffness: got 1000000000000.0, expected a number in (0, 1e9] N/m");
  // At the bounds, accepted.
  EXPECT_NO_THROW(parseScenario(paperWith("substeps = 1 ", "substeps = 1000"), "variant.toml"));
  EXPECT_NO_THROW(parseScenario(paperWith("[controller]", "[controller]\nkappa = 20.0\nk1 = 1000.0"), "variant.toml"));
}

TEST(ScenarioBuilder, RefusesAContactTheSubStepCannotResolve) {
  // ω = sqrt(K_e / m_eff) against h = period / substeps (docs/plant.md): the paper's 100 N/m
  // gives ω·h ≈ 0.012 with its one sub-step of 2.5 ms; 1e8 N/m is far above 0.5 and refused by name.
  ScenarioSpec s = paperScenarioSpec();
  s.surface.stiffness = 1e8;
  s.task.path.type = "none";  // the check comes before the lifting; skip it either way
  const std::string e = buildError(s);
  EXPECT_NE(e.find("surface.stiffness: got 1"), std::string::npos) << e;
  EXPECT_NE(e.find("expected omega*h <= 0.5"), std::string::npos) << e;
  // A stiff but resolvable contact is accepted (1e5 N/m: ω·h ≈ 0.37 with the paper's sub-step).
  s.surface.stiffness = 1e5;
  EXPECT_NO_THROW(buildScenario(s));
}

}  // namespace
}  // namespace surfctl
