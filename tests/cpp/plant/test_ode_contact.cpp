// The ODE plant in contact: press tests against the spring law F = K_e · depth (an isolated
// rail and the whole arm under computed torque), a tip leaving the surface, Coulomb friction,
// and the contact events of links, the tip, obstacles and the surface.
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

// ---------------------------------------------------------------------------- press tests

// The contact of the 1 kg rail: stiffness K, critically damped (c_e = 2√(K m)), tip radius r.
OdePlantOptions criticalRailContact(double K, double r) {
  OdePlantOptions opt;
  opt.stiffness = K;
  opt.damping = 2.0 * std::sqrt(K * 1.0);
  opt.tip_radius = r;
  return opt;
}

TEST(OdePlant, IsolatedRailPressSettlesAtForceOverStiffness) {
  // A 1 kg carriage on a slider along −N, pushed by a constant 2 N (plus its gravity
  // compensation), against the paper's ellipsoid: the isolated spring. Critically
  // damped contact (c_e = 2√(K m)), 3 s. Expect depth = F/K_e and F_n = K_e·depth, 1 %.
  const Ellipsoid surface = paperEllipsoid();
  const double F = 2.0, r = 0.005, gap = 0.01;
  for (double K : kStiffnesses) {
    double worst_depth = 0.0, worst_force = 0.0;
    for (const SurfacePoint& sp : kPressPoints) {
      const Eigen::Vector3d p = surface.point(sp.s1, sp.s2), N = surface.normal(sp.s1, sp.s2);
      RobotModel rail = railAt(p, N, r, gap);
      OdePlant plant(rail, surface, criticalRailContact(K, r));
      Eigen::VectorXd tau(1);
      for (int k = 0; k < 1200; ++k) {
        tau = gravity(rail, plant.q());
        tau[0] += F;
        plant.step(tau);
      }
      const ForceSensorReading& s = plant.forceSensor();
      const double depth = F / K;
      ASSERT_TRUE(s.in_contact) << sp.name;
      EXPECT_EQ(s.contact_substeps, 5);
      EXPECT_NEAR(s.penetration, depth, 0.01 * depth) << sp.name << " K=" << K;
      EXPECT_NEAR(s.normal_force, K * s.penetration, 0.01 * K * s.penetration) << sp.name << " K=" << K;
      EXPECT_NEAR(plant.q()[0], gap + depth, 0.01 * depth) << sp.name << " K=" << K;
      // The tool pushes the surface inwards (−N) with F, and nothing else (frictionless).
      EXPECT_LT((s.force + F * N).norm(), 0.01 * F) << sp.name;
      EXPECT_LT((s.normal - N).norm(), 1e-6) << sp.name;
      EXPECT_LT(s.torque.norm(), 1e-9);
      worst_depth = std::max(worst_depth, std::abs(s.penetration - depth) / depth);
      worst_force = std::max(worst_force, std::abs(s.normal_force - K * s.penetration) / (K * s.penetration));
    }
    std::printf("[measured] rail press K_e = %6.0f N/m: max |depth - F/K|/(F/K) = %.2e, max |F_n - K depth|/(K depth) = %.2e\n",
                K, worst_depth, worst_force);
  }
}



