// The masses of links off the chain in the dynamics (docs/body-model.md, "Links off the
// chain"): a hand and a finger carried by the tool link are lumped into its segment. The
// oracle is the same arm with the hand and the finger put on the chain as fixed segments (the
// finger joint frozen into its origin at the held position): the recursions themselves (KDL's
// for G, C q̇ and the inverse dynamics, the composite-rigid-body algorithm for M) then carry
// them, with none of the lumping code involved.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "surfctl/model/robot_data.hpp"
#include "surfctl/model/robot_model.hpp"
#include "test_support.hpp"

namespace surfctl {
namespace {

const std::string kArm = R"(<robot name="carried">
  <link name="base"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="arm"/><origin xyz="0 0 0.1"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" velocity="1" effort="1"/></joint>
  <link name="arm"><inertial><origin xyz="0.25 0 0"/><mass value="2"/>
    <inertia ixx="0.002" iyy="0.04" izz="0.04" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="j2" type="revolute"><parent link="arm"/><child link="tool"/><origin xyz="0.5 0 0" rpy="1.2 0 0"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" velocity="1" effort="1"/></joint>
  <link name="tool"><inertial><origin xyz="0.1 0.02 0"/><mass value="1"/>
    <inertia ixx="0.003" iyy="0.01" izz="0.012" ixy="0.0005" ixz="0" iyz="0.0002"/></inertial></link>
  <joint name="j3" type="revolute"><parent link="tool"/><child link="wrist"/><origin xyz="0.2 0 0" rpy="0 1.5707963267948966 0"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" velocity="1" effort="1"/></joint>
  <link name="wrist"><inertial><origin xyz="0 0 0.03"/><mass value="0.4"/>
    <inertia ixx="0.001" iyy="0.001" izz="0.0005" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="hand_mount" type="fixed"><parent link="wrist"/><child link="hand"/><origin xyz="0.05 0.01 0.08" rpy="0.4 -0.3 0.9"/></joint>
  <link name="hand"><inertial><origin xyz="0.01 -0.02 0.04" rpy="0.2 0.5 -0.1"/><mass value="0.7"/>
    <inertia ixx="0.004" iyy="0.002" izz="0.003" ixy="0.0003" ixz="-0.0002" iyz="0.0001"/></inertial></link>
)";

// The finger behind a prismatic joint (passive) or, for the oracle, a fixed joint at `held`.
std::string finger(bool passive, double held = 0.0) {
  // The prismatic motion is along y of the joint frame, which is turned by 0.3 rad about z.
  char origin[160];
  std::snprintf(origin, sizeof(origin), R"(<origin xyz="%.17g %.17g 0.06" rpy="0 0 0.3"/>)", -held * std::sin(0.3),
                0.02 + held * std::cos(0.3));
  const std::string joint =
      passive ? R"(<joint name="finger" type="prismatic"><parent link="hand"/><child link="finger"/><origin xyz="0 0.02 0.06" rpy="0 0 0.3"/>
    <axis xyz="0 1 0"/><limit lower="0" upper="0.04" velocity="1" effort="1"/></joint>)"
              : R"(<joint name="finger" type="fixed"><parent link="hand"/><child link="finger"/>)" + std::string(origin) +
                    "</joint>";
  return joint + R"(<link name="finger"><inertial><origin xyz="0 0.01 0.02"/><mass value="0.15"/>
    <inertia ixx="0.0002" iyy="0.0001" izz="0.0002" ixy="0" ixz="0" iyz="0"/></inertial></link></robot>)";
}

// The model under test: tool link "wrist", the hand and the finger carried by it.
RobotModel carried() { return RobotModel::fromUrdfString(kArm + finger(true), "base", "wrist"); }
// The oracle: the same arm with the hand and the finger on the chain.
RobotModel onChain(double held) { return RobotModel::fromUrdfString(kArm + finger(false, held), "base", "finger"); }

struct Dynamics {
  Eigen::MatrixXd M;
  Eigen::VectorXd g, c, tau;
};

Dynamics dynamicsAt(const RobotModel& m, const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
  RobotData data(m);
  Dynamics d{Eigen::MatrixXd(3, 3), Eigen::VectorXd(3), Eigen::VectorXd(3), Eigen::VectorXd(3)};
  m.massMatrix(data, q, d.M);
  m.gravityTorque(data, q, d.g);
  m.coriolis(data, q, qd, d.c);
  m.inverseDynamics(data, q, qd, Eigen::Vector3d(0.3, -1.1, 0.7), d.tau);
  return d;
}

