// DynamicController (Proposition 2) in isolation: the backstepping law against a hand
// computation, the argmin rule of π1 at a kink, the rate guard, and the closed loop on
// the double integrator q̈ = y that computed torque makes of the arm.
#include <gtest/gtest.h>

#include <cmath>

#include "surfctl/control/dynamic_controller.hpp"
#include "surfctl/model/robot_data.hpp"
#include "surfctl/plant/double_integrator_plant.hpp"
#include "test_support.hpp"

namespace surfctl {
namespace {

// A free-space configuration of the PA10 well inside its limits and away from the
// wrist singularity (q4, q6 bent).
Eigen::VectorXd bentConfiguration() {
  Eigen::VectorXd q(7);
  q << 0.3, 0.4, -0.2, 1.1, 0.3, 0.9, -0.4;
  return q;
}

DynamicControllerParams paramsWithoutGuard() {
  DynamicControllerParams p;
  p.rate_guard = false;
  return p;
}

TEST(GeneralizedFieldRate, InsideSaturatedAndAtTheKink) {
  bool kink = true;
  // Inside the bounds at t and at both shifted points: the plain derivative.
  EXPECT_EQ(generalizedFieldRate(0.7, -0.2, 0, 0, 0, 1.0, kink), 0.7);
  EXPECT_FALSE(kink);
  // On the same bound throughout: the bound's own rate.
  EXPECT_EQ(generalizedFieldRate(0.7, -0.2, 1, 1, 1, 1.0, kink), -0.2);
  EXPECT_FALSE(kink);
  EXPECT_EQ(generalizedFieldRate(0.7, -0.2, -1, -1, -1, -1.0, kink), -0.2);
  EXPECT_FALSE(kink);
  // At a kink both candidates belong to the generalized derivative; argmin ζ_i ξ_i.
  EXPECT_EQ(generalizedFieldRate(0.7, -0.2, 0, 1, 0, 1.0, kink), -0.2);  // −0.2·1 < 0.7·1
  EXPECT_TRUE(kink);
  EXPECT_EQ(generalizedFieldRate(0.7, -0.2, 0, 1, 0, -1.0, kink), 0.7);  // 0.7·(−1) < −0.2·(−1)
  EXPECT_TRUE(kink);
  EXPECT_EQ(generalizedFieldRate(0.7, -0.2, 1, 1, 0, 2.0, kink), -0.2);
  EXPECT_TRUE(kink);
  // Saturated on opposite sides at the two shifted points is a kink too.
  EXPECT_EQ(generalizedFieldRate(-0.5, 0.3, 1, 1, -1, 1.0, kink), -0.5);
  EXPECT_TRUE(kink);
}

TEST(DynamicController, BacksteppingLawMatchesAHandComputation) {
  RobotModel model = test::pa10();
  const Scene scene;  // free space: only the workspace, joint-limit and singularity factors
  DynamicControllerParams params = paramsWithoutGuard();
  params.kinematic.k1 = 2.0;  // a field inside the rate bounds everywhere near q
  DynamicController controller(model, scene, std::nullopt, params);
  KinematicController field(model, scene, std::nullopt, params.kinematic);

  const Eigen::VectorXd q = bentConfiguration();
  Eigen::VectorXd qd(7), q_d(7), qd_d(7), qdd_d(7);
  qd << 0.05, -0.03, 0.02, 0.04, -0.06, 0.03, 0.01;
  q_d = q + Eigen::VectorXd::LinSpaced(7, 0.02, -0.03);
  qd_d << 0.01, 0.02, -0.01, 0.0, 0.03, -0.02, 0.01;
  qdd_d << 0.1, -0.05, 0.02, 0.0, 0.04, 0.03, -0.02;
  const Eigen::Vector3d force(0.3, -1.2, 2.0);
  Eigen::VectorXd tau(7);
  const DynamicDiagnostics& d = controller.step(NavigationMode::A, q, qd, q_d, qd_d, qdd_d, force, tau);
  ASSERT_EQ(d.status, ControlStatus::Ok);
  ASSERT_EQ(d.n_saturated, 0) << "the hand computation below assumes no joint is saturated";

  // ξ = (q̇ − q̇_d) − f_new, with f_new from a second, independent controller instance.
  const KinematicOutput k = field.compute(NavigationMode::A, q, q_d, qd_d);
  const Eigen::VectorXd grad = field.navigation().last().grad;
  const Eigen::VectorXd xi = (qd - qd_d) - k.f_new;
  // π1: central difference of f along (ż, 1): q ± ε q̇ + ½ε² q̈_d against the reference
  // Taylor-shifted to t ± ε.
  const double e = params.fd_step;
  Eigen::VectorXd fp(7), fm(7);
  ASSERT_TRUE(field.field(NavigationMode::A, q + e * qd + 0.5 * e * e * qdd_d, q_d + e * qd_d + 0.5 * e * e * qdd_d,
                          qd_d + e * qdd_d, fp));
  ASSERT_TRUE(field.field(NavigationMode::A, q - e * qd + 0.5 * e * e * qdd_d, q_d - e * qd_d + 0.5 * e * e * qdd_d,
                          qd_d - e * qdd_d, fm));
  const Eigen::VectorXd pi1 = (fp - fm) / (2.0 * e);
  // The default, forward difference from the nominal point: (f(q + ε q̇ + ½ε² q̈_d, t + ε) − f) / ε.
  const Eigen::VectorXd pi1_forward = (fp - k.f) / e;
  ASSERT_GT((pi1_forward - pi1).norm(), 1e-9 * (1.0 + pi1.norm())) << "the two differences must be told apart";
  EXPECT_LT((d.pi1 - pi1_forward).norm(), 1e-9 * (1.0 + pi1.norm()));
  // U = π1 − π2 ξ − k_V ∇V; y = U + q̈_d; τ = M y + C q̇ + G at the period's predicted
  // midpoint (q + ½T q̇ + ⅛T² y, q̇ + ½T y), + J_v(q)ᵀ F, from the model's three separate
  // queries (M by the composite-rigid-body algorithm, C q̇ and G by KDL; the controller uses one
  // Newton–Euler pass).
  const Eigen::VectorXd U = pi1 - params.pi2 * xi - params.cross_gain * grad;
  const Eigen::VectorXd y = U + qdd_d;
  Eigen::MatrixXd M(7, 7), J(6, 7);
  Eigen::VectorXd c(7), g(7);
  RobotData data(model);
  auto handTorque = [&](const Eigen::VectorXd& qq, const Eigen::VectorXd& vv) {
    model.massMatrix(data, qq, M);
    model.coriolis(data, qq, vv, c);
    model.gravityTorque(data, qq, g);
    model.forwardKinematics(data, q);
    model.toolJacobian(data, J);
    return Eigen::VectorXd(M * y + c + g + J.topRows(3).transpose() * force);
  };
  const double T = params.period;
  const Eigen::VectorXd tau_hand = handTorque(q + 0.5 * T * qd + 0.125 * T * T * y, qd + 0.5 * T * y);

  // The rest of the law is checked on the central difference (the forward one differs only in π1).
  params.field_rate = FieldRate::Central;
  DynamicController central(model, scene, std::nullopt, params);
  const DynamicDiagnostics& dc = central.step(NavigationMode::A, q, qd, q_d, qd_d, qdd_d, force, tau);
  EXPECT_LT((d.xi - xi).norm(), 1e-14);
  EXPECT_LT((dc.pi1 - pi1).norm(), 1e-9 * (1.0 + pi1.norm()));
  EXPECT_LT((dc.U - U).norm(), 1e-9 * (1.0 + U.norm()));
  EXPECT_LT((dc.y - y).norm(), 1e-9 * (1.0 + y.norm()));
  EXPECT_LT((tau - tau_hand).norm(), 1e-9 * (1.0 + tau_hand.norm()));
  EXPECT_EQ(dc.guarded, 0);
  // midpoint_torque = false: the paper's τ sampled at the period's start; the two differ.
  params.midpoint_torque = false;
  DynamicController start_point(model, scene, std::nullopt, params);
  Eigen::VectorXd tau_start(7);
  start_point.step(NavigationMode::A, q, qd, q_d, qd_d, qdd_d, force, tau_start);
  const Eigen::VectorXd tau_start_hand = handTorque(q, qd);
  EXPECT_LT((tau_start - tau_start_hand).norm(), 1e-9 * (1.0 + tau_start_hand.norm()));
  EXPECT_GT((tau_start - tau).norm(), 1e-9 * (1.0 + tau.norm()));
}

TEST(DynamicController, PaperCrossTermIsItsRegularizedFormula) {
  RobotModel model = test::pa10();
  const Scene scene;
  DynamicControllerParams standard = paramsWithoutGuard(), paper = paramsWithoutGuard();
  paper.cross_term = CrossTerm::Paper;
  DynamicController a(model, scene, std::nullopt, standard), b(model, scene, std::nullopt, paper);
  const Eigen::VectorXd q = bentConfiguration(), zero = Eigen::VectorXd::Zero(7);
  Eigen::VectorXd qd(7);
  qd << 0.05, -0.03, 0.02, 0.04, -0.06, 0.03, 0.01;
  const Eigen::VectorXd q_d = q + Eigen::VectorXd::Constant(7, 0.03);
  Eigen::VectorXd tau(7);
  const DynamicDiagnostics da = a.step(NavigationMode::A, q, qd, q_d, zero, zero, Eigen::Vector3d::Zero(), tau);
  const DynamicDiagnostics& db = b.step(NavigationMode::A, q, qd, q_d, zero, zero, Eigen::Vector3d::Zero(), tau);
  // The two laws differ only in the cross term: standard −k_V ∇V, paper −(∇Vᵀξ/(‖ξ‖²+ε)) ξ.
  const Eigen::VectorXd grad = a.kinematic().navigation().last().grad;
  const Eigen::VectorXd cross_std = -standard.cross_gain * grad;
  const Eigen::VectorXd cross_paper = -(grad.dot(db.xi) / (db.xi.squaredNorm() + paper.cross_epsilon)) * db.xi;
  EXPECT_LT((da.xi - db.xi).norm(), 1e-15);
  EXPECT_LT(((db.U - cross_paper) - (da.U - cross_std)).norm(), 1e-12 * (1.0 + da.U.norm()));
  // Both terms give the same contribution to the Lyapunov derivative, −∇Vᵀξ (up to ε).
  EXPECT_NEAR(cross_paper.dot(db.xi), cross_std.dot(da.xi),
              1e-6 * std::abs(cross_std.dot(da.xi)) + paper.cross_epsilon * grad.norm() / db.xi.norm());
}

TEST(DynamicController, RateGuardKeepsTheNextRateInsideTheLimit) {
  RobotModel model = test::pa10();
  const Scene scene;
  DynamicControllerParams params;  // guard on, 2 % margin
  DynamicController guarded(model, scene, std::nullopt, params);
  const Eigen::VectorXd u_max = model.velocityLimit();
  const Eigen::VectorXd q = bentConfiguration(), zero = Eigen::VectorXd::Zero(7);
  // Moving at 99 % of the limit towards a destination far ahead: the law asks for more.
  const Eigen::VectorXd qd = 0.99 * u_max;
  const Eigen::VectorXd q_d = q + Eigen::VectorXd::Constant(7, 0.3);
  Eigen::VectorXd tau(7);
  const DynamicDiagnostics& d = guarded.step(NavigationMode::A, q, qd, q_d, zero, zero, Eigen::Vector3d::Zero(), tau);
  ASSERT_EQ(d.status, ControlStatus::Ok);
  EXPECT_GT(d.guarded, 0);
  const double T = params.period, limit = 1.0 - params.rate_guard_margin;
  for (int i = 0; i < 7; ++i) {
    EXPECT_LE(std::abs(qd[i] + T * d.y[i]), limit * u_max[i] * (1.0 + 1e-12)) << "joint " << i;
  }
  // Where the law already respects the limit the guard changes nothing, bit for bit.
  DynamicController plain(model, scene, std::nullopt, paramsWithoutGuard());
  Eigen::VectorXd slow(7);
  slow << 0.05, -0.03, 0.02, 0.04, -0.06, 0.03, 0.01;
  const Eigen::VectorXd near = q + Eigen::VectorXd::Constant(7, 0.01);
  Eigen::VectorXd tau_a(7), tau_b(7);
  const DynamicDiagnostics& a = guarded.step(NavigationMode::A, q, slow, near, zero, zero, Eigen::Vector3d::Zero(), tau_a);
  EXPECT_EQ(a.guarded, 0);
  const Eigen::VectorXd y_guarded = a.y;
  const DynamicDiagnostics& b = plain.step(NavigationMode::A, q, slow, near, zero, zero, Eigen::Vector3d::Zero(), tau_b);
  EXPECT_EQ(y_guarded, b.y);
  EXPECT_EQ(tau_a, tau_b);
}

TEST(DynamicController, RateGuardShrinksItsBoxWithTheCommandedChange) {
  // Every joint near its limit, the destination behind it and a stiff π2: the guard lets the
  // rates reverse within one period (ρ ≈ 2); the change term then aims at (1 − m − e ρ) u_max.
  RobotModel model = test::pa10();
  const Scene scene;
  DynamicControllerParams params;
  params.pi2 = 1000.0;
  DynamicControllerParams without = params;
  without.rate_guard_change_margin = 0.0;
  DynamicController with_term(model, scene, std::nullopt, params), plain(model, scene, std::nullopt, without);
  const Eigen::VectorXd u_max = model.velocityLimit();
  const Eigen::VectorXd q = bentConfiguration(), zero = Eigen::VectorXd::Zero(7);
  const Eigen::VectorXd qd = 0.9 * u_max;
  const Eigen::VectorXd q_d = q - Eigen::VectorXd::Constant(7, 0.4);
  const double T = params.period, m = params.rate_guard_margin, e = params.rate_guard_change_margin;
  Eigen::VectorXd tau(7);
  const Eigen::VectorXd y_plain = plain.step(NavigationMode::A, q, qd, q_d, zero, zero, Eigen::Vector3d::Zero(), tau).y;
  const DynamicDiagnostics& d = with_term.step(NavigationMode::A, q, qd, q_d, zero, zero, Eigen::Vector3d::Zero(), tau);
  ASSERT_EQ(d.status, ControlStatus::Ok);
  const double rho_plain = (T * y_plain.array().abs() / u_max.array()).maxCoeff();
  ASSERT_GT(rho_plain, 1.5);  // a reversal: without the term the box lets it through whole
  double rho = 0.0;
  for (int i = 0; i < 7; ++i) {
    EXPECT_LE(std::abs(qd[i] + T * y_plain[i]), (1.0 - m) * u_max[i] * (1.0 + 1e-12)) << "joint " << i;
    rho = std::max(rho, std::abs(T * y_plain[i]) / u_max[i]);
  }
  const double fraction = 1.0 - m - e * rho;
  bool shrunk = false;
  for (int i = 0; i < 7; ++i) {
    EXPECT_LE(std::abs(qd[i] + T * d.y[i]), fraction * u_max[i] * (1.0 + 1e-12)) << "joint " << i;
    shrunk = shrunk || std::abs(qd[i] + T * d.y[i]) < std::abs(qd[i] + T * y_plain[i]) - 1e-9;
  }
  EXPECT_TRUE(shrunk);
  EXPECT_THROW(
      [] {
        DynamicControllerParams bad;
        bad.rate_guard_change_margin = 0.5;
        bad.validate();
      }(),
      std::invalid_argument);
}

TEST(DynamicController, ClosedLoopOnTheDoubleIntegratorConvergesInsideTheRateLimits) {
  // Computed torque turns the arm into q̈ = y; drive that from rest to a destination
  // 0.8 rad away in every joint. The rates must stay inside u_max at every step and z, ξ
  // must go to zero.
  RobotModel model = test::pa10();
  const Scene scene;
  const DynamicControllerParams params;
  DynamicController controller(model, scene, std::nullopt, params);
  DoubleIntegratorPlant plant(7, params.period);
  const Eigen::VectorXd q0 = bentConfiguration(), zero = Eigen::VectorXd::Zero(7);
  Eigen::VectorXd q_d = q0;
  q_d.head(4).array() -= 0.8;
  q_d.tail(3).array() += 0.8;
  plant.setState(q0, zero);
  const Eigen::VectorXd u_max = model.velocityLimit();
  Eigen::VectorXd tau(7);
  double max_ratio = 0.0;
  int saturated_steps = 0;
  for (int k = 0; k < 4000; ++k) {  // 10 s
    const DynamicDiagnostics& d =
        controller.step(NavigationMode::A, plant.q(), plant.qd(), q_d, zero, zero, Eigen::Vector3d::Zero(), tau);
    ASSERT_EQ(d.status, ControlStatus::Ok) << "step " << k;
    if (d.n_saturated > 0) ++saturated_steps;
    plant.step(d.y);
    max_ratio = std::max(max_ratio, (plant.qd().array().abs() / u_max.array()).maxCoeff());
  }
  EXPECT_GT(saturated_steps, 100) << "the approach should run on the rate limits for a while";
  EXPECT_LE(max_ratio, 1.0);
  EXPECT_LT((plant.q() - q_d).norm(), 1e-6);
  EXPECT_LT(controller.diagnostics().xi_norm, 1e-6);
}

}  // namespace
}  // namespace surfctl
