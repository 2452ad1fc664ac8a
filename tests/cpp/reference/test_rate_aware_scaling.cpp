// The rate-aware time scaling (rate_aware_scaling.hpp, liftPath with TimeScaling::RateAware;
// docs/reference.md §4): on a loop of the paper's front that passes O1 within its influence
// distance (the arm's forearm comes ~2.3 cm from it; Fig. 4's situation), against the
// uniform scaling, and checked on the result: the joint rates against u_max by finite
// differences of q_d(t), q̇_d and q̈_d against finite differences, q̈_d continuous, both
// ends at rest, and the path's u at every sample.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <utility>

#include "surfctl/reference/lead_in_path.hpp"
#include "surfctl/reference/rate_aware_scaling.hpp"
#include "surfctl/scenario/scenario_builder.hpp"
#include "test_support.hpp"

namespace surfctl {
namespace {

BuiltScenario loopNearO1(const char* time_scaling) {
  ScenarioSpec s = test::paperSpec();
  s.task.path.center_s1s2 = Eigen::Vector2d(-1.35, 0.3);
  s.task.path.radii_s1s2 = Eigen::Vector2d(0.4, 0.15);
  s.task.path.start_angle = 5.32;
  s.task.path.time_scaling = time_scaling;
  return buildScenario(s);
}

struct Loops {
  BuiltScenario uniform = loopNearO1("uniform");
  BuiltScenario rate_aware = loopNearO1("rate_aware");
};

const Loops& loops() {
  static const Loops l;
  return l;
}

TEST(RateAwareScaling, RunsTheLoopNearO1InAThirdOfTheUniformTime) {
  const LiftedPath& u = *loops().uniform.lifted;
  const LiftedPath& r = *loops().rate_aware.lifted;
  std::printf("uniform T = %.2f s, rate-aware T = %.2f s; max rate ratio %.4f / %.4f; body to O1 %.4f m (%s)\n",
              u.duration, r.duration, u.max_velocity_ratio, r.max_velocity_ratio, r.min_clearance,
              r.min_clearance_pair.c_str());
  EXPECT_EQ(r.time_scaling, TimeScaling::RateAware);
  EXPECT_NEAR(u.duration, 49.98, 0.5);  // measured 49.89 s: j5's peak sets the pace of the whole loop
  EXPECT_NEAR(r.duration, 18.5, 0.5);   // measured 18.58 s
  EXPECT_LE(r.max_velocity_ratio, r.alpha * (1.0 + 1e-12));
  // The same geometry: the same nodes in u (the scaling only changes time).
  EXPECT_LE((u.q_nodes - r.q_nodes).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NE(r.min_clearance_pair.find("x obstacle 0"), std::string::npos) << r.min_clearance_pair;
  EXPECT_LT(r.min_clearance, 0.1);  // within O1's influence distance
  EXPECT_GE(r.min_clearance, 0.02);
}

/// What finite differences of a lifted reference's samples say about it.
struct Differences {
  double rate_ratio = 0.0;  ///< max |Δq/Δt| / u_max (central differences of q_d)
  double qd_error = 0.0;    ///< max |q̇_d − Δq_d/Δt|, rad/s
  double qdd_error = 0.0;   ///< max |q̈_d − Δq̇_d/Δt|, rad/s²
  double qdd_max = 0.0;     ///< max |q̈_d|, rad/s²
  double qdd_step = 0.0;    ///< largest change of q̈_d between two samples, rad/s²
};

Differences differences(const JointTrajectory& tr, const Eigen::VectorXd& u_max) {
  const double h = tr.period();
  const Eigen::MatrixXd& q = tr.positions();
  const Eigen::MatrixXd& qd = tr.velocities();
  const Eigen::MatrixXd& qdd = tr.accelerations();
  Differences d;
  for (int k = 1; k + 1 < tr.sampleCount(); ++k) {
    const Eigen::VectorXd v = (q.col(k + 1) - q.col(k - 1)) / (2 * h);
    const Eigen::VectorXd a = (qd.col(k + 1) - qd.col(k - 1)) / (2 * h);
    d.rate_ratio = std::max(d.rate_ratio, v.cwiseAbs().cwiseQuotient(u_max).maxCoeff());
    d.qd_error = std::max(d.qd_error, (v - qd.col(k)).cwiseAbs().maxCoeff());
    d.qdd_error = std::max(d.qdd_error, (a - qdd.col(k)).cwiseAbs().maxCoeff());
  }
  for (int k = 0; k + 1 < tr.sampleCount(); ++k) {
    d.qdd_step = std::max(d.qdd_step, (qdd.col(k + 1) - qdd.col(k)).cwiseAbs().maxCoeff());
    d.qdd_max = std::max(d.qdd_max, qdd.col(k).cwiseAbs().maxCoeff());
  }
  return d;
}

TEST(RateAwareScaling, TheJointRatesNeverExceedTheLimitAndTheReferenceIsC2) {
  const BuiltScenario& b = loops().rate_aware;
  const LiftedPath& l = *b.lifted;
  const JointTrajectory& tr = l.trajectory;
  const int count = tr.sampleCount();
  const Eigen::MatrixXd& q = tr.positions();
  const Eigen::MatrixXd& qd = tr.velocities();
  const Eigen::MatrixXd& qdd = tr.accelerations();
  const Differences r = differences(tr, b.model.velocityLimit());
  const Differences u = differences(loops().uniform.lifted->trajectory, b.model.velocityLimit());
  for (const auto& [name, d] : {std::pair<const char*, Differences>{"rate-aware", r}, {"uniform", u}}) {
    std::printf("%s: finite-difference rate ratio %.5f; qd vs differences %.2e rad/s, qdd vs differences %.2e "
                "rad/s^2; max |qdd| %.3f rad/s^2, largest change of qdd between samples %.3f rad/s^2\n",
                name, d.rate_ratio, d.qd_error, d.qdd_error, d.qdd_max, d.qdd_step);
  }
  // The rate bound on the result itself, not only on the q̇_d the lifting reports.
  EXPECT_LE(r.rate_ratio, l.alpha * (1.0 + 1e-4));
  // q̇_d, q̈_d are the derivatives of q_d(t) (to the differences' own error, h²/6 of q⁽³⁾ and q⁽⁴⁾),
  // and q̈_d changes by a bounded amount between samples: C², no jump.
  EXPECT_LE(r.qd_error, 2e-3);     // measured 9.1e-4
  EXPECT_LE(r.qdd_error, 0.5);     // measured 0.31
  EXPECT_LE(r.qdd_step, 3.0);      // measured 2.2
  EXPECT_LE(r.qdd_max, 20.0);      // measured 13.2
  // At rest at both ends, q̈_d = 0 there too (it joins the holds before and after).
  EXPECT_EQ(qd.col(0).norm() + qdd.col(0).norm() + qd.col(count - 1).norm() + qdd.col(count - 1).norm(), 0.0);
  // The path's u at every sample: 0 → 1, increasing, and the tip at q_d is the path's point there.
  ASSERT_EQ(l.u_samples.size(), count);
  EXPECT_EQ(l.u_samples[0], 0.0);
  EXPECT_EQ(l.u_samples[count - 1], 1.0);
  RobotData data(b.model);
  double tip_err = 0.0;
  const LeadInPath destination(b.plan.surface_path, b.target.params, b.spec.task.path.lead_in);
  for (int k = 0; k < count; ++k) {
    if (k > 0) {
      ASSERT_GE(l.u_samples[k], l.u_samples[k - 1]) << k;
    }
    b.model.forwardKinematics(data, q.col(k));
    const Eigen::Vector2d s = destination.params(l.u_samples[k]);
    tip_err = std::max(tip_err, (b.model.toolPoint(data) - b.belt.tipCenterAt(s.x(), s.y(), b.belt.delta())).norm());
  }
  EXPECT_LE(tip_err, 1e-9);
  EXPECT_EQ(b.plan.path_parameter.size(), count);  // the controller's target follows the same u(t)
}

TEST(RateAwareScaling, BoundsTheMaxRateNeedAndInvertsItsIntegral) {
  const LiftedPath& l = *loops().rate_aware.lifted;
  const int N = static_cast<int>(l.u_nodes.size()) - 1;
  const double du = 1.0 / N;
  // The nodes' derivatives, as liftPath's interpolant uses them (central differences suffice here).
  Eigen::MatrixXd Q1(l.q_nodes.rows(), N + 1), Q2(l.q_nodes.rows(), N + 1);
  for (int k = 0; k <= N; ++k) {
    const int c = std::min(std::max(k, 1), N - 1);  // the stencil's centre (one-sided at the ends)
    Q1.col(k) = (l.q_nodes.col(c + 1) - l.q_nodes.col(c - 1)) / (2 * du);
    Q2.col(k) = (l.q_nodes.col(c + 1) - 2 * l.q_nodes.col(c) + l.q_nodes.col(c - 1)) / (du * du);
  }
  const JointTrajectory in_u(0.0, du, l.q_nodes, Q1, Q2);
  const Eigen::VectorXd budget = 0.5 * loops().rate_aware.model.velocityLimit();
  const RateAwareScaling sc(in_u, budget);
  double worst = INFINITY, deriv = 0.0;
  for (int k = 0; k <= N; k += 7) {
    const double u = k * du;
    worst = std::min(worst, sc.rate(u) - Q1.col(k).cwiseAbs().cwiseQuotient(budget).maxCoeff());
    if (k > 0 && k < N) {
      const double e = 1e-6, fd = (sc.rate(u + e) - sc.rate(u - e)) / (2 * e);
      deriv = std::max(deriv, std::abs(fd - sc.rateDerivative(u)) / std::max(1.0, std::abs(fd)));
    }
  }
  EXPECT_GE(worst, -1e-12);  // r ≥ max_i |q_i'| / b_i at every node
  EXPECT_LE(deriv, 1e-2);    // the quintic of these differenced data has a large q⁽³⁾ near its nodes
  // r' exactly, on a path with analytic derivatives: q = (sin 3u, u²).
  {
    const int n = 100;
    Eigen::MatrixXd A(2, n + 1), A1(2, n + 1), A2(2, n + 1);
    for (int k = 0; k <= n; ++k) {
      const double v = static_cast<double>(k) / n;
      A.col(k) << std::sin(3 * v), v * v;
      A1.col(k) << 3 * std::cos(3 * v), 2 * v;
      A2.col(k) << -9 * std::sin(3 * v), 2.0;
    }
    const RateAwareScaling exact(JointTrajectory(0.0, 1.0 / n, A, A1, A2), Eigen::Vector2d(1.0, 2.0));
    for (double v : {0.1, 0.33, 0.5, 0.77}) {
      const double e = 1e-6, fd = (exact.rate(v + e) - exact.rate(v - e)) / (2 * e);
      EXPECT_NEAR(exact.rateDerivative(v), fd, 1e-6 * std::max(1.0, std::abs(fd))) << v;
    }
  }
  // parameterAt inverts w(u) = W(u)/L: brute-force trapezoid integral of r up to the result.
  for (double w : {0.1, 0.37, 0.5, 0.81, 0.99}) {
    const double u = sc.parameterAt(w);
    const int n = 20000;
    double W = 0.0;
    for (int k = 0; k < n; ++k) W += 0.5 * (sc.rate(u * k / n) + sc.rate(u * (k + 1) / n)) * (u / n);
    EXPECT_NEAR(W / sc.length(), w, 1e-6) << w;
  }
  EXPECT_NEAR(sc.minimumDuration(), 1.875 * sc.length(), 1e-12);
  EXPECT_THROW(RateAwareScaling(in_u, Eigen::VectorXd::Ones(3)), std::invalid_argument);
  EXPECT_THROW(RateAwareScaling(in_u, -budget), std::invalid_argument);
  EXPECT_THROW(RateAwareScaling(in_u, budget, 0), std::invalid_argument);
  const JointTrajectory still = JointTrajectory(0.0, 0.5, Eigen::MatrixXd::Zero(7, 3), Eigen::MatrixXd::Zero(7, 3),
                                                Eigen::MatrixXd::Zero(7, 3));
  EXPECT_THROW(RateAwareScaling(still, budget), std::invalid_argument);
}

}  // namespace
}  // namespace surfctl
