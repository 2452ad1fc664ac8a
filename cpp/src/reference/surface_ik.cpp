#include "surfctl/reference/surface_ik.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

namespace surfctl {

namespace {

constexpr double kPi = 3.14159265358979323846;

std::string fmt(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string fmtVec(const Eigen::Ref<const Eigen::VectorXd>& v) {
  std::string s = "(";
  for (Eigen::Index i = 0; i < v.size(); ++i) s += (i ? ", " : "") + fmt(v[i]);
  return s + ")";
}

void requireOption(const char* owner, const char* field, double value, bool ok, const char* expected) {
  if (!std::isfinite(value) || !ok) {
    throw std::invalid_argument(std::string(owner) + ": " + field + " = " + fmt(value) + ", expected " + expected);
  }
}

/// Any unit vector orthogonal to z, chosen deterministically from the coordinate axis
/// least aligned with z (so it is never near-parallel).
Eigen::Vector3d orthogonalTo(const Eigen::Vector3d& z) {
  Eigen::Index k = 0;
  z.cwiseAbs().minCoeff(&k);
  return z.cross(Eigen::Vector3d::Unit(k)).normalized();
}

}  // namespace

// ------------------------------------------------------------------ SurfaceTask

SurfaceTask::SurfaceTask(int dof)
    : jacobian_(5, std::max(dof, 0)),
      tool_jacobian_(6, std::max(dof, 0)),
      weights_(Eigen::VectorXd::Ones(std::max(dof, 0))),
      weighted_jacobian_(5, std::max(dof, 0)) {
  if (dof <= 0) throw std::invalid_argument("SurfaceTask: dof = " + std::to_string(dof) + ", expected > 0");
  error_.setZero();
  jacobian_.setZero();
  weighted_jacobian_.setZero();
  gram_.setIdentity();
}

void SurfaceTask::setJointWeights(const Eigen::VectorXd& weights) {
  if (weights.size() != weights_.size()) {
    throw std::invalid_argument("SurfaceTask: joint weights have size " + std::to_string(weights.size()) +
                                ", expected " + std::to_string(weights_.size()) + " (dof)");
  }
  for (Eigen::Index i = 0; i < weights.size(); ++i) {
    if (!std::isfinite(weights[i]) || weights[i] <= 0.0) {
      throw std::invalid_argument("SurfaceTask: joint weight " + std::to_string(i) + " = " + fmt(weights[i]) +
                                  ", expected a finite value > 0");
    }
  }
  weights_ = weights;
}

void SurfaceTask::evaluate(const RobotModel& model, const RobotData& data, const Eigen::Vector3d& tip_target,
                           const Eigen::Vector3d& axis_target) {
  const Eigen::Isometry3d tool = model.toolPose(data);
  const Eigen::Vector3d p = tool.translation();
  const Eigen::Vector3d z = tool.linear().col(2);
  model.toolJacobian(data, tool_jacobian_);

  const Eigen::Vector3d dp = tip_target - p;
  position_error_ = dp.norm();

  // The rotation vector that turns z onto the target axis. atan2 keeps the angle accurate
  // near 0 (where acos loses half the digits) and near π.
  const Eigen::Vector3d c = z.cross(axis_target);
  const double sin_t = c.norm();
  const double cos_t = z.dot(axis_target);
  axis_error_ = std::atan2(sin_t, cos_t);
  Eigen::Vector3d r = Eigen::Vector3d::Zero();
  if (sin_t > 1e-300) {
    r = (axis_error_ / sin_t) * c;
  } else if (cos_t < 0.0) {
    // Anti-parallel: every axis normal to z is a valid rotation axis; pick one deterministically.
    r = axis_error_ * orthogonalTo(z);
  }
  const Eigen::Vector3d t1 = orthogonalTo(z);
  const Eigen::Vector3d t2 = z.cross(t1);

  error_.head<3>() = dp;
  error_[3] = t1.dot(r);
  error_[4] = t2.dot(r);
  jacobian_.topRows<3>() = tool_jacobian_.topRows<3>();
  jacobian_.row(3).noalias() = t1.transpose() * tool_jacobian_.bottomRows<3>();
  jacobian_.row(4).noalias() = t2.transpose() * tool_jacobian_.bottomRows<3>();

  gram_.noalias() = jacobian_ * jacobian_.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 5, 5>> eig(gram_, Eigen::EigenvaluesOnly);
  sigma_min_ = std::sqrt(std::max(0.0, eig.eigenvalues()[0]));
  weighted_jacobian_ = jacobian_ * weights_.asDiagonal();
  gram_.noalias() = weighted_jacobian_ * jacobian_.transpose();
  eig.compute(gram_, Eigen::EigenvaluesOnly);
  sigma_min_weighted_ = std::sqrt(std::max(0.0, eig.eigenvalues()[0]));
}

void SurfaceTask::solve(const Vector5d& rhs, double damping, double threshold, Eigen::Ref<Eigen::VectorXd> dq) const {
  double lambda_sq = 0.0;
  if (sigma_min_weighted_ < threshold) {
    const double ratio = sigma_min_weighted_ / threshold;
    lambda_sq = (1.0 - ratio * ratio) * damping * damping;
  }
  Eigen::Matrix<double, 5, 5> A = gram_;
  A.diagonal().array() += lambda_sq;
  // A tiny floor keeps the factorization defined at an exact singularity with damping 0.
  if (lambda_sq == 0.0 && sigma_min_weighted_ < 1e-12) A.diagonal().array() += 1e-24;
  const Vector5d x = A.ldlt().solve(rhs);
  dq.noalias() = weighted_jacobian_.transpose() * x;
}

void SurfaceTask::projectOntoNullSpace(const Eigen::Ref<const Eigen::VectorXd>& g, double damping, double threshold,
                                       Eigen::Ref<Eigen::VectorXd> out) const {
  const Vector5d JWg = weighted_jacobian_ * g;
  solve(JWg, damping, threshold, out);
  out = weights_.cwiseProduct(g) - out;
}

// ------------------------------------------------------------------ MarginCost

MarginCost::MarginCost(const RobotModel& model, const MarginCostOptions& options)
    : options_(options),
      lower_(model.positionLower()),
      upper_(model.positionUpper()),
      mid_(0.5 * (model.positionLower() + model.positionUpper())),
      half_(0.5 * (model.positionUpper() - model.positionLower())),
      task_(model.dof()),
      q_work_(model.dof()) {
  requireOption("MarginCost", "center_weight", options.center_weight, options.center_weight >= 0.0, ">= 0");
  requireOption("MarginCost", "barrier_weight", options.barrier_weight, options.barrier_weight >= 0.0, ">= 0");
  requireOption("MarginCost", "joint_influence", options.joint_influence, options.joint_influence > 0.0, "> 0");
  requireOption("MarginCost", "clearance_influence", options.clearance_influence,
                options.clearance_influence > 0.0, "> 0");
  requireOption("MarginCost", "singular_influence", options.singular_influence, options.singular_influence >= 0.0,
                ">= 0");
  for (Eigen::Index i = 0; i < half_.size(); ++i) {
    // A continuous joint has no limit to keep away from: its centring weight is zero.
    if (!std::isfinite(half_[i])) {
      mid_[i] = 0.0;
      half_[i] = std::numeric_limits<double>::infinity();
    }
  }
}

double MarginCost::singularValueAt(const RobotModel& model, RobotData& data,
                                   const Eigen::Ref<const Eigen::VectorXd>& q) const {
  model.forwardKinematics(data, q);
  // The targets do not change σ: any point and any unit axis.
  task_.evaluate(model, data, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ());
  return task_.smallestSingularValue();
}

double MarginCost::evaluate(const RobotModel& model, RobotData& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                            const ClearanceQuery& clearances, Eigen::Ref<Eigen::VectorXd> gradient) const {
  const Eigen::Index n = q.size();
  const double wc = options_.center_weight / static_cast<double>(n);
  const double wb = options_.barrier_weight;
  double cost = 0.0;
  gradient.setZero();
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!std::isfinite(half_[i])) continue;
    const double x = (q[i] - mid_[i]) / half_[i];
    cost += wc * x * x;
    gradient[i] += wc * 2.0 * x / half_[i];
    // Joint-limit barrier on the nearer limit.
    const double d = options_.joint_influence;
    const double to_upper = upper_[i] - q[i], to_lower = q[i] - lower_[i];
    const double m = std::min(to_upper, to_lower);
    if (m < d) {
      const double s = (d - m) / d;
      cost += wb * s * s * s;
      const double dm_dq = to_upper < to_lower ? -1.0 : 1.0;
      gradient[i] += wb * (-3.0 * s * s / d) * dm_dq;
    }
  }
  const double d = options_.clearance_influence;
  for (int k = 0; k < clearances.size(); ++k) {
    const double c = clearances.value(k);
    if (c >= d) continue;
    const double s = (d - c) / d;
    cost += wb * s * s * s;
    gradient.noalias() += (wb * (-3.0 * s * s / d)) * clearances.gradient(k);
  }
  const double ds = options_.singular_influence;
  if (ds > 0.0 && wb > 0.0) {
    task_.evaluate(model, data, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ());
    const double sigma = task_.smallestSingularValue();
    if (sigma < ds) {
      const double s = (ds - sigma) / ds;
      cost += wb * s * s * s;
      const double scale = wb * (-3.0 * s * s / ds);
      constexpr double h = 1e-6;
      q_work_ = q;
      for (Eigen::Index j = 0; j < n; ++j) {
        q_work_[j] = q[j] + h;
        const double plus = singularValueAt(model, data, q_work_);
        q_work_[j] = q[j] - h;
        const double minus = singularValueAt(model, data, q_work_);
        q_work_[j] = q[j];
        gradient[j] += scale * (plus - minus) / (2.0 * h);
      }
      model.forwardKinematics(data, q);
    }
  }
  return cost;
}

