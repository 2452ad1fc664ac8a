// RobotModel against independent oracles: a standard-DH forward kinematics written
// here from the PA10's published DH table (docs/pa10.md §1, [FGM07]), finite differences
// of FK for every Jacobian, KDL's RNE for M q̈ + C q̇ + G, a hand-computed gravity
// torque, and the documented rejections of bad URDFs.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>
#include <stdexcept>

#include "alloc_counter.hpp"
#include "surfctl/model/robot_model.hpp"
#include "test_support.hpp"

namespace surfctl {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Standard DH: T_i = Rz(θ_i) Tz(d_i) Tx(a_i) Rx(α_i), all a_i = 0 for the PA10.
Eigen::Isometry3d dhFlange(const Eigen::VectorXd& q) {
  const double d[7] = {0.315, 0.0, 0.450, 0.0, 0.500, 0.0, 0.080};
  const double alpha[7] = {-kPi / 2, kPi / 2, -kPi / 2, kPi / 2, -kPi / 2, kPi / 2, 0.0};
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 7; ++i) {
    const double ct = std::cos(q[i]), st = std::sin(q[i]);
    const double ca = std::cos(alpha[i]), sa = std::sin(alpha[i]);
    Eigen::Matrix4d A;
    A << ct, -st * ca, st * sa, 0.0,  //
        st, ct * ca, -ct * sa, 0.0,   //
        0.0, sa, ca, d[i],            //
        0.0, 0.0, 0.0, 1.0;
    T = T * Eigen::Isometry3d(A);
  }
  return T;
}

// Rotation-vector difference, for finite differences of orientation.
Eigen::Vector3d rotationLog(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

TEST(RobotModel, Pa10Description) {
  RobotModel model = test::pa10();
  EXPECT_EQ(model.dof(), 7);
  EXPECT_TRUE(model.hasDynamics());
  EXPECT_EQ(model.links().front().name, "base_link");
  EXPECT_EQ(model.links().back().name, "tool_link");
  EXPECT_NEAR(model.movingMass(), 9.78 + 8.41 + 3.51 + 4.31 + 3.45 + 1.46 + 0.24, 1e-9);
  const double vmax[7] = {0.6, 0.6, 1.2, 1.2, 1.2, 1.2 * kPi, 1.2 * kPi};
  const double qmax[7] = {3.1, 1.6, 3.0, 2.4, 4.5, 2.9, 4.5};
  for (int i = 0; i < 7; ++i) {
    EXPECT_NEAR(model.velocityLimit()[i], vmax[i], 1e-9) << "joint " << i;
    EXPECT_NEAR(model.positionUpper()[i], qmax[i], 1e-12) << "joint " << i;
    EXPECT_NEAR(model.positionLower()[i], -qmax[i], 1e-12) << "joint " << i;
  }
}

TEST(RobotModel, ZeroPoseFlangeStraightUp) {
  const RobotModel model = test::pa10(Eigen::Vector3d::Zero());
  const Eigen::Isometry3d T = test::toolPoseAt(model, Eigen::VectorXd::Zero(7));
  EXPECT_LT((T.translation() - Eigen::Vector3d(0, 0, 1.345)).norm(), 1e-12);
  EXPECT_LT((T.linear() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
}

TEST(RobotModel, ForwardKinematicsMatchesStandardDh) {
  const RobotModel model = test::pa10(Eigen::Vector3d::Zero());
  RobotData data(model);
  std::mt19937 rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::VectorXd q = test::randomConfiguration(model, rng, 0.0);
    model.forwardKinematics(data, q);
    const Eigen::Isometry3d ours = model.toolPose(data);
    const Eigen::Isometry3d dh = dhFlange(q);
    EXPECT_LT((ours.translation() - dh.translation()).norm(), 1e-12) << "trial " << trial;
    EXPECT_LT((ours.linear() - dh.linear()).norm(), 1e-12) << "trial " << trial;
  }
}

TEST(RobotModel, ToolOffsetAndBasePlacement) {
  const Eigen::Vector3d offset(0.01, -0.02, 0.12);
  RobotModel model = test::pa10(offset);
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.translate(Eigen::Vector3d(0.0, -0.8, -0.5));
  base.rotate(Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.3, 0.2, 1.0).normalized()));
  model.setBasePlacement(base);
  RobotData data(model);
  std::mt19937 rng(11);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::VectorXd q = test::randomConfiguration(model, rng, 0.0);
    model.forwardKinematics(data, q);
    const Eigen::Isometry3d T = model.toolPose(data);
    const Eigen::Isometry3d expected = base * dhFlange(q);
    EXPECT_LT((T.translation() - expected * offset).norm(), 1e-12);
    EXPECT_LT((T.linear() - expected.linear()).norm(), 1e-12);
    EXPECT_LT((model.toolPoint(data) - T.translation()).norm(), 1e-15);
  }
}

