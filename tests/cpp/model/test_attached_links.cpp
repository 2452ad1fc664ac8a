// Links off the chain (RobotModel::attachedLinks, docs/body-model.md): which chain link carries
// each, where (against the URDF's transforms composed here by hand), the passive joints'
// positions and their errors; and their place in the body model: covered in the carrier's
// frame (every sampled point of their real shapes inside the union), a link behind a floating
// joint a hole, explicit spheres that leave geometry outside a hole naming the distance.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "surfctl/geometry/body_sphere_covering.hpp"
#include "surfctl/model/robot_data.hpp"
#include "surfctl/model/robot_model.hpp"

namespace surfctl {
namespace {

constexpr double kHalfPi = 1.57079632679489661923;

// pedestal --fixed--> base --j1--> arm --j2--> tool --fixed--> hand --finger_a / finger_b (mimic)
// arm --floating--> cable; arm --sensor_mount (revolute, limits [0.5, 1])--> sensor.
const char* kUrdf = R"(<robot name="attached">
  <link name="pedestal"><collision><geometry><box size="0.2 0.2 0.1"/></geometry></collision></link>
  <joint name="mount" type="fixed"><parent link="pedestal"/><child link="base"/><origin xyz="0 0 0.05"/></joint>
  <link name="base"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="arm"/><origin xyz="0 0 0.1"/>
    <axis xyz="0 0 1"/><limit lower="-2" upper="2" velocity="1" effort="1"/></joint>
  <link name="arm"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0.25 0 0"/><geometry><box size="0.5 0.05 0.05"/></geometry></collision></link>
  <joint name="j2" type="revolute"><parent link="arm"/><child link="tool"/><origin xyz="0.5 0 0"/>
    <axis xyz="0 0 1"/><limit lower="-2" upper="2" velocity="1" effort="1"/></joint>
  <link name="tool"><inertial><mass value="0.5"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="hand_mount" type="fixed"><parent link="tool"/><child link="hand"/><origin xyz="0.05 0 0" rpy="0 1.5707963267948966 0"/></joint>
  <link name="hand"><collision><geometry><sphere radius="0.03"/></geometry></collision></link>
  <joint name="finger_a" type="prismatic"><parent link="hand"/><child link="finger_a"/><origin xyz="0 0.02 0.04"/>
    <axis xyz="0 1 0"/><limit lower="0" upper="0.04" velocity="1" effort="1"/></joint>
  <link name="finger_a"><collision><geometry><box size="0.01 0.01 0.04"/></geometry></collision></link>
  <joint name="finger_b" type="prismatic"><parent link="hand"/><child link="finger_b"/><origin xyz="0 -0.02 0.04"/>
    <axis xyz="0 -1 0"/><limit lower="0" upper="0.04" velocity="1" effort="1"/><mimic joint="finger_a"/></joint>
  <link name="finger_b"><collision><geometry><box size="0.01 0.01 0.04"/></geometry></collision></link>
  <joint name="loose" type="floating"><parent link="arm"/><child link="cable"/></joint>
  <link name="cable"><collision><geometry><sphere radius="0.01"/></geometry></collision></link>
  <joint name="sensor_mount" type="revolute"><parent link="arm"/><child link="sensor"/><origin xyz="0.2 0 0.05"/>
    <axis xyz="1 0 0"/><limit lower="0.5" upper="1" velocity="1" effort="1"/></joint>
  <link name="sensor"><collision><origin xyz="0 0 0.02"/><geometry><sphere radius="0.01"/></geometry></collision></link>
</robot>)";

RobotModel model() { return RobotModel::fromUrdfString(kUrdf, "base", "tool"); }

const AttachedLink& attached(const RobotModel& m, const std::string& name) {
  for (const AttachedLink& a : m.attachedLinks()) {
    if (a.name == name) return a;
  }
  throw std::runtime_error("no attached link " + name);
}

Eigen::Isometry3d translation(double x, double y, double z) {
  return Eigen::Isometry3d(Eigen::Translation3d(x, y, z));
}

// tool_T_finger_a at finger position s, from the URDF's numbers.
Eigen::Isometry3d toolToFingerA(double s) {
  return translation(0.05, 0, 0) * Eigen::AngleAxisd(kHalfPi, Eigen::Vector3d::UnitY()) * translation(0, 0.02 + s, 0.04);
}

TEST(AttachedLinks, EveryOtherLinkIsCarriedByTheNearestChainLinkAtItsPlace) {
  const RobotModel m = model();
  ASSERT_EQ(m.links().size(), 3u);
  EXPECT_EQ(m.attachedLinks().size(), 6u);  // pedestal, hand, finger_a, finger_b, cable, sensor
  const AttachedLink& pedestal = attached(m, "pedestal");
  EXPECT_EQ(pedestal.chain_link, 0);  // above the base: walked upwards, the joint origin inverted
  EXPECT_TRUE(pedestal.chain_T_link.isApprox(translation(0, 0, -0.05), 1e-12));
  EXPECT_EQ(attached(m, "hand").chain_link, 2);
  EXPECT_TRUE(attached(m, "hand").chain_T_link.isApprox(toolToFingerA(0) * translation(0, -0.02, -0.04), 1e-12));
  EXPECT_TRUE(attached(m, "finger_a").chain_T_link.isApprox(toolToFingerA(0.0), 1e-12));
  const AttachedLink& sensor = attached(m, "sensor");
  EXPECT_EQ(sensor.chain_link, 1);
  // Its default position is 0 clamped into [0.5, 1].
  const Eigen::Isometry3d expected = translation(0.2, 0, 0.05) * Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitX());
  EXPECT_TRUE(sensor.chain_T_link.isApprox(expected, 1e-12));
  EXPECT_FALSE(attached(m, "cable").unplaceable.empty());
  EXPECT_NE(attached(m, "cable").unplaceable.find("floating joint 'loose'"), std::string::npos);
  ASSERT_EQ(m.passiveJoints().size(), 3u);
  EXPECT_EQ(m.passiveJoints()[2].mimics, "finger_a");  // tree order: sensor_mount (on arm) first
}

