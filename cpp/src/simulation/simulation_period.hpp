#pragma once
// What the stages of one Simulation::step() hand each other.
#include "surfctl/simulation/simulation.hpp"

namespace surfctl {

struct Simulation::Period {
  double t = 0.0;                               ///< s, at the start of the period
  const TaskDiagnostics* diag = nullptr;        ///< the controller's output of this period
  double controller_us = 0.0;                   ///< wall time of the controller step
  const ClearanceQuery* clearances = nullptr;   ///< the clearances at the true q
  double min_clearance = 0.0;
  int min_clearance_pair = -1;
  int saturated_mask = 0;                       ///< bit i: joint i saturated
  /// max_i |q̇_i| / u_max,i at the period's start and after each of the plant's sub-steps
  double substep_velocity_ratio = 0.0;
};

}  // namespace surfctl
