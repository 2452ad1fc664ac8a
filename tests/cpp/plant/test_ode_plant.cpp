// Tests of the ODE plant (OdePlant) and of the spring ↔ ERP/CFM mapping (soft_contact).
//
// The oracles are independent of the plant's implementation: the RobotModel's KDL
// dynamics (gravity hold, computed torque), its forward kinematics (read-back), the
// spring law F = K·depth (press tests), energy conservation (free swing), and exact
// closed forms (the low-pass filter). Numbers worth reporting are printed with the
// prefix "[measured]".
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>
#include <string>

#include "alloc_counter.hpp"
#include "ode_plant_fixtures.hpp"
#include "surfctl/geometry/ellipsoid.hpp"
#include "surfctl/geometry/plane.hpp"
#include "surfctl/geometry/sphere.hpp"
#include "surfctl/plant/double_integrator_plant.hpp"
#include "surfctl/plant/ode_plant.hpp"
#include "surfctl/plant/soft_contact.hpp"
#include "test_support.hpp"

namespace surfctl {
namespace {

using namespace surfctl::test;

// ---------------------------------------------------------------------------- soft contact

TEST(SoftContact, MapsSpringToErpCfmAndBack) {
  const double h = 5e-4;
  for (double K : {50.0, 100.0, 5000.0}) {
    for (double c : {0.0, 1.0, 30.0}) {
      const SoftContact s = softContactFromSpringDamper(K, c, h);
      EXPECT_DOUBLE_EQ(s.erp, h * K / (h * K + c));
      EXPECT_DOUBLE_EQ(s.cfm, 1.0 / (h * K + c));
      // The static force of an ODE contact row is ERP·depth/(h·CFM): it must be K·depth.
      EXPECT_NEAR(s.erp / (h * s.cfm), K, 1e-9 * K);
      const SpringDamper back = springDamperFromSoftContact(s.erp, s.cfm, h);
      EXPECT_NEAR(back.stiffness, K, 1e-9 * K);
      EXPECT_NEAR(back.damping, c, 1e-9 * (1.0 + c));
    }
  }
  EXPECT_DOUBLE_EQ(softContactFromSpringDamper(100.0, 0.0, 1e-3).erp, 1.0);
}

TEST(SoftContact, RejectsBadInputNamingTheField) {
  auto msg = [](auto&& f) { return invalidArgumentMessage(f); };
  EXPECT_CONTAINS(msg([] { softContactFromSpringDamper(0.0, 1.0, 1e-3); }), "stiffness = 0");
  EXPECT_CONTAINS(msg([] { softContactFromSpringDamper(-5.0, 1.0, 1e-3); }), "stiffness = -5");
  EXPECT_CONTAINS(msg([] { softContactFromSpringDamper(INFINITY, 1.0, 1e-3); }), "stiffness");
  EXPECT_CONTAINS(msg([] { softContactFromSpringDamper(100.0, -1.0, 1e-3); }), "damping = -1");
  EXPECT_CONTAINS(msg([] { softContactFromSpringDamper(100.0, NAN, 1e-3); }), "damping");
  EXPECT_CONTAINS(msg([] { softContactFromSpringDamper(100.0, 1.0, 0.0); }), "step = 0");
  EXPECT_CONTAINS(msg([] { springDamperFromSoftContact(1.5, 0.1, 1e-3); }), "erp");
  EXPECT_CONTAINS(msg([] { springDamperFromSoftContact(0.5, 0.0, 1e-3); }), "cfm");
}

// ---------------------------------------------------------------------------- construction

TEST(OdePlant, BuildsOneBodyPerMovingLinkWithTheModelsMass) {
  RobotModel model = placedPa10();
  OdePlant plant(model, farSurface());
  ASSERT_EQ(plant.dof(), 7);
  ASSERT_EQ(plant.bodyCount(), 7);
  double mass = 0.0;
  for (int b = 0; b < plant.bodyCount(); ++b) {
    const LinkInfo& link = model.links()[static_cast<std::size_t>(plant.bodyLink(b))];
    EXPECT_EQ(link.joint_index, b);
    // tool_link is massless, so every body carries exactly its link's inertial.
    EXPECT_DOUBLE_EQ(plant.bodyMass(b), link.inertial.mass);
    EXPECT_TRUE(plant.bodyCom(b).isApprox(link.inertial.com, 1e-15)) << link.name;
    EXPECT_TRUE(plant.bodyInertia(b).isApprox(link.inertial.inertia, 1e-12)) << link.name;
    mass += plant.bodyMass(b);
  }
  EXPECT_NEAR(mass, model.movingMass(), 1e-12);
  EXPECT_DOUBLE_EQ(plant.substepSize(), 0.0025 / 5);
}

TEST(OdePlant, MergesFixedChildrenWithMassIntoTheirParentBody) {
  // The rail's carriage with a 0.5 kg point-like payload on a fixed child link.
  std::string urdf = kRailUrdf;
  const std::string tool = R"(<link name="tool_link"/>)";
  urdf.replace(urdf.find(tool), tool.size(),
               R"(<link name="tool_link"><inertial><origin xyz="0 0.2 0" rpy="0.3 0 0"/><mass value="0.5"/>
                  <inertia ixx="0.002" iyy="0.001" izz="0.003" ixy="0" ixz="0" iyz="0"/></inertial></link>)");
  RobotModel model = RobotModel::fromUrdfString(urdf, "base_link", "tool_link");
  OdePlant plant(model, farSurface());
  ASSERT_EQ(plant.bodyCount(), 1);
  EXPECT_DOUBLE_EQ(plant.bodyMass(0), 1.5);
  // Carriage COM (0,0,0.05) m=1, payload at (0,0.2,0.1) m=0.5 (tool link 0.1 ahead).
  const Eigen::Vector3d com(0.0, 0.2 * 0.5 / 1.5, (0.05 + 0.1 * 0.5) / 1.5);
  EXPECT_TRUE(plant.bodyCom(0).isApprox(com, 1e-14));
  // Parallel-axis theorem, payload inertia rotated by rpy 0.3 about x.
  const Eigen::Matrix3d Rx = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()).toRotationMatrix();
  Eigen::Matrix3d I = 0.01 * Eigen::Matrix3d::Identity() + Rx * Eigen::Vector3d(0.002, 0.001, 0.003).asDiagonal() * Rx.transpose();
  const Eigen::Vector3d d1 = Eigen::Vector3d(0, 0, 0.05) - com, d2 = Eigen::Vector3d(0, 0.2, 0.1) - com;
  I += 1.0 * (d1.squaredNorm() * Eigen::Matrix3d::Identity() - d1 * d1.transpose());
  I += 0.5 * (d2.squaredNorm() * Eigen::Matrix3d::Identity() - d2 * d2.transpose());
  EXPECT_TRUE(plant.bodyInertia(0).isApprox(I, 1e-12)) << plant.bodyInertia(0);
}

TEST(OdePlant, ALinkOffTheChainWeighsOnTheBodyCarryingIt) {
  // The payload of the test above on a link off the chain (a child of the tool link): the model
  // lumps it into the carriage's body_inertial, the plant must see the same body as when the
  // payload sits on the chain's tool link and the plant merges it itself.
  const std::string payload = R"(<inertial><origin xyz="0 0.2 0" rpy="0.3 0 0"/><mass value="0.5"/>
                  <inertia ixx="0.002" iyy="0.001" izz="0.003" ixy="0" ixz="0" iyz="0"/></inertial>)";
  const std::string tool = R"(<link name="tool_link"/>)";
  std::string on_chain = kRailUrdf, off_chain = kRailUrdf;
  on_chain.replace(on_chain.find(tool), tool.size(), R"(<link name="tool_link">)" + payload + "</link>");
  off_chain.replace(off_chain.find(tool), tool.size(),
                    tool + R"(<joint name="grip" type="fixed"><parent link="tool_link"/><child link="payload"/></joint>
                    <link name="payload">)" + payload + "</link>");
  const RobotModel a = RobotModel::fromUrdfString(on_chain, "base_link", "tool_link");
  const RobotModel b = RobotModel::fromUrdfString(off_chain, "base_link", "tool_link");
  ASSERT_EQ(b.attachedLinks().size(), 1u);
  OdePlant pa(a, farSurface()), pb(b, farSurface());
  ASSERT_EQ(pb.bodyCount(), 1);
  EXPECT_NEAR(pb.bodyMass(0), 1.5, 1e-15);
  EXPECT_TRUE(pb.bodyCom(0).isApprox(pa.bodyCom(0), 1e-14)) << pb.bodyCom(0).transpose();
  EXPECT_TRUE(pb.bodyInertia(0).isApprox(pa.bodyInertia(0), 1e-12)) << pb.bodyInertia(0);
}

