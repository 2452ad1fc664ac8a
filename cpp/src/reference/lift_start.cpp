#include "surfctl/reference/lift_start.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace surfctl {

namespace {

constexpr double kTwoPi = 6.28318530717958647692;

std::string fmtWindings(const Eigen::VectorXi& k) {
  std::string s = "(";
  for (Eigen::Index i = 0; i < k.size(); ++i) s += (i ? ", " : "") + std::to_string(k[i]);
  return s + ")";
}

bool sameStart(const Eigen::VectorXd& a, const Eigen::VectorXd& b, double tolerance) {
  return a.size() == b.size() && (a - b).cwiseAbs().maxCoeff() <= tolerance;
}

/// One start probed in step 2.
struct Probe {
  int start = 0;
  Eigen::VectorXi windings;
  Eigen::VectorXd q;
  double travel = 0.0;  ///< s, from the seed at u_max (0 without a seed)
  bool lifted = false;
  double margin = -1.0;  ///< the ranking's path margin (lifted probes)
  double refused_u = -1.0;
  std::string refusal;
};

/// min(1, m / d_joint, c / d_clear) over the nodes of a lifting: 1 when every margin is
/// beyond the barriers' influence (there the lifting no longer distinguishes them).
double pathMargin(const LiftedPath& l, const PathLiftingOptions& o) {
  const double joints = l.min_joint_margin / o.cost.joint_influence;
  const double clear = l.min_clearance / o.cost.clearance_influence;
  return std::min(1.0, std::min(joints, clear));
}

}  // namespace

std::vector<Eigen::VectorXd> liftStartCandidates(const SurfaceIkResult& target) {
  std::vector<Eigen::VectorXd> out{target.q};
  for (const SurfaceIkCandidate& c : target.candidates) {
    if (!c.feasible) continue;
    const bool seen = std::any_of(out.begin(), out.end(), [&](const Eigen::VectorXd& q) { return sameStart(q, c.q, 1e-6); });
    if (!seen) out.push_back(c.q);
  }
  return out;
}

std::vector<Eigen::VectorXi> jointWindings(const RobotModel& model, const Eigen::VectorXd& q, double joint_margin,
                                           int max_count) {
  const int n = model.dof();
  const Eigen::VectorXd& lo = model.positionLower();
  const Eigen::VectorXd& hi = model.positionUpper();
  // The turns each joint can take: k with q_i + 2πk inside [lo + margin, hi − margin].
  std::vector<std::vector<int>> turns(static_cast<std::size_t>(n), std::vector<int>{0});
  for (int i = 0; i < n; ++i) {
    if (model.joints()[static_cast<std::size_t>(i)].type != JointType::Revolute) continue;
    if (!std::isfinite(lo[i]) || !std::isfinite(hi[i]) || hi[i] - lo[i] <= kTwoPi) continue;
    const int k_min = static_cast<int>(std::ceil((lo[i] + joint_margin - q[i]) / kTwoPi));
    const int k_max = static_cast<int>(std::floor((hi[i] - joint_margin - q[i]) / kTwoPi));
    for (int k = k_min; k <= k_max; ++k) {
      if (k != 0) turns[static_cast<std::size_t>(i)].push_back(k);
    }
  }
  // Every combination (the product is small: a joint's range of a few 2π gives a few turns),
  // then the fewest turns first; the order within a count is the enumeration's (deterministic).
  std::vector<Eigen::VectorXi> all{Eigen::VectorXi::Zero(n)};
  for (int i = 0; i < n; ++i) {
    const std::vector<int>& ks = turns[static_cast<std::size_t>(i)];
    if (ks.size() == 1) continue;
    std::vector<Eigen::VectorXi> next;
    for (const Eigen::VectorXi& w : all) {
      for (int k : ks) {
        Eigen::VectorXi v = w;
        v[i] = k;
        next.push_back(v);
      }
      // A bound on the enumeration itself: more than 64 × max_count combinations are not
      // ranked (the cap below keeps the fewest turns among those).
      if (next.size() > static_cast<std::size_t>(64 * std::max(max_count, 1))) break;
    }
    all = std::move(next);
  }
  std::stable_sort(all.begin(), all.end(), [](const Eigen::VectorXi& a, const Eigen::VectorXi& b) {
    return a.cwiseAbs().sum() < b.cwiseAbs().sum();
  });
  if (static_cast<int>(all.size()) > max_count) all.resize(static_cast<std::size_t>(std::max(max_count, 1)));
  return all;
}

