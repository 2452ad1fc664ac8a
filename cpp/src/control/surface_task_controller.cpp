#include "surfctl/control/surface_task_controller.hpp"

#include "surfctl/geometry/normal_reach.hpp"
#include "surfctl/model/format.hpp"
#include "surfctl/reference/path_lifting.hpp"
#include "surfctl/reference/touchdown.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace surfctl {

const char* toString(TaskPhase phase) {
  switch (phase) {
    case TaskPhase::Approach: return "approach";
    case TaskPhase::Stabilize: return "stabilize";
    case TaskPhase::Track: return "track";
    case TaskPhase::Done: return "done";
    case TaskPhase::Move: return "move";
  }
  return "unknown";
}

void TaskPlan::validate(int dof) const {
  if (q_target.size() != dof) {
    throw std::invalid_argument("TaskPlan: q_target has " + std::to_string(q_target.size()) + " entries; expected " +
                                std::to_string(dof));
  }
  if (!q_target.allFinite()) throw std::invalid_argument("TaskPlan: q_target must be finite");
  if (q_above.size() != 0 && (q_above.size() != dof || !q_above.allFinite())) {
    throw std::invalid_argument("TaskPlan: q_above has " + std::to_string(q_above.size()) +
                                " entries or is not finite; expected empty or " + std::to_string(dof) + " finite entries");
  }
  if (!(above_radius > 0.0) || !std::isfinite(above_radius)) {
    throw std::invalid_argument("TaskPlan: above_radius = " + std::to_string(above_radius) + ", expected a finite value > 0");
  }
  auto positive = [](const char* field, double v) {
    if (!std::isfinite(v) || v <= 0.0) {
      throw std::invalid_argument(std::string("TaskPlan: ") + field + " = " + formatNumber(v) +
                                  ", expected a finite value > 0");
    }
  };
  positive("approach_timeout", approach_timeout);
  positive("stabilize_duration", stabilize_duration);
  if (!std::isfinite(track_settle) || track_settle < 0.0) {
    throw std::invalid_argument("TaskPlan: track_settle = " + formatNumber(track_settle) +
                                ", expected a finite value >= 0");
  }
  for (std::size_t k = 0; k < moves.size(); ++k) {
    const TaskMove& m = moves[k];
    const std::string field = "TaskPlan: moves[" + std::to_string(k) + "]";
    if (!m.path || !m.surface_path) throw std::invalid_argument(field + " needs both path and surface_path");
    if (m.path->dof() != dof) {
      throw std::invalid_argument(field + ".path has " + std::to_string(m.path->dof()) + " joints; expected " +
                                  std::to_string(dof));
    }
    if (!std::isfinite(m.hold) || m.hold < 0.0) {
      throw std::invalid_argument(field + ".hold = " + formatNumber(m.hold) + ", expected a finite value >= 0");
    }
    // Each move starts at rest where the stage before it ended.
    const Eigen::VectorXd before = k == 0 ? q_target : moves[k - 1].path->positions().rightCols<1>().eval();
    const double gap = (m.path->positions().col(0) - before).norm();
    if (gap > 1e-6) {
      throw std::invalid_argument(field + " starts " + formatNumber(gap) + " rad away from where " +
                                  (k == 0 ? std::string("the stabilization (q_target)") : "moves[" + std::to_string(k - 1) + "]") +
                                  " ends");
    }
  }
  if (path && path->dof() != dof) {
    throw std::invalid_argument("TaskPlan: path has " + std::to_string(path->dof()) + " joints; expected " +
                                std::to_string(dof));
  }
  // Unused without a path (like surface_path), so a plan whose path is removed in code keeps working.
  if (path && path_parameter.size() > 0 && path_parameter.size() != path->sampleCount()) {
    throw std::invalid_argument("TaskPlan: path_parameter has " + std::to_string(path_parameter.size()) +
                                " entries; expected one per sample of path (" + std::to_string(path->sampleCount()) +
                                ")");
  }
  if (path_laps < 1) {
    throw std::invalid_argument("TaskPlan: path_laps = " + std::to_string(path_laps) + ", expected >= 1");
  }
}