JointMargin jointMargin(const RobotModel& model, const Eigen::Ref<const Eigen::VectorXd>& q) {
  JointMargin out;
  out.min_margin = std::numeric_limits<double>::infinity();
  out.min_normalized = std::numeric_limits<double>::infinity();
  const Eigen::VectorXd& lo = model.positionLower();
  const Eigen::VectorXd& hi = model.positionUpper();
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    const double m = std::min(hi[i] - q[i], q[i] - lo[i]);
    if (m < out.min_margin) {
      out.min_margin = m;
      out.joint = static_cast<int>(i);
    }
    const double half = 0.5 * (hi[i] - lo[i]);
    if (std::isfinite(half)) out.min_normalized = std::min(out.min_normalized, m / half);
  }
  return out;
}

// ------------------------------------------------------------------ solveSurfaceTarget

namespace {

struct Candidate {
  Eigen::VectorXd q;
  double position_error = std::numeric_limits<double>::infinity();
  double axis_error = std::numeric_limits<double>::infinity();
  bool converged = false;
  JointMargin joints;
  double min_clearance = std::numeric_limits<double>::infinity();
  std::string min_clearance_pair;
  bool feasible = false;
  double score = -std::numeric_limits<double>::infinity();  ///< feasible: larger is better
  double violation = std::numeric_limits<double>::infinity();  ///< converged, infeasible: smaller is better
  double travel_time = 0.0;  ///< from the caller's seed, s
  int seed_index = -1;
  bool travel_descent = false;
};

/// True when a is the better candidate (ties go to the earlier candidate, so the choice is
/// deterministic and a good caller seed wins). by_travel: feasible candidates are ranked
/// by travel time first; times within 1e-9 s count as equal (the same configuration
/// reached from two seeds differs in the last digits), then by score.
bool better(const Candidate& a, const Candidate& b, bool by_travel) {
  if (a.converged != b.converged) return a.converged;
  if (!a.converged) return a.position_error + a.axis_error < b.position_error + b.axis_error;
  if (a.feasible != b.feasible) return a.feasible;
  if (a.feasible) {
    if (by_travel && std::abs(a.travel_time - b.travel_time) > 1e-9) return a.travel_time < b.travel_time;
    return a.score > b.score;
  }
  return a.violation < b.violation;
}

/// T = max_i |q_i − from_i| / rate_i: the least time any motion with |q̇_i| ≤ rate_i needs.
double travelTime(const Eigen::VectorXd& q, const Eigen::VectorXd& from, const Eigen::VectorXd& rate) {
  return ((q - from).cwiseAbs().array() / rate.array()).maxCoeff();
}

/// Gradient of the p-norm ‖x‖_p of x_i = (q_i − from_i)/rate_i, a smooth stand-in for the
/// max-norm T (its subgradient moves one joint at a time and stalls where two tie); p = 8
/// puts the weight on the joints within ~10 % of the slowest. Each component is at most
/// 1/rate_i in magnitude, so the descent step is bounded whatever the distance.
void travelGradient(const Eigen::VectorXd& q, const Eigen::VectorXd& from, const Eigen::VectorXd& rate,
                    Eigen::Ref<Eigen::VectorXd> gradient) {
  constexpr int p = 8;
  const Eigen::ArrayXd x = (q - from).array() / rate.array();
  const double norm = std::pow(x.abs().pow(p).sum(), 1.0 / p);
  if (!(norm > 0.0)) {
    gradient.setZero();
    return;
  }
  gradient = ((x.abs() / norm).pow(p - 1) * x.sign() / rate.array()).matrix();
}

/// Seeds independent of the caller: a few "reach toward the target" postures built from
/// the target's azimuth in the base frame, then configurations from a fixed-seed
/// generator (mt19937 is specified bit-exactly by the standard; the conversion to [0, 1)
/// is ours, so the seeds are the same on every platform).
std::vector<Eigen::VectorXd> generatedSeeds(const RobotModel& model, const Eigen::Vector3d& tip_target, int count) {
  const int n = model.dof();
  const Eigen::VectorXd& lo = model.positionLower();
  const Eigen::VectorXd& hi = model.positionUpper();
  std::vector<Eigen::VectorXd> seeds;
  if (count <= 0) return seeds;
  auto clampInside = [&](Eigen::VectorXd q) {
    for (int i = 0; i < n; ++i) {
      const double l = std::isfinite(lo[i]) ? lo[i] : -kPi, h = std::isfinite(hi[i]) ? hi[i] : kPi;
      q[i] = std::min(std::max(q[i], l + 0.05 * (h - l)), h - 0.05 * (h - l));
    }
    return q;
  };
  const Eigen::Vector3d p_base = model.basePlacement().inverse() * tip_target;
  const double yaw = std::atan2(p_base.y(), p_base.x());
  if (n == 7) {
    // The PA10's pitch joints turn about +y of their link frames, so a positive shoulder
    // and elbow pitch lean the arm toward the link's +x: q1 = azimuth points it at the
    // target. Elbow-up and elbow-down variants, and the mirrored (q1 + π, pitches negated).
    const double postures[4][7] = {{0.0, 0.5, 0.0, 1.2, 0.0, 1.0, 0.0},
                                   {0.0, 0.2, 0.0, 1.8, 0.0, 0.8, 0.0},
                                   {0.0, 0.9, 0.0, 0.6, 0.0, 1.4, 0.0},
                                   {0.0, 0.5, 1.5, -1.2, 1.5, -1.0, 0.0}};
    for (const auto& posture : postures) {
      for (int mirror = 0; mirror < 2 && static_cast<int>(seeds.size()) < count; ++mirror) {
        Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(posture, 7);
        if (mirror) {
          q[0] = std::remainder(yaw + kPi, 2.0 * kPi);
          q[1] = -q[1];
          q[3] = -q[3];
          q[5] = -q[5];
        } else {
          q[0] = yaw;
        }
        seeds.push_back(clampInside(q));
      }
    }
  }
  std::mt19937 rng(20240611u);
  while (static_cast<int>(seeds.size()) < count) {
    Eigen::VectorXd q(n);
    for (int i = 0; i < n; ++i) {
      const double u = static_cast<double>(rng()) * (1.0 / 4294967296.0);
      const double l = std::isfinite(lo[i]) ? lo[i] : -kPi, h = std::isfinite(hi[i]) ? hi[i] : kPi;
      // The middle 70 % of each range: seeds near a limit start with no room to move.
      q[i] = l + (0.15 + 0.7 * u) * (h - l);
    }
    seeds.push_back(q);
  }
  return seeds;
}

void clampToLimits(const RobotModel& model, Eigen::VectorXd& q) {
  const Eigen::VectorXd& lo = model.positionLower();
  const Eigen::VectorXd& hi = model.positionUpper();
  for (Eigen::Index i = 0; i < q.size(); ++i) q[i] = std::min(std::max(q[i], lo[i]), hi[i]);
}

/// Scale a task error so one step asks for at most max_position metres and max_angle
/// radians: far from the solution the linearization is poor and a full step overshoots.
SurfaceTask::Vector5d limitedTaskError(const SurfaceTask::Vector5d& e, double max_position, double max_angle) {
  SurfaceTask::Vector5d r = e;
  const double np = e.head<3>().norm(), na = e.tail<2>().norm();
  if (np > max_position) r.head<3>() *= max_position / np;
  if (na > max_angle) r.tail<2>() *= max_angle / na;
  return r;
}

void limitStep(Eigen::VectorXd& dq, double max_step) {
  const double m = dq.cwiseAbs().maxCoeff();
  if (m > max_step) dq *= max_step / m;
}

void checkIkOptions(const char* who, const SurfaceIkOptions& options) {
  requireOption(who, "joint_margin", options.joint_margin, options.joint_margin >= 0.0, ">= 0");
  requireOption(who, "clearance_margin", options.clearance_margin, true, "a finite value");
  requireOption(who, "position_tolerance", options.position_tolerance, options.position_tolerance > 0.0, "> 0");
  requireOption(who, "axis_tolerance", options.axis_tolerance, options.axis_tolerance > 0.0, "> 0");
  requireOption(who, "optimize_iterations", options.optimize_iterations, options.optimize_iterations >= 0, ">= 0");
  requireOption(who, "polish_iterations", options.polish_iterations, options.polish_iterations >= 1, ">= 1");
  requireOption(who, "generated_seeds", options.generated_seeds, options.generated_seeds >= 0, ">= 0");
  requireOption(who, "min_feasible", options.min_feasible, options.min_feasible >= 0, ">= 0");
  requireOption(who, "adaptive_batch", options.adaptive_batch, options.adaptive_batch >= 1, ">= 1");
  requireOption(who, "max_generated_seeds", options.max_generated_seeds, options.max_generated_seeds >= 0, ">= 0");
  requireOption(who, "damping", options.damping, options.damping >= 0.0, ">= 0");
  requireOption(who, "singular_value_threshold", options.singular_value_threshold,
                options.singular_value_threshold > 0.0, "> 0");
  requireOption(who, "max_step", options.max_step, options.max_step > 0.0, "> 0");
  requireOption(who, "null_space_gain", options.null_space_gain, options.null_space_gain >= 0.0, ">= 0");
  requireOption(who, "clearance_scale", options.clearance_scale, options.clearance_scale > 0.0, "> 0");
  requireOption(who, "travel_gain", options.travel_gain, options.travel_gain >= 0.0, ">= 0");
}

/// The solver behind solveSurfaceTarget and solveToolTarget: result.tip_target and
/// result.axis_target (unit) are set by the caller; `what` describes the target for errors.
void solveTask(const char* who, const RobotModel& model, const Scene& scene, const Eigen::VectorXd& seed,
               const SurfaceIkOptions& options, const std::string& what, SurfaceIkResult& result) {
  const int n = model.dof();
  if (seed.size() != 0) {
    if (seed.size() != n) {
      throw std::invalid_argument(std::string(who) + ": seed has size " + std::to_string(seed.size()) +
                                  ", expected " + std::to_string(n) + " (the model's dof) or 0 (no seed)");
    }
    model.checkConfiguration(seed, "seed");
  }

  RobotData data(model);
  ClearanceQuery clearances(model, scene);
  const MarginCost cost(model, options.cost);
  // The travel candidate keeps every barrier of the margin cost but not the centring,
  // which would pull it towards the middle of the ranges and away from the seed.
  MarginCostOptions barrier_options = options.cost;
  barrier_options.center_weight = 0.0;
  const MarginCost barriers(model, barrier_options);
  SurfaceTask task(n);

  const Eigen::Vector3d& p_d = result.tip_target;
  const Eigen::Vector3d& a_d = result.axis_target;
  const Eigen::VectorXd& rate = model.velocityLimit();
  const bool by_travel = options.selection == TargetSelection::TravelTime && seed.size() != 0;

  std::vector<Eigen::VectorXd> seeds;
  if (seed.size() != 0) seeds.push_back(seed);
  for (Eigen::VectorXd& s : generatedSeeds(model, p_d, options.generated_seeds)) seeds.push_back(std::move(s));
  if (seeds.empty()) {
    throw std::invalid_argument(std::string(who) + ": no seed: give a seed or generated_seeds >= 1");
  }
  // Runs: every seed with the margin descent, then (ranking by travel) the caller's seed
  // with the travel descent: the margin descent from the seed drifts towards mid-range,
  // which is rarely the configuration nearest the seed. The adaptive seeds follow.
  const std::size_t runs = seeds.size() + (by_travel && options.travel_gain > 0.0 ? 1 : 0);

  // The barrier terms need exact clearances within their influence distance only.
  const double cutoff = std::max(options.cost.clearance_influence, options.clearance_margin);
  Eigen::VectorXd grad(n), travel_grad(n), null_dir(n), dq_task(n), dq(n);
  Candidate best;
  int feasible = 0;
  result.candidates.clear();
  // One run: seed si with the margin descent (or the travel descent), polished and measured;
  // true when it is the new best.
  const auto run = [&](std::size_t si, bool travel_descent) {
    Eigen::VectorXd q = seeds[si];
    clampToLimits(model, q);
    // Phase 1: converge the task while descending the margin cost in the null space.
    for (int it = 0; it < options.optimize_iterations; ++it) {
      model.forwardKinematics(data, q);
      task.evaluate(model, data, p_d, a_d);
      task.solve(limitedTaskError(task.error(), 0.1, 0.5), options.damping, options.singular_value_threshold, dq_task);
      clearances.evaluate(model, data, cutoff);
      // grad is the step's direction times its gain (the null-space projection is linear).
      if (travel_descent) {
        barriers.evaluate(model, data, q, clearances, grad);
        travelGradient(q, seed, rate, travel_grad);
        grad = options.null_space_gain * grad + options.travel_gain * travel_grad;
      } else {
        cost.evaluate(model, data, q, clearances, grad);
        grad *= options.null_space_gain;
      }
      task.projectOntoNullSpace(grad, options.damping, options.singular_value_threshold, null_dir);
      dq = -null_dir;
      limitStep(dq, 0.5 * options.max_step);
      dq += dq_task;
      limitStep(dq, options.max_step);
      q += dq;
      clampToLimits(model, q);
    }
    // Phase 2: the task alone (minimum-norm Newton steps), to the tolerances.
    Candidate c;
    for (int it = 0; it <= options.polish_iterations; ++it) {
      model.forwardKinematics(data, q);
      task.evaluate(model, data, p_d, a_d);
      if (task.positionError() <= options.position_tolerance && task.axisError() <= options.axis_tolerance) {
        c.converged = true;
        break;
      }
      if (it == options.polish_iterations) break;
      task.solve(limitedTaskError(task.error(), 0.1, 0.5), options.damping, options.singular_value_threshold, dq);
      limitStep(dq, options.max_step);
      q += dq;
      clampToLimits(model, q);
    }
    c.q = q;
    c.seed_index = static_cast<int>(si);
    c.travel_descent = travel_descent;
    c.travel_time = seed.size() != 0 ? travelTime(q, seed, rate) : 0.0;
    c.position_error = task.positionError();
    c.axis_error = task.axisError();
    c.joints = jointMargin(model, q);
    clearances.evaluate(model, data);
    c.min_clearance = clearances.minValue();
    c.min_clearance_pair = clearances.argmin() >= 0 ? clearances.describe(clearances.argmin()) : std::string("none");
    if (c.converged) {
      c.feasible = c.joints.min_margin >= options.joint_margin && c.min_clearance >= options.clearance_margin;
      c.score = std::min(c.joints.min_normalized, c.min_clearance / options.clearance_scale);
      c.violation = std::max(std::max(0.0, options.joint_margin - c.joints.min_margin),
                             std::max(0.0, options.clearance_margin - c.min_clearance) / options.clearance_scale);
    }
    if (c.feasible) ++feasible;
    SurfaceIkCandidate view;
    view.q = c.q;
    view.seed_index = c.seed_index;
    view.travel_descent = c.travel_descent;
    view.converged = c.converged;
    view.feasible = c.feasible;
    view.score = c.converged ? c.score : 0.0;
    view.travel_time = c.travel_time;
    view.min_joint_margin = c.joints.min_margin;
    view.min_clearance = c.min_clearance;
    result.candidates.push_back(std::move(view));
    const bool improved = best.seed_index < 0 || better(c, best, by_travel);
    if (improved) best = std::move(c);
    return improved;
  };
  for (std::size_t r = 0; r < runs; ++r) run(r == seeds.size() ? 0 : r, r == seeds.size());

  // Where the feasible set is small, search before refusing: more generated seeds, a batch at
  // a time, while a batch still improves the best candidate or adds a feasible one.
  int added = 0;
  const int first_generated = options.generated_seeds;
  while (feasible < options.min_feasible && first_generated + added < options.max_generated_seeds) {
    const int batch = std::min(options.adaptive_batch, options.max_generated_seeds - first_generated - added);
    std::vector<Eigen::VectorXd> more = generatedSeeds(model, p_d, first_generated + added + batch);
    const int feasible_before = feasible;
    bool improved = false;
    for (std::size_t k = static_cast<std::size_t>(first_generated + added); k < more.size(); ++k) {
      seeds.push_back(std::move(more[k]));
      improved = run(seeds.size() - 1, false) || improved;
    }
    added += batch;
    if (!improved && feasible == feasible_before) break;
  }

  result.q = best.q;
  result.position_error = best.position_error;
  result.axis_error = best.axis_error;
  result.min_joint_margin = best.joints.min_margin;
  result.min_joint_margin_joint = best.joints.joint;
  result.min_normalized_joint_margin = best.joints.min_normalized;
  result.min_clearance = best.min_clearance;
  result.min_clearance_pair = best.min_clearance_pair;
  result.seed_index = best.seed_index;
  result.travel_descent = best.travel_descent;
  result.travel_time = best.travel_time;
  result.seeds_tried = static_cast<int>(seeds.size());
  result.feasible_seeds = feasible;

  if (!best.feasible) {
    bool best_violation = false;  // the best converged: its violation of the margins is the least
    std::string msg = std::string(who) + ": no feasible q_d for " + what + " (tip centre " + fmtVec(p_d) +
                      ", tool axis " + fmtVec(a_d) + ") from " + std::to_string(seeds.size()) + " seeds" +
                      (added > 0 ? " (" + std::to_string(added) + " generated after the first " +
                                         std::to_string(seeds.size() - static_cast<std::size_t>(added)) +
                                         ", until a batch no longer improved)"
                                   : "") +
                      "; best candidate (seed " + std::to_string(best.seed_index) + "): ";
    if (!best.converged) {
      // Say which half of the task failed and by how much: a position miss means the point
      // is out of reach; an axis miss alone means the arm reaches it but cannot hold the tool
      // along the normal there.
      const bool position_missed = best.position_error > options.position_tolerance;
      const bool axis_missed = best.axis_error > options.axis_tolerance;
      msg += "task did not converge: position error " + fmt(best.position_error) + " m / axis error " +
             fmt(best.axis_error) + " rad (tolerances " + fmt(options.position_tolerance) + " m, " +
             fmt(options.axis_tolerance) + " rad); ";
      if (position_missed) {
        msg += "the position could not be met: the tip centre stays " + fmt(best.position_error) +
               " m from the target";
      }
      if (axis_missed) {
        msg += std::string(position_missed ? ", and " : "") +
               "the orientation could not be met: the tool axis stays " + fmt(best.axis_error) +
               " rad from the surface normal";
      }
      msg += position_missed ? "; the target is probably out of reach"
                             : axis_missed ? "; the target is reachable only with another tool orientation" : "";
    } else if (best.joints.min_margin < options.joint_margin) {
      msg += "joint " + model.joints()[static_cast<std::size_t>(best.joints.joint)].name + " margin " +
             fmt(best.joints.min_margin) + " rad < required " + fmt(options.joint_margin) + " rad";
      best_violation = true;
      if (best.min_clearance < options.clearance_margin) {
        msg += "; also clearance '" + best.min_clearance_pair + "' = " + fmt(best.min_clearance) + " m < required " +
               fmt(options.clearance_margin) + " m";
      }
    } else {
      msg += "clearance '" + best.min_clearance_pair + "' = " + fmt(best.min_clearance) + " m < required " +
             fmt(options.clearance_margin) + " m";
      best_violation = true;
    }
    if (best_violation) {
      msg += " (the least violation of the " + std::to_string(result.candidates.size()) + " candidates)";
    }
    throw std::runtime_error(msg);
  }
}

}  // namespace