// ---------------------------------------------------------------------------- read-back

void expectBodiesMatchFk(const OdePlant& plant, const RobotModel& model, double tol, double* worst = nullptr) {
  RobotData data(model);
  model.forwardKinematics(data, plant.q());
  double w = 0.0;
  for (int b = 0; b < plant.bodyCount(); ++b) {
    const Eigen::Isometry3d& link = model.linkPose(data, plant.bodyLink(b));
    const Eigen::Isometry3d body = plant.bodyPose(b);
    const double dp = (link * plant.bodyCom(b) - body.translation()).norm();
    const double dR = (link.linear() - body.linear()).cwiseAbs().maxCoeff();
    w = std::max({w, dp, dR});
    EXPECT_LT(dp, tol) << "body " << b << " COM position";
    EXPECT_LT(dR, tol) << "body " << b << " orientation";
  }
  if (worst) *worst = std::max(*worst, w);
}

TEST(OdePlant, ReadBackEqualsSetStateIncludingAnglesBeyondPi) {
  RobotModel model = placedPa10();
  OdePlant plant(model, farSurface());
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> rate(-1.0, 1.0), far(3.3, 4.45), sign(-1.0, 1.0);
  for (int trial = 0; trial < 8; ++trial) {
    Eigen::VectorXd q = test::randomConfiguration(model, rng, 0.01);
    // Joints 5 and 7 (indices 4, 6) beyond ±π, where ODE's wrapped angle differs from q.
    q[4] = (sign(rng) < 0 ? -1.0 : 1.0) * far(rng);
    q[6] = (sign(rng) < 0 ? -1.0 : 1.0) * far(rng);
    Eigen::VectorXd qd(7);
    for (int i = 0; i < 7; ++i) qd[i] = rate(rng);
    plant.setState(q, qd);
    EXPECT_LT((plant.q() - q).cwiseAbs().maxCoeff(), 1e-9) << plant.q().transpose() << "\n" << q.transpose();
    EXPECT_LT((plant.qd() - qd).cwiseAbs().maxCoeff(), 1e-9);
    expectBodiesMatchFk(plant, model, 1e-12);
    // The COM velocities of every body from the Jacobians.
    Eigen::MatrixXd J(3, 7);
    RobotData data(model);
    model.forwardKinematics(data, plant.q());
    for (int b = 0; b < plant.bodyCount(); ++b) {
      model.pointJacobian(data, plant.bodyLink(b), plant.bodyCom(b), J);
      EXPECT_LT((J * qd - plant.bodyLinearVelocity(b)).norm(), 1e-12);
    }
  }
}

