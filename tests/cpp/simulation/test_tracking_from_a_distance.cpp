// Tracking a path that starts away from the tool (docs/navigation.md §4.1): the tracking
// phase begins where the stabilization left the arm, the destination merges onto the path
// (LeadInPath), and the error against the path's own reference point falls from the offset
// to below 1 cm — with every claim of the run kept and the force held. Whole runs of the
// paper scenario's robot on the ODE plant (dynamic controller), on the paper's ellipsoid
// and on a sphere.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>
#include <algorithm>

#include "surfctl/geometry/belt_zone.hpp"
#include "surfctl/reference/lead_in_path.hpp"
#include "surfctl/reference/path_lifting.hpp"
#include "surfctl/scenario/scenario_builder.hpp"
#include "surfctl/simulation/run_summary.hpp"
#include "test_support.hpp"

namespace surfctl {
namespace {

/// The paper's spec with short stabilization and settle, and the uniform (smoothstep) time
/// scaling: these tests build their own short ellipses and time the merge by the smoothstep's
/// u(t) (pathParameterAt); the times stated below were measured with it. The paper's own
/// rate-aware loop is tested whole in test_paper_scenario. The stabilization claim is the force
/// mean over the whole phase, the landing included: over 1 s the sphere's landing put it on the
/// claim's 5 % edge at every sub-step count (docs/plant.md §9), so the phase is 2 s.
ScenarioSpec shortSpec() {
  ScenarioSpec s = test::paperSpec();
  s.task.stabilize_duration = 2.0;
  s.task.track_settle = 0.5;
  s.task.path.time_scaling = "uniform";
  return s;
}

/// The paper's spec on a sphere of radius 0.45 m at the origin (the target lies 0.08 m off it
/// and is projected), without the workspace obstacles (O1 would overlap the sphere).
ScenarioSpec sphereSpec() {
  ScenarioSpec s = shortSpec();
  s.surface.type = "sphere";
  s.surface.radius = 0.45;
  s.obstacles.clear();
  return s;
}

Eigen::Vector2d targetParams(const ScenarioSpec& s) { return buildSurface(s)->project(s.task.target).params; }

BeltZone beltOf(const ScenarioSpec& s) {
  return BeltZone(*buildSurface(s), s.task.delta, s.epsD(), s.robot.tip_radius);
}

/// An ellipse of radii (0.15, 0.1) rad whose start (its +s1 vertex) lies `offset` metres
/// (between tip centres on g') from the target, along −s1.
ScenarioSpec withEllipseAt(ScenarioSpec s, double offset) {
  const BeltZone belt = beltOf(s);
  const Eigen::Vector2d t = targetParams(s);
  const Eigen::Vector3d x_t = belt.tipCenterAt(t.x(), t.y(), belt.delta());
  double lo = 0.0, hi = 1.5;  // Δs1, by bisection on the distance (monotone on the front)
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    ((belt.tipCenterAt(t.x() - mid, t.y(), belt.delta()) - x_t).norm() < offset ? lo : hi) = mid;
  }
  PathSpec& p = s.task.path;
  p.type = "ellipse";
  p.start_at_target = false;
  p.radii_s1s2 = Eigen::Vector2d(0.15, 0.1);
  p.start_angle = 0.0;
  p.center_s1s2 = Eigen::Vector2d(t.x() - lo - 0.15, t.y());
  return s;
}

struct TrackingRun {
  RunSummary summary;
  double offset = 0.0;            ///< m, the path's start from the target (tip centres)
  double initial_error = NAN;     ///< m, tool vs the path's reference at the first Track row
  double merge_time = NAN;        ///< s after Track began at which u(t) reaches the merge fraction
  double below_1cm_time = NAN;    ///< s after Track began from which the error stays below 1 cm
  double max_error_after_merge = 0.0;
  double max_force_deviation = NAN;  ///< N, |F − F_d| over Track after contact was last regained
  double contact_regained = NAN;     ///< s after Track began (0: never lost)
  double max_target_off_path = 0.0;  ///< m, the logged target's distance to the path's curve
  double max_coverage_gap = 0.0;     ///< largest gap in u of the path left uncovered by the logged targets
  double track_duration = NAN;
};

/// u of the path's point (the tip centre on g' at s(u), as the controller's target) nearest
/// the world point x: a grid in u, then golden-section refinement in the best cell's neighbours.
double nearestU(const SurfacePath& path, const BeltZone& belt, const Eigen::Vector3d& x, double* distance) {
  auto gap = [&](double u) {
    const Eigen::Vector2d s = path.params(u);
    return (belt.tipCenterAt(s.x(), s.y(), belt.delta()) - x).norm();
  };
  constexpr int kGrid = 4000;
  int best = 0;
  double best_d = INFINITY;
  for (int j = 0; j <= kGrid; ++j) {
    const double d = gap(static_cast<double>(j) / kGrid);
    if (d < best_d) best_d = d, best = j;
  }
  double a = std::max(0.0, (best - 1.0) / kGrid), b = std::min(1.0, (best + 1.0) / kGrid);
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  for (int it = 0; it < 80; ++it) {
    const double c = b - g * (b - a), d = a + g * (b - a);
    if (gap(c) < gap(d)) {
      b = d;
    } else {
      a = c;
    }
  }
  const double u = 0.5 * (a + b);
  *distance = gap(u);
  return u;
}

TrackingRun runTracking(const ScenarioSpec& spec) {
  const BuiltScenario built = buildScenario(spec);
  EXPECT_TRUE(built.path && built.lifted);
  auto sim = makeSimulation(built);
  sim->run();
  EXPECT_TRUE(sim->finished()) << sim->stopReason();
  TrackingRun r;
  r.summary = summarizeRun(*sim, built.summaryOptions());
  const SimulationLog& log = sim->log();
  const SurfacePath& path = *built.path;
  const double r_merge = spec.task.path.lead_in;
  const double T = built.plan.path->duration();
  r.track_duration = T;
  const Eigen::Vector3d x_t = built.belt.tipCenterAt(built.target.params.x(), built.target.params.y(),
                                                      built.belt.delta());
  const Eigen::Vector2d s0 = path.params(0.0);
  r.offset = (built.belt.tipCenterAt(s0.x(), s0.y(), built.belt.delta()) - x_t).norm();
  int first = -1, last = -1;
  for (int k = 0; k < log.size; ++k) {
    if (log.phase[k] != static_cast<int>(TaskPhase::Track)) continue;
    if (first < 0) first = k;
    last = k;
  }
  if (first < 0) {
    ADD_FAILURE() << "no Track phase";
    return r;
  }
  const double t0 = log.time[first];
  r.initial_error = (log.tool.col(first) - log.target.col(first)).norm();
  int last_no_contact = -1;
  for (int k = first; k <= last; ++k) {
    const double t = log.time[k] - t0;
    const double e = (log.tool.col(k) - log.target.col(k)).norm();
    if (e >= 0.01) r.below_1cm_time = NAN;
    else if (std::isnan(r.below_1cm_time)) r.below_1cm_time = t;
    if (std::isnan(r.merge_time) && pathParameterAt(std::min(t / T, 1.0)) >= r_merge) r.merge_time = t;
    if (!std::isnan(r.merge_time)) r.max_error_after_merge = std::max(r.max_error_after_merge, e);
    if (!(log.normal_force[k] > 0.0)) last_no_contact = k;
  }
  r.contact_regained = last_no_contact < 0 ? 0.0 : log.time[last_no_contact] - t0;
  r.max_force_deviation = 0.0;
  for (int k = std::max(first, last_no_contact + 1); k <= last; ++k) {
    r.max_force_deviation = std::max(r.max_force_deviation, std::abs(log.normal_force[k] - built.desired_force));
  }
  // The logged target against the path's own (s1, s2) curve mapped to the tip centre on g':
  // every target is a point of it, and the targets cover it (no gap in u above 1 %).
  std::vector<double> us;
  for (int k = first; k <= last; k += 10) {  // every 10th row: u moves < 6e-3 between them
    double d = 0.0;
    us.push_back(nearestU(path, built.belt, log.target.col(k), &d));
    r.max_target_off_path = std::max(r.max_target_off_path, d);
  }
  us.push_back(0.0);
  us.push_back(1.0);
  std::sort(us.begin(), us.end());
  for (std::size_t i = 1; i < us.size(); ++i) r.max_coverage_gap = std::max(r.max_coverage_gap, us[i] - us[i - 1]);
  return r;
}

/// below_1cm_bound: the stated time (s after Track began), near the measured value; the error
/// must also be below 1 cm by the time the destination has merged.
void expectTracksFromADistance(const TrackingRun& r, double offset, double below_1cm_bound, const char* what) {
  SCOPED_TRACE(what);
  std::printf("%s: offset %.3f m, initial error %.4f m, merge at %.2f s of %.2f s, below 1 cm from %.2f s, "
              "max error after the merge %.2e m, contact regained at %.3f s, max |F - F_d| %.3f N, target off "
              "the path %.1e, coverage gap %.1e\n",
              what, r.offset, r.initial_error, r.merge_time, r.track_duration, r.below_1cm_time,
              r.max_error_after_merge, r.contact_regained, r.max_force_deviation, r.max_target_off_path,
              r.max_coverage_gap);
  for (const Claim& c : r.summary.claims) {
    EXPECT_NE(c.status, ClaimStatus::Fail) << c.name << " = " << c.value << " (" << c.threshold << ")";
  }
  EXPECT_NEAR(r.offset, offset, 1e-6);
  // Tracking begins where the arm stands: the error starts at the offset (the stabilization
  // error is ~1e-12 m).
  EXPECT_NEAR(r.initial_error, offset, 1e-3);
  // Below 1 cm once the destination has merged (u(t) ≥ lead_in), and within the stated time.
  EXPECT_LE(r.max_error_after_merge, 0.01);
  EXPECT_LE(r.below_1cm_time, below_1cm_bound);
  EXPECT_LE(r.below_1cm_time, r.merge_time);
  // The force within 10 % of F_d from contact regained on (the tip never left it here).
  EXPECT_LE(r.max_force_deviation, 0.1 * 2.0);
  EXPECT_LT(r.contact_regained, r.merge_time);
  // The logged target is the path's own point (within the search grid's resolution, ~1e-4 m:
  // measured 2.8e-5 m on the ellipsoid, 1e-16 on the sphere) and runs over all of it.
  EXPECT_LE(r.max_target_off_path, 1e-4);
  EXPECT_LE(r.max_coverage_gap, 0.01);
}

// Measured (s after Track began, error below 1 cm for good): ellipsoid 2.71, 3.75, 5.63,
// 7.30 s; sphere 3.58, 5.46, 29.4, 79.8 s (on the sphere the lead-in of 0.2 and 0.3 m passes
// where the arm needs large joint rates, so the time scaling stretches T to 83 and 221 s).
// The stated bounds are these plus 10 %.
TEST(TrackingFromADistance, EllipsoidOffsets) {
  const double offsets[] = {0.05, 0.1, 0.2, 0.3}, bounds[] = {3.0, 4.1, 6.2, 8.0};
  for (int i = 0; i < 4; ++i) {
    const std::string what = "ellipsoid, offset " + std::to_string(offsets[i]);
    expectTracksFromADistance(runTracking(withEllipseAt(shortSpec(), offsets[i])), offsets[i], bounds[i],
                              what.c_str());
  }
}

TEST(TrackingFromADistance, SphereOffsets) {
  const double offsets[] = {0.05, 0.1, 0.2, 0.3}, bounds[] = {3.9, 6.0, 32.4, 87.7};
  for (int i = 0; i < 4; ++i) {
#if defined(__SANITIZE_ADDRESS__)
    // The 83 s and 221 s references cost minutes under the sanitizers; the Release ctest runs them.
    if (offsets[i] > 0.15) continue;
#endif
    const std::string what = "sphere, offset " + std::to_string(offsets[i]);
    expectTracksFromADistance(runTracking(withEllipseAt(sphereSpec(), offsets[i])), offsets[i], bounds[i],
                              what.c_str());
  }
}

TEST(TrackingFromADistance, RasterThatStartsAwayFromTheTool) {
  ScenarioSpec s = shortSpec();
  const Eigen::Vector2d t = targetParams(s);
  PathSpec& p = s.task.path;
  p = PathSpec();
  p.type = "raster";
  p.corner_s1s2 = Eigen::Vector2d(t.x() - 0.4, t.y() - 0.15);  // the raster of docs/scenario.md §4, from its corner
  p.width_s1 = 0.4;
  p.height_s2 = 0.15;
  p.passes = 3;
  const TrackingRun r = runTracking(s);
  EXPECT_GT(r.offset, 0.1);
  expectTracksFromADistance(r, r.offset, 5.5, "raster");  // measured 4.95 s
}

TEST(TrackingFromADistance, ASecondLapOfALeadInIsRefused) {
  ScenarioSpec s = withEllipseAt(shortSpec(), 0.1);
  s.task.path.laps = 2;
  EXPECT_NE(test::buildError(s).find("task.path.laps: got 2 with a path that starts away from the target"),
            std::string::npos)
      << test::buildError(s);
}

}  // namespace
}  // namespace surfctl