double TaskPlan::trackDuration() const { return path ? path_laps * path->duration() : 0.0; }

double TaskPlan::movesDuration() const {
  double total = 0.0;
  for (const TaskMove& m : moves) total += m.duration();
  return total;
}

Eigen::VectorXd TaskPlan::pathStart() const {
  return moves.empty() ? q_target : Eigen::VectorXd(moves.back().path->positions().rightCols<1>());
}

SurfaceTaskController::SurfaceTaskController(const RobotModel& model, const Scene& scene, const BeltZone& belt,
                                             const TaskPlan& task, const DynamicControllerParams& params)
    : SurfaceTaskController(std::make_shared<const RobotModel>(model), scene, belt, task, params) {}

SurfaceTaskController::SurfaceTaskController(std::shared_ptr<const RobotModel> model, const Scene& scene,
                                             const BeltZone& belt, const TaskPlan& task,
                                             const DynamicControllerParams& params)
    : model_(std::move(model)),
      data_(requireModel(model_, "SurfaceTaskController")),
      belt_(belt),
      task_(task),
      dyn_(model_, scene, belt, params),
      modes_(belt.delta(), params.kinematic.belt_entry_fraction),
      force_(params.force_adaptation, belt.epsD(), belt.delta(),
             std::min(belt.minRadiusOfCurvature(), belt.surface().solidHalfThickness()), params.period) {
  task_.validate(model_->dof());
  const int n = model_->dof();
  J6_.setZero(6, n);
  Jv_.setZero(3, n);
  diag_.q_d = task_.q_target;
  diag_.qd_d.setZero(n);
  diag_.qdd_d.setZero(n);
  if (task_.path) {
    // The path must start where the stabilization (or the last move) ends, at rest (docs/design.md §3.1).
    Eigen::VectorXd q0(n), qd0(n), qdd0(n);
    task_.path->sample(task_.path->startTime(), q0, qd0, qdd0);
    const Eigen::VectorXd start = task_.pathStart();
    if ((q0 - start).norm() > 1e-6) {
      throw std::invalid_argument("TaskPlan: the path starts " + formatNumber((q0 - start).norm()) + " rad away from " +
                                  (task_.moves.empty() ? "q_target; it must start at the stabilization target"
                                                       : "the last move's end; it must start there"));
    }
    const Eigen::MatrixXd& samples = task_.path->positions();
    path_closed_ = (samples.rightCols<1>() - samples.col(0)).norm() <= 1e-9;
  }
  model_->forwardKinematics(data_, task_.pathStart());
  const Eigen::Vector3d x_path_start = model_->toolPoint(data_);
  model_->forwardKinematics(data_, task_.q_target);
  x_target_ = model_->toolPoint(data_);
  diag_.x_d = x_target_;
  if (task_.q_above.size() != 0) {
    model_->forwardKinematics(data_, task_.q_above);
    x_above_ = model_->toolPoint(data_);
    hover_influence_ = hoverInfluence(belt_);
    diag_.above = true;
    diag_.q_d = task_.q_above;
    diag_.x_d = x_above_;
  }
  if (task_.path && task_.surface_path) {
    // The arc length of the target curve, for path_progress: 1000 chords are within ~1e-6
    // of the length of a smooth curve whose curvature radius is above a few mm.
    constexpr int kArcIntervals = 1000;
    arc_.setZero(kArcIntervals + 1);
    Eigen::Vector3d prev = targetOnPath(0.0);
    for (int k = 1; k <= kArcIntervals; ++k) {
      const Eigen::Vector3d x = targetOnPath(static_cast<double>(k) / kArcIntervals);
      arc_[k] = arc_[k - 1] + (x - prev).norm();
      prev = x;
    }
    // The surface path must be the one lifted into `path`, or the one a lead-in (LeadInPath)
    // merges onto: either way `path` ends at its end.
    Eigen::VectorXd q1(n), qd1(n), qdd1(n);
    task_.path->sample(task_.path->endTime(), q1, qd1, qdd1);
    model_->forwardKinematics(data_, q1);
    const double end_gap = (targetOnPath(1.0) - model_->toolPoint(data_)).norm();
    if (end_gap > 1e-5) {
      throw std::invalid_argument("TaskPlan: surface_path ends " + formatNumber(end_gap) +
                                  " m from the tool point at the end of `path`; it must be the path lifted into "
                                  "`path` (or the path its lead-in merges onto)");
    }
    // A path that starts away from q_target is reached by its lead-in once; a second lap would
    // run the lead-in again (or backwards), away from the path.
    const double start_gap = (targetOnPath(0.0) - x_path_start).norm();
    if (start_gap > 1e-5 && task_.path_laps > 1) {
      throw std::invalid_argument("TaskPlan: path_laps = " + std::to_string(task_.path_laps) + " with a path that starts " +
                                  formatNumber(start_gap) + " m from the tool point where it begins; expected 1 (the " +
                                  "lead-in onto the path is run once)");
    }
  }
  if (force_.enabled()) {
    // The belt zone need be regular only where the tool is while the depth adapts (docs/force.md
    // §1): within the tracking allowance of its reference, whose region's reach bounds the depth.
    const double reach = workRegionReach();
    force_.setWorkRegionReach(reach);
    belt_.setDepthBound(reach);
    dyn_.kinematic().navigation().setBeltDepthBound(reach);
  }
  reset(0.0);
}

