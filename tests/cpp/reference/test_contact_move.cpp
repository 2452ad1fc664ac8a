// planContactMove (contact_move.hpp; docs/navigation.md §4.2): a move whose tip-only route
// takes the arm's body under an obstacle is re-planned around it, and the refusals name the
// link, the obstacle and the clearance when nothing works.
//
// The case is built for it: the paper's robot at its target, a move 0.5 rad left and 0.3 rad
// down on the front of the ellipsoid, planned for the tip alone (no obstacle standoff, so
// the route is the straight segment); an obstacle of radius 0.035 m is put where the forearm
// (the body sphere link5/2/7) stands halfway along that route, 0.2 m and more off the surface.
// The tip never comes near it; the body does.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "surfctl/reference/contact_move.hpp"
#include "surfctl/scenario/scenario_builder.hpp"
#include "test_support.hpp"

namespace surfctl {
namespace {

struct ShadowCase {
  BuiltScenario built = buildScenario(test::paperSpec());
  Eigen::Vector2d from, to;
  ContactMoveOptions options;
  Eigen::Vector3d obstacle_center = Eigen::Vector3d::Zero();
  LiftedPath before;  ///< the straight route lifted before the obstacle was added

  ShadowCase() {
    from = built.target.params;
    to = from + Eigen::Vector2d(-0.5, -0.3);
    options.route.standoff_weight = 0.0;  // the tip-only route: the straight segment
    const SurfaceRoute route = planSurfaceRoute(built.scene, built.belt, from, to, options.route);
    before = liftPath(built.model, built.scene, built.belt, *route.path, built.target.q, options.lifting);
    RobotData data(built.model);
    built.model.forwardKinematics(data, before.q_nodes.col(before.q_nodes.cols() / 2));
    for (const BodySphere& s : built.scene.body_spheres) {
      if (s.name == "link5/2/7") obstacle_center = built.model.linkPose(data, s.link) * s.center;
    }
    built.scene.obstacles.emplace_back(obstacle_center, Eigen::Vector3d::Constant(0.035));
  }
};

const ShadowCase& shadowCase() {
  static const ShadowCase c;
  return c;
}

/// Brute force over the lifted nodes: the smallest clearance of every body sphere to obstacle `o`.
double bodyClearanceTo(const BuiltScenario& b, const LiftedPath& lifted, std::size_t o) {
  RobotData data(b.model);
  double worst = INFINITY;
  for (int k = 0; k < lifted.q_nodes.cols(); ++k) {
    b.model.forwardKinematics(data, lifted.q_nodes.col(k));
    for (const BodySphere& s : b.scene.body_spheres) {
      const Eigen::Vector3d c = b.model.linkPose(data, s.link) * s.center;
      worst = std::min(worst, b.scene.obstacles[o].clearance(c, s.radius).value);
    }
  }
  return worst;
}

TEST(ContactMove, TheTipOnlyRouteTakesTheBodyUnderTheObstacle) {
  const ShadowCase& c = shadowCase();
  ASSERT_GT(c.obstacle_center.norm(), 0.0) << "no body sphere link5/2/7";
  const std::size_t o = c.built.scene.obstacles.size() - 1;
  // The obstacle stands off the surface, clear of the tip everywhere on the route.
  EXPECT_GE(c.built.belt.surface().signedDistance(c.obstacle_center), 0.15);
  const SurfaceRoute route = planSurfaceRoute(c.built.scene, c.built.belt, c.from, c.to, c.options.route);
  EXPECT_EQ(route.path->waypoints().size(), 2u);  // straight
  EXPECT_GE(pathTipClearance(c.built.scene, c.built.belt, *route.path).min_clearance, 0.1);
  // Without the obstacle the body passes through where it now stands.
  EXPECT_LT(bodyClearanceTo(c.built, c.before, o), -0.03);
  try {
    liftPath(c.built.model, c.built.scene, c.built.belt, *route.path, c.built.target.q, c.options.lifting);
    ADD_FAILURE() << "the straight route lifted";
  } catch (const BodyClearanceError& e) {
    const std::string what = e.what();
    std::printf("the straight route: %s\n", what.c_str());
    EXPECT_NE(e.pair().find("x obstacle " + std::to_string(o)), std::string::npos) << e.pair();
    EXPECT_LT(e.clearance(), c.options.lifting.clearance_margin);
    EXPECT_GT(e.u(), 0.1);
    EXPECT_LT(e.u(), 0.9);
    EXPECT_NE(what.find(e.pair()), std::string::npos) << what;
  }
}

TEST(ContactMove, TheRePlanGoesAroundTheBodysObstacle) {
  const ShadowCase& c = shadowCase();
  const std::size_t o = c.built.scene.obstacles.size() - 1;
  const ContactMove m = planContactMove(c.built.model, c.built.scene, c.built.belt, c.from, c.to, c.built.target.q,
                                        c.options);
  std::printf("re-planned %d times, %zu keep-outs, %zu waypoints, T = %.2f s, min clearance %.4f m (%s), body to "
              "the obstacle %.4f m\n", m.replans, m.keep_outs.size(), m.route.path->waypoints().size(),
              m.lifted.duration, m.lifted.min_clearance, m.lifted.min_clearance_pair.c_str(),
              bodyClearanceTo(c.built, m.lifted, o));
  EXPECT_GE(m.replans, 1);
  ASSERT_FALSE(m.keep_outs.empty());
  EXPECT_NE(m.keep_outs[0].what.find("the arm's body ('link"), std::string::npos) << m.keep_outs[0].what;
  // Every node of the reference keeps the margin from the obstacle (brute force over the
  // body spheres), and the route ends where it was asked to.
  EXPECT_GE(bodyClearanceTo(c.built, m.lifted, o), c.options.lifting.clearance_margin);
  EXPECT_GE(m.lifted.min_clearance, c.options.lifting.clearance_margin);
  EXPECT_LE((m.route.path->params(0.0) - c.from).norm(), 1e-12);
  EXPECT_LE((m.route.path->params(1.0) - c.to).norm(), 1e-12);
  // The route keeps its tip out of every keep-out by the margin.
  for (int k = 0; k <= 2000; ++k) {
    const Eigen::Vector2d s = m.route.path->params(k / 2000.0);
    const Eigen::Vector3d x = c.built.belt.tipCenterAt(s.x(), s.y(), c.built.belt.delta());
    for (const RouteKeepOut& ko : m.keep_outs) {
      ASSERT_GE((x - ko.center).norm() - ko.radius, c.options.route.clearance_margin - 1e-9) << k;
    }
  }
  // Regression: measured 1 re-plan, 7 waypoints, body clearance 0.0278 m.
  EXPECT_LE(m.replans, 2);
}

TEST(ContactMove, RefusalsNameTheLinkTheObstacleAndTheClearance) {
  const ShadowCase& c = shadowCase();
  ContactMoveOptions no_replan = c.options;
  no_replan.max_replans = 0;
  try {
    planContactMove(c.built.model, c.built.scene, c.built.belt, c.from, c.to, c.built.target.q, no_replan);
    ADD_FAILURE() << "accepted without re-planning";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("cannot be tracked: liftPath: the reference cannot be kept collision-free at u = ", 0), 0u)
        << what;
    EXPECT_NE(what.find("x obstacle 2' = 0.0"), std::string::npos) << what;
    EXPECT_NE(what.find("no route keeps the arm's body clear"), std::string::npos) << what;
  }
  // A violation at the move's start cannot be routed around: an obstacle on the forearm there.
  ShadowCase at_start;
  RobotData data(at_start.built.model);
  at_start.built.model.forwardKinematics(data, at_start.built.target.q);
  for (const BodySphere& s : at_start.built.scene.body_spheres) {
    if (s.name == "link5/2/7") {
      at_start.built.scene.obstacles.back() =
          EllipsoidObstacle(at_start.built.model.linkPose(data, s.link) * s.center, Eigen::Vector3d::Constant(0.01));
    }
  }
  try {
    planContactMove(at_start.built.model, at_start.built.scene, at_start.built.belt, at_start.from, at_start.to,
                    at_start.built.target.q, at_start.options);
    ADD_FAILURE() << "accepted a move that starts in collision";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("at u = 0.0000: clearance 'link5/"), std::string::npos) << what;
    EXPECT_NE(what.find("x obstacle 2'"), std::string::npos) << what;
    EXPECT_NE(what.find("m from an end of the move, too close to route around"), std::string::npos) << what;
  }
  // Bad options.
  ContactMoveOptions bad = c.options;
  bad.max_replans = -1;
  EXPECT_THROW(planContactMove(c.built.model, c.built.scene, c.built.belt, c.from, c.to, c.built.target.q, bad),
               std::invalid_argument);
  bad = c.options;
  bad.keep_out_growth = 1.0;
  EXPECT_THROW(planContactMove(c.built.model, c.built.scene, c.built.belt, c.from, c.to, c.built.target.q, bad),
               std::invalid_argument);
  bad = c.options;
  bad.keep_out_radius = NAN;
  EXPECT_THROW(planContactMove(c.built.model, c.built.scene, c.built.belt, c.from, c.to, c.built.target.q, bad),
               std::invalid_argument);
  bad = c.options;
  bad.route.keep_outs.push_back({Eigen::Vector3d::Zero(), -1.0, "bad"});
  try {
    planContactMove(c.built.model, c.built.scene, c.built.belt, c.from, c.to, c.built.target.q, bad);
    ADD_FAILURE() << "accepted a keep-out of radius -1";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("keep_outs[0] has centre (0.0, 0.0, 0.0) and radius -1.0"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace surfctl
