// The navigation functions against finite differences (∇_z V and ∂V/∂t, both modes, both
// forms), their safety (no NaN, the violated factor reported), the saturation of the
// kinematic controller, the mode switch, and allocation-free evaluation.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <memory>
#include <random>

#include "alloc_counter.hpp"
#include "surfctl/geometry/body_sphere_covering.hpp"
#include "surfctl/geometry/ellipsoid.hpp"
#include "surfctl/geometry/plane.hpp"
#include "surfctl/control/kinematic_controller.hpp"
#include "surfctl/navigation/navigation_function.hpp"
#include "surfctl/scenario/scenario_builder.hpp"
#include "test_support.hpp"

namespace surfctl {
namespace {

// The paper's belt zone and robot (paper.toml).
const double kDelta = test::paperSpec().task.delta, kEpsD = test::paperSpec().epsD(),
             kTip = test::paperSpec().robot.tip_radius;

RobotModel placedPa10() { return buildRobotModel(test::paperSpec()); }

std::shared_ptr<const Surface> paperSurface() { return buildSurface(test::paperSpec()); }

/// The paper's obstacles with its first surface region only.
Scene obstacleScene(const RobotModel& model, std::shared_ptr<const Surface> surface) {
  Scene scene = buildScene(test::paperSpec(), model, std::move(surface));
  scene.regions.erase(scene.regions.begin() + 1, scene.regions.end());
  return scene;
}

// A surface in front of the tool at q whose belt level at the tip is h_target: an
// ellipsoid on the tool axis, slid along it until h matches (bisection on the offset).
std::shared_ptr<Ellipsoid> surfaceAtLevel(const RobotModel& model, const Eigen::VectorXd& q, double h_target,
                                          std::mt19937& rng) {
  const Eigen::Isometry3d tool = test::toolPoseAt(model, q);
  const Eigen::Vector3d tip = tool.translation(), axis = tool.linear().col(2);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(M_PI * u(rng), Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized()).toRotationMatrix();
  const Eigen::Vector3d axes(0.45, 0.25, 0.35);
  auto levelAt = [&](double t) {
    Ellipsoid e(tip + t * axis, axes, R);
    return BeltZone(e, kDelta, kEpsD, kTip).h(tip);
  };
  double lo = 0.0, hi = 1.5;  // h decreases as the surface moves towards the tip
  for (int k = 0; k < 80; ++k) {
    const double mid = 0.5 * (lo + hi);
    (levelAt(mid) > h_target ? hi : lo) = mid;
  }
  return std::make_shared<Ellipsoid>(tip + 0.5 * (lo + hi) * axis, axes, R);
}

// A plane patch facing the tool at q whose belt level at the tip is h_target and whose
// nearest border edge lies so that the tip's border clearance is c_target (in (0, δ): the
// border factor is strictly between 0 and 1), in a random orientation about the normal.
std::shared_ptr<Plane> planeAtLevel(const RobotModel& model, const Eigen::VectorXd& q, double h_target,
                                    double c_target, std::mt19937& rng) {
  const Eigen::Isometry3d tool = test::toolPoseAt(model, q);
  const Eigen::Vector3d tip = tool.translation(), N = -tool.linear().col(2);
  std::uniform_real_distribution<double> u(-M_PI, M_PI);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), N).toRotationMatrix() *
               Eigen::AngleAxisd(u(rng), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const double sigma = h_target - kDelta - kEpsD + kTip, half = 0.25;
  const double x = half - (kDelta + kEpsD + c_target);  // the tip's foot, c_target inside the margin
  T.translation() = tip - sigma * N - x * T.linear().col(0);
  return std::make_shared<Plane>(T, half, half);
}

struct Case {
  NavigationMode mode;
  NavigationForm form;
  bool plane_border = false;  // a plane patch with the tip near its border
  bool hover = false;         // mode A with the hover barrier, the tip within its influence outside g2
};

void checkGradients(const Case& c, int wanted) {
  RobotModel model = placedPa10();
  std::mt19937 rng(c.hover ? 23 : c.mode == NavigationMode::A ? 21 : 22);
  const double d_hover = 0.5 * std::max(kDelta, 0.02);  // hoverInfluence of the paper's belt
  std::uniform_real_distribution<double> hover_level(2.0 * kDelta + 0.05 * d_hover, 2.0 * kDelta + 0.95 * d_hover);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> level(0.15 * kDelta, 1.85 * kDelta);
  int checked = 0, attempts = 0, singular_checked = 0;
  double worst = 0.0;
  while (checked < wanted && attempts < 40 * wanted) {
    ++attempts;
    const Eigen::VectorXd q = test::randomConfiguration(model, rng, attempts % 3 == 0 ? 0.01 : 0.08);
    Eigen::VectorXd q_d = q, qd_d(7);
    for (int i = 0; i < 7; ++i) {
      q_d[i] += 0.4 * n(rng);
      qd_d[i] = 0.3 * n(rng);
    }
    std::shared_ptr<const Surface> surface =
        c.plane_border ? std::shared_ptr<const Surface>(planeAtLevel(model, q, level(rng), kDelta * (0.05 + 0.9 * std::abs(std::tanh(n(rng)))), rng))
                       : std::shared_ptr<const Surface>(surfaceAtLevel(model, q, c.hover ? hover_level(rng) : level(rng), rng));
    NavigationParams params;
    params.form = c.form;
    NavigationFunction nav(model, obstacleScene(model, surface), BeltZone(*surface, kDelta, kEpsD, kTip), params);
    if (c.hover) nav.setHoverBarrier(d_hover);
    const NavigationEvaluation e = nav.evaluate(c.mode, q, q_d, qd_d);
    if (!e.valid) continue;
    // Central differences with one Richardson step (O(h⁴)): near a boundary the log
    // barrier has large higher derivatives, and plain O(h²) differences would measure
    // their truncation error rather than ours.
    auto richardson = [&](const std::function<double(double)>& V) {
      const double h = 1e-5;
      const double d1 = (V(h) - V(-h)) / (2.0 * h), d2 = (V(0.5 * h) - V(-0.5 * h)) / h;
      return (4.0 * d2 - d1) / 3.0;
    };
    Eigen::VectorXd fd(7);
    for (int j = 0; j < 7; ++j) {
      fd[j] = richardson([&](double s) {
        Eigen::VectorXd qs = q;
        qs[j] += s;
        return nav.evaluate(c.mode, qs, q_d, qd_d).V;
      });
    }
    const double fd_t =
        richardson([&](double s) { return nav.evaluate(c.mode, q + s * qd_d, q_d + s * qd_d, qd_d).V; });
    const double scale = std::max(e.grad.norm(), 1e-3);
    const double err = (fd - e.grad).norm() / scale;
    worst = std::max(worst, err);
    EXPECT_LT(err, 1e-6) << "V=" << e.V << " grad=" << e.grad.transpose() << "\nfd=" << fd.transpose();
    EXPECT_LT(std::abs(fd_t - e.dV_dt), 1e-6 * std::max(std::abs(e.dV_dt), 1e-3)) << fd_t << " vs " << e.dV_dt;
    if (c.mode == NavigationMode::B) {
      EXPECT_LT(e.beta_belt, 1.0);
    }
    if (c.plane_border) {
      // The border factor is part of β: β / β_B / (other factors) is its value in (0, 1).
      const BorderInsets bc = nav.belt()->borderClearances(test::toolPoseAt(model, q).translation());
      EXPECT_GT(bc.smallest(), 0.0);
      EXPECT_LT(bc.smallest(), kDelta);
    }
    if (e.beta_singularity < 1.0) ++singular_checked;
    ++checked;
  }
  EXPECT_GE(checked, wanted) << "only " << checked << " valid configurations in " << attempts << " attempts";
  // β_s's gradient (∂w/∂q) is part of what was checked only where β_s < 1: mode A's draws
  // reach such configurations (6 of 50 measured), mode B's, near the surface, do not.
  if (c.mode == NavigationMode::A && !c.hover) {
    EXPECT_GE(singular_checked, 3) << "too few configurations near a singularity";
  }
  std::printf("[ gradient ] mode %s form %s%s%s: %d configurations (%d with beta_s < 1), worst relative error %.2e\n",
              c.mode == NavigationMode::A ? "A" : "B", c.form == NavigationForm::Paper ? "paper" : "R-K",
              c.plane_border ? " (plane patch, tip near its border)" : "", c.hover ? " (hover barrier)" : "", checked,
              singular_checked, worst);
}

TEST(NavigationFunction, GradientModeARimonKoditschek) { checkGradients({NavigationMode::A, NavigationForm::RimonKoditschek}, 50); }
TEST(NavigationFunction, GradientModeBRimonKoditschek) { checkGradients({NavigationMode::B, NavigationForm::RimonKoditschek}, 50); }
TEST(NavigationFunction, GradientModeAPaperForm) { checkGradients({NavigationMode::A, NavigationForm::Paper}, 50); }
TEST(NavigationFunction, GradientModeBPaperForm) { checkGradients({NavigationMode::B, NavigationForm::Paper}, 50); }
TEST(NavigationFunction, GradientModeBNearAPlaneBorder) {
  checkGradients({NavigationMode::B, NavigationForm::RimonKoditschek, true}, 30);
}

TEST(NavigationFunction, GradientModeAWithTheHoverBarrier) {
  checkGradients({NavigationMode::A, NavigationForm::RimonKoditschek, false, true}, 30);
}

// β_H: invalid on the belt's side of g2 (reported as the hover factor), exactly 1 (the field
// bit for bit that without it) from d_H outside g2, absent in mode B.
TEST(NavigationFunction, HoverBarrierGuardsTheBeltAndVanishesBeyondItsInfluence) {
  RobotModel model = placedPa10();
  std::mt19937 rng(31);
  const double d_hover = 0.5 * std::max(kDelta, 0.02);
  const Eigen::VectorXd q = test::randomConfiguration(model, rng, 0.08);
  const Eigen::VectorXd q_d = q + 0.1 * Eigen::VectorXd::Ones(7), zero = Eigen::VectorXd::Zero(7);
  auto build = [&](double h) {
    std::shared_ptr<const Surface> surface = surfaceAtLevel(model, q, h, rng);
    return NavigationFunction(model, obstacleScene(model, surface), BeltZone(*surface, kDelta, kEpsD, kTip));
  };
  NavigationFunction inside = build(1.5 * kDelta);  // in the belt's outer half
  inside.setHoverBarrier(d_hover);
  const NavigationEvaluation a = inside.evaluate(NavigationMode::A, q, q_d, zero);
  EXPECT_FALSE(a.valid);
  EXPECT_EQ(a.violated, NavigationFactor::Hover);
  EXPECT_TRUE(inside.evaluate(NavigationMode::B, q, q_d, zero).valid) << "no hover barrier in mode B";
  inside.setHoverBarrier(0.0);
  EXPECT_TRUE(inside.evaluate(NavigationMode::A, q, q_d, zero).valid);

  NavigationFunction beyond = build(2.0 * kDelta + 1.2 * d_hover);
  const NavigationEvaluation without = beyond.evaluate(NavigationMode::A, q, q_d, zero);
  const double V = without.V;
  const Eigen::VectorXd grad = without.grad;
  beyond.setHoverBarrier(d_hover);
  const NavigationEvaluation with = beyond.evaluate(NavigationMode::A, q, q_d, zero);
  EXPECT_EQ(with.V, V);
  EXPECT_EQ(with.grad, grad);

  NavigationFunction near = build(2.0 * kDelta + 0.5 * d_hover);
  const double V_free = near.evaluate(NavigationMode::A, q, q_d, zero).V;
  near.setHoverBarrier(d_hover);
  EXPECT_GT(near.evaluate(NavigationMode::A, q, q_d, zero).V, V_free) << "within d_H the barrier raises V";
}

TEST(NavigationFunction, BorderFactorBoundsModeBAndReportsTheEdge) {
  // The tip's foot on the lateral margin (c = 0): mode B is invalid, the border named.
  RobotModel model = placedPa10();
  std::mt19937 rng(5);
  const Eigen::VectorXd q = test::randomConfiguration(model, rng, 0.1);
  for (double c : {-0.01, 0.0}) {
    std::shared_ptr<const Surface> surface = planeAtLevel(model, q, kDelta, c, rng);
    NavigationFunction nav(model, Scene{surface, {}, {}, {}, kTip}, BeltZone(*surface, kDelta, kEpsD, kTip), NavigationParams{});
    const NavigationEvaluation e = nav.evaluate(NavigationMode::B, q, q, Eigen::VectorXd::Zero(7));
    EXPECT_FALSE(e.valid) << "c = " << c;
    EXPECT_EQ(e.violated, NavigationFactor::Border) << "c = " << c;
    EXPECT_EQ(e.violated_index, 0);  // the +x edge the tip was placed at
    EXPECT_EQ(std::string(toString(e.violated)), "belt zone border (beta_E)");
  }
  // A tip δ inside the margin: the factor is 1 and φ = 0 at the destination.
  std::shared_ptr<const Surface> surface = planeAtLevel(model, q, kDelta, kDelta, rng);
  NavigationFunction nav(model, Scene{surface, {}, {}, {}, kTip}, BeltZone(*surface, kDelta, kEpsD, kTip), NavigationParams{});
  const NavigationEvaluation e = nav.evaluate(NavigationMode::B, q, q, Eigen::VectorXd::Zero(7));
  EXPECT_TRUE(e.valid);
  EXPECT_NEAR(e.V, 0.0, 1e-12);
}

TEST(NavigationFunction, ZeroAtTheDestinationAndSafeAtBoundaries) {
  RobotModel model = placedPa10();
  std::mt19937 rng(5);
  const Eigen::VectorXd q = test::randomConfiguration(model, rng, 0.2);
  std::shared_ptr<const Surface> surface = surfaceAtLevel(model, q, kDelta, rng);
  NavigationFunction nav(model, obstacleScene(model, surface), BeltZone(*surface, kDelta, kEpsD, kTip));
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(7);
  NavigationEvaluation e = nav.evaluate(NavigationMode::B, q, q, zero);
  ASSERT_TRUE(e.valid);
  EXPECT_NEAR(e.V, 0.0, 1e-12);
  EXPECT_LT(e.grad.norm(), 1e-9);
  // At a joint limit exactly: the factor is 0, reported, no NaN.
  Eigen::VectorXd q_lim = q;
  q_lim[3] = model.positionUpper()[3];
  e = nav.evaluate(NavigationMode::A, q_lim, q, zero);
  EXPECT_FALSE(e.valid);
  EXPECT_EQ(e.violated, NavigationFactor::JointLimits);
  EXPECT_TRUE(e.grad.allFinite());
  // Beyond the belt (tip pushed far inside the surface): β_B < 0 in mode B.
  std::shared_ptr<const Surface> deep = surfaceAtLevel(model, q, -0.01, rng);
  NavigationFunction nav_deep(model, obstacleScene(model, deep), BeltZone(*deep, kDelta, kEpsD, kTip));
  e = nav_deep.evaluate(NavigationMode::B, q, q, zero);
  EXPECT_FALSE(e.valid);
  EXPECT_TRUE(e.violated == NavigationFactor::Belt || e.violated == NavigationFactor::Obstacle);
  EXPECT_TRUE(e.grad.allFinite());
  // γ = 0 with one factor exactly zero: the denominator vanishes; reported, never NaN.
  e = nav.evaluate(NavigationMode::A, q_lim, q_lim, zero);
  EXPECT_FALSE(e.valid);
  EXPECT_TRUE(e.grad.allFinite());
  EXPECT_FALSE(std::isnan(e.V));
}

TEST(NavigationFunction, RimonKoditschekValueInUnitInterval) {
  RobotModel model = placedPa10();
  std::mt19937 rng(9);
  NavigationParams params;
  params.log_reshape = false;
  std::shared_ptr<const Surface> surface = paperSurface();
  NavigationFunction nav(model, obstacleScene(model, surface), BeltZone(*surface, kDelta, kEpsD, kTip), params);
  for (int k = 0; k < 200; ++k) {
    const Eigen::VectorXd q = test::randomConfiguration(model, rng, 0.0);
    const Eigen::VectorXd q_d = test::randomConfiguration(model, rng, 0.1);
    const NavigationEvaluation e = nav.evaluate(NavigationMode::A, q, q_d, Eigen::VectorXd::Zero(7));
    EXPECT_FALSE(std::isnan(e.V));
    if (e.valid) {
      EXPECT_GE(e.phi, 0.0);
      EXPECT_LE(e.phi, 1.0);
    }
  }
}

TEST(KinematicController, SaturationKeepsEveryJointRateInsideItsLimit) {
  RobotModel model = placedPa10();
  std::shared_ptr<const Surface> surface = paperSurface();
  KinematicControllerParams params;
  params.k1 = 40.0;  // large enough to saturate often
  KinematicController ctrl(model, obstacleScene(model, surface), BeltZone(*surface, kDelta, kEpsD, kTip), params);
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> u(-0.99, 0.99);
  int saturated = 0, unsaturated = 0;
  for (int k = 0; k < 300; ++k) {
    const Eigen::VectorXd q = test::randomConfiguration(model, rng, 0.05);
    const Eigen::VectorXd q_d = test::randomConfiguration(model, rng, 0.1);
    Eigen::VectorXd qd_d(7);
    for (int i = 0; i < 7; ++i) qd_d[i] = u(rng) * model.velocityLimit()[i];
    const KinematicOutput& out = ctrl.compute(NavigationMode::A, q, q_d, qd_d);
    if (out.status != ControlStatus::Ok) continue;
    for (int i = 0; i < 7; ++i) {
      EXPECT_LE(std::abs(out.qd_cmd[i]), model.velocityLimit()[i] * (1 + 1e-15));
      if (out.saturated[i] == 0) {
        EXPECT_EQ(out.f_new[i], out.f[i]);
        ++unsaturated;
      } else {
        ++saturated;
      }
    }
  }
  EXPECT_GT(saturated, 50);
  EXPECT_GT(unsaturated, 50);
}

TEST(KinematicController, RefusesAReferenceAtTheVelocityLimit) {
  RobotModel model = placedPa10();
  std::shared_ptr<const Surface> surface = paperSurface();
  KinematicController ctrl(model, obstacleScene(model, surface), BeltZone(*surface, kDelta, kEpsD, kTip));
  Eigen::VectorXd qd_d = Eigen::VectorXd::Zero(7);
  qd_d[2] = -1.2;
  try {
    ctrl.validateReference(qd_d);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("qd_d[2]"), std::string::npos) << e.what();
  }
  const KinematicOutput& out = ctrl.compute(NavigationMode::A, Eigen::VectorXd::Constant(7, 0.3), Eigen::VectorXd::Zero(7), qd_d);
  EXPECT_EQ(out.status, ControlStatus::ReferenceTooFast);
  EXPECT_EQ(out.bad_joint, 2);
  EXPECT_EQ(out.qd_cmd.norm(), 0.0);
}