TEST(OdePlant, ReadBackMatchesBodyPosesAfterStepping) {
  // At rest under gravity compensation, FK of the read-back q reproduces every ODE body
  // pose to 1e-9 after stepping (the bodies hardly move, so the joint constraints have
  // no drift to correct).
  RobotModel model = placedPa10();
  OdePlant plant(model, farSurface());
  std::mt19937 rng(5);
  for (int trial = 0; trial < 4; ++trial) {
    Eigen::VectorXd q = test::randomConfiguration(model, rng, 0.02);
    q[4] = trial % 2 ? 4.2 : -3.9;
    q[6] = trial % 2 ? -4.3 : 3.6;
    plant.setState(q, Eigen::VectorXd::Zero(7));
    for (int k = 0; k < 40; ++k) plant.step(gravity(model, plant.q()));
    expectBodiesMatchFk(plant, model, 1e-9);
  }
  // In motion (joint rates ~1 rad/s) the hinge constraints drift by O(h² ω² r) per
  // sub-step, which ODE's joint ERP corrects; the read-back still matches FK closely.
  // The bound below is that drift, measured and documented in docs/plant.md.
  Eigen::VectorXd q = test::randomConfiguration(model, rng, 0.05), qd(7);
  qd << 0.6, -0.6, 1.0, 1.0, -1.2, 1.5, 2.0;
  plant.setState(q, qd);
  double worst = 0.0;
  for (int k = 0; k < 200; ++k) {
    plant.step(gravity(model, plant.q()));
    expectBodiesMatchFk(plant, model, 1e-5, &worst);
  }
  std::printf("[measured] read-back vs ODE body poses in motion (0.5 s, |qd| ~ 1 rad/s): max %.3g (m or rotation entry)\n",
              worst);
}

