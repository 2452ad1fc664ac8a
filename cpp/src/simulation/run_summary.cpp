#include "surfctl/simulation/run_summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace surfctl {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kStabilizeForceWindow = 1.0;  // s: the last second of Stabilize
constexpr double kSettlingBand = 0.05;          // the force settling time's band, a fraction of F_d

/// A phase counts as complete when a later phase was logged after its last row.
bool phaseCompleted(const SimulationLog& log, TaskPhase phase, int& first, int& last) {
  first = last = -1;
  const int which = static_cast<int>(phase);
  for (int k = 0; k < log.size; ++k) {
    if (log.phase[k] != which) continue;
    if (first < 0) first = k;
    last = k;
  }
  if (last < 0) return false;
  for (int k = last + 1; k < log.size; ++k) {
    if (log.phase[k] > which) return true;
  }
  return false;
}

double minOver(const Eigen::VectorXd& v, int n) {
  return n > 0 ? v.head(n).minCoeff() : kNaN;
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

RunSummary summarizeRun(const Simulation& sim, double desired_force, bool body_model_complete) {
  const SimulationLog& log = sim.log();
  const int n = log.size;
  const double period = sim.options().ode.period;
  RunSummary s;

  s.max_joint_velocity_ratio = n > 0 ? log.max_substep_velocity_ratio.head(n).maxCoeff() : kNaN;  // every sub-step
  s.min_joint_limit_margin = minOver(log.min_joint_limit_margin, n);
  const bool has_obstacles = !sim.scene().obstacles.empty();
  const bool has_regions = !sim.scene().regions.empty();
  const bool has_path = static_cast<bool>(sim.controller().task().path);
  s.min_obstacle_clearance = has_obstacles ? minOver(log.min_obstacle_clearance, n) : kNaN;
  s.min_region_clearance = has_regions ? minOver(log.min_region_clearance, n) : kNaN;
  for (const SimEvent& e : sim.events()) {
    if (e.type == SimEventType::Collision && e.index != static_cast<int>(PlantEventType::LinkLinkCollision)) {
      ++s.collisions;
    }
  }
  s.contact_step = sim.contactStep();

  s.stabilize_final_position_error = s.stabilize_force_mean = s.stabilize_force_error_rms = kNaN;
  s.force_settling_time = kNaN;
  int first = -1, last = -1;
  if (phaseCompleted(log, TaskPhase::Stabilize, first, last)) {
    s.stabilize_final_position_error = (log.tool.col(last) - log.target.col(last)).norm();
    const double from = log.time[last] - kStabilizeForceWindow + 0.5 * period;
    double sum = 0.0, sq = 0.0;
    int count = 0;
    for (int k = first; k <= last; ++k) {
      if (log.phase[k] != static_cast<int>(TaskPhase::Stabilize) || log.time[k] < from) continue;
      sum += log.normal_force[k];
      sq += (log.normal_force[k] - desired_force) * (log.normal_force[k] - desired_force);
      ++count;
    }
    s.stabilize_force_mean = sum / count;
    s.stabilize_force_error_rms = std::sqrt(sq / count);
    int settled = -1;  // the first row of the final run of rows inside the band
    for (int k = first; k <= last; ++k) {
      if (log.phase[k] != static_cast<int>(TaskPhase::Stabilize)) continue;
      const bool inside = std::abs(log.normal_force[k] - desired_force) <= kSettlingBand * desired_force;
      settled = !inside ? -1 : settled < 0 ? k : settled;
    }
    if (s.contact_step >= 0 && settled >= 0) {
      s.force_settling_time = std::max(0.0, log.time[settled] - s.contact_step * period);
    }
  }

  s.track_error_initial = s.track_error_max_second_half = s.track_force_mean = s.track_force_error_rms = kNaN;
  s.track_path_coverage = kNaN;
  if (has_path) {
    // Over every Track row, finished or not: how much of the path the reference got through.
    for (int k = 0; k < n; ++k) {
      if (log.phase[k] != static_cast<int>(TaskPhase::Track)) continue;
      s.track_path_coverage = std::isnan(s.track_path_coverage) ? log.path_progress[k]
                                                                : std::max(s.track_path_coverage, log.path_progress[k]);
    }
  }
  if (phaseCompleted(log, TaskPhase::Track, first, last)) {
    const int track = static_cast<int>(TaskPhase::Track);
    const double t0 = log.time[first], half = t0 + 0.5 * (log.time[last] - t0);
    double worst = 0.0, sum = 0.0, sq = 0.0;
    int count = 0;
    s.track_error_initial = (log.tool.col(first) - log.target.col(first)).norm();
    for (int k = first; k <= last; ++k) {
      if (log.phase[k] != track) continue;
      if (log.time[k] >= half) worst = std::max(worst, (log.tool.col(k) - log.target.col(k)).norm());
      sum += log.normal_force[k];
      sq += (log.normal_force[k] - desired_force) * (log.normal_force[k] - desired_force);
      ++count;
    }
    s.track_error_max_second_half = worst;
    s.track_force_mean = sum / count;
    s.track_force_error_rms = std::sqrt(sq / count);
  }
  s.sim_time = n > 0 ? log.time[n - 1] + period : 0.0;

  auto claim = [&](const char* name, std::string threshold, double value, bool ok, bool applies = true) {
    const ClaimStatus status =
        !applies ? ClaimStatus::NotApplicable : (!std::isnan(value) && ok ? ClaimStatus::Pass : ClaimStatus::Fail);
    s.claims.push_back(
        Claim{name, std::move(threshold), applies ? value : kNaN, status, status == ClaimStatus::Pass, std::string()});
  };
  const double F_d = desired_force;
  claim("max_joint_velocity_ratio", "<= 1.0", s.max_joint_velocity_ratio, s.max_joint_velocity_ratio <= 1.0);
  claim("min_joint_limit_margin", "> 0 rad", s.min_joint_limit_margin, s.min_joint_limit_margin > 0.0);
  claim("min_obstacle_clearance", "> 0 m", s.min_obstacle_clearance, s.min_obstacle_clearance > 0.0,
        has_obstacles);
  claim("min_region_clearance", "> 0 m", s.min_region_clearance, s.min_region_clearance > 0.0, has_regions);
  claim("collisions", "= 0", n > 0 ? s.collisions : kNaN, s.collisions == 0);
  claim("contact_step", "present", s.contact_step >= 0 ? s.contact_step : kNaN, s.contact_step >= 0);
  claim("stabilize_final_position_error", "<= 0.002 m", s.stabilize_final_position_error,
        s.stabilize_final_position_error <= 0.002);
  claim("stabilize_force_mean", percentBand(F_d, 5), s.stabilize_force_mean,
        std::abs(s.stabilize_force_mean - F_d) <= 0.05 * F_d);
  claim("track_error_max_second_half", "<= 0.01 m", s.track_error_max_second_half,
        s.track_error_max_second_half <= 0.01, has_path);
  claim("track_force_mean", percentBand(F_d, 10), s.track_force_mean,
        std::abs(s.track_force_mean - F_d) <= 0.10 * F_d, has_path);
  s.body_model_complete = body_model_complete;
  if (!body_model_complete) {
    for (Claim& c : s.claims) {
      if (c.name == "min_obstacle_clearance" || c.name == "min_region_clearance" || c.name == "collisions") {
        c.status = ClaimStatus::Fail;
        c.passed = false;
        c.note = "not checked: body model incomplete";
      }
    }
  }
  s.passed = body_model_complete && std::all_of(s.claims.begin(), s.claims.end(),
                                                [](const Claim& c) { return c.status != ClaimStatus::Fail; });
  return s;
}

}  // namespace surfctl