TEST(ModeSwitch, EntersOnceAndReportsLeaving) {
  ModeSwitch sw(kDelta, 0.9);
  EXPECT_EQ(sw.update(0.1), ModeSwitch::Transition::None);
  EXPECT_EQ(sw.update(0.055), ModeSwitch::Transition::None);  // inside g2 but above the entry level
  EXPECT_EQ(sw.update(0.053), ModeSwitch::Transition::EnteredBelt);
  EXPECT_EQ(sw.mode(), NavigationMode::B);
  EXPECT_EQ(sw.update(0.059), ModeSwitch::Transition::None);
  EXPECT_EQ(sw.update(0.0601), ModeSwitch::Transition::LeftBelt);
  EXPECT_EQ(sw.mode(), NavigationMode::A);
  EXPECT_EQ(sw.switchesToB(), 1);
  EXPECT_EQ(sw.switchesToA(), 1);
}

/// A trial at q: a surface whose belt level at the tool is δ, the paper's obstacles, a
/// destination and its velocity drawn around q, and a direction (in that order from rng, n).
struct TrialNearTheBelt {
  std::shared_ptr<const Surface> surface;
  Scene scene;
  Eigen::VectorXd q_d, qd_d, dir;
  TrialNearTheBelt(const RobotModel& model, const Eigen::VectorXd& q, std::mt19937& rng,
                   std::normal_distribution<double>& n)
      : surface(surfaceAtLevel(model, q, kDelta, rng)), scene(obstacleScene(model, surface)), q_d(q), qd_d(7), dir(7) {
    for (int i = 0; i < 7; ++i) {
      q_d[i] += 0.3 * n(rng);
      qd_d[i] = 0.3 * n(rng);
      dir[i] = n(rng);
    }
  }
  BeltZone belt() const { return BeltZone(*surface, kDelta, kEpsD, kTip); }
};

