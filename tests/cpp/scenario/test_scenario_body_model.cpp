// The body model of a scenario (docs/geometry.md, "The body model"): URDF collision
// geometry that cannot be used is refused by link and file unless
// robot.allow_missing_collision; [[robot.body_spheres]] replaces the covering of the links
// it names and completes a mesh robot; continuous joints are refused naming
// robot.position_limits. Robot variants are the shipped PA10 URDF with its text edited.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "surfctl/geometry/body_sphere_covering.hpp"
#include "surfctl/scenario/paper_scenario.hpp"
#include "test_support.hpp"

namespace surfctl {
namespace {

using test::buildError;

std::string pa10Text() {
  std::ifstream in(test::dataPath("pa10.urdf"));
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

const char* const kMesh = "<geometry><mesh filename=\"package://surfctl_no_such_package/y.stl\"/></geometry>";

/// Writes `text` to a file in the temporary directory and returns its path.
std::string writeUrdf(const std::string& name, const std::string& text) {
  const std::filesystem::path p = std::filesystem::temp_directory_path() / ("surfctl_" + name + ".urdf");
  std::ofstream(p) << text;
  return p.string();
}

/// Every collision primitive of the PA10 replaced by a mesh (the visuals keep theirs).
std::string meshOnlyPa10() {
  std::string text = pa10Text();
  for (std::size_t at = text.find("<collision"); at != std::string::npos; at = text.find("<collision", at + 1)) {
    const std::size_t g = text.find("<geometry>", at);
    const std::size_t e = text.find("</geometry>", g) + std::string("</geometry>").size();
    text.replace(g, e - g, kMesh);
  }
  return text;
}

/// The first collision primitive of link4 replaced by a mesh: a partially covered link.
std::string partlyMeshedPa10() {
  std::string text = pa10Text();
  const std::size_t at = text.find("<collision name=\"link4_elbow\">");
  const std::size_t g = text.find("<geometry>", at);
  const std::size_t e = text.find("</geometry>", g) + std::string("</geometry>").size();
  text.replace(g, e - g, kMesh);
  return text;
}

TEST(BodyModel, ThePa10IsCompleteAndItsOvershootFollowsTheFormula) {
  const ScenarioSpec paper = paperScenarioSpec();
  const BuiltScenario s = buildScenario(paper);
  EXPECT_TRUE(s.body.complete());
  ASSERT_EQ(s.body.links.size(), s.model.links().size());
  // The same spheres as before the body model existed (the paper log must not change).
  const BodySphereSet cover = bodySpheresFromCollisionGeometry(s.model, paper.robot.body_sphere_spacing);
  ASSERT_EQ(s.scene.body_spheres.size(), cover.spheres.size());
  for (std::size_t i = 0; i < cover.spheres.size(); ++i) {
    EXPECT_EQ(s.scene.body_spheres[i].center, cover.spheres[i].center);
    EXPECT_EQ(s.scene.body_spheres[i].radius, cover.spheres[i].radius);
  }
  for (const LinkBodyModel& l : s.body.links) {
    if (l.link == "tool_link") {
      EXPECT_EQ(l.source, "none");  // a massless frame: no geometry, not a hole
      EXPECT_FALSE(l.missing);
    } else {
      EXPECT_EQ(l.source, "collision") << l.link;
      EXPECT_GT(l.spheres, 0) << l.link;
    }
  }
  // link4's elbow cylinder (r 0.05, L 0.1: two spheres at ratio 1, s = 0.05, R = sqrt(0.05² + 0.025²)):
  // overshoot R − min(r, s/2); the link's overshoot is the largest of its primitives'.
  const auto& link4 = s.body.links[static_cast<std::size_t>(s.model.linkIndex("link4"))];
  EXPECT_GE(link4.overshoot, std::sqrt(0.0025 + 0.025 * 0.025) - 0.025 - 1e-12);
}

TEST(BodyModel, OvershootIsTheFarthestReachBeyondThePrimitive) {
  // Brute force over each sphere's surface: the largest distance to a box.
  const double a = 0.04, b = 0.1, c = 0.3;  // box edges; longest along z
  std::string text = pa10Text();
  const std::size_t at = text.find("<collision name=\"link4_elbow\">");
  const std::size_t g = text.find("<geometry>", at);
  const std::size_t e = text.find("</geometry>", g) + std::string("</geometry>").size();
  std::ostringstream box;
  box << "<geometry><box size=\"" << a << " " << b << " " << c << "\"/></geometry>";
  text.replace(g, e - g, box.str());
  // Only link4's first primitive matters: measure it on a chain whose other shapes are gone.
  const RobotModel model = RobotModel::fromUrdfFile(writeUrdf("box", text), "base_link", "tool_link");
  const BodyModel body = bodyModel(model, 1.0);
  const int link4 = model.linkIndex("link4");
  const Eigen::Isometry3d T = model.links()[static_cast<std::size_t>(link4)].collisions[0].link_T_shape;
  double worst = 0.0;
  for (const BodySphere& s : body.spheres) {
    if (s.link != link4 || s.name.rfind("link4/0/", 0) != 0) continue;
    for (int i = 0; i < 40; ++i) {
      for (int j = 0; j < 80; ++j) {
        const double th = M_PI * (i + 0.5) / 40, ph = 2 * M_PI * j / 80;
        const Eigen::Vector3d p = T.inverse() * (s.center + s.radius * Eigen::Vector3d(std::sin(th) * std::cos(ph),
                                                                                         std::sin(th) * std::sin(ph),
                                                                                         std::cos(th)));
        const Eigen::Vector3d half(a / 2, b / 2, c / 2);
        worst = std::max(worst, (p.cwiseAbs() - half).cwiseMax(0.0).norm());
      }
    }
  }
  // The box's own overshoot by the formula (the link's is the largest over its primitives):
  // n = ceil(c / r_section) spheres at spacing c/n, R = sqrt(r_section² + (s/2)²).
  const double section = 0.5 * std::sqrt(a * a + b * b);
  const int n = static_cast<int>(std::ceil(c / section - 1e-12));
  const double sp = c / n, R = std::sqrt(section * section + 0.25 * sp * sp);
  const double reported = R - std::min({a / 2, b / 2, sp / 2});
  EXPECT_NEAR(worst, reported, 2e-3);
  EXPECT_GE(body.links[static_cast<std::size_t>(link4)].overshoot, reported - 1e-12);
}

TEST(BodyModel, MeshRobotIsRefusedNamingLinkAndFile) {
  ScenarioSpec s = paperScenarioSpec();
  s.robot.urdf = writeUrdf("mesh_only", meshOnlyPa10());
  const std::string err = buildError(s);
  EXPECT_NE(err.find("robot: the body model has holes: link 'base_link' (" + s.robot.urdf +
                     "): cannot use mesh 'package://surfctl_no_such_package/y.stl'"),
            std::string::npos)
      << err;
  EXPECT_NE(err.find("link 'link4' (" + s.robot.urdf + "): cannot use 7 x mesh 'package://surfctl_no_such_package/y.stl'"), std::string::npos)
      << err;  // seven primitives, one entry
  EXPECT_NE(err.find("link 'link7'"), std::string::npos) << err;
  EXPECT_NE(err.find("cannot use 7 x mesh 'package://surfctl_no_such_package/y.stl': unknown package 'surfctl_no_such_package' in 'package://surfctl_no_such_package/y.stl' (searched "
                     "robot.package_paths, ROS_PACKAGE_PATH and the folders above the URDF); link 'link5'"),
            std::string::npos)
      << err;
  EXPECT_NE(err.find("robot.allow_missing_collision = true"), std::string::npos) << err;
  // Allowed: it builds, with no spheres at all, and says so.
  s.robot.allow_missing_collision = true;
  const BuiltScenario b = buildScenario(s);
  EXPECT_FALSE(b.body.complete());
  EXPECT_TRUE(b.scene.body_spheres.empty());
}

TEST(BodyModel, PartlyMeshedLinkIsAHole) {
  ScenarioSpec s = paperScenarioSpec();
  s.robot.urdf = writeUrdf("partly_meshed", partlyMeshedPa10());
  const std::string err = buildError(s);
  EXPECT_NE(err.find("link 'link4' (" + s.robot.urdf + "): only part of its collision geometry can be used; "
                     "cannot use mesh 'package://surfctl_no_such_package/y.stl'"),
            std::string::npos)
      << err;
  EXPECT_EQ(err.find("link 'link3'"), std::string::npos) << err;  // only the meshed link is named
}

TEST(BodyModel, ExplicitSpheresCompleteAMeshRobot) {
  const ScenarioSpec paper = paperScenarioSpec();
  const BuiltScenario reference = buildScenario(paper);
  ScenarioSpec s = paper;
  s.robot.urdf = writeUrdf("mesh_given", meshOnlyPa10());
  for (const BodySphere& b : reference.scene.body_spheres) {
    s.robot.body_spheres.push_back({reference.model.links()[static_cast<std::size_t>(b.link)].name, b.center, b.radius});
  }
  const BuiltScenario built = buildScenario(s);
  EXPECT_TRUE(built.body.complete());
  ASSERT_EQ(built.scene.body_spheres.size(), reference.scene.body_spheres.size());
  for (std::size_t i = 0; i < built.scene.body_spheres.size(); ++i) {
    EXPECT_EQ(built.scene.body_spheres[i].link, reference.scene.body_spheres[i].link);
    EXPECT_EQ(built.scene.body_spheres[i].center, reference.scene.body_spheres[i].center);
  }
  EXPECT_EQ(built.body.links[1].source, "explicit");
  EXPECT_TRUE(std::isnan(built.body.links[1].overshoot));
  // A link not on the chain is named by its field.
  s.robot.body_spheres[0].link = "no_link";
  EXPECT_NE(buildError(s).find("robot.body_spheres[0].link: got \"no_link\", expected a link of the chain (base_link, "),
            std::string::npos)
      << buildError(s);
}

TEST(BodyModel, ReaderChecksTheSpheres) {
  const std::string base = [] {
    std::ifstream in(test::dataPath("paper.toml"));
    std::ostringstream t;
    t << in.rdbuf();
    return t.str();
  }();
  const auto with = [&](const std::string& robot_lines) {
    std::string text = base;
    text.replace(text.find("[robot]\n"), 8, "[robot]\n" + robot_lines + "\n");
    return text;
  };
  const auto error = [&](const std::string& lines, std::string* field) -> std::string {
    try {
      parseScenario(with(lines), "variant.toml");
    } catch (const ScenarioError& e) {
      *field = e.field();
      return e.what();
    }
    return "";
  };
  const ScenarioSpec ok = parseScenario(
      with("allow_missing_collision = true\nbody_spheres = [{link = \"link4\", center = [0, 0, 0.1], radius = 0.06}]"),
      "variant.toml");
  EXPECT_TRUE(ok.robot.allow_missing_collision);
  ASSERT_EQ(ok.robot.body_spheres.size(), 1u);
  EXPECT_EQ(ok.robot.body_spheres[0].link, "link4");
  EXPECT_EQ(ok.robot.body_spheres[0].center, Eigen::Vector3d(0, 0, 0.1));
  EXPECT_EQ(ok.robot.body_spheres[0].radius, 0.06);
  EXPECT_FALSE(paperScenarioSpec().robot.allow_missing_collision);
  std::string field;
  EXPECT_NE(error("body_spheres = [{link = \"link4\", center = [0, 0, 0.1], radius = -1}]", &field)
                .find("robot.body_spheres[0].radius: got -1"),
            std::string::npos);
  EXPECT_EQ(field, "robot.body_spheres[0].radius");
  error("body_spheres = [{link = \"link4\", center = [0, 0], radius = 0.1}]", &field);
  EXPECT_EQ(field, "robot.body_spheres[0].center");
  error("body_spheres = [{link = \"link4\", center = [0, 0, nan], radius = 0.1}]", &field);
  EXPECT_EQ(field, "robot.body_spheres[0].center[2]");
  error("body_spheres = [{center = [0, 0, 0], radius = 0.1}]", &field);
  EXPECT_EQ(field, "robot.body_spheres[0].link");
  error("body_spheres = [{link = \"link4\", center = [0, 0, 0], radius = 0.1, r = 1}]", &field);
  EXPECT_EQ(field, "robot.body_spheres[0].r");
  error("allow_missing_collision = 1", &field);
  EXPECT_EQ(field, "robot.allow_missing_collision");
}

TEST(BodyModel, ContinuousJointIsRefusedNamingThePositionLimits) {
  std::string text = pa10Text();
  const std::size_t at = text.find("<joint name=\"j7\" type=\"revolute\">");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, std::string("<joint name=\"j7\" type=\"revolute\">").size(), "<joint name=\"j7\" type=\"continuous\">");
  ScenarioSpec s = paperScenarioSpec();
  s.robot.urdf = writeUrdf("continuous", text);
  EXPECT_NE(buildError(s).find("robot.position_limits: joint 6 ('j7') is continuous and has no finite position "
                               "limits; the navigation function needs them. Set [robot.position_limits]"),
            std::string::npos)
      << buildError(s);
  // Finite limits from the scenario make it usable.
  const BuiltScenario paper = buildScenario(paperScenarioSpec());
  s.robot.position_lower = paper.model.positionLower();
  s.robot.position_upper = paper.model.positionUpper();
  EXPECT_EQ(buildError(s), "");
}

TEST(BodyModel, CollisionEventsNameTheLinks) {
  const BuiltScenario s = buildScenario(paperScenarioSpec());
  const std::unique_ptr<Simulation> sim = makeSimulation(s);
  const auto name = [&](int sphere) {
    return s.model.links()[static_cast<std::size_t>(s.scene.body_spheres[static_cast<std::size_t>(sphere)].link)].name;
  };
  const int last = static_cast<int>(s.scene.body_spheres.size()) - 1;
  SimEvent e;
  e.type = SimEventType::Collision;
  e.index = static_cast<int>(PlantEventType::LinkLinkCollision);
  e.body_sphere = 0;
  e.other = last;
  EXPECT_EQ(sim->collisionDescription(e), "link '" + name(0) + "' and link '" + name(last) + "'");
  EXPECT_EQ(name(0), "base_link");
  EXPECT_EQ(name(last), "link7");
  e.index = static_cast<int>(PlantEventType::TipObstacleCollision);
  e.body_sphere = -1;
  e.other = 1;
  EXPECT_EQ(sim->collisionDescription(e), "the tool tip and obstacle 1");
  e.index = static_cast<int>(PlantEventType::LinkSurfaceCollision);
  e.body_sphere = last;
  EXPECT_EQ(sim->collisionDescription(e), "link 'link7' and the surface");
  e.type = SimEventType::PhaseChange;
  EXPECT_EQ(sim->collisionDescription(e), "");
}

}  // namespace
}  // namespace surfctl