TEST(OdePlant, ArmPressWithComputedTorqueSettlesAtForceOverStiffness) {
  // The PA10 holds its tip against the ellipsoid: τ = M y + C q̇ + G + J_vᵀ F_sensed with
  // y = Kp (q_ref − q) − Kd q̇, q_ref the IK of the tip centre F/K_e inside the surface.
  // The J_vᵀ F term cancels the contact force with the sensor of the previous period, so
  // the arm settles at q_ref only if the sensed force equals what the tip receives (sign,
  // frame, magnitude). Expect depth = F/K_e (1 %) and F_n = K_e·depth (1 %).
  const Ellipsoid surface = paperEllipsoid();
  const double F = 2.0, r = 0.005, Kp = 400.0, Kd = 40.0;
  Eigen::MatrixXd J(6, 7);
  for (double K : kStiffnesses) {
    double worst_depth = 0.0, worst_force = 0.0;
    for (const SurfacePoint& sp : kPressPoints) {
      const Eigen::Vector3d p = surface.point(sp.s1, sp.s2), N = surface.normal(sp.s1, sp.s2);
      RobotModel model = test::pa10(Eigen::Vector3d(0.0, 0.0, 0.1));
      model.setBasePlacement(baseFor(p, N));
      const Eigen::VectorXd q_start = reach(model, p + N * (r + 0.01));
      const Eigen::VectorXd q_ref = reach(model, p + N * (r - F / K), &q_start);
      OdePlantOptions opt;
      opt.stiffness = K;
      opt.tip_radius = r;
      OdePlant plant(model, surface, opt);
      plant.setState(q_start, Eigen::VectorXd::Zero(7));
      RobotData data(model);
      for (int k = 0; k < 600; ++k) {
        const Eigen::VectorXd q = plant.q(), qd = plant.qd();
        const Eigen::VectorXd y = Kp * (q_ref - q) - Kd * qd;
        model.forwardKinematics(data, q);
        model.toolJacobian(data, J);
        const Eigen::VectorXd tau = computedTorque(model, q, qd, y) + J.topRows(3).transpose() * plant.contactForce();
        plant.step(tau);
      }
      const ForceSensorReading& s = plant.forceSensor();
      const double depth = F / K;
      ASSERT_TRUE(s.in_contact) << sp.name << " K=" << K;
      EXPECT_NEAR(s.penetration, depth, 0.01 * depth) << sp.name << " K=" << K;
      EXPECT_NEAR(s.normal_force, K * s.penetration, 0.01 * K * s.penetration) << sp.name << " K=" << K;
      EXPECT_NEAR(s.normal_force, F, 0.01 * F) << sp.name << " K=" << K;
      worst_depth = std::max(worst_depth, std::abs(s.penetration - depth) / depth);
      worst_force = std::max(worst_force, std::abs(s.normal_force - K * s.penetration) / (K * s.penetration));
    }
    std::printf("[measured] arm press  K_e = %6.0f N/m: max |depth - F/K|/(F/K) = %.2e, max |F_n - K depth|/(K depth) = %.2e\n",
                K, worst_depth, worst_force);
  }
}

TEST(OdePlant, TipLeavingTheSurfaceReadsExactlyZeroForce) {
  const Ellipsoid surface = paperEllipsoid();
  const Eigen::Vector3d p = surface.point(-1.2, 0.3), N = surface.normal(-1.2, 0.3);
  RobotModel rail = railAt(p, N, 0.005, 0.002);
  OdePlantOptions opt;
  opt.stiffness = 500.0;
  opt.damping = 2.0 * std::sqrt(500.0);
  OdePlant plant(rail, surface, opt);
  Eigen::VectorXd tau(1);
  for (int k = 0; k < 400; ++k) {
    tau = gravity(rail, plant.q());
    tau[0] += 3.0;
    plant.step(tau);
  }
  ASSERT_TRUE(plant.inContact());
  ASSERT_GT(plant.normalForce(), 2.9);
  // Pull back: once the tip is off, every reading is exactly zero.
  int free_periods = 0;
  for (int k = 0; k < 400; ++k) {
    tau = gravity(rail, plant.q());
    tau[0] -= 3.0;
    plant.step(tau);
    if (plant.forceSensor().gap > 0.0 && !plant.inContact()) {
      ++free_periods;
      EXPECT_EQ(plant.contactForce(), Eigen::Vector3d::Zero());
      EXPECT_EQ(plant.normalForce(), 0.0);
      EXPECT_EQ(plant.forceSensor().torque, Eigen::Vector3d::Zero());
      EXPECT_EQ(plant.penetration(), 0.0);
      EXPECT_EQ(plant.forceSensor().contact_substeps, 0);
      EXPECT_EQ(plant.eventCount(), 0);
    }
  }
  EXPECT_GT(free_periods, 300);
  EXPECT_GT(plant.forceSensor().gap, 0.05);
}

