#include "surfctl/simulation/run_summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace surfctl {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kSettlingBand = 0.05;  // the force settling time's band, a fraction of F_d
constexpr double kStabilizeForceWindow = 1.0;  // s: the hold's force is that of its last second

/// The task's stages in order: 0 approach, 1 stabilize, 2 … 1 + M the moves, then track (with
/// a path); `stages` for Done. A row's stage says that every earlier stage is complete, since
/// the controller leaves a stage only when its own condition is met (docs/scenario-format.md).
struct Stages {
  int moves = 0;
  bool has_path = false;
  int count() const { return 2 + moves + (has_path ? 1 : 0); }
  int of(int phase, int move) const {
    switch (static_cast<TaskPhase>(phase)) {
      case TaskPhase::Approach: return 0;
      case TaskPhase::Stabilize: return 1;
      case TaskPhase::Move: return 2 + std::max(0, move);
      case TaskPhase::Track: return 2 + moves;
      case TaskPhase::Done: return count();
    }
    return 0;
  }
  std::string name(int stage) const {
    if (stage == 0) return "approach";
    if (stage == 1) return "stabilize";
    if (stage < 2 + moves) return "move " + std::to_string(stage - 2);
    return "track";
  }
};

double minOver(const Eigen::VectorXd& v, int n) {
  return n > 0 ? v.head(n).minCoeff() : kNaN;
}

std::string format(const char* pattern, double value) {
  char buffer[96];
  std::snprintf(buffer, sizeof buffer, pattern, value);
  return buffer;
}

std::string percentBand(double F_d, int percent) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%g N +- %d %%", F_d, percent);
  return buffer;
}

}  // namespace

const char* toString(ClaimStatus status) {
  switch (status) {
    case ClaimStatus::Pass: return "pass";
    case ClaimStatus::Fail: return "fail";
    case ClaimStatus::NotApplicable: return "n/a";
  }
  return "fail";
}

double SummaryOptions::maxForce() const {
  return max_force > 0.0 ? max_force : kDefaultMaxForceRatio * desired_force;
}