double SurfaceTaskController::workRegionReach() {
  // The contact phases' references: the stabilization target, each move's lifted route and
  // task-space route, the tracking path and its task-space target. The tool stays within the
  // tracking error of these while the loop runs (it runs only in contact), its contact patch
  // within the tip radius of the tool point's foot.
  const ForceAdaptationParams& fa = force_.params();
  const double radius = belt_.tipRadius() + fa.work_region_allowance;
  const auto toolPoints = [&](const JointTrajectory& path) {
    std::vector<Eigen::Vector3d> points;
    const Eigen::MatrixXd& q = path.positions();
    points.reserve(static_cast<std::size_t>(q.cols()));
    for (Eigen::Index k = 0; k < q.cols(); ++k) {
      model_->forwardKinematics(data_, q.col(k));
      points.push_back(model_->toolPoint(data_));
    }
    return points;
  };
  const auto routePoints = [&](const SurfacePath& route) {
    constexpr int kRouteSamples = 1000;  // as the arc length's chords
    std::vector<Eigen::Vector3d> points;
    for (int k = 0; k <= kRouteSamples; ++k) {
      const Eigen::Vector2d s = route.params(static_cast<double>(k) / kRouteSamples);
      points.push_back(belt_.surface().point(s.x(), s.y()));
    }
    return points;
  };
  NormalReachOptions options;
  const Surface& surface = belt_.surface();
  options.cap = surfctl::workRegionReach(surface, {x_target_}, radius, options);  // x_target_: set above
  for (const TaskMove& m : task_.moves) {
    if (m.path) options.cap = surfctl::workRegionReach(surface, toolPoints(*m.path), radius, options);
    if (m.surface_path) options.cap = surfctl::workRegionReach(surface, routePoints(*m.surface_path), radius, options);
  }
  if (task_.path) options.cap = surfctl::workRegionReach(surface, toolPoints(*task_.path), radius, options);
  if (task_.path && task_.surface_path) {
    options.cap = surfctl::workRegionReach(surface, routePoints(*task_.surface_path), radius, options);
  }
  return options.cap;
}

