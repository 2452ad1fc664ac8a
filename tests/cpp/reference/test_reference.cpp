// The reference generators of docs/design.md §2.7: the point-stabilization target
// (solveSurfaceTarget), paths in (s1, s2) (EllipsePath, RasterPath), their lifting to a
// joint reference (liftPath) and the JointTrajectory it produces — on the paper's scenario
// (docs/scenario.md).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <random>
#include <string>

#include "alloc_counter.hpp"
#include "surfctl/geometry/body_sphere_covering.hpp"
#include "surfctl/geometry/clearance_query.hpp"
#include "surfctl/geometry/ellipsoid.hpp"
#include "surfctl/reference/joint_trajectory.hpp"
#include "surfctl/reference/path_lifting.hpp"
#include "surfctl/reference/surface_ik.hpp"
#include "surfctl/reference/surface_path.hpp"
#include "surfctl/scenario/scenario_builder.hpp"
#include "test_support.hpp"

namespace surfctl {
namespace {

// ------------------------------------------------------------------ the paper's scenario

const Eigen::Vector3d kTarget = test::paperSpec().task.target;
const Eigen::Vector3d kStart = *test::paperSpec().task.start_tool_position;

struct Scenario {
  RobotModel model;
  Scene scene;
  BeltZone belt;
};

/// The robot, scene and belt zone of paper.toml (no IK: the tests here exercise it).
Scenario paperScenario() {
  const ScenarioSpec& paper = test::paperSpec();
  RobotModel model = buildRobotModel(paper);
  Scene scene = buildScene(paper, model, buildSurface(paper));
  BeltZone belt(*scene.surface, paper.task.delta, paper.epsD(), scene.tip_radius);
  return Scenario{model, scene, belt};
}

/// Every clearance of the scene at q.
double minClearance(const RobotModel& model, const Scene& scene, const Eigen::VectorXd& q,
                    std::string* pair = nullptr) {
  ClearanceQuery query(model, scene);
  RobotData data(model);
  model.forwardKinematics(data, q);
  query.evaluate(model, data);
  if (pair) *pair = query.describe(query.argmin());
  return query.minValue();
}

/// Independent check of a solution: tip on level δ above its projection, axis along −N.
void expectOnLevel(const RobotModel& model, const BeltZone& belt, const Eigen::VectorXd& q, const Eigen::Vector3d& tip,
                   const Eigen::Vector3d& axis, double tol) {
  const Eigen::Isometry3d T = test::toolPoseAt(model, q);
  EXPECT_LE((T.translation() - tip).norm(), tol);
  EXPECT_NEAR(belt.h(T.translation()), belt.delta(), tol);
  const double angle = std::atan2(T.linear().col(2).cross(axis).norm(), T.linear().col(2).dot(axis));
  EXPECT_LE(angle, tol);
}

void expectFeasible(const RobotModel& model, const Scene& scene, const SurfaceIkResult& r, double joint_margin,
                    double clearance_margin) {
  for (int i = 0; i < model.dof(); ++i) {
    EXPECT_GE(r.q[i], model.positionLower()[i] + joint_margin) << "joint " << i;
    EXPECT_LE(r.q[i], model.positionUpper()[i] - joint_margin) << "joint " << i;
  }
  EXPECT_GT(minClearance(model, scene, r.q), clearance_margin);
}

// ------------------------------------------------------------------ surface IK

TEST(SurfaceIk, PaperTargetAndStartSolveWithMargin) {
  Scenario s = paperScenario();
  const SurfaceIkOptions options;
  for (const Eigen::Vector3d& p : {kTarget, kStart}) {
    const SurfaceIkResult r = solveSurfaceTarget(s.model, s.scene, s.belt, p);
    std::printf("[ IK ] point (%g, %g, %g): (s1, s2) = (%.4f, %.4f), position error %.2e m, axis error %.2e rad,\n"
                "       min joint margin %.3f rad (%s, normalized %.3f), min clearance %.4f m ('%s'), seed %d, "
                "%d/%d seeds feasible\n",
                p.x(), p.y(), p.z(), r.params[0], r.params[1], r.position_error, r.axis_error, r.min_joint_margin,
                s.model.joints()[static_cast<std::size_t>(r.min_joint_margin_joint)].name.c_str(),
                r.min_normalized_joint_margin, r.min_clearance, r.min_clearance_pair.c_str(), r.seed_index,
                r.feasible_seeds, r.seeds_tried);
    EXPECT_LE(r.position_error, 1e-9);
    EXPECT_LE(r.axis_error, 1e-9);
    EXPECT_GE(r.min_joint_margin, options.joint_margin);
    EXPECT_GT(r.min_clearance, options.clearance_margin);
    // The projection of the point is the target.
    EXPECT_LE((s.belt.surface().project(p).params - r.params).norm(), 1e-12);
    expectOnLevel(s.model, s.belt, r.q, r.tip_target, r.axis_target, 1e-9);
    expectFeasible(s.model, s.scene, r, options.joint_margin, options.clearance_margin);
  }
}

TEST(SurfaceIk, ToolTargetInFreeSpace) {
  // The paper's start position is off the surface (~0.2 m out); the tool points at it.
  Scenario s = paperScenario();
  const Projection proj = s.scene.surface->project(kStart);
  const SurfaceIkResult r = solveToolTarget(s.model, s.scene, kStart, -2.0 * proj.normal);
  std::printf("[ IK ] start in free space: min joint margin %.3f rad, min clearance %.4f m ('%s')\n",
              r.min_joint_margin, r.min_clearance, r.min_clearance_pair.c_str());
  EXPECT_LE(r.position_error, 1e-9);
  EXPECT_LE(r.axis_error, 1e-9);
  EXPECT_LE((r.params - proj.params).norm(), 1e-12);
  RobotData data(s.model);
  s.model.forwardKinematics(data, r.q);
  EXPECT_LE((s.model.toolPoint(data) - kStart).norm(), 1e-9);
  EXPECT_LE((s.model.toolPose(data).linear().col(2) + proj.normal).norm(), 1e-9);
  expectFeasible(s.model, s.scene, r, 0.1, 0.02);
  EXPECT_THROW(solveToolTarget(s.model, s.scene, kStart, Eigen::Vector3d::Zero()), std::invalid_argument);
}

TEST(SurfaceIk, IsDeterministicAndUsesTheCallerSeed) {
  Scenario s = paperScenario();
  const SurfaceIkResult a = solveSurfaceTarget(s.model, s.scene, s.belt, kTarget);
  const SurfaceIkResult b = solveSurfaceTarget(s.model, s.scene, s.belt, kTarget);
  EXPECT_EQ((a.q - b.q).cwiseAbs().maxCoeff(), 0.0);
  // A caller seed that already solves the task well is kept (it is tried first and ties go
  // to the earlier seed; here it is the same optimum).
  const SurfaceIkResult c = solveSurfaceTarget(s.model, s.scene, s.belt, kTarget, a.q);
  EXPECT_LE(c.position_error, 1e-9);
  EXPECT_GE(c.min_normalized_joint_margin, a.min_normalized_joint_margin - 0.05);
  EXPECT_EQ(c.seeds_tried, a.seeds_tried + 1);
}

TEST(SurfaceIk, RandomReachablePointsOnTheFrontSolve) {
  Scenario s = paperScenario();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> s1(-2.6, -0.55), s2(-0.5, 0.7);
  int solved = 0, tried = 0;
  while (solved < 12 && tried < 40) {
    const Eigen::Vector2d target(s1(rng), s2(rng));
    const Eigen::Vector3d tip = s.belt.tipCenterAt(target.x(), target.y(), s.belt.delta());
    // Points inside a region's footprint or in an obstacle's shadow (the tool stands along
    // the normal: the wrist is ~0.2 m out, the forearm beyond) have no solution with margin;
    // skip those (the next test checks that such targets throw).
    const Eigen::Vector3d normal = s.belt.surface().normal(target.x(), target.y());
    bool clear = true;
    for (const SurfaceRegion& r : s.scene.regions) clear = clear && r.clearance(tip, 0.005).value > 0.05;
    for (double out = 0.0; out <= 0.45; out += 0.05) {
      for (const EllipsoidObstacle& o : s.scene.obstacles) {
        clear = clear && o.clearance(tip + out * normal, 0.005).value > 0.12;
      }
    }
    if (!clear) continue;
    ++tried;
    const SurfaceIkResult r = solveSurfaceTarget(s.model, s.scene, s.belt, target);
    EXPECT_LE(r.position_error, 1e-9);
    EXPECT_LE(r.axis_error, 1e-9);
    expectOnLevel(s.model, s.belt, r.q, r.tip_target, r.axis_target, 1e-9);
    expectFeasible(s.model, s.scene, r, 0.1, 0.02);
    ++solved;
  }
  EXPECT_GE(solved, 12);
}

std::string solveError(const Scenario& s, const Eigen::Vector3d& p) {
  try {
    solveSurfaceTarget(s.model, s.scene, s.belt, p);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(SurfaceIk, UnreachableTargetsThrowNamingTheCondition) {
  Scenario s = paperScenario();
  // Behind the ellipsoid, seen from the base: the arm would have to pass through it.
  const std::string behind = solveError(s, Eigen::Vector3d(0.0, 0.25, 0.0));
  std::printf("[ IK ] behind: %s\n", behind.c_str());
  ASSERT_FALSE(behind.empty());
  EXPECT_TRUE(behind.find("clearance '") != std::string::npos || behind.find("did not converge") != std::string::npos)
      << behind;
  // A point 3 m away projects onto the far end of the ellipsoid, out of reach.
  const std::string far = solveError(s, Eigen::Vector3d(3.0, 0.0, 0.0));
  std::printf("[ IK ] far: %s\n", far.c_str());
  EXPECT_NE(far.find("task did not converge: position error"), std::string::npos) << far;
  // Which half of the task failed, and by how much.
  EXPECT_NE(far.find("the position could not be met: the tip centre stays "), std::string::npos) << far;
  EXPECT_NE(far.find(" m from the target"), std::string::npos) << far;
  EXPECT_NE(far.find("; the target is probably out of reach"), std::string::npos) << far;
  // The orientation half alone: a position tolerance every candidate meets and an axis
  // tolerance none can (the branch a reachable point with an impossible tool axis takes).
  SurfaceIkOptions strict;
  strict.position_tolerance = 10.0;
  strict.axis_tolerance = 1e-300;
  strict.polish_iterations = 1;
  std::string axis_only;
  try {
    solveSurfaceTarget(s.model, s.scene, s.belt, kTarget, Eigen::VectorXd(), strict);
  } catch (const std::runtime_error& e) {
    axis_only = e.what();
  }
  EXPECT_EQ(axis_only.find("the position could not be met"), std::string::npos) << axis_only;
  EXPECT_NE(axis_only.find("the orientation could not be met: the tool axis stays "), std::string::npos) << axis_only;
  EXPECT_NE(axis_only.find(" rad from the surface normal; the target is reachable only with another tool orientation"),
            std::string::npos)
      << axis_only;
  // Inside a surface region: the tip itself violates the clearance.
  const std::string region = solveError(s, Eigen::Vector3d(-0.33, -0.3, -0.18));
  std::printf("[ IK ] region: %s\n", region.c_str());
  EXPECT_NE(region.find("tip x region 2"), std::string::npos) << region;
}

TEST(SurfaceIk, RejectsBadInputs) {
  Scenario s = paperScenario();
  EXPECT_THROW(solveSurfaceTarget(s.model, s.scene, s.belt, kTarget, Eigen::VectorXd::Zero(3)), std::invalid_argument);
  EXPECT_THROW(solveSurfaceTarget(s.model, s.scene, s.belt, Eigen::Vector2d(0.0, 2.0)), std::invalid_argument);
  SurfaceIkOptions bad;
  bad.joint_margin = -1.0;
  try {
    solveSurfaceTarget(s.model, s.scene, s.belt, kTarget, Eigen::VectorXd(), bad);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("joint_margin = -1"), std::string::npos) << e.what();
  }
}

TEST(SurfaceTask, JacobianMatchesFiniteDifferences) {
  const RobotModel model = test::pa10();
  RobotData data(model);
  std::mt19937 rng(3);
  SurfaceTask task(model.dof());
  const Eigen::Vector3d p_d(0.3, 0.2, 0.9), a_d = Eigen::Vector3d(0.2, -0.3, -1.0).normalized();
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::VectorXd q = test::randomConfiguration(model, rng);
    model.forwardKinematics(data, q);
    task.evaluate(model, data, p_d, a_d);
    const Eigen::MatrixXd J = task.jacobian();
    // Position rows: −d(error)/dq. Axis rows: the angular velocity of the axis, so the
    // change of the axis-angle error θ is −(r̂ᵀ J_ω) restricted to the normal plane.
    const auto f = [&](const Eigen::VectorXd& x) {
      model.forwardKinematics(data, x);
      task.evaluate(model, data, p_d, a_d);
      Eigen::VectorXd out(4);
      out << task.error().head<3>(), task.axisError();
      return out;
    };
    const Eigen::MatrixXd fd = test::centralDifference(f, q, 1e-6);
    EXPECT_LE((fd.topRows(3) + J.topRows(3)).cwiseAbs().maxCoeff(), 1e-7);
    model.forwardKinematics(data, q);
    task.evaluate(model, data, p_d, a_d);
    const Eigen::Vector2d r = task.error().tail<2>();
    const Eigen::RowVectorXd dtheta = -(r.transpose() / r.norm()) * J.bottomRows(2);
    EXPECT_LE((fd.row(3) - dtheta).cwiseAbs().maxCoeff(), 1e-6);
  }
}


TEST(SurfaceTask, EvaluateSolveAndMarginCostAreAllocationFree) {
  if (!test::AllocationCounter::available()) GTEST_SKIP() << "allocation counting unavailable (sanitizer build)";
  Scenario s = paperScenario();
  const SurfaceIkResult r = solveSurfaceTarget(s.model, s.scene, s.belt, kTarget);
  SurfaceTask task(7);
  task.setJointWeights(s.model.velocityLimit().cwiseAbs2());
  ClearanceQuery query(s.model, s.scene);
  const MarginCost cost(s.model);
  RobotData data(s.model);
  Eigen::VectorXd q = r.q, dq(7), g(7), out(7);
  q[1] += 0.05;
  test::AllocationCounter counter;
  s.model.forwardKinematics(data, q);
  task.evaluate(s.model, data, r.tip_target, r.axis_target);
  task.solve(task.error(), 0.05, 0.05, dq);
  query.evaluate(s.model, data, 0.1);
  cost.evaluate(s.model, data, q, query, g);
  task.projectOntoNullSpace(g, 0.0, 0.05, out);
  EXPECT_EQ(counter.count(), 0u);
  // The null-space direction does not move the task.
  EXPECT_LE((task.jacobian() * out).norm(), 1e-10 * std::max(1.0, out.norm()));
}

TEST(MarginCost, GradientMatchesFiniteDifferences) {
  Scenario s = paperScenario();
  const SurfaceIkResult r = solveSurfaceTarget(s.model, s.scene, s.belt, kTarget);
  MarginCostOptions options;
  // Wide influences so that every term (joint barrier, clearance barriers, singularity) is active.
  options.joint_influence = 1.2;
  options.clearance_influence = 0.3;
  options.singular_influence = 0.5;
  const MarginCost cost(s.model, options);
  ClearanceQuery query(s.model, s.scene);
  RobotData data(s.model);
  Eigen::VectorXd g(7);
  const auto f = [&](const Eigen::VectorXd& q) {
    s.model.forwardKinematics(data, q);
    query.evaluate(s.model, data);
    Eigen::VectorXd out(1);
    out[0] = cost.evaluate(s.model, data, q, query, g);
    return out;
  };
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> d(-0.2, 0.2);
  for (int trial = 0; trial < 3; ++trial) {
    Eigen::VectorXd q = r.q;
    for (int i = 0; i < 7; ++i) q[i] += d(rng);
    const Eigen::MatrixXd fd = test::centralDifference(f, q, 1e-6);
    f(q);
    EXPECT_LE((fd.row(0).transpose() - g).cwiseAbs().maxCoeff(), 1e-5 * std::max(1.0, g.norm())) << g.transpose();
  }
}

// ------------------------------------------------------------------ paths in (s1, s2)

void expectDerivativesMatch(const SurfacePath& path) {
  const double h = 1e-6;
  for (int k = 1; k < 200; ++k) {
    const double u = k / 200.0;
    const Eigen::Vector2d d1 = (path.params(u + h) - path.params(u - h)) / (2 * h);
    const Eigen::Vector2d d2 = (path.derivative(u + h) - path.derivative(u - h)) / (2 * h);
    const double scale1 = std::max(1.0, path.derivative(u).norm());
    const double scale2 = std::max(1.0, path.secondDerivative(u).norm());
    EXPECT_LE((d1 - path.derivative(u)).norm(), 1e-7 * scale1) << path.describe() << " u = " << u;
    EXPECT_LE((d2 - path.secondDerivative(u)).norm(), 1e-6 * scale2) << path.describe() << " u = " << u;
  }
}

TEST(SurfacePath, EllipseDerivativesAndClosure) {
  for (bool reverse : {false, true}) {
    const EllipsePath path(Eigen::Vector2d(-1.1, 0.3), Eigen::Vector2d(0.3, 0.25), 0.7, reverse);
    expectDerivativesMatch(path);
    EXPECT_TRUE(path.closed());
    EXPECT_LE((path.params(0.0) - path.params(1.0)).norm(), 1e-15);
    EXPECT_LE((path.derivative(0.0) - path.derivative(1.0)).norm(), 1e-12);
    EXPECT_LE((path.params(0.0) - Eigen::Vector2d(-1.1 + 0.3 * std::cos(0.7), 0.3 + 0.25 * std::sin(0.7))).norm(), 1e-15);
  }
}

TEST(SurfacePath, RasterGeometryIsC2) {
  const RasterPath path(Eigen::Vector2d(-1.2, 0.1), 0.4, 0.3, 4);
  expectDerivativesMatch(path);
  EXPECT_FALSE(path.closed());
  EXPECT_NEAR(path.spacing(), 0.1, 1e-15);
  EXPECT_LE((path.params(0.0) - Eigen::Vector2d(-1.2, 0.1)).norm(), 1e-15);
  // Four passes: the last one (odd) runs back to the near side at the top.
  EXPECT_LE((path.params(1.0) - Eigen::Vector2d(-1.2, 0.4)).norm(), 1e-12);
  // Constant speed in (s1, s2): |ds/du| = total length.
  // Continuity of s, ds/du and d²s/du² across every pass/turn junction.
  const double period = (path.widthS1() + path.turnLength()) / path.length();
  const double pass = path.widthS1() / path.length();
  for (int k = 0; k < 3; ++k) {
    for (double u : {k * period + pass, (k + 1) * period}) {
      const double e = 1e-9;
      EXPECT_LE((path.params(u + e) - path.params(u - e)).norm(), 1e-8);
      EXPECT_LE((path.derivative(u + e) - path.derivative(u - e)).norm(), 1e-6);
      EXPECT_LE((path.secondDerivative(u + e) - path.secondDerivative(u - e)).norm(), 1e-4);
      // Each turn ends on the next pass line, heading the other way.
      EXPECT_NEAR(path.params((k + 1) * period).y(), 0.1 + (k + 1) * 0.1, 1e-12);
    }
  }
  for (int k = 0; k <= 100; ++k) EXPECT_NEAR(path.derivative(k / 100.0).norm(), path.length(), 1e-9 * path.length());
  // The turns stay within the bulge beyond the rectangle.
  for (int k = 0; k <= 1000; ++k) {
    const Eigen::Vector2d p = path.params(k / 1000.0);
    EXPECT_GE(p.x(), -1.2 - path.bulge() - 1e-12);
    EXPECT_LE(p.x(), -0.8 + path.bulge() + 1e-12);
  }
}

TEST(SurfacePath, RejectsBadInputs) {
  EXPECT_THROW(EllipsePath(Eigen::Vector2d(0, 0), Eigen::Vector2d(0.0, 0.1)), std::invalid_argument);
  EXPECT_THROW(EllipsePath(Eigen::Vector2d(NAN, 0), Eigen::Vector2d(0.1, 0.1)), std::invalid_argument);
  EXPECT_THROW(RasterPath(Eigen::Vector2d(0, 0), 0.4, 0.3, 1), std::invalid_argument);
  try {
    RasterPath(Eigen::Vector2d(0, 0), -0.4, 0.3, 3);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("width_s1 = -0.4"), std::string::npos) << e.what();
  }
  const EllipsePath path(Eigen::Vector2d(0, 0), Eigen::Vector2d(0.1, 0.1));
  EXPECT_THROW(path.params(1.5), std::invalid_argument);
  EXPECT_THROW(path.derivative(-0.1), std::invalid_argument);
  EXPECT_THROW(path.secondDerivative(NAN), std::invalid_argument);
}

// ------------------------------------------------------------------ JointTrajectory

TEST(JointTrajectory, InterpolatesAndClampsAtRest) {
  // Samples of a known smooth motion; the quintic Hermite interpolant reproduces it between
  // samples to O(h⁶), and its derivatives are consistent.
  const double h = 0.01;
  const int count = 101;
  Eigen::MatrixXd q(2, count), qd(2, count), qdd(2, count);
  for (int k = 0; k < count; ++k) {
    const double t = 0.5 + k * h;
    q.col(k) << std::sin(2 * t), t * t * t;
    qd.col(k) << 2 * std::cos(2 * t), 3 * t * t;
    qdd.col(k) << -4 * std::sin(2 * t), 6 * t;
  }
  const JointTrajectory traj(0.5, h, q, qd, qdd);
  EXPECT_DOUBLE_EQ(traj.duration(), 1.0);
  EXPECT_DOUBLE_EQ(traj.endTime(), 1.5);
  Eigen::VectorXd a(2), ad(2), add(2);
  for (double t = 0.5; t <= 1.5; t += 0.00137) {
    traj.sample(t, a, ad, add);
    EXPECT_NEAR(a[0], std::sin(2 * t), 1e-12);
    EXPECT_NEAR(a[1], t * t * t, 1e-12);  // a cubic is reproduced exactly
    EXPECT_NEAR(ad[0], 2 * std::cos(2 * t), 1e-9);
    EXPECT_NEAR(add[0], -4 * std::sin(2 * t), 1e-6);
    EXPECT_NEAR(add[1], 6 * t, 1e-9);
  }
  // At the samples: the stored values.
  traj.sample(traj.time(37), a, ad, add);
  EXPECT_LE((a - q.col(37)).norm(), 1e-14);
  EXPECT_LE((ad - qd.col(37)).norm(), 1e-12);
  EXPECT_LE((add - qdd.col(37)).norm(), 1e-10);
  // Outside: at rest at the end points.
  traj.sample(0.0, a, ad, add);
  EXPECT_EQ(a, q.col(0));
  EXPECT_EQ(ad.norm() + add.norm(), 0.0);
  traj.sample(99.0, a, ad, add);
  EXPECT_EQ(a, q.col(count - 1));
  EXPECT_EQ(ad.norm() + add.norm(), 0.0);
  traj.sample(std::numeric_limits<double>::infinity(), a, ad, add);
  EXPECT_EQ(a, q.col(count - 1));
}

TEST(JointTrajectory, ConstantAndErrors) {
  const Eigen::VectorXd q0 = Eigen::VectorXd::LinSpaced(7, -1.0, 1.0);
  const JointTrajectory c = JointTrajectory::constant(q0);
  EXPECT_EQ(c.duration(), 0.0);
  EXPECT_EQ(c.dof(), 7);
  Eigen::VectorXd q(7), qd(7), qdd(7);
  for (double t : {-1.0, 0.0, 3.0}) {
    c.sample(t, q, qd, qdd);
    EXPECT_EQ(q, q0);
    EXPECT_EQ(qd.norm() + qdd.norm(), 0.0);
  }
  Eigen::VectorXd wrong(3);
  EXPECT_THROW(c.sample(0.0, wrong, qd, qdd), std::invalid_argument);
  EXPECT_THROW(c.sample(NAN, q, qd, qdd), std::invalid_argument);
  const Eigen::MatrixXd m = Eigen::MatrixXd::Zero(2, 3);
  EXPECT_THROW(JointTrajectory(0.0, 0.0, m, m, m), std::invalid_argument);
  EXPECT_THROW(JointTrajectory(0.0, 0.1, m, Eigen::MatrixXd::Zero(2, 2), m), std::invalid_argument);
  Eigen::MatrixXd bad = m;
  bad(1, 2) = NAN;
  try {
    JointTrajectory(0.0, 0.1, m, m, bad);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("qdd(1, 2)"), std::string::npos) << e.what();
  }
}

