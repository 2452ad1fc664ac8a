// task.approach = "nearest" and [[task.moves]] (docs/navigation.md §4.2): the builder's part
// that python/surfctl/run/simulation.py (Simulation._plan_moves) mirrors step for step, with the
// same fields and messages.
#include "surfctl/model/format.hpp"
#include "surfctl/reference/contact_move.hpp"
#include "surfctl/scenario/scenario_builder.hpp"

namespace surfctl {

namespace {

/// Landing and target closer than this in (s1, s2) need no move between them.
constexpr double kSamePoint = 1e-9;

}  // namespace

PlannedMoves planMoves(const ScenarioSpec& s, const RobotModel& model, const Scene& scene, const BeltZone& belt,
                       const Eigen::VectorXd& q0, const SurfaceIkResult& target) {
  PlannedMoves out;
  out.end_params = target.params;
  out.end_q = target.q;
  struct Leg {
    std::string field;
    MoveSpec move;
  };
  std::vector<Leg> legs;
  if (s.task.approach == "nearest") {
    // The surface point nearest the start's tool point: where a straight descent meets the surface first.
    RobotData data(model);
    model.forwardKinematics(data, q0);
    const Eigen::Vector3d p = belt.surface().project(model.toolPoint(data)).point;
    const std::string where = "got \"nearest\": the surface point nearest the start, (" + formatNumber(p.x()) + ", " +
                              formatNumber(p.y()) + ", " + formatNumber(p.z()) + ")";
    if (const std::string why = belt.borderProblem(p); !why.empty()) {
      throw ScenarioError("task.approach", where + ": " + why, s.source);
    }
    try {
      out.landing = solveSurfaceTarget(model, scene, belt, p, q0);
    } catch (const std::exception& e) {
      throw ScenarioError("task.approach", where + ", has no feasible configuration: " + e.what(), s.source);
    }
    out.end_params = out.landing->params;
    out.end_q = out.landing->q;
    if ((target.params - out.landing->params).norm() > kSamePoint) {
      MoveSpec to_target;
      to_target.to_s1s2 = target.params;
      to_target.hold = s.task.stabilize_duration;  // the stabilization at the target
      legs.push_back({"task.approach", to_target});
    }
  }
  for (std::size_t i = 0; i < s.task.moves.size(); ++i) {
    legs.push_back({"task.moves[" + std::to_string(i) + "]", s.task.moves[i]});
  }
  for (const Leg& leg : legs) {
    PlannedMove m;
    m.field = leg.field;
    m.from = out.end_params;
    m.to = leg.move.to_s1s2;
    m.hold = leg.move.hold;
    const std::string what = "the move from " + formatVector(m.from) + " to " + formatVector(m.to) + " ";
    try {
      ContactMoveOptions options;
      options.route.clearance_margin = leg.move.clearance_margin;
      options.lifting.alpha = leg.move.alpha;
      options.lifting.clearance_margin = leg.move.clearance_margin;
      options.lifting.sample_period = s.plant.period;
      ContactMove planned = planContactMove(model, scene, belt, m.from, m.to, out.end_q, options);
      m.route = std::move(planned.route);
      m.lifted = std::move(planned.lifted);
      m.replans = planned.replans;
      m.keep_outs = std::move(planned.keep_outs);
    } catch (const std::exception& e) {
      throw ScenarioError(leg.field, what + e.what(), s.source);
    }
    out.end_params = m.to;
    out.end_q = m.lifted.trajectory.positions().rightCols<1>();
    out.moves.push_back(std::move(m));
  }
  return out;
}

}  // namespace surfctl
