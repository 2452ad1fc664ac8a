// The start of the lifted reference (lift_start.hpp): the IK's choice when it lifts, else the
// best of its candidates and their 2π-equivalents; a path no family keeps inside the margins
// is still refused, naming the joint and u.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "surfctl/reference/lift_start.hpp"
#include "surfctl/scenario/scenario_builder.hpp"
#include "test_support.hpp"

namespace surfctl {
namespace {

constexpr double kTwoPi = 6.28318530717958647692;

/// paper.toml's robot, controller and plant with a campaign's surface and task (bench/campaign.py,
/// seed 7): no obstacles, no regions, a path started at the target.
ScenarioSpec campaignSpec(const SurfaceSpec& surface, const Eigen::Vector3d& start, const Eigen::Vector3d& target,
                          double force, double delta, const PathSpec& path) {
  ScenarioSpec s = test::paperSpec();
  s.surface = surface;
  s.obstacles.clear();
  s.regions.clear();
  s.task.start_tool_position = start;
  s.task.target = target;
  s.task.desired_force = force;
  s.task.delta = delta;
  s.task.approach_timeout = 20.0;
  s.task.stabilize_duration = 2.0;
  s.task.track_settle = 0.5;
  s.task.path = path;
  return s;
}

/// campaign-7-186-plane: the IK's first choice has q5 = −2.85 and its lifting drifts into j5's
/// margin; with q5 + 2π (the same pose) the plain lifting keeps ≥ 0.76 rad.
ScenarioSpec windingCase() {
  SurfaceSpec plane;
  plane.type = "plane";
  plane.position = Eigen::Vector3d(-0.021791973695375822, -0.08617128852827197, 0.03031874955883493);
  plane.rpy = Eigen::Vector3d(1.4333960871256382, 0.287857939660857, 0.0317604997719117);
  plane.half_extents = Eigen::Vector2d(0.4697038856587221, 0.41395927385622533);
  plane.stiffness = 8999.631938864588;
  plane.damping = 2.3132845860196185;
  PathSpec path;
  path.type = "ellipse";
  path.start_at_target = true;
  path.start_angle = 5.224443260899315;
  path.radii_s1s2 = Eigen::Vector2d(0.07814296636760074, 0.037613914064446974);
  return campaignSpec(plane, Eigen::Vector3d(-0.2854522881633963, -0.3270301603978238, 0.018403982069865737),
                      Eigen::Vector3d(-0.07356597706824472, -0.07494827517731949, 0.1425421640388474),
                      2.6894899672395667, 0.01891580724917981, path);
}

/// campaign-7-013-sphere: a raster whose elbow (j4) is forced into its margin by the tool pose
/// alone (the PA10's wrist centre lies on the tool axis), whatever the start.
ScenarioSpec noFamilyCase() {
  SurfaceSpec sphere;
  sphere.type = "sphere";
  sphere.center = Eigen::Vector3d(-0.020030612710949882, -0.04224534276489972, 0.02631809514014813);
  sphere.radius = 0.2696618482436981;
  sphere.stiffness = 76.90543264998638;
  sphere.damping = 3.625569461601028;
  PathSpec path;
  path.type = "raster";
  path.start_at_target = true;
  path.width_s1 = 0.10630610255291957;
  path.height_s2 = 0.1566322329794801;
  path.passes = 2;
  return campaignSpec(sphere, Eigen::Vector3d(-0.3789232328274562, -0.2602378934843615, -0.17731466967644607),
                      Eigen::Vector3d(-0.1487589427283827, -0.26225508126908953, -0.061671929365179706),
                      1.3421452394332347, 0.031740670618829445, path);
}

/// What buildScenario has before the path (the model, scene, belt, start and target: the
/// scenario built without its path), and the path with the builder's lifting options.
struct Prepared {
  BuiltScenario built;
  std::shared_ptr<const SurfacePath> path;
  PathLiftingOptions lifting;
};

Prepared prepare(const ScenarioSpec& spec) {
  ScenarioSpec without_path = spec;
  without_path.task.path.type = "none";
  Prepared s{buildScenario(without_path), nullptr, PathLiftingOptions()};
  s.path = buildSurfacePath(spec, s.built.target.params);
  s.lifting.alpha = spec.task.path.alpha;
  s.lifting.sample_period = spec.plant.period;
  return s;
}

LiftStart choose(const Prepared& s) {
  const BuiltScenario& b = s.built;
  return chooseLiftStart(b.model, b.scene, b.belt, *s.path, liftStartCandidates(b.target), b.q0, s.lifting);
}

bool sameBits(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0;
}

TEST(LiftStart, AFirstChoiceRefusedThroughItsWindingIsLiftedFromAnotherStart) {
  const Prepared s = prepare(windingCase());
  const BuiltScenario& b = s.built;
  const int j5 = 4;
  try {
    liftPath(b.model, b.scene, b.belt, *s.path, b.target.q, s.lifting);
    FAIL() << "the first choice was expected to drift into j5's margin";
  } catch (const JointMarginError& e) {
    EXPECT_EQ(e.joint(), j5) << e.what();
    EXPECT_LT(e.margin(), s.lifting.joint_margin);
  }
  // The same pose with q5 turned by 2π lifts with the plain options: the refusal was false.
  Eigen::VectorXd turned = b.target.q;
  turned[j5] += kTwoPi;
  const LiftedPath plain = liftPath(b.model, b.scene, b.belt, *s.path, turned, s.lifting);
  EXPECT_GE(plain.min_joint_margin, 0.7);

  const LiftStart chosen = choose(s);
  EXPECT_FALSE(chosen.first_choice);
  EXPECT_TRUE(chosen.limit_guard);
  EXPECT_GT(chosen.starts_tried, 2);
  EXPECT_GE(chosen.lifted.min_joint_margin, 0.5);
  EXPECT_GE(chosen.lifted.min_clearance, s.lifting.clearance_margin);
  EXPECT_GE(chosen.path_margin, 0.5);
  // The start solves the same task: the lifting's first sample is the chosen start.
  EXPECT_LT((chosen.lifted.trajectory.positions().col(0) - chosen.q0).cwiseAbs().maxCoeff(), 1e-6);

  // The scenario builds, and the approach's goal is the start the path was lifted from.
  const BuiltScenario built = buildScenario(windingCase());
  ASSERT_TRUE(built.lifted);
  EXPECT_TRUE(sameBits(built.plan.q_target, chosen.q0));
  EXPECT_EQ(built.lifted->duration, chosen.lifted.duration);
}

TEST(LiftStart, APathNoFamilyKeepsInsideTheMarginsIsStillRefusedNamingTheJointAndU) {
  const Prepared s = prepare(noFamilyCase());
  try {
    choose(s);
    FAIL() << "expected a refusal";
  } catch (const LiftRefusal& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("no start of the lifted reference keeps the margins"), std::string::npos) << m;
    EXPECT_NE(m.find("starts tried"), std::string::npos) << m;
    EXPECT_NE(m.find("joint j4 margin"), std::string::npos) << m;
    EXPECT_NE(m.find("at u = 0.4"), std::string::npos) << m;
    EXPECT_GT(e.u(), 0.3);
    EXPECT_LT(e.u(), 0.5);
  }
  const std::string error = test::buildError(noFamilyCase());
  EXPECT_NE(error.find("task.path"), std::string::npos) << error;
  EXPECT_NE(error.find("joint j4 margin"), std::string::npos) << error;
}

TEST(LiftStart, AFirstChoiceThatLiftsIsKeptExactly) {
  const Prepared s = prepare(test::paperSpecWithALoopAtTheTarget());
  const BuiltScenario& b = s.built;
  const LiftStart chosen = choose(s);
  EXPECT_TRUE(chosen.first_choice);
  EXPECT_FALSE(chosen.limit_guard);
  EXPECT_EQ(chosen.starts_tried, 1);
  EXPECT_EQ(chosen.start, 0);
  EXPECT_TRUE(sameBits(chosen.q0, b.target.q));
  const LiftedPath direct = liftPath(b.model, b.scene, b.belt, *s.path, b.target.q, s.lifting);
  EXPECT_TRUE(sameBits(chosen.lifted.trajectory.positions(), direct.trajectory.positions()));
  EXPECT_TRUE(sameBits(chosen.lifted.trajectory.velocities(), direct.trajectory.velocities()));
}

TEST(LiftStart, WindingsStayInsideTheLimitsAndComeFewestTurnsFirst) {
  const RobotModel model = test::pa10();  // j5 and j7: ±4.5 rad, a range above 2π; the others below
  Eigen::VectorXd q = Eigen::VectorXd::Zero(7);
  q[4] = -2.845;
  q[6] = 0.3;
  const std::vector<Eigen::VectorXi> w = jointWindings(model, q, 0.1, 32);
  ASSERT_EQ(w.size(), 2u);  // q7 ± 2π leaves [−4.4, 4.4]; q5 + 2π = 3.438 does not
  EXPECT_EQ(w[0], Eigen::VectorXi::Zero(7));
  Eigen::VectorXi up = Eigen::VectorXi::Zero(7);
  up[4] = 1;
  EXPECT_EQ(w[1], up);

  q[6] = -2.0;  // q7 + 2π = 4.28: both joints can turn
  const std::vector<Eigen::VectorXi> both = jointWindings(model, q, 0.1, 32);
  ASSERT_EQ(both.size(), 4u);
  EXPECT_EQ(both[3].cwiseAbs().sum(), 2);
  EXPECT_EQ(jointWindings(model, q, 0.1, 3).size(), 3u);  // the bound keeps the fewest turns
}

}  // namespace
}  // namespace surfctl