TEST(NavigationFunction, NearbyEvaluationIsTheFieldAndLeavesTheLastOneAlone) {
  // evaluateNearby (π1's shifted points) against a second navigation function's
  // evaluate(…, field_only = true) at the same point: the field bit for bit, in both modes,
  // from π1's step to far away; and last(), kinematics() and clearances() still the nominal's.
  RobotModel model = placedPa10();
  std::mt19937 rng(31);
  std::normal_distribution<double> n(0.0, 1.0);
  const double steps[] = {1e-6, 1e-3, 0.05, 0.5};
  int compared = 0, with_obstacle_factors = 0;
  for (int trial = 0; trial < 80; ++trial) {
    const Eigen::VectorXd q = test::randomConfiguration(model, rng, 0.08);
    const TrialNearTheBelt x(model, q, rng, n);
    NavigationFunction nav(model, x.scene, x.belt());
    NavigationFunction oracle(model, x.scene, x.belt());
    const NavigationMode mode = trial % 2 == 0 ? NavigationMode::A : NavigationMode::B;
    const Eigen::VectorXd &q_d = x.q_d, &qd_d = x.qd_d, &dir = x.dir;
    const NavigationEvaluation nominal = nav.evaluate(mode, q, q_d, qd_d);
    const Eigen::Vector3d tip = model.toolPoint(nav.kinematics());
    const double min_before = nav.clearances().minValue();
    const Eigen::VectorXd q1 = q + steps[trial % 4] * dir / dir.norm();
    const NavigationEvaluation& e = nav.evaluateNearby(mode, q1, q_d, qd_d);
    const NavigationEvaluation& o = oracle.evaluate(mode, q1, q_d, qd_d, true);
    ASSERT_EQ(e.valid, o.valid) << "trial " << trial;
    EXPECT_EQ(e.violated, o.violated);
    EXPECT_EQ(e.violated_index, o.violated_index);
    EXPECT_EQ(e.beta_obstacle_min, o.beta_obstacle_min);
    if (o.beta_obstacle_min < 1.0) ++with_obstacle_factors;
    if (o.valid) {
      ++compared;
      EXPECT_EQ(e.V, o.V) << "trial " << trial;
      EXPECT_EQ(e.dV_dt, o.dV_dt);
      EXPECT_TRUE(e.grad == o.grad);
      EXPECT_EQ(e.beta, o.beta);
    }
    EXPECT_EQ(nav.last().V, nominal.V);
    EXPECT_TRUE(nav.last().grad == nominal.grad);
    EXPECT_EQ(model.toolPoint(nav.kinematics()), tip);
    EXPECT_EQ(nav.clearances().minValue(), min_before);
  }
  EXPECT_GT(compared, 40);
  EXPECT_GT(with_obstacle_factors, 10);  // the obstacles shape the field in enough of them
}