TEST(JointTrajectory, SampleIsAllocationFree) {
  if (!test::AllocationCounter::available()) GTEST_SKIP() << "allocation counting unavailable (sanitizer build)";
  const Eigen::MatrixXd m = Eigen::MatrixXd::Random(7, 50);
  const JointTrajectory traj(0.0, 0.0025, m, m, m);
  Eigen::VectorXd q(7), qd(7), qdd(7);
  Eigen::MatrixXd out(7, 3);
  test::AllocationCounter counter;
  for (int k = -10; k < 60; ++k) {
    traj.sample(k * 0.0013, q, qd, qdd);
    traj.sample(k * 0.0013, out.col(0), out.col(1), out.col(2));
  }
  EXPECT_EQ(counter.count(), 0u);
}

// ------------------------------------------------------------------ path lifting

/// A loop started at the target (test::paperSpecWithALoopAtTheTarget, docs/scenario.md §4): an
/// ellipse in (s1, s2) on the −y side where the robot is, clear of the regions. (The paper
/// scenario's own loop starts 0.19 m away and is reached by a lead-in, lead_in_path.hpp.)
EllipsePath scenarioPath(const Eigen::Vector2d& target) {
  return dynamic_cast<const EllipsePath&>(*buildSurfacePath(test::paperSpecWithALoopAtTheTarget(), target));
}

