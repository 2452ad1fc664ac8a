#pragma once
// The fields of a SimulationLog, each declared once: name, element type, width (one value,
// a 3-vector or one per joint), unit and meaning. The table generates the log's members
// (simulation.hpp), their allocation and the Python views of them (bind_simulation.cpp,
// with _core.log_fields() listing this table).
//
// Truth and measurement: q, qd, tool, force, normal_force, penetration and the limit and
// clearance fields are the plant's truth; sensed_force is what the controller was given.
//
// X(name, element type, width, unit, meaning), width One, Three or Dof.
#define SURFCTL_SIMULATION_LOG_FIELDS(X)                                                                             \
  X(time, double, One, "s", "time at the start of the step")                                                         \
  X(phase, int, One, "", "task phase (TaskPhase)")                                                                   \
  X(move, int, One, "", "the move under way (index into task.moves) in the Move phase; -1 outside it")            \
  X(mode, int, One, "", "navigation mode: 0 = A (approach), 1 = B (belt)")                                           \
  X(status, int, One, "", "controller status (ControlStatus)")                                                       \
  X(q, double, Dof, "rad or m", "joint positions")                                                                   \
  X(qd, double, Dof, "rad/s or m/s", "joint rates")                                                                  \
  X(q_d, double, Dof, "rad or m", "desired joint positions")                                                         \
  X(qd_d, double, Dof, "rad/s or m/s", "desired joint rates")                                                        \
  X(tau, double, Dof, "N m or N; rad/s or m/s", "the command: torques, or joint rates for the kinematic controller") \
  X(tool, double, Three, "m", "the tool point, world")                                                               \
  X(target, double, Three, "m", "the task-space reference: the tip centre on g' at the path's u(t) in Track, the stabilization target before") \
  X(path_progress, double, One, "", "fraction of the path's length from u = 0 to the reference's u(t); 0 before Track") \
  X(force, double, Three, "N", "the force the tool applies to the surface, world")                                   \
  X(sensed_force, double, Three, "N", "the force the controller was given, world")                                   \
  X(force_model_error, double, One, "N", "force monitor: sensed - predicted normal force; 0 outside contact phases") \
  X(eps_d, double, One, "m", "desired depth: F_d/K_e, or the force loop's adapted value (docs/force.md)")          \
  X(stiffness_estimate, double, One, "N/m", "K_e the controller was told, or the force loop's estimate")          \
  X(stiffness_std_error, double, One, "N/m", "the force loop's standard error of its stiffness fit (+inf: no fit; 0 with the loop off)") \
  X(h, double, One, "m", "belt level of the tip")                                                                    \
  X(penetration, double, One, "m", "depth of the tip in the surface, >= 0")                                          \
  X(normal_force, double, One, "N", "pressing force along the outward surface normal, > 0 when pressing")            \
  X(phi, double, One, "", "the navigation function")                                                                 \
  X(V, double, One, "", "the Lyapunov function the controller descends")                                             \
  X(xi_norm, double, One, "", "|xi| of the dynamic controller's backstepping error; 0 for the kinematic one")        \
  X(min_clearance, double, One, "m", "the smallest clearance")                                                       \
  X(min_clearance_pair, int, One, "", "the clearance pair of min_clearance (Simulation::clearancePairName)")         \
  X(min_obstacle_clearance, double, One, "m", "the smallest clearance of a body sphere or the tip to an obstacle")   \
  X(min_region_clearance, double, One, "m", "the smallest clearance of the tip to the region's boundary")            \
  X(min_surface_clearance, double, One, "m", "the smallest clearance of a body sphere to the surface")               \
  X(min_joint_limit_margin, double, One, "rad or m", "the smallest distance of a joint to its position limits")      \
  X(max_velocity_ratio, double, One, "", "max over the joints of |qd_i| / u_max,i")                                  \
  X(max_substep_velocity_ratio, double, One, "", "max over the joints of |qd_i| / u_max,i at this row's state and after every plant sub-step until the next row (the physics rate)") \
  X(saturated_mask, int, One, "", "bit i set: joint i's command saturated")                                          \
  X(controller_us, double, One, "us", "wall time of the controller step (not deterministic)")                       

namespace surfctl {

enum class LogWidth { One, Three, Dof };
enum class LogElement { Double, Int };

struct LogFieldInfo {
  const char* name;
  LogElement element;
  LogWidth width;
  const char* unit;  ///< "" for a dimensionless value or an index
  const char* doc;
};

namespace detail {
template <typename T>
constexpr LogElement logElement();
template <>
constexpr LogElement logElement<double>() { return LogElement::Double; }
template <>
constexpr LogElement logElement<int>() { return LogElement::Int; }
}  // namespace detail

inline constexpr LogFieldInfo kSimulationLogFields[] = {
#define SURFCTL_LOG_FIELD_INFO(name, type, width, unit, doc) \
  {#name, detail::logElement<type>(), LogWidth::width, unit, doc},
    SURFCTL_SIMULATION_LOG_FIELDS(SURFCTL_LOG_FIELD_INFO)
#undef SURFCTL_LOG_FIELD_INFO
};

/// Rows of a field of that width in a log of `dof` joints.
constexpr int logFieldRows(LogWidth width, int dof) {
  return width == LogWidth::One ? 1 : width == LogWidth::Three ? 3 : dof;
}

}  // namespace surfctl