void SurfaceTaskController::reset(double t0) {
  model_->checkData(data_, "SurfaceTaskController::reset");
  modes_.reset(NavigationMode::A);
  diag_.phase = TaskPhase::Approach;
  diag_.mode = NavigationMode::A;
  diag_.approach_timed_out = false;
  diag_.move = -1;
  diag_.above = task_.q_above.size() != 0;
  diag_.hover_abandoned = false;
  hover_best_V_ = std::numeric_limits<double>::infinity();
  hover_best_t_ = t0;
  hover_started_ = false;
  phase_start_ = t0;
  if (force_.enabled()) {
    force_.reset();
    belt_.setEpsD(force_.nominalDepth());
    dyn_.kinematic().navigation().setBeltDepth(force_.nominalDepth());
  }
}

Eigen::Vector3d SurfaceTaskController::targetOnPath(double u) const {
  const Eigen::Vector2d s = task_.surface_path->params(std::min(std::max(u, 0.0), 1.0));
  return belt_.tipCenterAt(s.x(), s.y(), belt_.delta());  // the tip centre whose deepest point is on g'
}

double SurfaceTaskController::pathParameterAtTime(double local) const {
  const double D = task_.path->duration();
  if (task_.path_parameter.size() == 0) return pathParameterAt(D > 0.0 ? local / D : 1.0);
  // The lifting's u at its samples, linear between them (the samples are the control
  // period apart, so this is exact at the steps of a run on the lifting's grid).
  const Eigen::VectorXd& us = task_.path_parameter;
  const int last = static_cast<int>(us.size()) - 1;
  const double pos = std::min(std::max(local / task_.path->period(), 0.0), static_cast<double>(last));
  const int k = std::min(static_cast<int>(pos), std::max(last - 1, 0));
  if (last == 0) return us[0];
  return us[k] + (pos - k) * (us[k + 1] - us[k]);
}

void SurfaceTaskController::trackTarget(double u) {
  diag_.path_u = u;
  if (arc_.size() == 0) {
    // No surface path: the best task-space reference left is the tool point at q_d.
    model_->forwardKinematics(data_, diag_.q_d);
    diag_.x_d = model_->toolPoint(data_);
    diag_.path_progress = u;
    return;
  }
  diag_.x_d = targetOnPath(u);
  const int n = static_cast<int>(arc_.size()) - 1;
  const double pos = std::min(std::max(u, 0.0), 1.0) * n;
  const int k = std::min(static_cast<int>(pos), n - 1);
  const double length = arc_[n];
  const double covered = arc_[k] + (pos - k) * (arc_[k + 1] - arc_[k]);
  diag_.path_progress = length > 0.0 ? covered / length : u;
}

