// The force monitor of a Simulation (ForceMonitorOptions): in contact, the sensed normal
// force against the K_e · ε⊥ the controller's model predicts, with hysteresis; and the
// force loop's report that F_d is out of reach (ForceUnreachable).
#include <cmath>

#include "surfctl/simulation/simulation.hpp"

namespace surfctl {

void Simulation::monitorForce(const TaskDiagnostics& diag, const Eigen::Vector3d& measured_tool_point) {
  const ForceAdaptation& fa = controller_->forceAdaptation();
  if (fa.state().unreachable != force_unreachable_) {
    // Said once, by number, when the force loop finds F_d out of reach (docs/force.md §6).
    force_unreachable_ = fa.state().unreachable;
    if (force_unreachable_) {
      const std::size_t before = events_.size();
      addEvent(SimEventType::ForceUnreachable, static_cast<int>(fa.state().limit), fa.state().needed_depth, false);
      if (events_.size() > before) events_.back().bound = fa.state().depth_limit;
    }
  }
  const ForceMonitorOptions& fm = options_.force_monitor;
  const bool in_contact_phase =
      diag.phase == TaskPhase::Stabilize || diag.phase == TaskPhase::Move || diag.phase == TaskPhase::Track;
  if (!fm.enabled || options_.controller != ControllerKind::Dynamic || !in_contact_phase) {
    force_error_ = 0.0;
    return;
  }
  // The prediction uses only what the controller knows: its surface, its K_e (or, with the
  // force loop on, its estimate of the surface's answer), the measured q.
  const BeltState bs = controller_->belt().state(measured_tool_point);
  const double predicted = fa.enabled() ? fa.predictedForce(bs.penetration)
                           : bs.penetration > 0.0 ? options_.ode.stiffness * bs.penetration
                                                  : 0.0;
  const double sensed = -force_.dot(bs.projection.normal);
  force_error_ = sensed - predicted;
  const double T = options_.ode.period;
  const bool outside = std::abs(force_error_) > fm.tolerance + fm.relative_tolerance * predicted;
  // Hysteresis: the state changes only after `duration` s on the other side.
  mismatch_time_ = outside == mismatch_active_ ? 0.0 : mismatch_time_ + T;
  if (mismatch_time_ >= fm.duration - 1e-12) {
    mismatch_active_ = !mismatch_active_;
    mismatch_time_ = 0.0;
    if (mismatch_active_) {
      addEvent(SimEventType::ForceMismatch, -1, force_error_, fm.stop);
      if (fm.stop) stop("the sensed contact force left the model's prediction (force_monitor)");
    } else {
      addEvent(SimEventType::ForceMismatchCleared, -1, force_error_, false);
    }
  }
}

}  // namespace surfctl