TEST(RobotModel, ToolJacobianMatchesFiniteDifferences) {
  RobotModel model = test::pa10();
  model.setBasePlacement(Eigen::Isometry3d(Eigen::Translation3d(0.1, -0.8, -0.5)));
  RobotData data(model), probe(model);
  auto pose = [&](const Eigen::VectorXd& x) {
    model.forwardKinematics(probe, x);
    return model.toolPose(probe);
  };
  std::mt19937 rng(3);
  Eigen::MatrixXd J(6, 7);
  for (int trial = 0; trial < 30; ++trial) {
    const Eigen::VectorXd q = test::randomConfiguration(model, rng);
    model.forwardKinematics(data, q);
    model.toolJacobian(data, J);
    const Eigen::MatrixXd Jv = test::centralDifference(
        [&](const Eigen::VectorXd& x) -> Eigen::VectorXd { return pose(x).translation(); }, q);
    const Eigen::Matrix3d R0 = pose(q).linear();
    const Eigen::MatrixXd Jw = test::centralDifference(
        [&](const Eigen::VectorXd& x) -> Eigen::VectorXd { return rotationLog(pose(x).linear() * R0.transpose()); },
        q);
    EXPECT_LT((J.topRows(3) - Jv).cwiseAbs().maxCoeff(), 1e-8) << "trial " << trial;
    EXPECT_LT((J.bottomRows(3) - Jw).cwiseAbs().maxCoeff(), 1e-8) << "trial " << trial;
  }
}

TEST(RobotModel, PointJacobianOnEveryLinkMatchesFiniteDifferences) {
  const RobotModel model = test::pa10();
  RobotData data(model), probe(model);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  Eigen::MatrixXd J(3, 7);
  for (int link = 0; link < static_cast<int>(model.links().size()); ++link) {
    for (int trial = 0; trial < 5; ++trial) {
      const Eigen::VectorXd q = test::randomConfiguration(model, rng);
      const Eigen::Vector3d p(u(rng), u(rng), u(rng));
      model.forwardKinematics(data, q);
      model.pointJacobian(data, link, p, J);
      const Eigen::MatrixXd Jfd = test::centralDifference(
          [&](const Eigen::VectorXd& x) -> Eigen::VectorXd {
            model.forwardKinematics(probe, x);
            return model.pointPosition(probe, link, p);
          },
          q);
      EXPECT_LT((J - Jfd).cwiseAbs().maxCoeff(), 1e-8) << model.links()[static_cast<std::size_t>(link)].name;
    }
  }
}

TEST(RobotModel, MassMatrixSymmetricPositiveDefinite) {
  const RobotModel model = test::pa10();
  RobotData data(model);
  std::mt19937 rng(13);
  Eigen::MatrixXd M(7, 7);
  for (int trial = 0; trial < 50; ++trial) {
    model.massMatrix(data, test::randomConfiguration(model, rng), M);
    EXPECT_LT((M - M.transpose()).cwiseAbs().maxCoeff(), 1e-12);
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(M);
    EXPECT_GT(eig.eigenvalues().minCoeff(), 1e-6);
  }
}

TEST(RobotModel, EquationOfMotionMatchesRecursiveNewtonEuler) {
  RobotModel model = test::pa10();
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.rotate(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitX()));
  model.setBasePlacement(base);
  RobotData data(model);
  std::mt19937 rng(17);
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::MatrixXd M(7, 7);
  Eigen::VectorXd c(7), g(7), tau(7), qd(7), qdd(7);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::VectorXd q = test::randomConfiguration(model, rng);
    for (int i = 0; i < 7; ++i) {
      qd[i] = n(rng);
      qdd[i] = 2.0 * n(rng);
    }
    model.massMatrix(data, q, M);
    model.coriolis(data, q, qd, c);
    model.gravityTorque(data, q, g);
    model.inverseDynamics(data, q, qd, qdd, tau);
    EXPECT_LT((M * qdd + c + g - tau).cwiseAbs().maxCoeff(), 1e-9) << "trial " << trial;
    model.coriolis(data, q, Eigen::VectorXd::Zero(7), c);
    EXPECT_LT(c.cwiseAbs().maxCoeff(), 1e-14);
  }
}