LiftStart chooseLiftStart(const RobotModel& model, const Scene& scene, const BeltZone& belt, const SurfacePath& path,
                          const std::vector<Eigen::VectorXd>& starts, const Eigen::VectorXd& seed,
                          const PathLiftingOptions& options, const LiftStartOptions& so) {
  const int n = model.dof();
  if (starts.empty()) throw std::invalid_argument("chooseLiftStart: no start given");
  if (seed.size() != 0 && seed.size() != n) {
    throw std::invalid_argument("chooseLiftStart: seed has size " + std::to_string(seed.size()) + ", expected " +
                                std::to_string(n) + " (the model's dof) or 0 (no seed)");
  }
  if (so.max_windings < 1 || so.probe_steps < 4 || so.max_full_lifts < 1 || !(so.tie >= 0.0) ||
      !(so.duplicate >= 0.0)) {
    throw std::invalid_argument("chooseLiftStart: expected max_windings >= 1, probe_steps >= 4, max_full_lifts >= 1, "
                                "tie >= 0 and duplicate >= 0");
  }

  // 1. The preferred start as the caller would lift it. A refusal of the path itself
  // (not a LiftRefusal) propagates: no other start changes it.
  LiftStart out;
  out.windings = Eigen::VectorXi::Zero(n);
  std::string first_refusal;
  try {
    out.lifted = liftPath(model, scene, belt, path, starts[0], options);
    out.q0 = starts[0];
    out.path_margin = pathMargin(out.lifted, options);
    return out;
  } catch (const LiftRefusal& e) {
    first_refusal = e.what();
  }

  // 2. Every start and its equivalents, probed on a coarse grid with the guard on.
  std::vector<Probe> probes;
  const Eigen::VectorXd& rate = model.velocityLimit();
  for (std::size_t s = 0; s < starts.size(); ++s) {
    if (starts[s].size() != n) {
      throw std::invalid_argument("chooseLiftStart: start " + std::to_string(s) + " has size " +
                                  std::to_string(starts[s].size()) + ", expected " + std::to_string(n));
    }
    const std::vector<Eigen::VectorXi> windings =
        so.windings ? jointWindings(model, starts[s], options.joint_margin, so.max_windings)
                    : std::vector<Eigen::VectorXi>{Eigen::VectorXi::Zero(n)};
    for (const Eigen::VectorXi& w : windings) {
      Probe p;
      p.start = static_cast<int>(s);
      p.windings = w;
      p.q = starts[s] + kTwoPi * w.cast<double>();
      const bool seen = std::any_of(probes.begin(), probes.end(),
                                    [&](const Probe& o) { return sameStart(o.q, p.q, so.duplicate); });
      if (seen) continue;
      p.travel = seed.size() ? ((p.q - seed).cwiseAbs().array() / rate.array()).maxCoeff() : 0.0;
      probes.push_back(std::move(p));
    }
  }
  // The travel order (stable: without a seed, the order of the starts).
  std::stable_sort(probes.begin(), probes.end(), [](const Probe& a, const Probe& b) { return a.travel < b.travel; });

  PathLiftingOptions guarded = options;
  guarded.limit_guard = true;
  PathLiftingOptions probe_options = guarded;
  probe_options.steps = so.probe_steps;
  probe_options.sample_period = 1e15;  // one time sample: only the nodes are wanted
  probe_options.min_duration = 0.0;
  for (Probe& p : probes) {
    try {
      p.margin = pathMargin(liftPath(model, scene, belt, path, p.q, probe_options), options);
      p.lifted = true;
    } catch (const LiftRefusal& e) {
      p.refused_u = e.u();
      p.refusal = e.what();
    }
  }
  out.starts_tried = 1 + static_cast<int>(probes.size());

  // 3. The best path margin; near-ties in the travel order.
  double best = -1.0;
  for (const Probe& p : probes) {
    if (p.lifted) best = std::max(best, p.margin);
  }
  std::vector<std::size_t> order(probes.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  const auto tier = [&](const Probe& p) { return p.margin >= best - so.tie ? 1.0 : p.margin - 2.0; };
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return tier(probes[a]) > tier(probes[b]);
  });
  int full_lifts = 0;
  for (std::size_t idx : order) {
    Probe& p = probes[idx];
    if (!p.lifted || full_lifts >= so.max_full_lifts) break;
    ++full_lifts;
    try {
      out.lifted = liftPath(model, scene, belt, path, p.q, guarded);
    } catch (const LiftRefusal& e) {
      p.lifted = false;
      p.refused_u = e.u();
      p.refusal = e.what();
      continue;
    }
    out.q0 = p.q;
    out.start = p.start;
    out.windings = p.windings;
    out.first_choice = false;
    out.limit_guard = true;
    out.path_margin = pathMargin(out.lifted, options);
    return out;
  }

  // 4. No start lifts: the one that came furthest (the first in the travel order among equals).
  const Probe* furthest = nullptr;
  for (const Probe& p : probes) {
    if (!p.refusal.empty() && (!furthest || p.refused_u > furthest->refused_u)) furthest = &p;
  }
  std::string msg = "no start of the lifted reference keeps the margins: " + std::to_string(out.starts_tried) +
                    " starts tried (" + std::to_string(starts.size()) + " IK candidate" +
                    (starts.size() == 1 ? "" : "s") + (so.windings ? " and their 2pi-equivalents" : "") +
                    ", with the joint-limit guard); ";
  double u = 0.0;
  if (furthest) {
    u = furthest->refused_u;
    msg += "the one that came furthest along the path (candidate " + std::to_string(furthest->start) +
           ", turns " + fmtWindings(furthest->windings) + "): " + furthest->refusal;
  } else {
    msg += "the first: " + first_refusal;
  }
  throw LiftRefusal(msg, u);
}

}  // namespace surfctl