/// A 2-DOF gantry: a slider along base x carrying a slider along base z, 1 kg each, the
/// tool point 0.1 m ahead of the second carriage.
const char* kGantryUrdf = R"(<?xml version="1.0"?>
<robot name="gantry">
  <link name="base_link"/>
  <joint name="slide_x" type="prismatic">
    <parent link="base_link"/><child link="cart_x"/><origin xyz="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" velocity="1" effort="100"/>
  </joint>
  <link name="cart_x">
    <inertial><mass value="1.0"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="slide_z" type="prismatic">
    <parent link="cart_x"/><child link="cart_z"/><origin xyz="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="1" effort="100"/>
  </joint>
  <link name="cart_z">
    <inertial><origin xyz="0 0 0.05"/><mass value="1.0"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="tool_joint" type="fixed">
    <parent link="cart_z"/><child link="tool_link"/><origin xyz="0 0 0.1"/>
  </joint>
  <link name="tool_link"/>
</robot>)";

TEST(OdePlant, FrictionHoldsBelowMuTimesNormalForceAndSlidesAbove) {
  // The gantry presses a horizontal plane patch (normal +z) with 5 N and pushes along x
  // with 1 N for 1 s. μ = 0.5: static friction (limit 2.5 N) holds it. μ = 0.1: it
  // slides against 0.5 N of friction, a = 0.5 N / 2 kg. μ = 0: a = 1 N / 2 kg.
  const double r = 0.005;
  const Plane plane(Eigen::Isometry3d::Identity(), 1.0, 1.0);
  RobotModel gantry = RobotModel::fromUrdfString(kGantryUrdf, "base_link", "tool_link");
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();  // base z down
  T.translation() = Eigen::Vector3d(0.0, 0.0, 0.1 + r + 0.001);
  gantry.setBasePlacement(T);
  for (double mu : {0.5, 0.1, 0.0}) {
    OdePlantOptions opt;
    opt.stiffness = 5000.0;
    opt.damping = 2.0 * std::sqrt(5000.0);
    opt.tip_radius = r;
    opt.friction = mu;
    OdePlant plant(gantry, plane, opt);
    Eigen::VectorXd tau(2);
    // Settle the normal force first, then push sideways.
    for (int k = 0; k < 200; ++k) {
      tau = gravity(gantry, plant.q());
      tau[1] += 5.0;
      plant.step(tau);
    }
    const double x0 = plant.q()[0];
    const int periods = 400;
    for (int k = 0; k < periods; ++k) {
      tau = gravity(gantry, plant.q());
      tau[0] += 1.0;
      tau[1] += 5.0;
      plant.step(tau);
    }
    const double t = periods * plant.period();
    const double dx = plant.q()[0] - x0;
    const ForceSensorReading& s = plant.forceSensor();
    ASSERT_TRUE(s.in_contact);
    EXPECT_NEAR(s.normal_force, 5.0, 0.05);
    if (mu == 0.5) {
      EXPECT_LT(std::abs(dx), 1e-4) << "stick";
      // The tool drags the surface along +x with the 1 N it cannot slide against.
      EXPECT_NEAR(s.force.x(), 1.0, 0.02);
    } else {
      const double a = (1.0 - mu * 5.0) / 2.0;
      EXPECT_NEAR(dx, 0.5 * a * t * t, 0.05 * 0.5 * a * t * t) << "mu = " << mu;
      EXPECT_NEAR(s.force.x(), mu * 5.0, 0.02) << "mu = " << mu;
    }
    // With a tangential force the wrench has a torque about the tool point: the force
    // acts at the contact point, σ below the tip centre along −N.
    const Eigen::Vector3d arm = -(r - s.penetration) * Eigen::Vector3d::UnitZ();
    EXPECT_LT((s.torque - arm.cross(s.force)).norm(), 1e-3 * (1e-3 + s.force.norm() * r)) << "mu = " << mu;
  }
}

