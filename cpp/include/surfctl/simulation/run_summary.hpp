#pragma once
// RunSummary: a finished (or stopped) run against its claims, computed in C++ from the
// Simulation's log and events, for programs that embed the loop without Python. The Python
// package's `surfctl.summarize` computes the same figures from the same log, and
// tests/python/test_run_summary.py checks that the two agree; the definitions (windows,
// thresholds, what counts as a collision, the three states) are in docs/scenario-format.md
// ("What a run writes").
//
// Each claim is Pass, Fail or NotApplicable. A claim about something the scenario does not
// have is NotApplicable, its value NaN: the tracking claims without a path, the obstacle
// clearance without obstacles, the region clearance without regions. A claim that applies
// but whose stage the run did not complete (stopped early, cut by max_duration) has a NaN
// figure and Fails: it was asked for and not reached. The run passes when every applicable
// claim passes; `task_complete` fails whenever the run ended before its last stage was done.
//
// What the summary cannot know fails, with a note saying why: a body model that is not
// given (Unknown) or incomplete fails the obstacle, region and collision claims ("not
// checked: ..."), and so do events dropped past the event buffer's capacity.
#include <string>
#include <vector>

#include "surfctl/simulation/simulation.hpp"

namespace surfctl {

enum class ClaimStatus { Pass, Fail, NotApplicable };
/// "pass", "fail", "n/a" (the spelling of summary.json and the claims table).
const char* toString(ClaimStatus status);

/// Whether every link of the robot has collision spheres (BodyModel::complete()).
enum class BodyModelStatus { Unknown, Complete, Incomplete };

/// The bounds of the claims that are not fixed by the paper.
struct SummaryOptions {
  double desired_force = 0.0;  ///< F_d, N (> 0)
  /// F_max, N: the largest normal force allowed from first contact on; 0 = kDefaultMaxForceRatio · F_d.
  double max_force = 0.0;
  BodyModelStatus body_model = BodyModelStatus::Unknown;
  double maxForce() const;
};

/// task.max_force's default, a multiple of F_d (docs/force.md §7).
constexpr double kDefaultMaxForceRatio = 1.5;
/// s after first contact before the contact-force error counts (docs/force.md §7).
constexpr double kContactForceSettle = 0.5;
/// The stabilization bound, m: the tip within it of the target has arrived (and must end there).
constexpr double kStabilizationBound = 0.002;

struct Claim {
  std::string name;       ///< the figure's key, e.g. "max_joint_velocity_ratio"
  std::string threshold;  ///< as printed, e.g. "<= 1.0"
  double value = 0.0;     ///< NaN when the run gave no value
  ClaimStatus status = ClaimStatus::Fail;
  bool passed = false;  ///< status == Pass
  std::string note;     ///< why a claim failed unchecked, or which stage a run ended in
};

/// One move in contact (TaskPlan::moves) of the run.
struct MoveSummary {
  bool complete = false;               ///< its route and hold ran to their end
  double final_position_error = 0.0;   ///< m, tip to the route's end at the hold's last row; NaN if not complete
};

struct RunSummary {
  double max_joint_velocity_ratio = 0.0;  ///< over every plant sub-step (log.max_substep_velocity_ratio)
  double min_joint_limit_margin = 0.0;
  double min_obstacle_clearance = 0.0;   ///< NaN without obstacles
  double min_region_clearance = 0.0;     ///< NaN without regions
  int collisions = 0;                    ///< plant contacts with the world (not link–link self contact)
  long long dropped_events = 0;          ///< events past the buffer's capacity (their collisions are unknown)
  int contact_step = -1;                 ///< −1: no contact
  /// N, the largest normal force from the first contact to the end; NaN without contact.
  double max_normal_force = 0.0;
  double max_force = 0.0;                ///< F_max, N, the bound it is held to
  /// N, the largest RMS of F − F_d over one motion in contact — the touch-down (first contact
  /// to arrival at the target), the hold, each move, the tracking — counting the rows from
  /// kContactForceSettle after the first contact; NaN without such rows.
  double contact_force_error_rms = 0.0;
  std::string contact_force_worst_motion;  ///< "touch-down", "hold", "move 0", …, "track"
  double transfer_force_error_rms = 0.0;   ///< N, the touch-down's RMS alone; NaN without its rows
  /// s, the start of the hold at the target: the first Stabilize row from which the tip stays
  /// within kStabilizationBound of the target until Stabilize ends; NaN if it never does.
  double stabilize_arrival_time = 0.0;
  double stabilize_final_position_error = 0.0;
  double stabilize_force_mean = 0.0;     ///< over the hold's last second, none of it before arrival
  double stabilize_force_error_rms = 0.0;
  /// s from the first contact until |F − F_d| ≤ 5 % F_d holds for the rest of Stabilize;
  /// NaN without contact, before Stabilize completed, or if the force ends outside the band.
  double force_settling_time = 0.0;
  std::vector<MoveSummary> moves;        ///< one per TaskPlan::moves, in order
  double track_error_initial = 0.0;
  double track_error_max_second_half = 0.0;
  double track_force_mean = 0.0;
  double track_force_error_rms = 0.0;
  /// Fraction of the path's length (on g') that the reference covered during Track, 0..1;
  /// NaN without a path or when Track was never reached.
  double track_path_coverage = 0.0;
  /// The task's stages in order: approach, stabilize, each move, track (with a path).
  int stages = 0;
  int stages_completed = 0;              ///< how many of them the run finished
  double sim_time = 0.0;
  std::vector<Claim> claims;
  bool passed = false;  ///< every applicable claim passes
  BodyModelStatus body_model = BodyModelStatus::Unknown;
};

/// The summary of `sim` against its claims.
RunSummary summarizeRun(const Simulation& sim, const SummaryOptions& options);

}  // namespace surfctl
