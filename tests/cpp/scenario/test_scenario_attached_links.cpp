// Scenario keys of the body model's links off the chain and explicit spheres
// (docs/body-model.md): robot.passive_joint_positions read and refused by field, the same words
// as the Python reader (tests/python/test_body_model.py); explicit spheres that leave a link's
// collision geometry outside are a hole naming the link and the distance, and the PA10's own
// covering given as explicit spheres is not.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "surfctl/geometry/body_sphere_covering.hpp"
#include "surfctl/scenario/paper_scenario.hpp"
#include "test_support.hpp"

namespace surfctl {
namespace {

std::string paperToml() {
  std::ifstream in(test::dataPath("paper.toml"));
  std::ostringstream t;
  t << in.rdbuf();
  return t.str();
}

ScenarioSpec withRobotLines(const std::string& lines) {
  std::string text = paperToml();
  text.replace(text.find("[robot]\n"), 8, "[robot]\n" + lines + "\n");
  return parseScenario(text, "variant.toml");
}

std::string readError(const std::string& lines, std::string* field) {
  try {
    withRobotLines(lines);
  } catch (const ScenarioError& e) {
    *field = e.field();
    return e.what();
  }
  return "";
}

TEST(ScenarioAttachedLinks, PassiveJointPositionsAreReadInNameOrderAndCheckedByField) {
  const ScenarioSpec ok = withRobotLines("passive_joint_positions = { b = 0.5, a = 2 }");
  ASSERT_EQ(ok.robot.passive_joint_positions.size(), 2u);
  EXPECT_EQ(ok.robot.passive_joint_positions[0], std::make_pair(std::string("a"), 2.0));
  EXPECT_EQ(ok.robot.passive_joint_positions[1], std::make_pair(std::string("b"), 0.5));
  std::string field;
  EXPECT_NE(readError("passive_joint_positions = 3", &field)
                .find("robot.passive_joint_positions: got 3 (an integer), expected a table of joint name = position"),
            std::string::npos);
  EXPECT_EQ(field, "robot.passive_joint_positions");
  EXPECT_NE(readError("passive_joint_positions = { a = \"x\" }", &field).find("expected a number"), std::string::npos);
  EXPECT_EQ(field, "robot.passive_joint_positions.a");
  readError("passive_joint_positions = { a = nan }", &field);
  EXPECT_EQ(field, "robot.passive_joint_positions.a");
  // The PA10 has no joint off its chain.
  EXPECT_NE(test::buildError(withRobotLines("passive_joint_positions = { j1 = 0.1 }"))
                .find("robot.passive_joint_positions: joint 'j1' is not a passive joint of the model (passive "
                      "joints: none)"),
            std::string::npos)
      << test::buildError(withRobotLines("passive_joint_positions = { j1 = 0.1 }"));
}

const LinkBodyModel& entry(const BodyModel& body, const std::string& link) {
  for (const LinkBodyModel& l : body.links) {
    if (l.link == link) return l;
  }
  throw std::runtime_error("no link " + link);
}

TEST(ScenarioAttachedLinks, ExplicitSpheresLeavingGeometryOutsideAreAHole) {
  // One 6 cm sphere for link4, which is a 10 cm elbow cylinder and a 40 cm forearm.
  ScenarioSpec s = paperScenarioSpec();
  s.robot.body_spheres.push_back({"link4", Eigen::Vector3d(0.0, 0.0, 0.1), 0.06});
  const std::string err = test::buildError(s);
  EXPECT_NE(err.find("robot: the body model has holes: link 'link4' (pa10): its robot.body_spheres leave its "
                     "collision geometry up to "),
            std::string::npos)
      << err;
  EXPECT_NE(err.find(" mm outside them"), std::string::npos) << err;
  s.robot.allow_missing_collision = true;
  const BuiltScenario built = buildScenario(s);
  const LinkBodyModel& link4 = entry(built.body, "link4");
  EXPECT_TRUE(link4.missing);
  EXPECT_GT(link4.uncovered, 0.09);  // measured 98.1 mm
  EXPECT_LT(link4.uncovered, 0.11);
  EXPECT_TRUE(std::isnan(entry(built.body, "link3").uncovered));  // covered, not checked
}

TEST(ScenarioAttachedLinks, ThePa10sOwnCoveringGivenExplicitlyLeavesNothingOutside) {
  const BuiltScenario reference = buildScenario(paperScenarioSpec());
  ScenarioSpec s = paperScenarioSpec();
  for (const BodySphere& b : reference.scene.body_spheres) {
    s.robot.body_spheres.push_back({reference.model.links()[static_cast<std::size_t>(b.link)].name, b.center, b.radius});
  }
  const BuiltScenario built = buildScenario(s);
  EXPECT_TRUE(built.body.complete()) << built.body.missingDescription("pa10");
  for (const LinkBodyModel& l : built.body.links) {
    if (l.source != "explicit") continue;
    EXPECT_LE(l.uncovered, kUncoveredTolerance) << l.link;
  }
  EXPECT_EQ(entry(built.body, "link4").source, "explicit");
}

}  // namespace
}  // namespace surfctl
