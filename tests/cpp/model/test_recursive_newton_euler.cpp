// RobotModel::inverseDynamics (our recursive Newton–Euler, model/recursive_newton_euler.hpp)
// against two oracles that share none of its code:
// - KDL's ChainIdSolver_RNE on a KDL chain built here from the model's description, with the
//   world gravity seen in the base frame; a base placed far away and turned checks that gravity
//   is taken in the right axes and that no digits are lost to the placement;
// - the equation of motion M(q) q̈ + C(q, q̇) q̇ + G(q) with M by our composite-rigid-body
//   algorithm and C q̇, G by KDL's ChainDynParam.
// On the PA10 at random states and on a chain of revolute and prismatic joints with a massive
// fixed link on the chain and a payload carried off it; and the comparison's FAIL side.
#include <gtest/gtest.h>

#include <iostream>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <kdl/jntarray.hpp>
#include <random>

#include "alloc_counter.hpp"
#include "model/kdl_oracle.hpp"
#include "model/mixed_chain.hpp"
#include "surfctl/model/robot_data.hpp"
#include "surfctl/model/robot_model.hpp"
#include "test_support.hpp"

namespace surfctl {
namespace {

Eigen::VectorXd kdlInverseDynamics(const RobotModel& model, const KDL::Chain& chain, const Eigen::VectorXd& q,
                                   const Eigen::VectorXd& qd, const Eigen::VectorXd& qdd) {
  const Eigen::Vector3d g = model.basePlacement().linear().transpose() * model.gravity();
  KDL::ChainIdSolver_RNE rne(chain, KDL::Vector(g.x(), g.y(), g.z()));
  const auto n = static_cast<unsigned>(q.size());
  KDL::JntArray qk(n), qdk(n), qddk(n), tau(n);
  qk.data = q;
  qdk.data = qd;
  qddk.data = qdd;
  KDL::Wrenches no_wrenches(chain.getNrOfSegments(), KDL::Wrench::Zero());
  EXPECT_GE(rne.CartToJnt(qk, qdk, qddk, no_wrenches, tau), 0);
  return tau.data;
}

double relativeError(const Eigen::VectorXd& a, const Eigen::VectorXd& oracle) {
  return (a - oracle).norm() / oracle.norm();
}

struct Worst {
  double kdl = 0.0, equation_of_motion = 0.0;
};

// Our τ against both oracles at `trials` random states (rates and accelerations of a few rad/s
// and rad/s², so that the velocity terms weigh as much as gravity).
Worst compareAtRandomStates(const RobotModel& model, int trials, unsigned seed) {
  const KDL::Chain chain = test::kdlChain(model);
  RobotData data(model);
  const int n = model.dof();
  Eigen::VectorXd tau(n), c(n), g(n);
  Eigen::MatrixXd M(n, n);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> rate(-2.0, 2.0), accel(-5.0, 5.0);
  Worst worst;
  for (int t = 0; t < trials; ++t) {
    const Eigen::VectorXd q = test::randomConfiguration(model, rng, 0.0);
    const Eigen::VectorXd qd = Eigen::VectorXd::NullaryExpr(n, [&] { return rate(rng); });
    const Eigen::VectorXd qdd = Eigen::VectorXd::NullaryExpr(n, [&] { return accel(rng); });
    model.inverseDynamics(data, q, qd, qdd, tau);
    model.massMatrix(data, q, M);
    model.coriolis(data, q, qd, c);
    model.gravityTorque(data, q, g);
    worst.kdl = std::max(worst.kdl, relativeError(tau, kdlInverseDynamics(model, chain, q, qd, qdd)));
    worst.equation_of_motion = std::max(worst.equation_of_motion, relativeError(tau, M * qdd + c + g));
  }
  std::cout << model.name() << ": worst relative error against KDL's RNE " << worst.kdl
            << ", against M q̈ + C q̇ + G " << worst.equation_of_motion << "\n";
  return worst;
}

TEST(RecursiveNewtonEuler, Pa10MatchesKdlAndTheEquationOfMotion) {
  const Worst w = compareAtRandomStates(test::pa10(), 200, 31);
  EXPECT_LT(w.kdl, 1e-13);
  EXPECT_LT(w.equation_of_motion, 1e-13);
}

TEST(RecursiveNewtonEuler, GravityIsTakenInTheBaseAxesWhereverTheBaseIs) {
  RobotModel model = test::pa10();
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.translate(Eigen::Vector3d(40.0, -25.0, 3.0));
  base.rotate(Eigen::AngleAxisd(2.1, Eigen::Vector3d(0.3, -0.5, 0.8).normalized()));
  model.setBasePlacement(base);
  const Worst w = compareAtRandomStates(model, 50, 32);
  EXPECT_LT(w.kdl, 1e-13);
  EXPECT_LT(w.equation_of_motion, 1e-13);
}

TEST(RecursiveNewtonEuler, PrismaticJointsFixedLinksAndACarriedPayload) {
  const RobotModel model = RobotModel::fromUrdfString(test::kMixedChainUrdf, "base", "tool");
  ASSERT_EQ(model.dof(), 4);
  const Worst w = compareAtRandomStates(model, 100, 33);
  EXPECT_LT(w.kdl, 1e-13);
  EXPECT_LT(w.equation_of_motion, 1e-13);
}

TEST(RecursiveNewtonEuler, TheComparisonSeesAMissingCarriedPayloadAndAWrongGravity) {
  const RobotModel model = RobotModel::fromUrdfString(test::kMixedChainUrdf, "base", "tool");
  RobotData data(model);
  Eigen::VectorXd tau(4);
  const Eigen::VectorXd q = (Eigen::VectorXd(4) << 0.4, 0.1, -0.7, 0.05).finished();
  const Eigen::VectorXd qd = (Eigen::VectorXd(4) << 0.5, -0.2, 1.1, 0.3).finished();
  const Eigen::VectorXd qdd = (Eigen::VectorXd(4) << -1.0, 0.7, 2.0, -0.4).finished();
  model.inverseDynamics(data, q, qd, qdd, tau);
  EXPECT_GT(relativeError(tau, kdlInverseDynamics(model, test::kdlChain(model, false), q, qd, qdd)), 0.05);
  RobotModel turned = test::pa10();
  turned.setBasePlacement(Eigen::Isometry3d(Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitX())));
  const RobotModel upright = test::pa10();
  RobotData a(turned), b(upright);
  Eigen::VectorXd ta(7), tb(7);
  const Eigen::VectorXd q7 = Eigen::VectorXd::Constant(7, 0.3), zero = Eigen::VectorXd::Zero(7);
  turned.inverseDynamics(a, q7, zero, zero, ta);
  upright.inverseDynamics(b, q7, zero, zero, tb);
  EXPECT_GT(relativeError(ta, tb), 0.05);  // gravity in the base's axes differs once the base turns
}

TEST(RecursiveNewtonEuler, AllocatesNothingAndLeavesTheKinematicsAlone) {
  const RobotModel model = test::pa10();
  RobotData data(model);
  const Eigen::VectorXd q1 = Eigen::VectorXd::Constant(7, 0.3), q2 = Eigen::VectorXd::Constant(7, -0.6);
  const Eigen::VectorXd qd = Eigen::VectorXd::Constant(7, 0.4), qdd = Eigen::VectorXd::Constant(7, -1.2);
  Eigen::VectorXd tau(7);
  model.forwardKinematics(data, q1);
  const Eigen::Vector3d tool = model.toolPoint(data);
  model.inverseDynamics(data, q2, qd, qdd, tau);  // warm
  {
    test::AllocationCounter counter;
    model.inverseDynamics(data, q2, qd, qdd, tau);
    EXPECT_EQ(counter.count(), 0u);
  }
  EXPECT_TRUE(model.toolPoint(data) == tool);
}

}  // namespace
}  // namespace surfctl