void expectSameDynamics(const RobotModel& a, const RobotModel& b, double tol) {
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = 2.5 * Eigen::VectorXd::Random(3), qd = Eigen::VectorXd::Random(3);
    const Dynamics da = dynamicsAt(a, q, qd), db = dynamicsAt(b, q, qd);
    EXPECT_LT((da.M - db.M).norm(), tol * db.M.norm()) << "trial " << trial;
    EXPECT_LT((da.g - db.g).norm(), tol * db.g.norm()) << "trial " << trial;
    EXPECT_LT((da.c - db.c).norm(), tol * (db.c.norm() + 1e-12)) << "trial " << trial;
    EXPECT_LT((da.tau - db.tau).norm(), tol * db.tau.norm()) << "trial " << trial;
  }
}

TEST(CarriedInertia, CarriedLinksMoveTheDynamicsAsIfTheyWereOnTheChain) {
  const RobotModel m = carried();
  ASSERT_EQ(m.dof(), 3);
  ASSERT_EQ(m.attachedLinks().size(), 2u);
  expectSameDynamics(m, onChain(0.0), 1e-12);
  EXPECT_NEAR(m.movingMass(), 2 + 1 + 0.4 + 0.7 + 0.15, 1e-12);
  const LinkInfo& wrist = m.links().back();
  EXPECT_DOUBLE_EQ(wrist.inertial.mass, 0.4);  // its own, as the URDF says
  EXPECT_NEAR(wrist.body_inertial.mass, 0.4 + 0.7 + 0.15, 1e-15);
}

TEST(CarriedInertia, AWeightlessHandWouldBeSeen) {
  // The check above can fail: without the hand and the finger the gravity torques differ.
  const RobotModel bare = RobotModel::fromUrdfString(kArm.substr(0, kArm.find("<joint name=\"hand_mount\"")) + "</robot>",
                                                     "base", "wrist");
  const Eigen::Vector3d q(0.4, 0.9, -0.6);
  const Dynamics with = dynamicsAt(carried(), q, Eigen::Vector3d::Zero());
  const Dynamics without = dynamicsAt(bare, q, Eigen::Vector3d::Zero());
  EXPECT_GT((with.g - without.g).norm(), 0.1 * without.g.norm());
  EXPECT_GT((with.M - without.M).norm(), 0.05 * without.M.norm());
}

TEST(CarriedInertia, APassiveJointsPositionMovesTheLumpedMass) {
  RobotModel m = carried();
  m.setPassiveJointPositions({{"finger", 0.03}});
  expectSameDynamics(m, onChain(0.03), 1e-12);
}

TEST(CarriedInertia, ScaledMassesStayLumpedWhenThePassiveJointsMoveAfterwards) {
  RobotModel m = carried();
  m.scaleMasses(1.5);
  RobotModel oracle = onChain(0.0);
  oracle.scaleMasses(1.5);
  expectSameDynamics(m, oracle, 1e-12);
  EXPECT_NEAR(m.movingMass(), 1.5 * (2 + 1 + 0.4 + 0.7 + 0.15), 1e-12);
  m.setPassiveJointPositions({{"finger", 0.04}});
  RobotModel moved = onChain(0.04);
  moved.scaleMasses(1.5);
  expectSameDynamics(m, moved, 1e-12);
}

TEST(CarriedInertia, ALinkBehindAFloatingJointIsNotLumped) {
  // It has no pose to be lumped at; the body model reports it as a hole (test_attached_links).
  std::string urdf = kArm + finger(true);
  urdf.insert(urdf.rfind("</robot>"), R"(<joint name="loose" type="floating"><parent link="wrist"/><child link="cable"/></joint>
    <link name="cable"><inertial><mass value="5"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>)");
  const RobotModel m = RobotModel::fromUrdfString(urdf, "base", "wrist");
  EXPECT_NEAR(m.links().back().body_inertial.mass, 0.4 + 0.7 + 0.15, 1e-15);
  expectSameDynamics(m, onChain(0.0), 1e-12);
}

TEST(CarriedInertia, ThePa10CarriesNothingAndKeepsItsInertialsBitForBit) {
  // Why the paper run is unchanged: no link off the chain, every body inertial is the link's own.
  const RobotModel m = test::pa10();
  EXPECT_TRUE(m.attachedLinks().empty());
  for (const LinkInfo& link : m.links()) {
    EXPECT_EQ(link.body_inertial.mass, link.inertial.mass) << link.name;
    EXPECT_TRUE(link.body_inertial.com == link.inertial.com) << link.name;
    EXPECT_TRUE(link.body_inertial.inertia == link.inertial.inertia) << link.name;
  }
}

}  // namespace
}  // namespace surfctl
