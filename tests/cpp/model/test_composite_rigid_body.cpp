// RobotModel::massMatrix (the composite-rigid-body algorithm, model/composite_rigid_body.hpp)
// against two oracles that share none of its code:
// - KDL's ChainDynParam::JntToMass on a KDL chain built here from the model's description
//   (joint origins, axes, the links' body inertials), in the base frame: our M is computed in
//   the world frame, so a base placed far away and turned checks that M does not depend on it;
// - the sum over links of m_k J_v,kᵀ J_v,k + J_ω,kᵀ I_k J_ω,k (the kinetic energy ½ q̇ᵀ M q̇
//   written link by link) from our point Jacobians at each link's COM.
// On the PA10 at random q, on a chain of revolute and prismatic joints with a massive fixed
// link on the chain and a payload carried off it, and on the rail (M = its mass).
#include <gtest/gtest.h>

#include <iostream>
#include <kdl/chain.hpp>
#include <kdl/chaindynparam.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/jntspaceinertiamatrix.hpp>
#include <random>
#include <string>

#include "surfctl/model/robot_data.hpp"
#include "surfctl/model/robot_model.hpp"
#include "model/kdl_oracle.hpp"
#include "model/mixed_chain.hpp"
#include "test_support.hpp"

namespace surfctl {
namespace {

using test::kdlChain;

Eigen::MatrixXd kdlMassMatrix(const KDL::Chain& chain, const Eigen::VectorXd& q) {
  KDL::ChainDynParam dyn(chain, KDL::Vector(0.0, 0.0, -9.81));
  KDL::JntArray qk(static_cast<unsigned>(q.size()));
  qk.data = q;
  KDL::JntSpaceInertiaMatrix M(static_cast<unsigned>(q.size()));
  EXPECT_GE(dyn.JntToMass(qk, M), 0);
  return M.data;
}

// Σ_k m_k J_vᵀ J_v + J_ωᵀ (R I_com Rᵀ) J_ω over the moving links, at their COMs.
Eigen::MatrixXd linkByLinkMassMatrix(const RobotModel& model, const Eigen::VectorXd& q) {
  const int n = model.dof();
  RobotData data(model);
  model.forwardKinematics(data, q);
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n, n), Jv(3, n), Jw(3, n);
  for (int k = 0; k < static_cast<int>(model.links().size()); ++k) {
    const LinkInfo& link = model.links()[static_cast<std::size_t>(k)];
    const LinkInertial& b = link.body_inertial;
    model.pointJacobian(data, k, b.com, Jv);
    Jw.setZero();
    for (int j = 0; j < link.joints_before; ++j) {
      if (model.joints()[static_cast<std::size_t>(j)].type != JointType::Prismatic) Jw.col(j) = model.jointAxisWorld(data, j);
    }
    const Eigen::Matrix3d R = model.linkPose(data, k).linear();
    M += b.mass * Jv.transpose() * Jv + Jw.transpose() * (R * b.inertia * R.transpose()) * Jw;
  }
  return M;
}

double relativeError(const Eigen::MatrixXd& a, const Eigen::MatrixXd& oracle) {
  return (a - oracle).norm() / oracle.norm();
}

struct Worst {
  double kdl = 0.0, link_by_link = 0.0;
};

// Our M against both oracles at `trials` random configurations; M must also be exactly symmetric.
Worst compareAtRandomConfigurations(const RobotModel& model, int trials, unsigned seed) {
  const KDL::Chain chain = kdlChain(model);
  RobotData data(model);
  Eigen::MatrixXd M(model.dof(), model.dof());
  std::mt19937 rng(seed);
  Worst worst;
  for (int t = 0; t < trials; ++t) {
    const Eigen::VectorXd q = test::randomConfiguration(model, rng, 0.0);
    model.massMatrix(data, q, M);
    EXPECT_TRUE(M == M.transpose()) << "trial " << t;
    worst.kdl = std::max(worst.kdl, relativeError(M, kdlMassMatrix(chain, q)));
    worst.link_by_link = std::max(worst.link_by_link, relativeError(M, linkByLinkMassMatrix(model, q)));
  }
  std::cout << model.name() << ": worst relative error against KDL's JntToMass " << worst.kdl
            << ", against the link-by-link sum " << worst.link_by_link << "\n";
  return worst;
}

TEST(CompositeRigidBody, Pa10MatchesKdlAndTheLinkByLinkSum) {
  const Worst w = compareAtRandomConfigurations(test::pa10(), 200, 21);
  EXPECT_LT(w.kdl, 1e-14);
  EXPECT_LT(w.link_by_link, 1e-14);
}

TEST(CompositeRigidBody, DoesNotDependOnTheBasePlacement) {
  // Placed 40 m away and turned: world-frame sums about the world origin would lose digits here.
  RobotModel model = test::pa10();
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.translate(Eigen::Vector3d(40.0, -25.0, 3.0));
  base.rotate(Eigen::AngleAxisd(2.1, Eigen::Vector3d(0.3, -0.5, 0.8).normalized()));
  model.setBasePlacement(base);
  const Worst w = compareAtRandomConfigurations(model, 50, 22);
  EXPECT_LT(w.kdl, 1e-14);
  EXPECT_LT(w.link_by_link, 1e-12);  // the oracle's own Jacobians are taken 40 m from the origin
}

TEST(CompositeRigidBody, PrismaticJointsFixedLinksAndACarriedPayload) {
  const RobotModel model = RobotModel::fromUrdfString(test::kMixedChainUrdf, "base", "tool");
  ASSERT_EQ(model.dof(), 4);
  ASSERT_EQ(model.attachedLinks().size(), 1u);
  EXPECT_NEAR(model.movingMass(), 3 + 2 + 0.8 + 1.2 + 1.5 + 0.5, 1e-12);
  const Worst w = compareAtRandomConfigurations(model, 100, 23);
  EXPECT_LT(w.kdl, 1e-14);
  EXPECT_LT(w.link_by_link, 1e-14);
}

TEST(CompositeRigidBody, TheComparisonSeesAMissingCarriedPayload) {
  // The oracle comparison can fail: KDL without the payload (each link's own inertial) differs.
  const RobotModel model = RobotModel::fromUrdfString(test::kMixedChainUrdf, "base", "tool");
  RobotData data(model);
  Eigen::MatrixXd M(4, 4);
  const Eigen::VectorXd q = (Eigen::VectorXd(4) << 0.4, 0.1, -0.7, 0.05).finished();
  model.massMatrix(data, q, M);
  EXPECT_GT(relativeError(M, kdlMassMatrix(kdlChain(model, false), q)), 0.05);
}

TEST(CompositeRigidBody, TheRailWeighsItsCarriage) {
  const RobotModel rail = RobotModel::fromUrdfString(R"(<robot name="rail"><link name="base_link"/>
    <joint name="slide" type="prismatic"><parent link="base_link"/><child link="carriage"/><axis xyz="0 0 1"/>
      <limit lower="-1" upper="1" velocity="1" effort="100"/></joint>
    <link name="carriage"><inertial><origin xyz="0 0 0.05"/><mass value="1.25"/>
      <inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link></robot>)",
                                                     "base_link", "carriage");
  RobotData data(rail);
  Eigen::MatrixXd M(1, 1);
  rail.massMatrix(data, Eigen::VectorXd::Constant(1, 0.3), M);
  EXPECT_DOUBLE_EQ(M(0, 0), 1.25);
}