SurfaceIkResult solveSurfaceTarget(const RobotModel& model, const Scene& scene, const BeltZone& belt,
                                   const Eigen::Vector2d& s1s2, const Eigen::VectorXd& seed,
                                   const SurfaceIkOptions& options) {
  const char* who = "solveSurfaceTarget";
  checkIkOptions(who, options);
  if (!s1s2.allFinite()) throw std::invalid_argument(std::string(who) + ": s1s2 = " + fmtVec(s1s2) + " is not finite");
  const ParamBounds bounds = belt.surface().paramBounds();
  if (!bounds.s1_periodic && (s1s2[0] < bounds.s1_min || s1s2[0] > bounds.s1_max)) {
    throw std::invalid_argument(std::string(who) + ": s1 = " + fmt(s1s2[0]) + ", expected a value in [" +
                                fmt(bounds.s1_min) + ", " + fmt(bounds.s1_max) + "]");
  }
  if (!bounds.s2_periodic && (s1s2[1] < bounds.s2_min || s1s2[1] > bounds.s2_max)) {
    throw std::invalid_argument(std::string(who) + ": s2 = " + fmt(s1s2[1]) + ", expected a value in [" +
                                fmt(bounds.s2_min) + ", " + fmt(bounds.s2_max) + "]");
  }
  SurfaceIkResult result;
  result.params = s1s2;
  result.tip_target = belt.tipCenterAt(s1s2[0], s1s2[1], belt.delta());
  result.axis_target = -belt.surface().normal(s1s2[0], s1s2[1]);
  solveTask(who, model, scene, seed, options, "the surface target (s1, s2) = " + fmtVec(s1s2), result);
  return result;
}