TEST(PathLifting, EllipseOnTheFrontTracksTheSurfaceWithinLimits) {
  Scenario s = paperScenario();
  const SurfaceIkResult ik = solveSurfaceTarget(s.model, s.scene, s.belt, kTarget);
  const EllipsePath path = scenarioPath(ik.params);
  const PathClearance pc = pathTipClearance(s.scene, s.belt, path);
  PathLiftingOptions options;
  const LiftedPath lifted = liftPath(s.model, s.scene, s.belt, path, ik.q, options);
  const JointTrajectory& traj = lifted.trajectory;
  std::printf("[ PATH ] %s: tip clearance to regions/obstacles %.4f m (%s at u %.3f)\n", path.describe().c_str(),
              pc.min_clearance, pc.what.c_str(), pc.u);
  std::printf("[ PATH ] T = %.3f s (%d samples), alpha %.2f, max |qd_i|/u_max,i %.4f (%s), min joint margin %.3f rad "
              "(%s at u %.3f),\n         min clearance %.4f m ('%s' at u %.3f), min singular value %.4f, max task error "
              "%.2e m / %.2e rad\n",
              lifted.duration, traj.sampleCount(), lifted.alpha, lifted.max_velocity_ratio,
              s.model.joints()[static_cast<std::size_t>(lifted.max_velocity_joint)].name.c_str(),
              lifted.min_joint_margin,
              s.model.joints()[static_cast<std::size_t>(lifted.min_joint_margin_joint)].name.c_str(),
              lifted.min_joint_margin_u, lifted.min_clearance, lifted.min_clearance_pair.c_str(),
              lifted.min_clearance_u, lifted.min_singular_value, lifted.max_position_error, lifted.max_axis_error);

  EXPECT_NEAR(traj.duration(), lifted.duration, 1e-12);
  EXPECT_LE(lifted.max_velocity_ratio, options.alpha * (1 + 1e-12));
  const Eigen::VectorXd& u_max = s.model.velocityLimit();
  ClearanceQuery query(s.model, s.scene);
  RobotData data(s.model);
  const Eigen::MatrixXd& Q = traj.positions();
  const Eigen::MatrixXd& QD = traj.velocities();
  const Eigen::MatrixXd& QDD = traj.accelerations();
  const double h = traj.period();
  const int count = traj.sampleCount();
  double worst_level = 0, worst_axis = 0, worst_clearance = 1e9, worst_qd = 0, worst_qdd = 0;
  for (int k = 0; k < count; ++k) {
    // Independent check of the task: FK, the belt's level and the surface normal below the tip.
    s.model.forwardKinematics(data, Q.col(k));
    const Eigen::Isometry3d T = s.model.toolPose(data);
    const BeltState st = s.belt.state(T.translation());
    worst_level = std::max(worst_level, std::abs(st.h - s.belt.delta()));
    const Eigen::Vector3d z = T.linear().col(2), a = -st.projection.normal;
    worst_axis = std::max(worst_axis, std::atan2(z.cross(a).norm(), z.dot(a)));
    for (int i = 0; i < 7; ++i) EXPECT_LE(std::abs(QD(i, k)), options.alpha * u_max[i] * (1 + 1e-12));
    query.evaluate(s.model, data);
    worst_clearance = std::min(worst_clearance, query.minValue());
    for (int i = 0; i < 7; ++i) {
      EXPECT_GE(Q(i, k), s.model.positionLower()[i] + options.joint_margin);
      EXPECT_LE(Q(i, k), s.model.positionUpper()[i] - options.joint_margin);
    }
    if (k > 0 && k + 1 < count) {
      // q̇ and q̈ against central differences of the samples (error O(h²)).
      const Eigen::VectorXd fd1 = (Q.col(k + 1) - Q.col(k - 1)) / (2 * h);
      const Eigen::VectorXd fd2 = (QD.col(k + 1) - QD.col(k - 1)) / (2 * h);
      worst_qd = std::max(worst_qd, (fd1 - QD.col(k)).cwiseAbs().maxCoeff());
      worst_qdd = std::max(worst_qdd, (fd2 - QDD.col(k)).cwiseAbs().maxCoeff());
    }
  }
  std::printf("[ PATH ] samples: max |h - delta| %.2e m, max axis error %.2e rad, min clearance %.4f m, "
              "max |qd - FD| %.2e, max |qdd - FD| %.2e\n",
              worst_level, worst_axis, worst_clearance, worst_qd, worst_qdd);
  EXPECT_LE(worst_level, 1e-6);
  EXPECT_LE(worst_axis, 1e-6);
  EXPECT_GT(worst_clearance, options.clearance_margin);
  EXPECT_GT(lifted.min_clearance, options.clearance_margin);
  EXPECT_GE(lifted.min_joint_margin, options.joint_margin);
  // |q̇| reaches ~0.6 rad/s and |q̈| ~0.3 rad/s²; central differences over 2.5 ms agree to
  // O(h²) when q̇, q̈ are the derivatives of q (measured ~1e-6 for both).
  EXPECT_LE(worst_qd, 1e-5);
  EXPECT_LE(worst_qdd, 1e-4);
  // Starts at q0 and at rest; ends at rest.
  EXPECT_LE((Q.col(0) - ik.q).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_EQ(QD.col(0).norm() + QDD.col(0).norm() + QD.col(count - 1).norm() + QDD.col(count - 1).norm(), 0.0);
  EXPECT_LE(QD.col(1).cwiseAbs().maxCoeff(), 1e-6);
  Eigen::VectorXd q(7), qd(7), qdd(7);
  traj.sample(traj.endTime() + 1.0, q, qd, qdd);
  EXPECT_EQ(qd.norm() + qdd.norm(), 0.0);
  // The closed path brings the tip back to the target.
  s.model.forwardKinematics(data, Q.col(count - 1));
  EXPECT_LE((s.model.toolPoint(data) - ik.tip_target).norm(), 1e-9);
  // Deterministic.
  const LiftedPath again = liftPath(s.model, s.scene, s.belt, path, ik.q, options);
  EXPECT_EQ((again.trajectory.positions() - Q).cwiseAbs().maxCoeff(), 0.0);
}

TEST(PathLifting, RasterLiftsToo) {
  Scenario s = paperScenario();
  const SurfaceIkResult target = solveSurfaceTarget(s.model, s.scene, s.belt, kTarget);
  const RasterPath path(target.params - Eigen::Vector2d(0.4, 0.15), 0.4, 0.15, 3);
  const SurfaceIkResult start = solveSurfaceTarget(s.model, s.scene, s.belt, path.params(0.0), target.q);
  const LiftedPath lifted = liftPath(s.model, s.scene, s.belt, path, start.q);
  std::printf("[ PATH ] %s: T = %.3f s, max ratio %.4f, min joint margin %.3f, min clearance %.4f ('%s')\n",
              path.describe().c_str(), lifted.duration, lifted.max_velocity_ratio, lifted.min_joint_margin,
              lifted.min_clearance, lifted.min_clearance_pair.c_str());
  EXPECT_LE(lifted.max_velocity_ratio, 0.5 * (1 + 1e-12));
  EXPECT_LE(lifted.max_position_error, 1e-9);
  EXPECT_LE(lifted.max_axis_error, 1e-9);
}

std::string liftError(const Scenario& s, const SurfacePath& path, const Eigen::VectorXd& q0) {
  try {
    liftPath(s.model, s.scene, s.belt, path, q0);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(PathLifting, RefusesPathsThroughRegionsAndObstacleShadows) {
  Scenario s = paperScenario();
  const SurfaceIkResult ik = solveSurfaceTarget(s.model, s.scene, s.belt, kTarget);
  // A wider ellipse from the target reaches into region 0's footprint.
  const EllipsePath through_region(ik.params - Eigen::Vector2d(0.6, 0.0), Eigen::Vector2d(0.6, 0.2), 0.0);
  const std::string region = liftError(s, through_region, ik.q);
  std::printf("[ PATH ] %s\n", region.c_str());
  EXPECT_NE(region.find("enters surface region 0 at u = 0.4"), std::string::npos) << region;
  EXPECT_LT(pathTipClearance(s.scene, s.belt, through_region).min_clearance, 0.02);
  // An ellipse hanging down from the target crosses region 1; shrunk toward its start
  // (the target, so ik.q stays valid) it clears the region and lifts.
  const EllipsePath down(ik.params - Eigen::Vector2d(0.0, 0.45), Eigen::Vector2d(0.25, 0.45), M_PI / 2);
  EXPECT_NE(liftError(s, down, ik.q).find("enters surface region 1"), std::string::npos);
  const EllipsePath shrunk = shrinkEllipseToClear(s.scene, s.belt, down, 0.03);
  EXPECT_LT(shrunk.radii().y(), 0.45);
  EXPECT_GT(shrunk.radii().y(), 0.3);
  EXPECT_LE((shrunk.params(0.0) - ik.params).norm(), 1e-12);
  EXPECT_GE(pathTipClearance(s.scene, s.belt, shrunk).min_clearance, 0.03);
  const LiftedPath replanned = liftPath(s.model, s.scene, s.belt, shrunk, ik.q);
  std::printf("[ PATH ] re-planned %s: T = %.3f s, min clearance %.4f m ('%s')\n", shrunk.describe().c_str(),
              replanned.duration, replanned.min_clearance, replanned.min_clearance_pair.c_str());
  EXPECT_GT(replanned.min_clearance, 0.02);
  // A path that starts inside a region cannot be shrunk clear.
  const EllipsePath inside(Eigen::Vector2d(-2.05, -0.43) - Eigen::Vector2d(0.2, 0.0), Eigen::Vector2d(0.2, 0.1), 0.0);
  try {
    shrinkEllipseToClear(s.scene, s.belt, inside, 0.03);
    ADD_FAILURE() << "expected a runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("region 2"), std::string::npos) << e.what();
  }
  // Below region 0 and above region 2 the tip is clear, but the arm must reach past
  // obstacle 0 to stand on the normal there.
  const EllipsePath shadow(Eigen::Vector2d(-1.5, 0.0), Eigen::Vector2d(0.5, 0.15), 0.0);
  EXPECT_GT(pathTipClearance(s.scene, s.belt, shadow).min_clearance, 0.05);
  const SurfaceIkResult start = solveSurfaceTarget(s.model, s.scene, s.belt, shadow.params(0.0));
  const std::string blocked = liftError(s, shadow, start.q);
  std::printf("[ PATH ] %s\n", blocked.c_str());
  EXPECT_NE(blocked.find("cannot be kept collision-free at u = "), std::string::npos) << blocked;
  EXPECT_NE(blocked.find("x obstacle 0' = "), std::string::npos) << blocked;
  // A path leaving the latitude range is refused with the u where it does.
  const EllipsePath over_pole(ik.params - Eigen::Vector2d(0.0, 0.3), Eigen::Vector2d(0.1, 1.6), M_PI / 2);
  EXPECT_NE(liftError(s, over_pole, ik.q).find("parameter domain at u = "), std::string::npos);
  // q0 must solve the task at u = 0.
  EXPECT_THROW(liftPath(s.model, s.scene, s.belt, scenarioPath(ik.params), Eigen::VectorXd::Zero(7)),
               std::invalid_argument);
  EXPECT_THROW(liftPath(s.model, s.scene, s.belt, scenarioPath(ik.params), Eigen::VectorXd::Zero(6)),
               std::invalid_argument);
  PathLiftingOptions bad;
  bad.alpha = 1.5;
  EXPECT_THROW(liftPath(s.model, s.scene, s.belt, scenarioPath(ik.params), ik.q, bad), std::invalid_argument);
}

}  // namespace
}  // namespace surfctl
