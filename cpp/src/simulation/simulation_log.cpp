// The log of a Simulation: its buffers, allocated once, and the row one step writes.
#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

#include "simulation/simulation_period.hpp"
#include "surfctl/simulation/simulation.hpp"

namespace surfctl {

void SimulationLog::allocate(int dof, int cap) {
  capacity = cap;
  size = 0;
  const auto zero = [&](auto& field, LogWidth width) {
    using F = std::decay_t<decltype(field)>;
    if constexpr (F::ColsAtCompileTime == 1) {
      field.setZero(cap);
    } else {
      field.setZero(logFieldRows(width, dof), cap);
    }
  };
#define SURFCTL_LOG_ALLOCATE(name, type, width, unit, doc) zero(name, LogWidth::width);
  SURFCTL_SIMULATION_LOG_FIELDS(SURFCTL_LOG_ALLOCATE)
#undef SURFCTL_LOG_ALLOCATE
}

void Simulation::logRow(const Period& p) {
  const TaskDiagnostics& d = *p.diag;
  const NavigationEvaluation& nav = controller_->navigation();
  const int n = model_->dof();
  if (step_ % options_.log_every != 0 && log_.size > 0) {
    // An unlogged period still counts for the rate limit: its row is the last one written.
    double& row_max = log_.max_substep_velocity_ratio[log_.size - 1];
    row_max = std::max(row_max, p.substep_velocity_ratio);
  }
  if (step_ % options_.log_every == 0 && log_.size < log_.capacity) {
    const int k = log_.size;
    log_.time[k] = p.t;
    log_.phase[k] = static_cast<int>(d.phase);
    log_.move[k] = d.move;
    log_.mode[k] = d.mode == NavigationMode::A ? 0 : 1;
    log_.status[k] = static_cast<int>(d.status);
    log_.q.col(k) = q_true_;
    log_.qd.col(k) = qd_true_;
    log_.q_d.col(k) = d.q_d;
    log_.qd_d.col(k) = d.qd_d;
    log_.tau.col(k) = cmd_;
    log_.tool.col(k) = tool_true_;
    log_.target.col(k) = d.x_d;
    log_.path_progress[k] = d.path_progress;
    log_.force.col(k) = force_true_;
    log_.sensed_force.col(k) = force_;
    log_.normal_force[k] = normal_force_;
    log_.penetration[k] = penetration_;
    log_.force_model_error[k] = force_error_;
    const ForceAdaptation& fa = controller_->forceAdaptation();
    log_.eps_d[k] = fa.enabled() ? fa.state().eps_d : controller_->belt().epsD();
    log_.stiffness_estimate[k] = fa.enabled() ? fa.state().stiffness : options_.ode.stiffness;
    log_.stiffness_std_error[k] = fa.enabled() ? fa.state().stiffness_std_error : 0.0;
    log_.h[k] = d.h;
    log_.phi[k] = nav.phi;
    log_.V[k] = nav.V;
    log_.min_clearance[k] = p.min_clearance;
    log_.min_clearance_pair[k] = p.min_clearance_pair;
    const ClearanceMinima minima = p.clearances->minima();
    log_.min_obstacle_clearance[k] = std::min(minima.body_obstacle, minima.tip_obstacle);
    log_.min_region_clearance[k] = minima.tip_region;
    log_.min_surface_clearance[k] = minima.body_surface;
    double margin = std::numeric_limits<double>::infinity(), ratio = 0.0;
    for (int i = 0; i < n; ++i) {
      margin = std::min(margin, std::min(q_true_[i] - model_->positionLower()[i], model_->positionUpper()[i] - q_true_[i]));
      ratio = std::max(ratio, std::abs(qd_true_[i]) / model_->velocityLimit()[i]);
    }
    log_.min_joint_limit_margin[k] = margin;
    log_.max_velocity_ratio[k] = ratio;
    log_.max_substep_velocity_ratio[k] = std::max(ratio, p.substep_velocity_ratio);
    log_.saturated_mask[k] = p.saturated_mask;
    log_.xi_norm[k] =
        options_.controller == ControllerKind::Dynamic ? controller_->dynamic().diagnostics().xi_norm : 0.0;
    log_.controller_us[k] = p.controller_us;
    log_.size = k + 1;
  }
}

}  // namespace surfctl