void SurfaceTaskController::advance(double t, const Eigen::Ref<const Eigen::VectorXd>& q) {
  TaskDiagnostics& d = diag_;
  d.phase_changed = false;
  d.transition = ModeSwitch::Transition::None;
  // The navigation function's workspace: its evaluation at this q, next, reuses them.
  const Eigen::Vector3d tip = model_->toolPoint(dyn_.kinematic().navigation().kinematicsAt(q));
  const BeltState belt_state = tip.allFinite() ? belt_.state(tip) : BeltState{};
  d.h = belt_state.h;
  // Mode B only starts where the belt exists: not over a bounded surface's border margin
  // (its border factor would be ≤ 0 there, docs/navigation.md §1).
  const bool beyond_border = modes_.mode() == NavigationMode::A && !(belt_state.border_clearance > 0.0);
  if (d.phase != TaskPhase::Done) {
    d.transition = modes_.update(beyond_border ? std::numeric_limits<double>::infinity() : d.h);
  }
  d.mode = modes_.mode();

  // The soft touch-down: the destination moves on from the hover point once the tool is there,
  // or once the approach has entered the belt anyway (then it presses where it is).
  // A hover point the approach cannot reach (the barrier's field holds it in a minimum) is
  // given up: the approach then heads for q_target as without one.
  d.hover_abandoned = false;
  if (d.above && hover_started_) {
    const double V = dyn_.kinematic().navigation().last().V;  // the last step's, for this destination
    const bool progress = std::isfinite(V) && V < hover_best_V_ * (1.0 - kHoverStallTolerance);
    if (progress) {
      hover_best_V_ = V;
      hover_best_t_ = t;
    } else if (t - hover_best_t_ >= kHoverStallWindow) {
      d.hover_abandoned = true;
    }
  }
  if (d.above && (d.phase != TaskPhase::Approach || (tip - x_above_).norm() <= task_.above_radius ||
                  modes_.mode() == NavigationMode::B || d.hover_abandoned)) {
    d.above = false;
  }
  hover_started_ = true;  // from the next step on, last().V is of an evaluation towards the hover point
  dyn_.kinematic().navigation().setHoverBarrier(d.above ? hover_influence_ : 0.0);

  auto enter = [&](TaskPhase next) {
    d.phase = next;
    d.phase_changed = true;
    phase_start_ = t;
  };
  switch (d.phase) {
    case TaskPhase::Approach:
      if (d.transition == ModeSwitch::Transition::EnteredBelt) {
        enter(TaskPhase::Stabilize);
      } else if (t - phase_start_ > task_.approach_timeout) {
        d.approach_timed_out = true;
        enter(TaskPhase::Done);
      }
      break;
    case TaskPhase::Stabilize:
      if (t - phase_start_ >= task_.stabilize_duration) {
        d.move = task_.moves.empty() ? -1 : 0;
        enter(!task_.moves.empty() ? TaskPhase::Move : task_.path ? TaskPhase::Track : TaskPhase::Done);
      }
      break;
    case TaskPhase::Move:
      if (t - phase_start_ >= task_.moves[static_cast<std::size_t>(d.move)].duration()) {
        // The next move (a new Move phase, reported as a change), else the path or the end.
        const bool more = d.move + 1 < static_cast<int>(task_.moves.size());
        d.move = more ? d.move + 1 : -1;
        enter(more ? TaskPhase::Move : task_.path ? TaskPhase::Track : TaskPhase::Done);
      }
      break;
    case TaskPhase::Track:
      if (t - phase_start_ >= task_.trackDuration() + task_.track_settle) enter(TaskPhase::Done);
      break;
    case TaskPhase::Done:
      break;
  }
  d.phase_time = t - phase_start_;
  if (d.phase == TaskPhase::Track) {
    // Lap k covers [k·D, (k+1)·D). A path closed in joint space is repeated; any other
    // is run back and forth (odd laps reversed in time), since the lifted joint path of a
    // closed surface curve generally ends elsewhere in the null space — both are
    // continuous at rest at the lap boundaries. After the last lap its end is held.
    const double D = task_.path->duration();
    const int last_lap = task_.path_laps - 1;
    const int lap = D > 0.0 ? std::min(static_cast<int>(std::floor(d.phase_time / D)), last_lap) : 0;
    const double local = std::min(d.phase_time - lap * D, D);
    const bool reversed = !path_closed_ && (lap % 2 == 1);
    task_.path->sample(task_.path->startTime() + (reversed ? D - local : local), d.q_d, d.qd_d, d.qdd_d);
    if (reversed) d.qd_d = -d.qd_d;  // q(D − s): the velocity flips, the acceleration does not
    trackTarget(pathParameterAtTime(reversed ? D - local : local));
  } else if (d.phase == TaskPhase::Move) {
    moveReference(d.phase_time);
  } else if (d.phase == TaskPhase::Done && !task_.path && !task_.moves.empty() && !d.approach_timed_out) {
    holdAfterMoves();
  } else if (d.phase == TaskPhase::Done && task_.path && !d.approach_timed_out) {
    // Hold where the last lap ended: the path's end, or its start after a reversed lap.
    const bool ends_reversed = !path_closed_ && (task_.path_laps % 2 == 0);
    task_.path->sample(ends_reversed ? task_.path->startTime() : task_.path->endTime(), d.q_d, d.qd_d, d.qdd_d);
    trackTarget(ends_reversed ? 0.0 : 1.0);
  } else {
    d.q_d = d.above ? task_.q_above : task_.q_target;
    d.qd_d.setZero();
    d.qdd_d.setZero();
    d.x_d = d.above ? x_above_ : x_target_;
    d.path_u = d.path_progress = 0.0;
  }
}