TEST(OdePlant, UnwrapsJointAnglesContinuouslyThroughPi) {
  // Spin the light last joint through several turns: q7 must grow continuously past ±π.
  RobotModel model = placedPa10();
  OdePlant plant(model, farSurface());
  Eigen::VectorXd q = Eigen::VectorXd::Zero(7), qd = Eigen::VectorXd::Zero(7);
  q << 0.3, 0.5, -0.2, 1.0, 0.1, 0.6, 2.9;
  qd[6] = 8.0;  // rad/s: 0.02 rad per period
  plant.setState(q, qd);
  double prev = plant.q()[6];
  for (int k = 0; k < 600; ++k) {
    plant.step(gravity(model, plant.q()));
    const double now = plant.q()[6];
    EXPECT_LT(std::abs(now - prev), 0.1) << "jump at period " << k;
    prev = now;
  }
  EXPECT_GT(plant.q()[6], 2.9 + 8.0);  // more than one and a half turns beyond the start
}

// ---------------------------------------------------------------------------- dynamics

TEST(OdePlant, GravityTorqueHoldsTheArmStill) {
  RobotModel model = placedPa10();
  OdePlant plant(model, farSurface());
  std::mt19937 rng(2024);
  double worst = 0.0;
  for (int trial = 0; trial < 6; ++trial) {
    const Eigen::VectorXd q0 = test::randomConfiguration(model, rng, 0.05);
    plant.setState(q0, Eigen::VectorXd::Zero(7));
    const int periods = static_cast<int>(std::lround(2.0 / plant.period()));
    for (int k = 0; k < periods; ++k) plant.step(gravity(model, plant.q()));
    const double drift = (plant.q() - q0).cwiseAbs().maxCoeff();
    worst = std::max(worst, drift);
    EXPECT_LT(drift, 1e-3) << "configuration " << q0.transpose();
  }
  std::printf("[measured] gravity hold: max joint drift over 2 s = %.3g rad (6 configurations)\n", worst);
}

/// Runs τ = M y + C q̇ + G for 1 s at control period T and returns the worst per-period
/// ‖q̈ − y‖ / ‖y‖ (and the mean in *mean).
double computedTorqueError(double period, int substeps, double* mean) {
  RobotModel model = placedPa10();
  OdePlantOptions opt;
  opt.period = period;
  opt.substeps = substeps;
  OdePlant plant(model, farSurface(), opt);
  Eigen::VectorXd q0(7);
  q0 << 0.4, 0.6, -0.5, 1.1, 0.8, -0.7, 3.5;
  plant.setState(q0, Eigen::VectorXd::Zero(7));
  auto y_of = [](double t) {
    Eigen::VectorXd y(7);
    for (int i = 0; i < 7; ++i) y[i] = std::sin(2.0 * M_PI * (0.5 + 0.13 * i) * t + 0.4 + 0.9 * i);
    return y;
  };
  const int periods = static_cast<int>(std::lround(1.0 / period));
  double worst = 0.0, sum = 0.0;
  for (int k = 0; k < periods; ++k) {
    const Eigen::VectorXd y = y_of(k * period);
    EXPECT_GE(y.norm(), 0.8);
    const Eigen::VectorXd qd_before = plant.qd();
    plant.step(computedTorque(model, plant.q(), plant.qd(), y));
    const Eigen::VectorXd qdd = (plant.qd() - qd_before) / period;
    const double rel = (qdd - y).norm() / y.norm();
    worst = std::max(worst, rel);
    sum += rel;
  }
  *mean = sum / periods;
  return worst;
}