TEST(RobotModel, GravityTorqueMatchesHandComputation) {
  // Arm stretched horizontally along +x (q2 = π/2): the shoulder and elbow pitch
  // joints hold every distal COM at its lever arm; roll joints carry no gravity load.
  const RobotModel model = test::pa10();
  RobotData data(model);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(7);
  q[1] = kPi / 2;
  Eigen::VectorXd G(7);
  model.gravityTorque(data, q, G);
  // Distance of each COM from the shoulder axis along the arm, from docs/pa10.md §3.
  const double mass[6] = {8.41, 3.51, 4.31, 3.45, 1.46, 0.24};  // links 2..7
  const double lever[6] = {0.06325, 0.28 + 0.08056, 0.45 + 0.04609, 0.70 + 0.0853, 0.95 - 0.030, 1.03 - 0.029};
  double shoulder = 0.0, elbow = 0.0, wrist = 0.0;
  for (int i = 0; i < 6; ++i) {
    shoulder += mass[i] * lever[i];
    if (i >= 2) elbow += mass[i] * (lever[i] - 0.45);
    if (i >= 4) wrist += mass[i] * (lever[i] - 0.95);
  }
  // Gravity's moment about +y of a mass at +x is +m g x; holding it takes the opposite.
  const double gz = 9.81;
  EXPECT_NEAR(G[1], -gz * shoulder, 1e-9);
  EXPECT_NEAR(G[3], -gz * elbow, 1e-9);
  EXPECT_NEAR(G[5], -gz * wrist, 1e-9);
  EXPECT_NEAR(G[0], 0.0, 1e-12);
  EXPECT_NEAR(G[2], 0.0, 1e-12);
  EXPECT_NEAR(G[4], 0.0, 1e-12);
  EXPECT_NEAR(G[6], 0.0, 1e-12);
}

TEST(RobotModel, QueriesAllocateNothing) {
  if (!test::AllocationCounter::available()) GTEST_SKIP() << "allocation counting disabled under sanitizers";
  const RobotModel model = test::pa10();
  RobotData data(model);
  const Eigen::VectorXd q = Eigen::VectorXd::Constant(7, 0.3), qd = Eigen::VectorXd::Constant(7, 0.2);
  Eigen::MatrixXd M(7, 7), J6(6, 7), J3(3, 7);
  Eigen::VectorXd c(7), g(7), tau(7);
  Eigen::Vector3d sink = Eigen::Vector3d::Zero();
  test::AllocationCounter counter;
  for (int k = 0; k < 3; ++k) {
    model.forwardKinematics(data, q);
    sink += model.toolPose(data).translation() + model.linkPose(data, 3).translation() + model.toolPoint(data);
    model.toolJacobian(data, J6);
    model.pointJacobian(data, 4, Eigen::Vector3d(0.01, 0.0, 0.1), J3);
    sink += model.pointPosition(data, 5, Eigen::Vector3d::UnitX());
    sink += model.jointAxisWorld(data, 2) + model.jointOriginWorld(data, 2);
    model.massMatrix(data, q, M);
    model.massMatrixAtKinematics(data, data, M);
    model.coriolis(data, q, qd, c);
    model.gravityTorque(data, q, g);
    model.inverseDynamics(data, q, qd, qd, tau);
    model.checkData(data);
  }
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_TRUE(sink.allFinite());
}

TEST(RobotModel, CopiesAreIndependent) {
  RobotModel a = test::pa10();
  RobotModel b = a;
  b.setBasePlacement(Eigen::Isometry3d(Eigen::Translation3d(1.0, 0.0, 0.0)));
  const Eigen::VectorXd q = Eigen::VectorXd::Constant(7, 0.2);
  EXPECT_NEAR((test::toolPoseAt(b, q).translation() - test::toolPoseAt(a, q).translation()).x(), 1.0, 1e-12);
  RobotData da(a), db(b);
  Eigen::VectorXd ga(7), gb(7);
  a.gravityTorque(da, q, ga);
  b.gravityTorque(db, q, gb);
  EXPECT_LT((ga - gb).norm(), 1e-12);  // translation does not change gravity torques
}

// ---------------------------------------------------------------- rejections

std::string twoLinkUrdf(const std::string& joint_type, bool with_inertial = true, const std::string& extra = "") {
  const std::string inertial = with_inertial
                                   ? "<inertial><mass value=\"1\"/><inertia ixx=\"0.01\" iyy=\"0.01\" izz=\"0.01\" "
                                     "ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>"
                                   : "";
  return "<robot name=\"r\"><link name=\"base\"/><link name=\"a\">" + inertial +
         "</link><joint name=\"j\" type=\"" + joint_type +
         "\"><parent link=\"base\"/><child link=\"a\"/><axis xyz=\"0 0 1\"/>"
         "<limit lower=\"-1\" upper=\"1\" velocity=\"1\" effort=\"1\"/></joint>" +
         extra + "</robot>";
}

template <typename F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no std::invalid_argument thrown)";
}

TEST(RobotModelRejects, MissingFile) {
  const std::string msg = errorOf([] { RobotModel::fromUrdfFile("/nonexistent/robot.urdf", "base", "tool"); });
  EXPECT_NE(msg.find("/nonexistent/robot.urdf"), std::string::npos) << msg;
}