RunSummary summarizeRun(const Simulation& sim, const SummaryOptions& options) {
  if (!(options.desired_force > 0.0) || !std::isfinite(options.desired_force)) {
    throw std::invalid_argument("summarizeRun: desired_force = " + std::to_string(options.desired_force) +
                                ", expected a finite value > 0");
  }
  const SimulationLog& log = sim.log();
  const int n = log.size;
  const double period = sim.options().ode.period;
  const double F_d = options.desired_force;
  const TaskPlan& task = sim.controller().task();
  RunSummary s;
  s.body_model = options.body_model;
  s.max_force = options.maxForce();

  s.max_joint_velocity_ratio = n > 0 ? log.max_substep_velocity_ratio.head(n).maxCoeff() : kNaN;  // every sub-step
  s.min_joint_limit_margin = minOver(log.min_joint_limit_margin, n);
  const bool has_obstacles = !sim.scene().obstacles.empty();
  const bool has_regions = !sim.scene().regions.empty();
  const bool has_path = static_cast<bool>(task.path);
  s.min_obstacle_clearance = has_obstacles ? minOver(log.min_obstacle_clearance, n) : kNaN;
  s.min_region_clearance = has_regions ? minOver(log.min_region_clearance, n) : kNaN;
  for (const SimEvent& e : sim.events()) {
    if (e.type == SimEventType::Collision && e.index != static_cast<int>(PlantEventType::LinkLinkCollision)) {
      ++s.collisions;
    }
  }
  s.dropped_events = sim.droppedEvents();
  s.contact_step = sim.contactStep();

  // ---- stages: how far the task got
  const Stages stages{static_cast<int>(task.moves.size()), has_path};
  s.stages = stages.count();
  std::vector<int> stage_last(static_cast<std::size_t>(s.stages) + 1, -1);  // each stage's last row
  for (int k = 0; k < n; ++k) {
    const int st = stages.of(log.phase[k], log.move[k]);
    stage_last[static_cast<std::size_t>(st)] = k;
    // A stopped run has not finished the stage it stopped in, whatever its last row says.
    if (st == s.stages && sim.stopped()) continue;
    s.stages_completed = std::max(s.stages_completed, st);
  }
  auto completed = [&](int stage) { return s.stages_completed > stage; };

  // ---- the force from first contact on: its peak (below)
  s.max_normal_force = s.contact_force_error_rms = s.transfer_force_error_rms = kNaN;
  const double touch = s.contact_step * period;
  if (s.contact_step >= 0) {
    double peak = -std::numeric_limits<double>::infinity();
    for (int k = 0; k < n; ++k) {
      if (log.time[k] >= touch - 0.5 * period) peak = std::max(peak, log.normal_force[k]);
    }
    if (std::isfinite(peak)) s.max_normal_force = peak;
  }

  // ---- stabilization: the hold at the target, from arrival
  s.stabilize_final_position_error = s.stabilize_force_mean = s.stabilize_force_error_rms = kNaN;
  s.stabilize_arrival_time = s.force_settling_time = kNaN;
  const int stabilize = static_cast<int>(TaskPhase::Stabilize);
  if (completed(1)) {
    const int last = stage_last[1];
    s.stabilize_final_position_error = (log.tool.col(last) - log.target.col(last)).norm();
    int arrival = -1;  // the first row of the final run of Stabilize rows within the bound
    int settled = -1;  // the first row of the final run of Stabilize rows inside the force band
    for (int k = 0; k <= last; ++k) {
      if (log.phase[k] != stabilize) continue;
      const bool near = (log.tool.col(k) - log.target.col(k)).norm() <= kStabilizationBound;
      arrival = !near ? -1 : arrival < 0 ? k : arrival;
      const bool inside = std::abs(log.normal_force[k] - F_d) <= kSettlingBand * F_d;
      settled = !inside ? -1 : settled < 0 ? k : settled;
    }
    if (arrival >= 0) {
      s.stabilize_arrival_time = log.time[arrival];
      // The hold's force: its last kStabilizeForceWindow, and none of it before arrival.
      const double from = std::max(log.time[arrival], log.time[last] - kStabilizeForceWindow + 0.5 * period);
      double sum = 0.0, sq = 0.0;
      int count = 0;
      for (int k = arrival; k <= last; ++k) {
        if (log.phase[k] != stabilize || log.time[k] < from) continue;
        sum += log.normal_force[k];
        sq += (log.normal_force[k] - F_d) * (log.normal_force[k] - F_d);
        ++count;
      }
      s.stabilize_force_mean = sum / count;
      s.stabilize_force_error_rms = std::sqrt(sq / count);
    }
    if (s.contact_step >= 0 && settled >= 0) {
      s.force_settling_time = std::max(0.0, log.time[settled] - s.contact_step * period);
    }
  }

  // ---- the force in each motion in contact, from kContactForceSettle after the first contact:
  // the touch-down (to arrival), the hold, each move, the tracking; the worst one is the claim.
  if (s.contact_step >= 0) {
    const double from = touch + kContactForceSettle - 0.5 * period;
    const double arrival = std::isnan(s.stabilize_arrival_time) ? std::numeric_limits<double>::infinity()
                                                                 : s.stabilize_arrival_time - 0.5 * period;
    const int motions = s.stages + 1;  // 0 touch-down, 1 hold, 1 + m move m, 1 + M + 1 track
    std::vector<double> sq(static_cast<std::size_t>(motions), 0.0);
    std::vector<int> count(static_cast<std::size_t>(motions), 0);
    for (int k = 0; k < n; ++k) {
      if (log.time[k] < from) continue;
      const int st = stages.of(log.phase[k], log.move[k]);
      if (st == 0 || st == s.stages) continue;  // not a motion in contact (the approach; Done's held end)
      const int motion = st == 1 ? (log.time[k] < arrival ? 0 : 1) : st;
      const double e = log.normal_force[k] - F_d;
      sq[static_cast<std::size_t>(motion)] += e * e;
      ++count[static_cast<std::size_t>(motion)];
    }
    for (int m = 0; m < motions; ++m) {
      if (count[static_cast<std::size_t>(m)] == 0) continue;
      const double rms = std::sqrt(sq[static_cast<std::size_t>(m)] / count[static_cast<std::size_t>(m)]);
      if (m == 0) s.transfer_force_error_rms = rms;
      if (std::isnan(s.contact_force_error_rms) || rms > s.contact_force_error_rms) {
        s.contact_force_error_rms = rms;
        s.contact_force_worst_motion = m == 0 ? "touch-down" : m == 1 ? "hold" : stages.name(m);
      }
    }
  }

  // ---- the moves: each reached its route's end and held it
  s.moves.resize(task.moves.size());
  for (std::size_t m = 0; m < s.moves.size(); ++m) {
    const int stage = 2 + static_cast<int>(m);
    MoveSummary& ms = s.moves[m];
    ms.complete = completed(stage);
    const int last = stage_last[static_cast<std::size_t>(stage)];
    ms.final_position_error = ms.complete && last >= 0 ? (log.tool.col(last) - log.target.col(last)).norm() : kNaN;
  }

  // ---- tracking
  s.track_error_initial = s.track_error_max_second_half = s.track_force_mean = s.track_force_error_rms = kNaN;
  s.track_path_coverage = kNaN;
  const int track = static_cast<int>(TaskPhase::Track);
  if (has_path) {
    // Over every Track row, finished or not: how much of the path the reference got through.
    for (int k = 0; k < n; ++k) {
      if (log.phase[k] != track) continue;
      s.track_path_coverage = std::isnan(s.track_path_coverage) ? log.path_progress[k]
                                                                : std::max(s.track_path_coverage, log.path_progress[k]);
    }
  }
  if (has_path && completed(2 + stages.moves)) {
    int first = -1;
    const int last = stage_last[static_cast<std::size_t>(2 + stages.moves)];
    for (int k = 0; k <= last && first < 0; ++k) first = log.phase[k] == track ? k : -1;
    const double t0 = log.time[first], half = t0 + 0.5 * (log.time[last] - t0);
    double worst = 0.0, sum = 0.0, sq = 0.0;
    int count = 0;
    s.track_error_initial = (log.tool.col(first) - log.target.col(first)).norm();
    for (int k = first; k <= last; ++k) {
      if (log.phase[k] != track) continue;
      if (log.time[k] >= half) worst = std::max(worst, (log.tool.col(k) - log.target.col(k)).norm());
      sum += log.normal_force[k];
      sq += (log.normal_force[k] - F_d) * (log.normal_force[k] - F_d);
      ++count;
    }
    s.track_error_max_second_half = worst;
    s.track_force_mean = sum / count;
    s.track_force_error_rms = std::sqrt(sq / count);
  }
  s.sim_time = n > 0 ? log.time[n - 1] + period : 0.0;

  // ---- the claims
  auto claim = [&](std::string name, std::string threshold, double value, bool ok, bool applies = true) {
    const ClaimStatus status =
        !applies ? ClaimStatus::NotApplicable : (!std::isnan(value) && ok ? ClaimStatus::Pass : ClaimStatus::Fail);
    s.claims.push_back(Claim{std::move(name), std::move(threshold), applies ? value : kNaN, status,
                             status == ClaimStatus::Pass, std::string()});
  };
  const std::string bound = format("<= %g m", kStabilizationBound);
  claim("max_joint_velocity_ratio", "<= 1.0", s.max_joint_velocity_ratio, s.max_joint_velocity_ratio <= 1.0);
  claim("min_joint_limit_margin", "> 0 rad", s.min_joint_limit_margin, s.min_joint_limit_margin > 0.0);
  claim("min_obstacle_clearance", "> 0 m", s.min_obstacle_clearance, s.min_obstacle_clearance > 0.0,
        has_obstacles);
  claim("min_region_clearance", "> 0 m", s.min_region_clearance, s.min_region_clearance > 0.0, has_regions);
  claim("collisions", "= 0", n > 0 ? s.collisions : kNaN, s.collisions == 0);
  claim("contact_step", "present", s.contact_step >= 0 ? s.contact_step : kNaN, s.contact_step >= 0);
  claim("max_normal_force", format("<= %g N", s.max_force), s.max_normal_force, s.max_normal_force <= s.max_force);
  claim("contact_force_error_rms", format("<= %g N", 0.1 * F_d), s.contact_force_error_rms,
        s.contact_force_error_rms <= 0.1 * F_d);
  claim("stabilize_final_position_error", bound, s.stabilize_final_position_error,
        s.stabilize_final_position_error <= kStabilizationBound);
  claim("stabilize_force_mean", percentBand(F_d, 5), s.stabilize_force_mean,
        std::abs(s.stabilize_force_mean - F_d) <= 0.05 * F_d);
  for (std::size_t m = 0; m < s.moves.size(); ++m) {
    const double e = s.moves[m].final_position_error;
    claim("move_" + std::to_string(m) + "_final_position_error", bound, e, e <= kStabilizationBound);
  }
  claim("track_error_max_second_half", "<= 0.01 m", s.track_error_max_second_half,
        s.track_error_max_second_half <= 0.01, has_path);
  claim("track_force_mean", percentBand(F_d, 10), s.track_force_mean,
        std::abs(s.track_force_mean - F_d) <= 0.10 * F_d, has_path);
  const bool all_done = s.stages_completed == s.stages && !sim.stopped();
  claim("task_complete", "= " + std::to_string(s.stages) + " stages", s.stages_completed, all_done);
  if (!all_done) {
    const int at = std::min(s.stages_completed, s.stages - 1);
    const double t_end = n > 0 ? log.time[n - 1] : 0.0;
    std::string why = sim.stopped() ? "stopped: " + sim.stopReason()
                                    : std::string("the step limit (simulation.max_duration) ended the run");
    s.claims.back().note = "ended in " + stages.name(at) + format(" at %.4g s; ", t_end) + why;
  }

  auto unchecked = [&](const char* note) {
    for (Claim& c : s.claims) {
      if (c.name == "min_obstacle_clearance" || c.name == "min_region_clearance" || c.name == "collisions") {
        if (c.status == ClaimStatus::NotApplicable) continue;
        c.status = ClaimStatus::Fail;
        c.passed = false;
        c.note = note;
      }
    }
  };
  if (options.body_model == BodyModelStatus::Incomplete) unchecked("not checked: body model incomplete");
  if (options.body_model == BodyModelStatus::Unknown) unchecked("not checked: body model not given");
  if (s.dropped_events > 0) {
    for (Claim& c : s.claims) {
      if (c.name != "collisions") continue;
      c.status = ClaimStatus::Fail;
      c.passed = false;
      c.note = "not checked: " + std::to_string(s.dropped_events) + " events dropped";
    }
  }
  s.passed = std::all_of(s.claims.begin(), s.claims.end(),
                         [](const Claim& c) { return c.status != ClaimStatus::Fail; });
  return s;
}

}  // namespace surfctl