TEST(OdePlant, ComputedTorqueRealizesTheCommandedAcceleration) {
  // Measure: per control period, ‖q̈ − y‖ / ‖y‖ with q̈ = (q̇_{k+1} − q̇_k)/T the finite
  // difference of the read-back rates and y = y(t_k) the acceleration the torque of
  // period k was computed for. y(t) is a set of sinusoids (amplitude 1 rad/s²,
  // 0.5–1.3 Hz) with ‖y‖ ≥ 0.8 throughout (checked), so the ratio is a true relative
  // error. Bound: 2 % in every period.
  double mean = 0.0;
  const double worst = computedTorqueError(0.0025, 5, &mean);
  EXPECT_LE(worst, 0.02);
  std::printf("[measured] computed torque over 1 s (T = 2.5 ms, h = 0.5 ms): max ||qdd - y||/||y|| = %.3g, mean %.3g\n",
              worst, mean);
  // What is left is the zero-order hold, not a model mismatch: τ is computed at the
  // period's start, and G(q) and C(q, q̇) change as q moves during the period, so the
  // error scales with T·q̇. At the same sub-step h = 0.5 ms and a 5x shorter period it
  // must shrink (at least 2.5x: q̇ is the same trajectory).
  double mean_short = 0.0;
  const double worst_short = computedTorqueError(0.0005, 1, &mean_short);
  std::printf("[measured] computed torque over 1 s (T = 0.5 ms, h = 0.5 ms): max %.3g, mean %.3g\n", worst_short,
              mean_short);
  EXPECT_LT(worst_short, worst / 2.5);
}

TEST(OdePlant, FreeSwingConservesEnergy) {
  // No contact, no damping, gravity on, τ = 0: the arm falls from near horizontal and
  // swings hard (KE up to ~130 J, link rates of several rad/s). Measure:
  // max_t |E(t) − E(0)| / max_t KE(t), the drift relative to the energy the swing
  // exchanges (the zero of the potential is arbitrary, so E itself has no scale), with E
  // from the ODE bodies themselves. ODE's integrator is first order; the plant's midpoint
  // gyroscopic term (docs/plant.md §1) removes the larger part of its energy error, which
  // ODE's own implicit term causes. Bounds near the measured values (docs/plant.md §5):
  // midpoint 1.44 % at h = 2.5 ms (one step per period), 0.10 % at 0.5 ms, and halving h
  // from 0.5 ms must at least reduce it to 65 %; ODE's implicit term 7.6 % at 2.5 ms and
  // 1.25 % at 0.5 ms.
  RobotModel model = placedPa10();
  auto drift = [&](int substeps, GyroscopicTerm term) {
    OdePlantOptions opt;
    opt.substeps = substeps;
    opt.gyroscopic = term;
    OdePlant plant(model, farSurface(), opt);
    Eigen::VectorXd q0(7);
    q0 << 0.2, 1.0, 0.3, -0.9, 0.5, 1.2, 0.0;
    plant.setState(q0, Eigen::VectorXd::Zero(7));
    const double E0 = plant.kineticEnergy() + plant.potentialEnergy();
    double max_ke = 0.0, max_dE = 0.0;
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(7);
    for (int k = 0; k < 800; ++k) {
      plant.step(zero);
      const double ke = plant.kineticEnergy();
      max_ke = std::max(max_ke, ke);
      max_dE = std::max(max_dE, std::abs(ke + plant.potentialEnergy() - E0));
    }
    EXPECT_GT(max_ke, 1.0);  // it really swung
    const double ratio = max_dE / max_ke;
    std::printf("[measured] free swing 2 s, h = %.3g ms, %s: max|dE| = %.4g J, max KE = %.4g J, ratio %.3g\n",
                plant.substepSize() * 1e3, term == GyroscopicTerm::Midpoint ? "midpoint" : "ODE implicit", max_dE,
                max_ke, ratio);
    return ratio;
  };
  const double one_step = drift(1, GyroscopicTerm::Midpoint);
  const double half_ms = drift(5, GyroscopicTerm::Midpoint);
  const double quarter_ms = drift(10, GyroscopicTerm::Midpoint);
  EXPECT_LT(one_step, 0.02);
  EXPECT_LT(half_ms, 0.002);
  EXPECT_LT(quarter_ms, 0.65 * half_ms);
  const double ode_one_step = drift(1, GyroscopicTerm::OdeImplicit);
  const double ode_half_ms = drift(5, GyroscopicTerm::OdeImplicit);
  EXPECT_LT(ode_half_ms, 0.02);
  EXPECT_GT(ode_one_step, 3.0 * one_step);  // what the midpoint term is for
}

}  // namespace
}  // namespace surfctl