TEST(OdePlant, PlanePatchContactExistsOnlyOverThePatch) {
  // The rail pushes a wall-like patch (rotated, translated; a slab behind it) with 2 N:
  // over the patch, also 1 cm inside its edge, it settles at depth F/K_e with
  // F_n = K_e·depth along N; beyond the border, where an infinite plane would have
  // reported the whole travel as penetration, there is no contact at all.
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix() *
               Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(0.7, -0.2, 0.5);
  const double u = 0.2, v = 0.15;
  const Plane patch(T, u, v);
  const Eigen::Vector3d N = T.linear().col(2);
  const double F = 2.0, r = 0.005, gap = 0.01, K = 500.0;
  for (double x : {0.0, u - 0.01, u + 0.02, u + 0.1}) {
    const Eigen::Vector3d p = T * Eigen::Vector3d(x, 0.05, 0.0);
    RobotModel rail = railAt(p, N, r, gap);
    OdePlant plant(rail, patch, criticalRailContact(K, r));
    Eigen::VectorXd tau(1);
    bool ever = false;
    for (int k = 0; k < 400; ++k) {
      tau = gravity(rail, plant.q());
      tau[0] += F;
      plant.step(tau);
      ever = ever || plant.forceSensor().in_contact;
    }
    const ForceSensorReading& s = plant.forceSensor();
    if (x <= u) {
      ASSERT_TRUE(s.in_contact) << "x = " << x;
      EXPECT_NEAR(s.penetration, F / K, 0.01 * F / K) << "x = " << x;
      EXPECT_NEAR(s.normal_force, K * s.penetration, 0.01 * K * s.penetration) << "x = " << x;
      EXPECT_LT((s.normal - N).norm(), 1e-6) << "x = " << x;
    } else {
      EXPECT_FALSE(ever) << "x = " << x << ": contact beyond the border";
      EXPECT_EQ(s.normal_force, 0.0);
      EXPECT_GT(plant.q()[0], gap + 0.05) << "the rail passed the border freely";
    }
  }
}

// ---------------------------------------------------------------------------- events

int linkOf(const RobotModel& m, const char* name) { return m.linkIndex(name); }

TEST(OdePlant, LinkDrivenIntoAnObstacleIsStoppedAndLogged) {
  RobotModel model = test::pa10(Eigen::Vector3d(0.0, 0.0, 0.1));
  const int link4 = linkOf(model, "link4");
  const std::vector<BodySphere> spheres{{link4, Eigen::Vector3d(0.0, 0.0, 0.15), 0.06, "forearm"}};
  Eigen::VectorXd q0(7), q1(7);
  q0 << 0.0, 0.8, 0.0, 1.0, 0.0, 0.5, 0.0;
  q1 = q0;
  q1[0] += 0.8;
  RobotData data(model);
  model.forwardKinematics(data, q1);
  const Eigen::Vector3d target = model.pointPosition(data, link4, spheres[0].center);
  const std::vector<EllipsoidObstacle> obstacles{EllipsoidObstacle(target, Eigen::Vector3d(0.05, 0.05, 0.05))};
  OdePlantOptions opt;
  opt.stiffness = 5000.0;
  opt.damping = 50.0;

  auto drive = [&](OdePlant& plant, int* first_event_step, long long* events_seen) {
    plant.setState(q0, Eigen::VectorXd::Zero(7));
    for (int k = 0; k < 800; ++k) {
      const Eigen::VectorXd y = 100.0 * (q1 - plant.q()) - 20.0 * plant.qd();
      plant.step(computedTorque(model, plant.q(), plant.qd(), y));
      for (int e = 0; e < plant.eventCount(); ++e) {
        const PlantEvent& ev = plant.event(e);
        EXPECT_EQ(ev.type, PlantEventType::LinkObstacleCollision);
        EXPECT_EQ(ev.body_sphere, 0);
        EXPECT_EQ(ev.other, 0);
        EXPECT_EQ(ev.step, k);
        EXPECT_GE(ev.depth, 0.0);
        if (*first_event_step < 0) *first_event_step = k;
        ++*events_seen;
      }
    }
    model.forwardKinematics(data, plant.q());
    return (model.pointPosition(data, link4, spheres[0].center) - target).norm();
  };

  // Without the obstacle the arm reaches q1: the sphere ends on the target.
  OdePlant free_plant(model, farSurface(), opt, spheres);
  int first = -1;
  long long seen = 0;
  EXPECT_LT(drive(free_plant, &first, &seen), 1e-3);
  EXPECT_EQ(seen, 0);
  EXPECT_EQ(free_plant.totalEventCount(), 0);

  // With it, the sphere is stopped outside (centre distance > obstacle radius + a
  // margin) and every period of touching is logged.
  OdePlant plant(model, farSurface(), opt, spheres, obstacles);
  first = -1;
  seen = 0;
  const double dist = drive(plant, &first, &seen);
  EXPECT_GT(dist, 0.07) << "the link went through the obstacle";
  EXPECT_GT(first, 0);
  EXPECT_GT(seen, 100);
  EXPECT_EQ(plant.totalEventCount(), seen);
  std::printf("[measured] link stopped by obstacle: sphere centre %.4f m from the obstacle centre (touching at %.4f)\n",
              dist, 0.05 + 0.06);
}