SurfaceIkResult solveToolTarget(const RobotModel& model, const Scene& scene, const Eigen::Vector3d& tip_point,
                                const Eigen::Vector3d& axis, const Eigen::VectorXd& seed,
                                const SurfaceIkOptions& options) {
  const char* who = "solveToolTarget";
  checkIkOptions(who, options);
  if (!tip_point.allFinite()) {
    throw std::invalid_argument(std::string(who) + ": tip_point = " + fmtVec(tip_point) + " is not finite");
  }
  if (!axis.allFinite() || !(axis.norm() > 1e-12)) {
    throw std::invalid_argument(std::string(who) + ": axis = " + fmtVec(axis) + ", expected a finite non-zero vector");
  }
  SurfaceIkResult result;
  result.params = scene.surface ? scene.surface->project(tip_point).params : Eigen::Vector2d::Zero();
  result.tip_target = tip_point;
  result.axis_target = axis.normalized();
  solveTask(who, model, scene, seed, options, "the tool target", result);
  return result;
}

SurfaceIkResult solveSurfaceTarget(const RobotModel& model, const Scene& scene, const BeltZone& belt,
                                   const Eigen::Vector3d& point, const Eigen::VectorXd& seed,
                                   const SurfaceIkOptions& options) {
  if (!point.allFinite()) {
    throw std::invalid_argument("solveSurfaceTarget: point = " + fmtVec(point) + " is not finite");
  }
  return solveSurfaceTarget(model, scene, belt, belt.surface().project(point).params, seed, options);
}

}  // namespace surfctl
