#pragma once
// RunSummary: a finished (or stopped) run against the paper's claims, computed in C++ from
// the Simulation's log and events, for programs that embed the loop without Python. The
// Python package's `surfctl.summarize` computes the same figures from the same log, and
// tests/python/test_run_summary.py checks that the two agree; the definitions (windows,
// thresholds, what counts as a collision, the three states) are in docs/scenario-format.md
// ("What a run writes").
//
// Each claim is Pass, Fail or NotApplicable. A claim about something the scenario does not
// have is NotApplicable, its value NaN: the tracking claims without a path, the obstacle
// clearance without obstacles, the region clearance without regions. A claim that applies
// but whose phase the run did not complete (stopped early, cut by max_duration) has a NaN
// figure and Fails: it was asked for and not reached. The run passes when every applicable
// claim passes.
//
// The body model: a run whose robot has links without collision spheres (a scenario with
// robot.allow_missing_collision) cannot vouch for its clearances, so when the caller says the
// body model is incomplete, the obstacle, region and collision claims Fail with the note
// "not checked: body model incomplete" and the run does not pass (as surfctl.summarize).
#include <string>
#include <vector>

#include "surfctl/simulation/simulation.hpp"

namespace surfctl {

enum class ClaimStatus { Pass, Fail, NotApplicable };
/// "pass", "fail", "n/a" (the spelling of summary.json and the claims table).
const char* toString(ClaimStatus status);

struct Claim {
  std::string name;       ///< the figure's key, e.g. "max_joint_velocity_ratio"
  std::string threshold;  ///< as printed, e.g. "<= 1.0"
  double value = 0.0;     ///< NaN when the run gave no value
  ClaimStatus status = ClaimStatus::Fail;
  bool passed = false;  ///< status == Pass
  std::string note;     ///< why a claim could not be checked, e.g. "not checked: body model incomplete"
};

struct RunSummary {
  double max_joint_velocity_ratio = 0.0;  ///< over every plant sub-step (log.max_substep_velocity_ratio)
  double min_joint_limit_margin = 0.0;
  double min_obstacle_clearance = 0.0;   ///< NaN without obstacles
  double min_region_clearance = 0.0;     ///< NaN without regions
  int collisions = 0;                    ///< plant contacts with the world (not link–link self contact)
  int contact_step = -1;                 ///< −1: no contact
  double stabilize_final_position_error = 0.0;
  double stabilize_force_mean = 0.0;     ///< over the last second of Stabilize
  double stabilize_force_error_rms = 0.0;
  /// s from the first contact until |F − F_d| ≤ 5 % F_d holds for the rest of Stabilize;
  /// NaN without contact, before Stabilize completed, or if the force ends outside the band.
  double force_settling_time = 0.0;
  double track_error_initial = 0.0;
  double track_error_max_second_half = 0.0;
  double track_force_mean = 0.0;
  double track_force_error_rms = 0.0;
  /// Fraction of the path's length (on g') that the reference covered during Track, 0..1;
  /// NaN without a path or when Track was never reached.
  double track_path_coverage = 0.0;
  double sim_time = 0.0;
  std::vector<Claim> claims;
  bool passed = false;  ///< every applicable claim passes (and the body model is complete)
  bool body_model_complete = true;
};

/// The summary of `sim` for the desired normal force F_d (N). `body_model_complete`: whether
/// every link of the robot has collision spheres (BodyModel::complete(), e.g. from
/// BuiltScenario::body); false fails the claims the robot's geometry decides.
RunSummary summarizeRun(const Simulation& sim, double desired_force, bool body_model_complete = true);

}  // namespace surfctl