void SurfaceTaskController::moveReference(double local) {
  TaskDiagnostics& d = diag_;
  const TaskMove& m = task_.moves[static_cast<std::size_t>(d.move)];
  const double D = m.path->duration();
  const double at = std::min(local, D);
  m.path->sample(m.path->startTime() + at, d.q_d, d.qd_d, d.qdd_d);
  // The smoothstep rounds to 1 + 2e-16 just below τ = 1; the route's parameter must stay in [0, 1]
  // (SurfacePath::params throws outside it, and step() must not throw).
  const double u = std::min(std::max(pathParameterAt(D > 0.0 ? at / D : 1.0), 0.0), 1.0);
  const Eigen::Vector2d s = m.surface_path->params(u);
  d.x_d = belt_.tipCenterAt(s.x(), s.y(), belt_.delta());
  d.path_u = d.path_progress = 0.0;  // the path has not begun
}

void SurfaceTaskController::holdAfterMoves() {
  TaskDiagnostics& d = diag_;
  const TaskMove& m = task_.moves.back();
  m.path->sample(m.path->endTime(), d.q_d, d.qd_d, d.qdd_d);
  const Eigen::Vector2d s = m.surface_path->params(1.0);
  d.x_d = belt_.tipCenterAt(s.x(), s.y(), belt_.delta());
  d.path_u = d.path_progress = 0.0;
}

const TaskDiagnostics& SurfaceTaskController::step(double t, const Eigen::Ref<const Eigen::VectorXd>& q,
                                                   const Eigen::Ref<const Eigen::VectorXd>& qd,
                                                   const Eigen::Vector3d& force, Eigen::Ref<Eigen::VectorXd> tau) {
  const int n = model_->dof();
  if (q.size() != n || qd.size() != n || tau.size() != n) {
    // A programming error on the caller's side, reported rather than read out of bounds.
    // With a good q the arm is held against gravity; without one nothing sensible can be
    // computed and the torque is zero (as for a NaN configuration).
    diag_.status = ControlStatus::WrongInputSize;
    if (tau.size() == n) {
      if (q.size() == n && q.allFinite()) {
        model_->gravityTorque(data_, q, tau);
      } else {
        tau.setZero();
      }
    }
    return diag_;
  }
  if (q.allFinite()) advance(t, q);
  if (force_.enabled() && q.allFinite()) adaptForce(q, force);
  const DynamicDiagnostics& dd = dyn_.step(diag_.mode, q, qd, diag_.q_d, diag_.qd_d, diag_.qdd_d, force, tau);
  diag_.status = dd.status;
  return diag_;
}

const TaskDiagnostics& SurfaceTaskController::stepKinematic(double t, const Eigen::Ref<const Eigen::VectorXd>& q,
                                                            Eigen::Ref<Eigen::VectorXd> qd_cmd) {
  if (q.size() != model_->dof() || qd_cmd.size() != model_->dof()) {
    diag_.status = ControlStatus::WrongInputSize;
    if (qd_cmd.size() == model_->dof()) qd_cmd.setZero();  // a velocity robot stops
    return diag_;
  }
  if (!q.allFinite()) {
    diag_.status = ControlStatus::NonFiniteInput;
    qd_cmd.setZero();
    return diag_;
  }
  advance(t, q);
  const KinematicOutput& k = dyn_.kinematic().compute(diag_.mode, q, diag_.q_d, diag_.qd_d);
  qd_cmd = k.qd_cmd;
  diag_.status = k.status;
  return diag_;
}

}  // namespace surfctl