TEST(RobotModelRejects, MalformedXml) {
  const std::string msg = errorOf([] { RobotModel::fromUrdfString("<robot name='x'><link name='a'>", "a", "a"); });
  EXPECT_NE(msg.find("not a valid URDF"), std::string::npos) << msg;
  EXPECT_NE(errorOf([] { RobotModel::fromUrdfString("   ", "a", "a"); }).find("empty"), std::string::npos);
}

TEST(RobotModelRejects, UnknownLinks) {
  std::string msg = errorOf([] { RobotModel::fromUrdfString(twoLinkUrdf("revolute"), "nope", "a"); });
  EXPECT_NE(msg.find("unknown base link 'nope'"), std::string::npos) << msg;
  msg = errorOf([] { RobotModel::fromUrdfString(twoLinkUrdf("revolute"), "base", "nope"); });
  EXPECT_NE(msg.find("unknown tool link 'nope'"), std::string::npos) << msg;
  msg = errorOf([] { test::pa10().linkIndex("elbow"); });
  EXPECT_NE(msg.find("'elbow'"), std::string::npos) << msg;
}

TEST(RobotModelRejects, ToolNotBelowBase) {
  const std::string msg = errorOf([] { RobotModel::fromUrdfString(twoLinkUrdf("revolute"), "a", "base"); });
  EXPECT_NE(msg.find("is not below base link 'a'"), std::string::npos) << msg;
}

TEST(RobotModelRejects, UnsupportedJointTypes) {
  for (const char* type : {"floating", "planar"}) {
    const std::string msg = errorOf([&] { RobotModel::fromUrdfString(twoLinkUrdf(type), "base", "a"); });
    EXPECT_NE(msg.find("joint 'j' has type '" + std::string(type) + "'"), std::string::npos) << msg;
  }
}

TEST(RobotModelRejects, ZeroJoints) {
  const std::string msg = errorOf([] { RobotModel::fromUrdfString(twoLinkUrdf("fixed"), "base", "a"); });
  EXPECT_NE(msg.find("zero actuated joints"), std::string::npos) << msg;
}

TEST(RobotModelRejects, MissingInertialWhenDynamicsAreAsked) {
  const RobotModel model = RobotModel::fromUrdfString(twoLinkUrdf("revolute", false), "base", "a");
  EXPECT_FALSE(model.hasDynamics());
  RobotData data(model);
  Eigen::MatrixXd M(1, 1);
  try {
    model.massMatrix(data, Eigen::VectorXd::Zero(1), M);
    FAIL() << "expected std::logic_error";
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("link 'a' has none"), std::string::npos) << e.what();
  }
  // Kinematics still work without inertials.
  EXPECT_NEAR(test::toolPoseAt(model, Eigen::VectorXd::Zero(1)).translation().norm(), 0.0, 1e-15);
}

TEST(RobotModelRejects, BadLimitsAndConfigurations) {
  RobotModel model = test::pa10();
  std::string msg = errorOf([&] { model.setVelocityLimits(Eigen::VectorXd::Constant(7, -1.0)); });
  EXPECT_NE(msg.find("velocity limit of joint 'j1' is -1"), std::string::npos) << msg;
  msg = errorOf([&] { model.setPositionLimits(Eigen::VectorXd::Ones(7), Eigen::VectorXd::Zero(7)); });
  EXPECT_NE(msg.find("joint 'j1'"), std::string::npos) << msg;
  msg = errorOf([&] { model.checkConfiguration(Eigen::VectorXd::Zero(6)); });
  EXPECT_NE(msg.find("expected 7"), std::string::npos) << msg;
  Eigen::VectorXd q = Eigen::VectorXd::Zero(7);
  q[2] = std::nan("");
  msg = errorOf([&] { model.checkConfiguration(q); });
  EXPECT_NE(msg.find("q[2]"), std::string::npos) << msg;
}

TEST(RobotModel, PrismaticJointSupported) {
  const RobotModel model = RobotModel::fromUrdfString(twoLinkUrdf("prismatic"), "base", "a");
  RobotData data(model);
  Eigen::VectorXd q(1);
  q[0] = 0.3;
  model.forwardKinematics(data, q);
  EXPECT_NEAR(model.toolPose(data).translation().z(), 0.3, 1e-15);
  Eigen::MatrixXd J(6, 1);
  model.toolJacobian(data, J);
  EXPECT_NEAR(J(2, 0), 1.0, 1e-15);
  Eigen::VectorXd g(1);
  model.gravityTorque(data, q, g);
  EXPECT_NEAR(g[0], 9.81, 1e-12);  // holding a 1 kg slider up against gravity
}

}  // namespace
}  // namespace surfctl
