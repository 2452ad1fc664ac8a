#include "surfctl/reference/path_lifting.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <stdexcept>
#include <utility>

#include "surfctl/geometry/clearance_query.hpp"
#include "surfctl/reference/rate_aware_scaling.hpp"

namespace surfctl {

namespace {

std::string fmt(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string fmtU(double u) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.4f", u);
  return buf;
}

void requireOption(const char* field, double value, bool ok, const char* expected) {
  if (!std::isfinite(value) || !ok) {
    throw std::invalid_argument(std::string("liftPath: ") + field + " = " + fmt(value) + ", expected " + expected);
  }
}

/// The quintic smoothstep s(τ) and its first two derivatives.
struct Smoothstep {
  double s, ds, dds;
};
Smoothstep smoothstep(double tau) {
  tau = std::min(std::max(tau, 0.0), 1.0);
  const double t2 = tau * tau, t3 = t2 * tau;
  return {t3 * (10.0 - 15.0 * tau + 6.0 * t2), 30.0 * t2 * (1.0 - tau) * (1.0 - tau),
          60.0 * tau * (1.0 - tau) * (1.0 - 2.0 * tau)};
}

/// τ with s(τ) = u (s is strictly increasing on (0, 1)): bisection to rounding error.
double smoothstepInverse(double u) {
  if (u <= 0.0) return 0.0;
  if (u >= 1.0) return 1.0;
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (smoothstep(mid).s < u ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

/// Tip centre and axis of the task at u.
struct TaskTarget {
  Eigen::Vector2d s;
  Eigen::Vector3d tip;
  Eigen::Vector3d axis;
};

void checkParams(const BeltZone& belt, const SurfacePath& path, double u, const Eigen::Vector2d& s) {
  const ParamBounds b = belt.surface().paramBounds();
  if ((!b.s1_periodic && (s.x() < b.s1_min || s.x() > b.s1_max)) ||
      (!b.s2_periodic && (s.y() < b.s2_min || s.y() > b.s2_max))) {
    throw std::runtime_error("liftPath: " + path.describe() + " leaves the surface's parameter domain at u = " +
                             fmtU(u) + ": (s1, s2) = (" + fmt(s.x()) + ", " + fmt(s.y()) + "), bounds s1 [" +
                             fmt(b.s1_min) + ", " + fmt(b.s1_max) + "], s2 [" + fmt(b.s2_min) + ", " +
                             fmt(b.s2_max) + "]");
  }
}

TaskTarget targetAt(const BeltZone& belt, const SurfacePath& path, double u) {
  TaskTarget t;
  t.s = path.params(u);
  checkParams(belt, path, u, t.s);
  t.tip = belt.tipCenterAt(t.s.x(), t.s.y(), belt.delta());
  t.axis = -belt.surface().normal(t.s.x(), t.s.y());
  return t;
}

/// Minimum-norm Newton steps onto the task; true when both tolerances hold.
bool correct(const RobotModel& model, RobotData& data, SurfaceTask& task, const TaskTarget& target,
             const PathLiftingOptions& o, Eigen::VectorXd& q, Eigen::VectorXd& dq) {
  for (int it = 0; it <= o.max_corrections; ++it) {
    model.forwardKinematics(data, q);
    task.evaluate(model, data, target.tip, target.axis);
    if (task.positionError() <= o.position_tolerance && task.axisError() <= o.axis_tolerance) return true;
    if (it == o.max_corrections) break;
    task.solve(task.error(), 0.0, o.singular_value_threshold, dq);
    q += dq;
  }
  return false;
}

/// The joint weights of the limit guard (PathLiftingOptions::limit_guard): the base weight
/// times 1 − (1 − floor)·h(s), h the quintic smoothstep of s = (d − m)/(d − margin) on [0, 1],
/// m the joint's distance to its nearer limit, d the barrier's influence distance. Joints
/// without limits, or a zone that is empty (d ≤ margin), keep their base weight.
class LimitGuard {
 public:
  LimitGuard(const RobotModel& model, const PathLiftingOptions& o, Eigen::VectorXd base)
      : lower_(model.positionLower()),
        upper_(model.positionUpper()),
        base_(std::move(base)),
        weights_(base_),
        influence_(o.cost.joint_influence),
        margin_(o.joint_margin),
        floor_(o.limit_guard_floor) {}

  const Eigen::VectorXd& weights(const Eigen::VectorXd& q) {
    weights_ = base_;
    const double width = influence_ - margin_;
    if (!(width > 0.0)) return weights_;
    for (Eigen::Index i = 0; i < q.size(); ++i) {
      const double m = std::min(upper_[i] - q[i], q[i] - lower_[i]);
      if (!std::isfinite(m)) continue;
      const double s = std::min(std::max((influence_ - m) / width, 0.0), 1.0);
      const double h = s * s * s * (10.0 - 15.0 * s + 6.0 * s * s);
      weights_[i] = base_[i] * (1.0 - (1.0 - floor_) * h);
    }
    return weights_;
  }

 private:
  Eigen::VectorXd lower_, upper_, base_, weights_;
  double influence_, margin_, floor_;
};

}  // namespace

PathClearance pathTipClearance(const Scene& scene, const BeltZone& belt, const SurfacePath& path, int samples) {
  if (samples < 1) {
    throw std::invalid_argument("pathTipClearance: samples = " + std::to_string(samples) + ", expected >= 1");
  }
  PathClearance out;
  out.min_clearance = std::numeric_limits<double>::infinity();
  out.what = "none";
  for (int k = 0; k <= samples; ++k) {
    const double u = static_cast<double>(k) / samples;
    const TaskTarget t = targetAt(belt, path, u);
    for (std::size_t r = 0; r < scene.regions.size(); ++r) {
      const double c = scene.regions[r].clearance(t.tip, scene.tip_radius).value;
      if (c < out.min_clearance) {
        out = {c, u, "region " + std::to_string(r)};
      }
    }
    for (std::size_t o = 0; o < scene.obstacles.size(); ++o) {
      const double c = scene.obstacles[o].clearance(t.tip, scene.tip_radius).value;
      if (c < out.min_clearance) {
        out = {c, u, "obstacle " + std::to_string(o)};
      }
    }
  }
  return out;
}

EllipsePath shrinkEllipseToClear(const Scene& scene, const BeltZone& belt, const EllipsePath& path,
                                 double clearance_margin, int samples) {
  if (!std::isfinite(clearance_margin)) {
    throw std::invalid_argument("shrinkEllipseToClear: clearance_margin = " + fmt(clearance_margin) +
                                ", expected a finite value");
  }
  const Eigen::Vector2d start = path.params(0.0);
  const auto scaled = [&](double lambda) {
    const Eigen::Vector2d radii = lambda * path.radii();
    const Eigen::Vector2d offset(radii.x() * std::cos(path.startAngle()), radii.y() * std::sin(path.startAngle()));
    return EllipsePath(start - offset, radii, path.startAngle(), path.reversed());
  };
  const auto clear = [&](double lambda) {
    return pathTipClearance(scene, belt, scaled(lambda), samples).min_clearance >= clearance_margin;
  };
  if (clear(1.0)) return path;
  double fail = 1.0, pass = -1.0;
  for (int k = 1; k <= 19; ++k) {
    const double lambda = 1.0 - 0.05 * k;
    if (clear(lambda)) {
      pass = lambda;
      break;
    }
    fail = lambda;
  }
  if (pass < 0.0) {
    const PathClearance c = pathTipClearance(scene, belt, scaled(0.05), samples);
    throw std::runtime_error("shrinkEllipseToClear: " + path.describe() + " cannot be shrunk clear of the regions " +
                             "and obstacles: even at scale 0.05 the tip clearance is " + fmt(c.min_clearance) +
                             " m (" + c.what + ") < required " + fmt(clearance_margin) +
                             " m; start the path elsewhere");
  }
  while (fail - pass > 1e-4) {
    const double mid = 0.5 * (fail + pass);
    (clear(mid) ? pass : fail) = mid;
  }
  return scaled(pass);
}

double pathParameterAt(double tau) { return smoothstep(tau).s; }

LiftedPath liftPath(const RobotModel& model, const Scene& scene, const BeltZone& belt, const SurfacePath& path,
                    const Eigen::VectorXd& q0, const PathLiftingOptions& o) {
  requireOption("alpha", o.alpha, o.alpha > 0.0 && o.alpha <= 1.0, "a value in (0, 1]");
  requireOption("joint_margin", o.joint_margin, o.joint_margin >= 0.0, ">= 0");
  requireOption("clearance_margin", o.clearance_margin, true, "a finite value");
  requireOption("steps", o.steps, o.steps >= 4, ">= 4");
  requireOption("sample_period", o.sample_period, o.sample_period > 0.0, "> 0");
  requireOption("min_duration", o.min_duration, o.min_duration >= 0.0, ">= 0");
  requireOption("null_space_gain", o.null_space_gain, o.null_space_gain >= 0.0, ">= 0");
  requireOption("max_null_step", o.max_null_step, o.max_null_step >= 0.0, ">= 0");
  requireOption("singular_value_threshold", o.singular_value_threshold, o.singular_value_threshold > 0.0, "> 0");
  requireOption("position_tolerance", o.position_tolerance, o.position_tolerance > 0.0, "> 0");
  requireOption("axis_tolerance", o.axis_tolerance, o.axis_tolerance > 0.0, "> 0");
  requireOption("max_corrections", o.max_corrections, o.max_corrections >= 1, ">= 1");
  requireOption("start_tolerance", o.start_tolerance, o.start_tolerance > 0.0, "> 0");
  requireOption("limit_guard_floor", o.limit_guard_floor, o.limit_guard_floor > 0.0 && o.limit_guard_floor <= 1.0,
                "a value in (0, 1]");
  const int n = model.dof();
  if (q0.size() != n) {
    throw std::invalid_argument("liftPath: q0 has size " + std::to_string(q0.size()) + ", expected " +
                                std::to_string(n) + " (the model's dof)");
  }
  model.checkConfiguration(q0, "q0");

  // 1. The path itself must keep the tip clear of the regions and obstacles.
  for (int k = 0; k <= o.steps; ++k) {
    const double u = static_cast<double>(k) / o.steps;
    const TaskTarget t = targetAt(belt, path, u);
    for (std::size_t r = 0; r < scene.regions.size(); ++r) {
      const double c = scene.regions[r].clearance(t.tip, scene.tip_radius).value;
      if (c < o.clearance_margin) {
        throw std::runtime_error("liftPath: " + path.describe() + " enters surface region " + std::to_string(r) +
                                 " at u = " + fmtU(u) + " ((s1, s2) = (" + fmt(t.s.x()) + ", " + fmt(t.s.y()) +
                                 ")): tip clearance " + fmt(c) + " m < required " + fmt(o.clearance_margin) +
                                 " m; re-plan the path in (s1, s2) around the region");
      }
    }
    for (std::size_t ob = 0; ob < scene.obstacles.size(); ++ob) {
      const double c = scene.obstacles[ob].clearance(t.tip, scene.tip_radius).value;
      if (c < o.clearance_margin) {
        throw std::runtime_error("liftPath: " + path.describe() + " brings the tip into obstacle " +
                                 std::to_string(ob) + " at u = " + fmtU(u) + ": tip clearance " + fmt(c) +
                                 " m < required " + fmt(o.clearance_margin) + " m");
      }
    }
  }

  RobotData data(model);
  ClearanceQuery clearances(model, scene);
  const MarginCost cost(model, o.cost);
  SurfaceTask task(n);
  const Eigen::VectorXd& u_max = model.velocityLimit();
  const Eigen::VectorXd base_weights =
      o.rate_weighted ? Eigen::VectorXd(u_max.cwiseProduct(u_max)) : Eigen::VectorXd::Ones(n);
  task.setJointWeights(base_weights);
  LimitGuard guard(model, o, base_weights);
  const double cutoff = std::max(o.cost.clearance_influence, o.clearance_margin);

  LiftedPath out;
  out.alpha = o.alpha;
  out.min_joint_margin = std::numeric_limits<double>::infinity();
  out.min_clearance = std::numeric_limits<double>::infinity();
  out.min_singular_value = std::numeric_limits<double>::infinity();
  const int N = o.steps;
  const double du = 1.0 / N;
  out.u_nodes.resize(N + 1);
  out.q_nodes.resize(n, N + 1);

  Eigen::VectorXd q = q0, dq(n), grad(n), null_dir(n);
  {
    const TaskTarget t0 = targetAt(belt, path, 0.0);
    model.forwardKinematics(data, q);
    task.evaluate(model, data, t0.tip, t0.axis);
    if (task.positionError() > o.start_tolerance || task.axisError() > o.start_tolerance) {
      throw std::invalid_argument("liftPath: q0 does not solve the task at u = 0: position error " +
                                  fmt(task.positionError()) + " m, axis error " + fmt(task.axisError()) +
                                  " rad (start_tolerance " + fmt(o.start_tolerance) +
                                  "); start from solveSurfaceTarget at s(0) = (" + fmt(t0.s.x()) + ", " +
                                  fmt(t0.s.y()) + ")");
    }
    correct(model, data, task, t0, o, q, dq);
  }

  // 2. Differential IK along the dense grid, checking every node.
  for (int k = 0; k <= N; ++k) {
    const double u = k * du;
    if (k > 0) {
      const TaskTarget t = targetAt(belt, path, u);
      // Null-space step computed at the previous node (where clearances were evaluated).
      // The guard's weights are set after it, for the corrections onto the next node, so the
      // step's projection stays the one the task was evaluated with.
      task.projectOntoNullSpace(grad, 0.0, o.singular_value_threshold, null_dir);
      if (o.limit_guard) task.setJointWeights(guard.weights(q));
      dq = (-o.null_space_gain * du) * null_dir;
      const double m = dq.cwiseAbs().maxCoeff();
      if (m > o.max_null_step) dq *= o.max_null_step / m;
      q += dq;
      if (!correct(model, data, task, t, o, q, dq)) {
        throw LiftRefusal("liftPath: the task cannot be tracked at u = " + fmtU(u) + ": position error " +
                              fmt(task.positionError()) + " m, axis error " + fmt(task.axisError()) + " rad after " +
                              std::to_string(o.max_corrections) +
                              " Newton corrections (smallest singular value of the task Jacobian " +
                              fmt(task.smallestSingularValue()) + ")",
                          u);
      }
    }
    // The data and task are at (q, u) here.
    if (task.smallestSingularValue() < o.singular_value_threshold) {
      throw LiftRefusal("liftPath: the task cannot be tracked at u = " + fmtU(u) +
                            ": the task Jacobian is singular (smallest singular value " +
                            fmt(task.smallestSingularValue()) + " < singular_value_threshold " +
                            fmt(o.singular_value_threshold) + ")",
                        u);
    }
    if (task.smallestSingularValue() < out.min_singular_value) {
      out.min_singular_value = task.smallestSingularValue();
      out.min_singular_value_u = u;
    }
    const JointMargin jm = jointMargin(model, q);
    if (jm.min_margin < out.min_joint_margin) {
      out.min_joint_margin = jm.min_margin;
      out.min_joint_margin_joint = jm.joint;
      out.min_joint_margin_u = u;
    }
    if (jm.min_margin < o.joint_margin) {
      throw JointMarginError("liftPath: the reference cannot stay inside the joint limits at u = " + fmtU(u) +
                               ": joint " + model.joints()[static_cast<std::size_t>(jm.joint)].name + " margin " +
                               fmt(jm.min_margin) + " rad < required " + fmt(o.joint_margin) + " rad (q = " +
                               fmt(q[jm.joint]) + ")",
                             u, jm.joint, jm.min_margin);
    }
    clearances.evaluate(model, data, cutoff);
    const int worst = clearances.argmin();
    if (worst >= 0) {
      const double c = clearances.value(worst);
      if (c < out.min_clearance) {
        out.min_clearance = c;
        out.min_clearance_pair = clearances.describe(worst);
        out.min_clearance_u = u;
      }
      if (c < o.clearance_margin) {
        throw BodyClearanceError("liftPath: the reference cannot be kept collision-free at u = " + fmtU(u) +
                                     ": clearance '" + clearances.describe(worst) + "' = " + fmt(c) +
                                     " m < required " + fmt(o.clearance_margin) + " m",
                                 u, clearances.describe(worst), c);
      }
    }
    cost.evaluate(model, data, q, clearances, grad);
    out.u_nodes[k] = u;
    out.q_nodes.col(k) = q;
  }

  // The samples are re-projected in the plain metric (the guard shapes the nodes only).
  if (o.limit_guard) task.setJointWeights(base_weights);

  // dq/du and d²q/du² at the nodes by finite differences: fourth-order central stencils
  // inside, second-order next to the ends and fourth-order one-sided at the ends (u̇ = 0
  // there, so the lower order costs nothing). The order matters: the quintic interpolant
  // below takes these as exact derivative data, and data inconsistent with q by ε makes
  // its third derivative oscillate by ~ε/du², which shows up as q̈_d inconsistent with q_d.
  const Eigen::MatrixXd& Q = out.q_nodes;
  Eigen::MatrixXd Q1(n, N + 1), Q2(n, N + 1);
  for (int k = 2; k + 2 <= N; ++k) {
    Q1.col(k) = (-Q.col(k + 2) + 8.0 * Q.col(k + 1) - 8.0 * Q.col(k - 1) + Q.col(k - 2)) / (12.0 * du);
    Q2.col(k) = (-Q.col(k + 2) + 16.0 * Q.col(k + 1) - 30.0 * Q.col(k) + 16.0 * Q.col(k - 1) - Q.col(k - 2)) /
                (12.0 * du * du);
  }
  for (int k : {1, N - 1}) {
    Q1.col(k) = (Q.col(k + 1) - Q.col(k - 1)) / (2.0 * du);
    Q2.col(k) = (Q.col(k + 1) - 2.0 * Q.col(k) + Q.col(k - 1)) / (du * du);
  }
  for (int e : {0, 1}) {
    const int k = e == 0 ? 0 : N;
    const int d = e == 0 ? 1 : -1;  // step into the grid
    const auto c = [&](int j) { return Q.col(k + d * j); };
    Q1.col(k) = d * (-25.0 * c(0) + 48.0 * c(1) - 36.0 * c(2) + 16.0 * c(3) - 3.0 * c(4)) / (12.0 * du);
    Q2.col(k) = (45.0 * c(0) - 154.0 * c(1) + 214.0 * c(2) - 156.0 * c(3) + 61.0 * c(4) - 10.0 * c(5)) /
                (12.0 * du * du);
  }

  // q(u) between the nodes is the quintic Hermite interpolant of (q, dq/du, d²q/du²) — a
  // JointTrajectory whose "time" is u — so the q'(u) and q''(u) used below are its exact
  // derivatives and q̇_d, q̈_d are consistent with q_d(t).
  const JointTrajectory in_u(0.0, du, Q, Q1, Q2);

  // 3. The duration. Uniform: |q'_i(u)| s'(τ(u)) / T ≤ α u_max,i at every node (τ(u) does not
  // depend on T, so this gives T directly). Rate-aware: T = 15/8 ∫ r (rate_aware_scaling.hpp).
  const bool rate_aware = o.time_scaling == TimeScaling::RateAware;
  std::unique_ptr<RateAwareScaling> scaling;
  double T = 0.0;
  if (rate_aware) {
    scaling = std::make_unique<RateAwareScaling>(in_u, o.alpha * u_max);
    T = scaling->minimumDuration();
  } else {
    for (int k = 0; k <= N; ++k) {
      const double ds = smoothstep(smoothstepInverse(out.u_nodes[k])).ds;
      for (int i = 0; i < n; ++i) T = std::max(T, std::abs(Q1(i, k)) * ds / (o.alpha * u_max[i]));
    }
  }
  T = std::max(T, o.min_duration);

  // 4. Samples on the time grid; T grows if the bound is missed between nodes.
  const double h = o.sample_period;
  for (int attempt = 0;; ++attempt) {
    const long count = std::max(2L, static_cast<long>(std::ceil(T / h - 1e-9)) + 1);
    T = h * static_cast<double>(count - 1);
    Eigen::MatrixXd qs(n, count), qds(n, count), qdds(n, count);
    Eigen::VectorXd us(count);
    Eigen::VectorXd qu(n), q1(n), q2(n);
    double max_ratio = 0.0, max_pos = 0.0, max_axis = 0.0;
    int max_joint = -1;
    for (long j = 0; j < count; ++j) {
      const double tau = static_cast<double>(j) / static_cast<double>(count - 1);
      const Smoothstep ss = smoothstep(tau);
      // in_u ends at N·du, which may round just below 1: stay inside it.
      double u = std::min(std::max(ss.s, 0.0), in_u.endTime());
      double ud = ss.ds / T, udd = ss.dds / (T * T);
      if (rate_aware) {
        u = scaling->parameterAt(ss.s);
        scaling->rates(u, ss.ds / T, ss.dds / (T * T), ud, udd);
      }
      us[j] = u;
      in_u.sample(u, qu, q1, q2);
      const TaskTarget t = targetAt(belt, path, u);
      // Re-project onto the task: the interpolant is within ~du³ of it; this puts the tip on
      // the path to the tolerance at every sample.
      if (!correct(model, data, task, t, o, qu, dq)) {
        throw LiftRefusal("liftPath: the task cannot be tracked at u = " + fmtU(u) +
                              " while sampling: position error " + fmt(task.positionError()) + " m",
                          u);
      }
      max_pos = std::max(max_pos, task.positionError());
      max_axis = std::max(max_axis, task.axisError());
      qs.col(j) = qu;
      qds.col(j) = q1 * ud;
      qdds.col(j) = q2 * (ud * ud) + q1 * udd;
      for (int i = 0; i < n; ++i) {
        const double r = std::abs(qds(i, j)) / u_max[i];
        if (r > max_ratio) {
          max_ratio = r;
          max_joint = i;
        }
      }
    }
    if (max_ratio > o.alpha * (1.0 + 1e-12) && attempt < 8) {
      T *= max_ratio / o.alpha * (1.0 + 1e-6);
      continue;
    }
    if (max_ratio > o.alpha * (1.0 + 1e-12)) {
      throw std::runtime_error("liftPath: could not meet |qd_i| <= alpha u_max,i: joint " +
                               model.joints()[static_cast<std::size_t>(max_joint)].name + " reaches " +
                               fmt(max_ratio) + " u_max with alpha = " + fmt(o.alpha));
    }
    // Both ends at rest exactly (s' = s'' = 0 there; remove the rounding of the formulas).
    qds.col(0).setZero();
    qdds.col(0).setZero();
    qds.col(count - 1).setZero();
    qdds.col(count - 1).setZero();
    out.trajectory = JointTrajectory(0.0, h, std::move(qs), std::move(qds), std::move(qdds));
    us[0] = 0.0;
    us[count - 1] = 1.0;
    out.u_samples = std::move(us);
    out.time_scaling = o.time_scaling;
    out.duration = T;
    out.max_velocity_ratio = max_ratio;
    out.max_velocity_joint = max_joint;
    out.max_position_error = max_pos;
    out.max_axis_error = max_axis;
    break;
  }
  return out;
}

}  // namespace surfctl