TEST(AttachedLinks, PassivePositionsMoveTheLinksAndMimicsFollow) {
  RobotModel m = model();
  const auto before = m.revision();
  m.setPassiveJointPositions({{"finger_a", 0.03}});
  EXPECT_NE(m.revision(), before);
  EXPECT_TRUE(attached(m, "finger_a").chain_T_link.isApprox(toolToFingerA(0.03), 1e-12));
  const Eigen::Isometry3d finger_b = translation(0.05, 0, 0) * Eigen::AngleAxisd(kHalfPi, Eigen::Vector3d::UnitY()) *
                                     translation(0, -0.02 - 0.03, 0.04);
  EXPECT_TRUE(attached(m, "finger_b").chain_T_link.isApprox(finger_b, 1e-12));
  // Setting again starts from the defaults: finger_a back at 0.
  m.setPassiveJointPositions({{"sensor_mount", 1.0}});
  EXPECT_TRUE(attached(m, "finger_a").chain_T_link.isApprox(toolToFingerA(0.0), 1e-12));
}

void expectError(RobotModel& m, const std::string& joint, double value, const std::string& words) {
  try {
    m.setPassiveJointPositions({{joint, value}});
    FAIL() << "no error for " << joint;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

TEST(AttachedLinks, BadPassivePositionsAreNamedErrors) {
  RobotModel m = model();
  expectError(m, "j1", 0.1, "joint 'j1' is not a passive joint of the model (passive joints: sensor_mount, finger_a)");
  expectError(m, "finger_b", 0.01, "joint 'finger_b' mimics joint 'finger_a'; set 'finger_a' instead");
  expectError(m, "finger_a", 0.05, "joint 'finger_a' = 0.05, expected a finite value in [0.0, 0.04]");
  expectError(m, "finger_a", std::nan(""), "expected a finite value in [0.0, 0.04]");
}

// Points on a box's surface (corners and face centres), in the box's frame.
std::vector<Eigen::Vector3d> boxPoints(const Eigen::Vector3d& size) {
  std::vector<Eigen::Vector3d> p;
  for (int x = -1; x <= 1; ++x)
    for (int y = -1; y <= 1; ++y)
      for (int z = -1; z <= 1; ++z) p.push_back(0.5 * Eigen::Vector3d(x * size.x(), y * size.y(), z * size.z()));
  return p;
}

TEST(AttachedLinks, TheBodyModelCoversThemInTheCarriersFrame) {
  RobotModel m = model();
  m.setPassiveJointPositions({{"finger_a", 0.025}});
  const BodyModel body = bodyModel(m);
  RobotData data(m);
  const Eigen::VectorXd q = (Eigen::VectorXd(2) << 0.4, -0.7).finished();
  m.forwardKinematics(data, q);
  const auto inside = [&](const Eigen::Vector3d& x) {
    for (const BodySphere& b : body.spheres) {
      if ((m.pointPosition(data, b.link, b.center) - x).norm() <= b.radius + 1e-12) return true;
    }
    return false;
  };
  const Eigen::Isometry3d world_T_tool = m.linkPose(data, 2);
  for (const Eigen::Vector3d& p : boxPoints(Eigen::Vector3d(0.01, 0.01, 0.04))) {
    EXPECT_TRUE(inside(world_T_tool * toolToFingerA(0.025) * p)) << p.transpose();
  }
  // Far out along the finger's travel (where an open finger would be): not covered.
  EXPECT_FALSE(inside(world_T_tool * toolToFingerA(0.04 + 0.05) * Eigen::Vector3d::Zero()));
  const auto entry = [&](const std::string& name) {
    for (const LinkBodyModel& l : body.links) {
      if (l.link == name) return l;
    }
    throw std::runtime_error("no entry " + name);
  };
  EXPECT_EQ(entry("finger_a").attached_to, "tool");
  EXPECT_EQ(entry("finger_a").link_index, 2);
  ASSERT_EQ(entry("finger_b").passive_joints.size(), 1u);
  EXPECT_EQ(entry("finger_b").passive_joints[0].first, "finger_b");
  EXPECT_DOUBLE_EQ(entry("finger_b").passive_joints[0].second, 0.025);
  EXPECT_EQ(entry("pedestal").source, "collision");
  // The floating joint's link is a hole, named.
  EXPECT_TRUE(entry("cable").missing);
  EXPECT_FALSE(body.complete());
  EXPECT_NE(body.missingDescription("t.urdf").find("link 'cable' (t.urdf, carried by 'arm'): cannot use behind the "
                                                    "floating joint 'loose'"),
            std::string::npos)
      << body.missingDescription("t.urdf");
}

TEST(AttachedLinks, ExplicitSpheresAreCheckedAgainstTheGeometryTheyReplace) {
  const RobotModel m = model();
  // One sphere around the tool's origin: the hand (a 3 cm sphere 5 cm out) and the fingers
  // reach beyond a 6 cm ball; a 20 cm ball holds them all.
  const BodyModel tight = bodyModel(m, 1.0, {BodySphere{2, Eigen::Vector3d::Zero(), 0.06, "tool/given/0"}});
  const BodyModel wide = bodyModel(m, 1.0, {BodySphere{2, Eigen::Vector3d::Zero(), 0.2, "tool/given/0"}});
  const auto tool = [](const BodyModel& b) {
    for (const LinkBodyModel& l : b.links) {
      if (l.link == "tool") return l;
    }
    throw std::runtime_error("no tool");
  };
  // The hand sphere's far side is 8 cm out, the finger tips at hypot(0.05 + 0.06, 0.025) ≈ 11.3 cm.
  const double finger_tip = std::hypot(0.05 + 0.04 + 0.02, 0.02 + 0.005);
  EXPECT_NEAR(tool(tight).uncovered, finger_tip - 0.06, 2e-3);
  EXPECT_TRUE(tool(tight).missing);
  EXPECT_NE(tight.missingDescription("t.urdf").find("link 'tool' (t.urdf): its robot.body_spheres leave its collision "
                                                    "geometry up to 5"),
            std::string::npos)
      << tight.missingDescription("t.urdf");
  EXPECT_DOUBLE_EQ(tool(wide).uncovered, 0.0);
  EXPECT_FALSE(tool(wide).missing);
  // A link without explicit spheres is not checked.
  EXPECT_TRUE(std::isnan(wide.links[1].uncovered));
}

}  // namespace
}  // namespace surfctl