TEST(NavigationFunction, MinimaOnDemandAndSharedKinematicsChangeNothing) {
  // A task controller's loop: kinematicsAt(q) for the tool point, then evaluate at q, π1's
  // shifted point, then completeMinima() in the log stage. Against a navigation function
  // under the default policy: the field, the evaluation's every logged value and the
  // clearances bit for bit, and the kinematics computed once per q.
  RobotModel model = placedPa10();
  std::mt19937 rng(37);
  std::normal_distribution<double> n(0.0, 1.0);
  int beyond_the_influence = 0;
  for (int trial = 0; trial < 24; ++trial) {
    const Eigen::VectorXd q0 = test::randomConfiguration(model, rng, 0.08);
    const TrialNearTheBelt x(model, q0, rng, n);
    NavigationFunction lazy(model, x.scene, x.belt());
    NavigationFunction oracle(model, x.scene, x.belt());
    lazy.setMinimaPolicy(NavigationFunction::MinimaPolicy::OnDemand);
    const NavigationMode mode = trial % 2 == 0 ? NavigationMode::A : NavigationMode::B;
    const Eigen::VectorXd &q_d = x.q_d, &qd_d = x.qd_d;
    const Eigen::VectorXd dir = x.dir * (2e-3 / x.dir.norm());
    for (int step = 0; step < 10; ++step) {
      const Eigen::VectorXd q = q0 + step * dir;
      const RobotData& k = lazy.kinematicsAt(q);
      EXPECT_TRUE(k.hasKinematicsAt(q));
      const Eigen::Vector3d tip = model.toolPoint(k);
      const NavigationEvaluation& e = lazy.evaluate(mode, q, q_d, qd_d);
      EXPECT_EQ(model.toolPoint(lazy.kinematics()), tip);
      const NavigationEvaluation& o = oracle.evaluate(mode, q, q_d, qd_d);
      ASSERT_EQ(e.valid, o.valid);
      EXPECT_EQ(e.V, o.V) << "trial " << trial << ", step " << step;
      EXPECT_TRUE(e.grad == o.grad);
      EXPECT_EQ(e.dV_dt, o.dV_dt);
      EXPECT_EQ(e.beta_obstacle_min, o.beta_obstacle_min);
      if (step % 3 != 2) lazy.evaluateNearby(mode, q + 1e-6 * dir, q_d, qd_d);
      for (ClearanceKind kind : {ClearanceKind::BodyObstacle, ClearanceKind::BodySurface}) {
        const double m = oracle.clearances().minima().of(kind);
        if (std::isfinite(m) && m > lazy.params().obstacle_influence) ++beyond_the_influence;  // the completion's work
      }
      // Every third step leaves the completion to the next kinematicsAt(), which must do it
      // before it moves the kinematics.
      if (step % 3 == 1) continue;
      const NavigationEvaluation& c = lazy.completeMinima();
      EXPECT_EQ(c.min_clearance, o.min_clearance) << "trial " << trial << ", step " << step;
      EXPECT_EQ(c.min_clearance_pair, o.min_clearance_pair);
      for (ClearanceKind kind : {ClearanceKind::BodyObstacle, ClearanceKind::BodySurface, ClearanceKind::TipRegion,
                                 ClearanceKind::TipObstacle}) {
        EXPECT_EQ(lazy.clearances().minima().of(kind), oracle.clearances().minima().of(kind));
      }
      for (int i = 0; i < oracle.clearances().size(); ++i) {
        EXPECT_EQ(lazy.clearances().value(i), oracle.clearances().value(i));
      }
    }
  }
  EXPECT_GT(beyond_the_influence, 20);
}

