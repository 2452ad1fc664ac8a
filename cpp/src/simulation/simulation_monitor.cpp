// The monitor stage of Simulation::step: the force monitor (simulation_force_monitor.cpp),
// the clearances at the true q, and the events and limit checks of the period (the plant's
// own events come after it has stepped: reportPlantEvents).
#include <algorithm>
#include <cmath>

#include "simulation/simulation_period.hpp"
#include "surfctl/simulation/simulation.hpp"

namespace surfctl {

const char* toString(SimEventType type) {
  switch (type) {
    case SimEventType::PhaseChange: return "phase_change";
    case SimEventType::ModeToB: return "mode_to_B";
    case SimEventType::ModeToA: return "mode_to_A";
    case SimEventType::FirstContact: return "first_contact";
    case SimEventType::Collision: return "collision";
    case SimEventType::VelocityLimit: return "velocity_limit";
    case SimEventType::JointLimit: return "joint_limit";
    case SimEventType::ClearanceViolation: return "clearance_violation";
    case SimEventType::ControllerFault: return "controller_fault";
    case SimEventType::ApproachTimeout: return "approach_timeout";
    case SimEventType::NonFinite: return "non_finite";
    case SimEventType::Saturation: return "saturation";
    case SimEventType::ForceMismatch: return "force_mismatch";
    case SimEventType::ForceMismatchCleared: return "force_mismatch_cleared";
    case SimEventType::ForceUnreachable: return "force_unreachable";
    case SimEventType::ApproachStalled: return "approach_stalled";
    case SimEventType::HoverAbandoned: return "hover_abandoned";
  }
  return "unknown";
}

void Simulation::monitor(Period& p) {
  const int n = model_->dof();
  // The force monitor predicts from what the controller knows: the measured q.
  const bool q_noisy = options_.faults.sensor.q_noise_std > 0.0;
  monitorForce(*p.diag, q_noisy ? toolPointAt(q_) : tool_true_);

  // The truth for the log and the limit checks (the controller's evaluation leaves the
  // clearances' minima to this stage: Simulation's constructor sets them on demand).
  const NavigationEvaluation& nav = controller_->completeClearanceMinima();
  p.clearances = &controller_->kinematic().navigation().clearances();
  p.min_clearance = nav.min_clearance;
  p.min_clearance_pair = nav.min_clearance_pair;
  if (truth_clearances_) {
    model_->forwardKinematics(data_, q_true_);
    truth_clearances_->evaluate(*model_, data_, 1.0);  // exact below 1 m
    p.clearances = truth_clearances_.get();
    p.min_clearance = p.clearances->minValue();
    p.min_clearance_pair = p.clearances->argmin();
  }

  const Eigen::VectorXi& sat = options_.controller == ControllerKind::Dynamic
                                   ? controller_->dynamic().diagnostics().saturated
                                   : controller_->kinematicOutput().saturated;
  p.saturated_mask = 0;
  for (int i = 0; i < n && i < 30; ++i)
    if (sat[i] != 0) p.saturated_mask |= 1 << i;
  checkEvents(p);
}

// ApproachStalled: V must fall by this share of its best value within this window. The
// approach's V falls by orders of magnitude in a second or two when it works (the paper's
// reaches the belt in 2.3 s); a run held at a local minimum of V or on a saddle the
// dynamics hold moves V by far less than 0.1 % around a fixed value (docs/navigation.md §5).
constexpr double kApproachStallWindow = 2.0;        // s
constexpr double kApproachStallTolerance = 1e-3;

void Simulation::checkApproachProgress(const Period& p) {
  const TaskDiagnostics& d = *p.diag;
  if (stall_reported_ || d.phase != TaskPhase::Approach || d.mode != NavigationMode::A) return;
  const double V = controller_->navigation().V;
  if (!std::isfinite(V)) return;
  if (d.above != stall_above_) {
    // A new destination (the hover point reached): a new V to descend.
    stall_above_ = d.above;
    stall_best_V_ = V;
    stall_best_t_ = p.t;
    return;
  }
  if (V < stall_best_V_ * (1.0 - kApproachStallTolerance)) {
    stall_best_V_ = V;
    stall_best_t_ = p.t;
  } else if (p.t - stall_best_t_ >= kApproachStallWindow) {
    stall_reported_ = true;
    const std::size_t before = events_.size();
    addEvent(SimEventType::ApproachStalled, -1, V, false);
    if (events_.size() > before) events_.back().bound = (tool_true_ - d.x_d).norm();
  }
}

void Simulation::checkEvents(const Period& p) {
  const TaskDiagnostics& d = *p.diag;
  const int n = model_->dof();
  checkApproachProgress(p);
  if (d.hover_abandoned) addEvent(SimEventType::HoverAbandoned, -1, (tool_true_ - controller_->hoverToolPoint()).norm(), false);
  if (d.phase_changed) addEvent(SimEventType::PhaseChange, static_cast<int>(d.phase), p.t, false);
  if (d.transition == ModeSwitch::Transition::EnteredBelt) {
    addEvent(SimEventType::ModeToB, -1, d.h, false);
    if (mode_switch_step_ < 0) mode_switch_step_ = step_;
  } else if (d.transition == ModeSwitch::Transition::LeftBelt) {
    addEvent(SimEventType::ModeToA, -1, d.h, false);
  }
  if (p.saturated_mask != last_saturated_mask_) {
    int count = 0;
    for (int i = 0; i < n && i < 30; ++i) count += (p.saturated_mask >> i) & 1;
    addEvent(SimEventType::Saturation, p.saturated_mask, count, false);
    last_saturated_mask_ = p.saturated_mask;
  }
  if (contact_step_ < 0 && penetration_ > 0.0) {
    contact_step_ = step_;
    addEvent(SimEventType::FirstContact, -1, penetration_, false);
  }
  for (int i = 0; i < n; ++i) {
    if (q_true_[i] < model_->positionLower()[i] || q_true_[i] > model_->positionUpper()[i]) {
      addEvent(SimEventType::JointLimit, i, q_true_[i], true);
      stop("a joint left its position limits");
    }
  }
  if (p.min_clearance < 0.0) {
    addEvent(SimEventType::ClearanceViolation, p.min_clearance_pair, p.min_clearance, true);
    stop("a clearance became negative (body sphere or tip inside an obstacle, region or the surface)");
  }
  if (static_cast<int>(d.status) != last_status_) {
    last_status_ = static_cast<int>(d.status);
    if (d.status != ControlStatus::Ok) addEvent(SimEventType::ControllerFault, last_status_, p.t, true);
  }
  if (d.status == ControlStatus::NonFiniteInput) {
    addEvent(SimEventType::NonFinite, -1, p.t, true);
    stop("non-finite state");
  } else if (d.status != ControlStatus::Ok) {
    stop("the controller left its valid set (see the controller_fault event and the log's status)");
  }
  if (d.approach_timed_out) {
    addEvent(SimEventType::ApproachTimeout, -1, p.t, true);
    stop(stall_reported_ ? "the approach (mode A) did not reach the belt zone before approach_timeout: it had "
                           "stalled (the approach_stalled event: V held still, a local minimum of the navigation "
                           "function or a saddle the dynamics hold)"
                         : "the approach (mode A) did not reach the belt zone before approach_timeout");
  }
}

void Simulation::reportPlantEvents(double t) {
  const int n_events = plant_->eventCount();
  for (int e = 0; e < n_events; ++e) {
    const PlantEvent& pe = plant_->events()[e];
    if (pe.type == PlantEventType::NonFiniteState) {
      addEvent(SimEventType::NonFinite, -1, t, true);
      stop("the ODE plant produced a non-finite state");
    } else if (pe.type == PlantEventType::LinkLinkCollision) {
      // A genuine contact of the arm with itself (overlaps by construction of the
      // covering are not contacts, OdePlant): the controller does not model
      // self-collision, so it is reported once, not fatal.
      if (!self_contact_reported_) {
        addEvent(SimEventType::Collision, static_cast<int>(pe.type), pe.depth, false, pe.body_sphere, pe.other);
      }
      self_contact_reported_ = true;
    } else {
      addEvent(SimEventType::Collision, static_cast<int>(pe.type), pe.depth, options_.stop_on_collision, pe.body_sphere,
               pe.other);
      if (options_.stop_on_collision) stop("collision in the plant (a link or the tip touched an obstacle or the surface)");
    }
  }
}

// The rate limit is a claim about every instant, so it is checked where the physics is
// resolved: the period's start state and the state after each of the plant's sub-steps
// (Plant::maxVelocityRatios; the ideal plants' q̇ is linear over the period, so their ends
// are exact). A crossing is reported once per joint, at the step whose period it happened in.
void Simulation::checkPlantRates(Period& p) {
  const int n = model_->dof();
  const Eigen::VectorXd& period_max = plant_->maxVelocityRatios();
  double worst = 0.0;
  for (int i = 0; i < n; ++i) {
    const double r = std::max(std::abs(qd_true_[i]) / model_->velocityLimit()[i], period_max[i]);
    worst = std::max(worst, r);
    if (r > 1.0 + 1e-9 && !velocity_flagged_[static_cast<std::size_t>(i)]) {
      velocity_flagged_[static_cast<std::size_t>(i)] = 1;  // first crossing per joint
      addEvent(SimEventType::VelocityLimit, i, r, false);
    }
  }
  p.substep_velocity_ratio = worst;
}

void Simulation::addEvent(SimEventType type, int index, double value, bool fatal, int body_sphere, int other) {
  if (events_.size() < events_.capacity()) {
    events_.push_back({type, step_, index, value, fatal, body_sphere, other});
  } else {
    ++dropped_events_;  // never grow on the hot path
  }
}

void Simulation::stop(const char* reason) {
  if (!stopped_) {
    stopped_ = true;
    stop_reason_ = reason;  // allocates once, when the run ends: not on the normal path
  }
}

std::string Simulation::collisionDescription(const SimEvent& e) const {
  if (e.type != SimEventType::Collision) return "";
  const auto link = [this](int sphere) -> std::string {
    if (sphere < 0) return "the tool tip";
    if (sphere >= static_cast<int>(scene_.body_spheres.size())) return "body sphere " + std::to_string(sphere);
    const BodySphere& b = scene_.body_spheres[static_cast<std::size_t>(sphere)];
    const std::string& carrier = model_->links()[static_cast<std::size_t>(b.link)].name;
    // A covering sphere is named "link/shape/i" after the link whose geometry it covers, which
    // for a link off the chain is not the chain link whose frame carries it (bodyModel).
    const std::string owner = b.name.substr(0, b.name.find('/'));
    for (const AttachedLink& a : model_->attachedLinks()) {
      if (a.name == owner && a.chain_link == b.link) return "link '" + owner + "' (carried by '" + carrier + "')";
    }
    return "link '" + carrier + "'";
  };
  switch (static_cast<PlantEventType>(e.index)) {
    case PlantEventType::LinkLinkCollision: return link(e.body_sphere) + " and " + link(e.other);
    case PlantEventType::LinkObstacleCollision:
    case PlantEventType::TipObstacleCollision: return link(e.body_sphere) + " and obstacle " + std::to_string(e.other);
    case PlantEventType::LinkSurfaceCollision: return link(e.body_sphere) + " and the surface";
    case PlantEventType::NonFiniteState: break;
  }
  return "";
}

}  // namespace surfctl