// massMatrixAtKinematics runs on the world poses of forward kinematics: the same M up to rounding.
double worstAtKinematics(const RobotModel& model, unsigned seed) {
  RobotData kinematics(model), workspace(model);
  Eigen::MatrixXd M(model.dof(), model.dof()), M_fk(model.dof(), model.dof());
  std::mt19937 rng(seed);
  double worst = 0.0;
  for (int t = 0; t < 50; ++t) {
    const Eigen::VectorXd q = test::randomConfiguration(model, rng, 0.0);
    model.massMatrix(workspace, q, M);
    model.forwardKinematics(kinematics, q);
    model.massMatrixAtKinematics(kinematics, workspace, M_fk);
    EXPECT_TRUE(M_fk == M_fk.transpose());
    worst = std::max(worst, relativeError(M_fk, M));
  }
  return worst;
}

TEST(CompositeRigidBody, FromTheForwardKinematicsItIsTheSameMatrix) {
  RobotModel model = test::pa10();
  model.setBasePlacement(Eigen::Isometry3d(Eigen::Translation3d(0.0, -0.8, -0.5)));
  const double near = worstAtKinematics(model, 24);
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translate(Eigen::Vector3d(40.0, -25.0, 3.0));
  far.rotate(Eigen::AngleAxisd(2.1, Eigen::Vector3d(0.3, -0.5, 0.8).normalized()));
  model.setBasePlacement(far);
  const double away = worstAtKinematics(model, 25);
  std::cout << "massMatrixAtKinematics against massMatrix: worst relative difference " << near << " (base near the "
            << "origin), " << away << " (40 m away)\n";
  EXPECT_LT(near, 1e-14);
  EXPECT_LT(away, 1e-13);
  // Not a copy of massMatrix's result: at other kinematics it is another matrix.
  RobotData kinematics(model), workspace(model);
  Eigen::MatrixXd M(7, 7), M_fk(7, 7);
  model.massMatrix(workspace, Eigen::VectorXd::Constant(7, 0.3), M);
  model.forwardKinematics(kinematics, Eigen::VectorXd::Constant(7, -0.6));
  model.massMatrixAtKinematics(kinematics, workspace, M_fk);
  EXPECT_GT(relativeError(M_fk, M), 1e-2);
}

TEST(CompositeRigidBody, LeavesTheKinematicsAlone) {
  const RobotModel model = test::pa10();
  RobotData data(model);
  const Eigen::VectorXd q1 = Eigen::VectorXd::Constant(7, 0.3), q2 = Eigen::VectorXd::Constant(7, -0.6);
  model.forwardKinematics(data, q1);
  const Eigen::Vector3d tool = model.toolPoint(data);
  Eigen::MatrixXd M(7, 7), M_fresh(7, 7);
  model.massMatrix(data, q2, M);
  EXPECT_TRUE(model.toolPoint(data) == tool);
  RobotData fresh(model);
  model.massMatrix(fresh, q2, M_fresh);
  EXPECT_TRUE(M == M_fresh);  // and nothing of the kinematics leaks into M
}

}  // namespace
}  // namespace surfctl