TEST(NavigationFunction, EvaluateAndControlAllocateNothing) {
  if (!test::AllocationCounter::available()) GTEST_SKIP();
  RobotModel model = placedPa10();
  std::mt19937 rng(3);
  const Eigen::VectorXd q = test::randomConfiguration(model, rng, 0.2);
  std::shared_ptr<const Surface> surface = surfaceAtLevel(model, q, kDelta, rng);
  KinematicController ctrl(model, obstacleScene(model, surface), BeltZone(*surface, kDelta, kEpsD, kTip));
  const Eigen::VectorXd q_d = q + Eigen::VectorXd::Constant(7, 0.05), qd_d = Eigen::VectorXd::Constant(7, 0.1);
  const Eigen::VectorXd q_near = q + Eigen::VectorXd::Constant(7, 1e-6);  // π1's shifted point
  Eigen::VectorXd f(7);
  test::AllocationCounter counter;
  for (int k = 0; k < 3; ++k) {
    ctrl.navigation().setMinimaPolicy(k == 1 ? NavigationFunction::MinimaPolicy::OnDemand
                                             : NavigationFunction::MinimaPolicy::WithEvaluation);
    ctrl.navigation().kinematicsAt(q);
    ctrl.compute(NavigationMode::A, q, q_d, qd_d);
    ctrl.fieldNearby(NavigationMode::A, q_near, q_d, qd_d, f);
    ctrl.navigation().completeMinima();
    ctrl.compute(NavigationMode::B, q, q_d, qd_d);
    ctrl.fieldNearby(NavigationMode::B, q_near, q_d, qd_d, f);
  }
  EXPECT_EQ(counter.count(), 0u);
}

TEST(NavigationParams, RejectsBadValues) {
  NavigationParams p;
  p.kappa = 0.0;
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p = NavigationParams{};
  p.obstacle_influence = std::nan("");
  EXPECT_THROW(p.validate(), std::invalid_argument);
  KinematicControllerParams k;
  k.k1 = -1.0;
  try {
    k.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("k1 = -1"), std::string::npos);
  }
}

}  // namespace
}  // namespace surfctl
