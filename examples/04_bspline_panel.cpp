// A freeform surface: the PA10 reaches a curved B-spline panel (python/surfctl/data/panel.toml),
// presses it with 2 N and covers it with a raster, in C++. Prints the panel's geometry — its
// smallest radius of curvature, which bounds the belt zone, and the normal it presents to the
// robot — then the run against the paper's claims.
#include <cmath>
#include <cstdio>
#include <exception>

#include "surfctl/geometry/bspline_surface.hpp"
#include "surfctl/scenario/scenario_builder.hpp"
#include "surfctl/simulation/run_summary.hpp"

namespace {

int run(int argc, char** argv) {
  const surfctl::BuiltScenario s = surfctl::loadScenario(argc > 1 ? argv[1] : "panel");
  const auto* panel = dynamic_cast<const surfctl::BSplineSurface*>(s.scene.surface.get());
  if (panel == nullptr) {
    std::fprintf(stderr, "%s: expected a [surface] type = \"bspline\"\n", s.spec.source.c_str());
    return 2;
  }
  const Eigen::Vector3d centre = panel->point(0.5, 0.5), n = panel->normal(0.5, 0.5);
  std::printf("panel: %d x %d control points, degree %d, rho_m = %.3f m, centre (%.3f, %.3f, %.3f), "
              "normal (%.3f, %.3f, %.3f)\n",
              panel->rows(), panel->cols(), panel->degree(), panel->minRadiusOfCurvature(), centre.x(), centre.y(),
              centre.z(), n.x(), n.y(), n.z());

  surfctl::Simulation sim(s.model, s.scene, s.belt, s.plan, s.params, s.options, s.q0);
  sim.run();
  const surfctl::RunSummary summary = surfctl::summarizeRun(sim, s.summaryOptions());
  std::printf("%s after %d steps (%.2f s simulated); first contact at step %d\n",
              sim.stopped() ? ("stopped: " + sim.stopReason()).c_str() : "finished", sim.log().size, sim.time(),
              sim.contactStep());
  for (const surfctl::Claim& c : summary.claims) {
    std::printf("  %-31s %-12s %-12.6g %s\n", c.name.c_str(), c.threshold.c_str(), c.value,
                c.note.empty() ? surfctl::toString(c.status) : c.note.c_str());
  }
  std::printf("%s\n", summary.passed ? "every applicable claim met" : "NOT PASSED");
  return sim.stopped() || !summary.passed ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {  // a bad scenario file: its message names the field
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
}
