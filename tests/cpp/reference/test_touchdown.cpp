// The soft touch-down's hover configuration (reference/touchdown.hpp): its gap above the surface,
// its tool point and axis above the target, its family of joint solutions, and the start check.
#include <gtest/gtest.h>

#include "surfctl/reference/touchdown.hpp"
#include "surfctl/scenario/scenario_builder.hpp"
#include "test_support.hpp"

namespace surfctl {
namespace {

TEST(Touchdown, TheHoverGapIsOutsideTheBeltAndAboveTheSurface) {
  const std::shared_ptr<const Surface> surface = buildSurface(test::paperSpec());
  // δ > ε_d: g2 lies δ − ε_d above the surface, the hover point max(δ, 2 cm) beyond it.
  const BeltZone paper(*surface, 0.03, 0.02, 0.005);
  EXPECT_DOUBLE_EQ(hoverGap(paper), 0.01 + 0.03);
  EXPECT_DOUBLE_EQ(hoverInfluence(paper), 0.015);
  // δ < 2 cm: the 2 cm floor.
  EXPECT_DOUBLE_EQ(hoverGap(BeltZone(*surface, 0.01, 0.002, 0.005)), 0.008 + 0.02);
  // ε_d > δ: g2 is inside the surface; the hover point is still above the surface by max(δ, 2 cm).
  EXPECT_DOUBLE_EQ(hoverGap(BeltZone(*surface, 0.02, 0.03, 0.005)), 0.02);
}

TEST(Touchdown, TheHoverConfigurationIsAboveTheTargetInItsFamily) {
  const BuiltScenario s = buildScenario(test::paperSpec());
  ASSERT_TRUE(s.hover.has_value()) << s.hover_problem;
  const SurfaceIkResult& hover = *s.hover;
  RobotData data(s.model);
  s.model.forwardKinematics(data, hover.q);
  const Eigen::Vector3d tip = s.model.toolPoint(data);
  const Projection p = s.belt.surface().project(tip);
  EXPECT_NEAR((p.params - s.target.params).norm(), 0.0, 1e-6) << "on the target's normal";
  EXPECT_NEAR(s.belt.state(tip).gap, hoverGap(s.belt), 1e-6);
  EXPECT_GE(s.belt.h(tip) - 2.0 * s.belt.delta(), 2.0 * hoverInfluence(s.belt) - 1e-9) << "beta_H = 1 there";
  const Eigen::Vector3d axis = s.model.toolPose(data).linear().col(2);
  EXPECT_NEAR(axis.dot(s.target.axis_target), 1.0, 1e-8);
  // The target's own family: a short joint-space move, no joint turned around.
  EXPECT_LT((hover.q - s.plan.q_target).cwiseAbs().maxCoeff(), 0.5);
  EXPECT_EQ(s.plan.q_above, hover.q);
}

TEST(Touchdown, AStartInsideTheBeltCannotHover) {
  const BuiltScenario s = buildScenario(test::paperSpec());
  EXPECT_EQ(hoverStartProblem(s.model, s.belt, s.q0), "");
  // The target configuration presses the surface: its tip is in the belt.
  const std::string why = hoverStartProblem(s.model, s.belt, s.plan.q_target);
  EXPECT_NE(why.find("not outside the belt"), std::string::npos) << why;
}

}  // namespace
}  // namespace surfctl