TEST(OdePlant, LogsTipObstacleLinkSurfaceAndLinkLinkContactsButNotAdjacentLinks) {
  RobotModel model = test::pa10(Eigen::Vector3d(0.0, 0.0, 0.1));
  Eigen::VectorXd q(7);
  q << 0.2, 0.5, 0.1, 2.4, 0.0, 0.4, 0.0;
  RobotData data(model);
  model.forwardKinematics(data, q);
  const int link2 = linkOf(model, "link2"), link3 = linkOf(model, "link3"), link4 = linkOf(model, "link4"),
            link6 = linkOf(model, "link6");
  const std::vector<BodySphere> spheres{
      {link2, Eigen::Vector3d(0.0, 0.0, 0.2), 0.1, "upper arm"},   // 0: meets 2 (elbow folded at 2.4 rad)
      {link3, Eigen::Vector3d(0.0, 0.0, 0.12), 0.08, "elbow"},     // 1: overlaps 2, but adjacent: no event
      {link4, Eigen::Vector3d(0.0, 0.0, 0.2), 0.1, "forearm"},     // 2
      {link6, Eigen::Vector3d(0.0, 0.0, 0.0), 0.05, "wrist"},      // 3: inside the surface
  };
  // Sanity of the setup: 0–2 and 1–2 overlap.
  auto world = [&](int i) { return model.pointPosition(data, spheres[i].link, spheres[i].center); };
  ASSERT_LT((world(0) - world(2)).norm(), 0.2);
  ASSERT_LT((world(1) - world(2)).norm(), 0.18);
  // A small working surface beside the wrist sphere (0.02 m deep), away from the rest.
  const Sphere surface(world(3) + 0.06 * model.linkPose(data, link4).linear().col(1), 0.03);
  const Eigen::Vector3d tip = model.toolPoint(data);
  const std::vector<EllipsoidObstacle> obstacles{
      EllipsoidObstacle(Eigen::Vector3d(5.0, 5.0, 5.0), Eigen::Vector3d(0.1, 0.1, 0.1)),  // 0: far away
      EllipsoidObstacle(tip + Eigen::Vector3d(0.02, 0.0, 0.0), Eigen::Vector3d(0.03, 0.04, 0.05)),  // 1: at the tip
  };
  OdePlant plant(model, surface, OdePlantOptions(), spheres, obstacles);
  plant.setState(q, Eigen::VectorXd::Zero(7));
  plant.step(gravity(model, plant.q()));
  bool tip_obstacle = false, wrist_surface = false, arm_arm = false;
  for (int e = 0; e < plant.eventCount(); ++e) {
    const PlantEvent& ev = plant.event(e);
    EXPECT_EQ(ev.step, 0);
    EXPECT_EQ(ev.substep, 0);
    EXPECT_GT(ev.depth, 0.0);
    switch (ev.type) {
      case PlantEventType::TipObstacleCollision:
        tip_obstacle = ev.body_sphere == -1 && ev.other == 1;
        break;
      case PlantEventType::LinkSurfaceCollision:
        wrist_surface = ev.body_sphere == 3 && ev.other == -1;
        break;
      case PlantEventType::LinkLinkCollision:
        arm_arm = ev.body_sphere == 0 && ev.other == 2;
        break;
      default:
        ADD_FAILURE() << "unexpected event type " << static_cast<int>(ev.type);
    }
  }
  EXPECT_EQ(plant.eventCount(), 3);
  EXPECT_TRUE(tip_obstacle);
  EXPECT_TRUE(wrist_surface);
  EXPECT_TRUE(arm_arm);
  EXPECT_LE(plant.eventCount(), plant.eventCapacity());
  EXPECT_THROW(plant.event(3), std::out_of_range);
  // The tip is not on the working surface: no force.
  EXPECT_FALSE(plant.inContact());
}

}  // namespace
}  // namespace surfctl
