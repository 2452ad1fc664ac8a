// Control: the saturated kinematic controller (Proposition 1), the dynamic controller
// (Proposition 2) and their parameters, the task's phases and plan.
//
// Parameter structs are keyword-constructible (`KinematicControllerParams(k1=10.0)`) and every
// field is a read-write attribute; an unknown keyword is a TypeError naming it. Results
// of the hot-path calls (NavigationFunction.evaluate, KinematicController.compute,
// DynamicController.step) are copied into small result objects, so they stay valid
// after the next call.
#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include <memory>
#include <sstream>
#include <typeinfo>

#include "array_checks.hpp"
#include "bindings.hpp"
#include "struct_helpers.hpp"
#include "surfctl/control/dynamic_controller.hpp"
#include "surfctl/control/force_adaptation.hpp"
#include "surfctl/reference/joint_trajectory.hpp"
#include "surfctl/control/kinematic_controller.hpp"
#include "surfctl/control/surface_task_controller.hpp"

namespace surfctl::python {

void bind_control(py::module_& m) {
  // ------------------------------------------------------------------ enums
  py::enum_<ControlStatus>(m, "ControlStatus")
      .value("OK", ControlStatus::Ok)
      .value("INVALID_STATE", ControlStatus::InvalidState)
      .value("REFERENCE_TOO_FAST", ControlStatus::ReferenceTooFast)
      .value("NON_FINITE_INPUT", ControlStatus::NonFiniteInput)
      .value("NOT_INITIALIZED", ControlStatus::NotInitialized)
      .value("WRONG_INPUT_SIZE", ControlStatus::WrongInputSize)
      .def_property_readonly("description", [](ControlStatus s) { return std::string(toString(s)); });
  py::enum_<CrossTerm>(m, "CrossTerm", "STANDARD: -k_V grad V (default); PAPER: the paper's regularized term")
      .value("STANDARD", CrossTerm::Standard)
      .value("PAPER", CrossTerm::Paper);
  py::enum_<FieldRate>(m, "FieldRate",
                       "pi1's difference of f along the motion: FORWARD (one shifted evaluation, default) or CENTRAL (two)")
      .value("FORWARD", FieldRate::Forward)
      .value("CENTRAL", FieldRate::Central);
  py::enum_<DepthLimit>(m, "DepthLimit", "the bound the force loop's depth may not pass (docs/force.md)")
      .value("BELT_ZONE", DepthLimit::BeltZone)
      .value("BODY_CLEARANCE", DepthLimit::BodyClearance)
      .def_property_readonly("description", [](DepthLimit l) { return std::string(toString(l)); });
  py::enum_<TaskPhase>(m, "TaskPhase")
      .value("APPROACH", TaskPhase::Approach)
      .value("STABILIZE", TaskPhase::Stabilize)
      .value("TRACK", TaskPhase::Track)
      .value("DONE", TaskPhase::Done)
      .value("MOVE", TaskPhase::Move);

  // ------------------------------------------------------------------ parameters
  py::class_<KinematicControllerParams> kin_params(m, "KinematicControllerParams",
                                                   "Proposition 1 parameters; keyword-constructible.");
  kin_params
      .def(py::init([](const py::kwargs& kw) { return kwConstruct<KinematicControllerParams>(kw); }))
      .def_readwrite("k1", &KinematicControllerParams::k1)
      .def_readwrite("destination_regularization", &KinematicControllerParams::destination_regularization)
      .def_readwrite("navigation", &KinematicControllerParams::navigation)
      .def_readwrite("belt_entry_fraction", &KinematicControllerParams::belt_entry_fraction)
      .def("validate", &KinematicControllerParams::validate)
      .def("copy", [](const KinematicControllerParams& p) { return KinematicControllerParams(p); })
      .def("__repr__", [](const py::object& self) {
        return fieldRepr(self, "KinematicControllerParams",
                         {"k1", "destination_regularization", "belt_entry_fraction", "navigation"});
      });

  py::class_<ForceAdaptationParams> force_params(m, "ForceAdaptationParams",
                                                "The outer force loop's parameters (docs/force.md); keyword-constructible.");
  force_params
      .def(py::init([](const py::kwargs& kw) { return kwConstruct<ForceAdaptationParams>(kw); }))
      .def_readwrite("enabled", &ForceAdaptationParams::enabled)
      .def_readwrite("desired_force", &ForceAdaptationParams::desired_force, "F_d, N")
      .def_readwrite("stiffness", &ForceAdaptationParams::stiffness, "K_e the controller was told, N/m")
      .def_readwrite("bandwidth", &ForceAdaptationParams::bandwidth, "omega_f, rad/s")
      .def_readwrite("max_depth_rate", &ForceAdaptationParams::max_depth_rate, "m/s")
      .def_readwrite("depth_margin", &ForceAdaptationParams::depth_margin)
      .def_readwrite("forgetting_time", &ForceAdaptationParams::forgetting_time, "s")
      .def_readwrite("outlier_gate", &ForceAdaptationParams::outlier_gate, "N")
      .def_readwrite("outlier_periods", &ForceAdaptationParams::outlier_periods)
      .def_readwrite("stiffness_ratio_max", &ForceAdaptationParams::stiffness_ratio_max)
      .def_readwrite("body_clearance_margin", &ForceAdaptationParams::body_clearance_margin, "m")
      .def_readwrite("work_region_allowance", &ForceAdaptationParams::work_region_allowance,
                     "m: how far the tool may stray from its reference while the depth adapts")
      .def("validate", &ForceAdaptationParams::validate)
      .def("copy", [](const ForceAdaptationParams& p) { return ForceAdaptationParams(p); })
      .def("__repr__", [](const py::object& self) {
        return fieldRepr(self, "ForceAdaptationParams",
                         {"enabled", "desired_force", "stiffness", "bandwidth", "max_depth_rate", "depth_margin",
                          "forgetting_time", "outlier_gate", "outlier_periods", "stiffness_ratio_max",
                          "body_clearance_margin", "work_region_allowance"});
      });

  py::class_<DynamicControllerParams> dyn_params(m, "DynamicControllerParams",
                                                 "Proposition 2 parameters; keyword-constructible.");
  dyn_params
      .def(py::init([](const py::kwargs& kw) { return kwConstruct<DynamicControllerParams>(kw); }))
      .def_readwrite("kinematic", &DynamicControllerParams::kinematic)
      .def_readwrite("pi2", &DynamicControllerParams::pi2, "1/s")
      .def_readwrite("cross_gain", &DynamicControllerParams::cross_gain)
      .def_readwrite("cross_term", &DynamicControllerParams::cross_term)
      .def_readwrite("cross_epsilon", &DynamicControllerParams::cross_epsilon, "(rad/s)^2")
      .def_readwrite("field_rate", &DynamicControllerParams::field_rate)
      .def_readwrite("fd_step", &DynamicControllerParams::fd_step, "s")
      .def_readwrite("compensate_contact", &DynamicControllerParams::compensate_contact)
      .def_readwrite("midpoint_torque", &DynamicControllerParams::midpoint_torque,
                     "evaluate M, C qd, G at the period's predicted midpoint state (the torque is held)")
      .def_readwrite("rate_guard", &DynamicControllerParams::rate_guard)
      .def_readwrite("rate_guard_margin", &DynamicControllerParams::rate_guard_margin)
      .def_readwrite("rate_guard_change_margin", &DynamicControllerParams::rate_guard_change_margin,
                     "e: the guard's box shrinks by e * max_j |T y_j| / u_max_j")
      .def_readwrite("period", &DynamicControllerParams::period, "s")
      .def_readwrite("contact_speed_guard", &DynamicControllerParams::contact_speed_guard)
      .def_readwrite("contact_stiffness", &DynamicControllerParams::contact_stiffness, "N/m")
      .def_readwrite("contact_damping", &DynamicControllerParams::contact_damping, "N s/m")
      .def_readwrite("contact_braking", &DynamicControllerParams::contact_braking, "m/s^2")
      .def_readwrite("contact_force_margin", &DynamicControllerParams::contact_force_margin,
                     "N: F_max - F_d, bounds the touch-down's normal speed by it / sqrt(K_e m_N); 0 = none")
      .def_readwrite("force_adaptation", &DynamicControllerParams::force_adaptation)
      .def("validate", &DynamicControllerParams::validate)
      .def("copy", [](const DynamicControllerParams& p) { return DynamicControllerParams(p); })
      .def("__repr__", [](const py::object& self) {
        return fieldRepr(self, "DynamicControllerParams",
                         {"pi2", "cross_gain", "cross_term", "cross_epsilon", "field_rate", "fd_step", "compensate_contact",
                          "midpoint_torque", "rate_guard", "rate_guard_margin", "rate_guard_change_margin", "period", "contact_speed_guard", "contact_stiffness",
                          "contact_damping", "contact_braking", "contact_force_margin", "force_adaptation",
                          "kinematic"});
      });

  // ------------------------------------------------------------------ kinematic controller
  py::class_<KinematicOutput>(m, "KinematicOutput", "One output of the kinematic controller (a copy).")
      .def_readonly("status", &KinematicOutput::status)
      .def_readonly("f", &KinematicOutput::f, "unsaturated field")
      .def_readonly("f_new", &KinematicOutput::f_new, "after the saturation")
      .def_readonly("qd_cmd", &KinematicOutput::qd_cmd, "joint-rate command, rad/s")
      .def_readonly("saturated", &KinematicOutput::saturated, "-1 lower bound, +1 upper bound, 0 inside")
      .def_readonly("n_saturated", &KinematicOutput::n_saturated)
      .def_readonly("bad_joint", &KinematicOutput::bad_joint)
      .def("__repr__", [](const KinematicOutput& o) {
        return std::string("<KinematicOutput status=") + toString(o.status) +
               " n_saturated=" + std::to_string(o.n_saturated) + ">";
      });

  py::class_<KinematicController>(m, "KinematicController",
                                  "Proposition 1: f = -k1 grad V - D, saturated so |qd_cmd_i| <= u_max_i")
      .def(py::init<const RobotModel&, const Scene&, std::optional<BeltZone>, const KinematicControllerParams&>(),
           py::arg("model"), py::arg("scene"), py::arg("belt") = py::none(),
           py::arg("params") = KinematicControllerParams())
      .def(
          "validate_reference",
          [](const KinematicController& self, const py::object& qd_d) {
            self.validateReference(vectorArg(qd_d, self.dof(), "qd_d"));
          },
          py::arg("qd_d"))
      .def(
          "compute",
          [](KinematicController& self, NavigationMode mode, const py::object& q, const py::object& q_d,
             const py::object& qd_d) {
            const RobotModel& model = self.navigation().model();
            const Eigen::VectorXd qv = configurationArg(model, q, "q"), qdv = configurationArg(model, q_d, "q_d"),
                                  qddv = configurationArg(model, qd_d, "qd_d");
            if (mode == NavigationMode::B && !self.navigation().belt()) {
              throw py::value_error("KinematicController.compute: mode B needs a belt zone (construct with belt=...)");
            }
            return KinematicOutput(self.compute(mode, qv, qdv, qddv));
          },
          py::arg("mode"), py::arg("q"), py::arg("q_d"), py::arg("qd_d"))
      .def_property_readonly("last", [](const KinematicController& self) { return KinematicOutput(self.last()); })
      .def_property_readonly("navigation", py::overload_cast<>(&KinematicController::navigation),
                             py::return_value_policy::reference_internal)
      .def_property_readonly("params", [](const KinematicController& self) { return self.params(); })
      .def_property_readonly("velocity_limit",
                             [](const KinematicController& self) { return Eigen::VectorXd(self.velocityLimit()); })
      .def_property_readonly("dof", &KinematicController::dof);

  // ------------------------------------------------------------------ dynamic controller
  py::class_<DynamicDiagnostics>(m, "DynamicDiagnostics", "One step of the dynamic controller (a copy).")
      .def_readonly("status", &DynamicDiagnostics::status)
      .def_readonly("xi", &DynamicDiagnostics::xi)
      .def_readonly("pi1", &DynamicDiagnostics::pi1)
      .def_readonly("U", &DynamicDiagnostics::U)
      .def_readonly("y", &DynamicDiagnostics::y)
      .def_readonly("tau", &DynamicDiagnostics::tau)
      .def_readonly("f_new", &DynamicDiagnostics::f_new)
      .def_readonly("saturated", &DynamicDiagnostics::saturated)
      .def_readonly("n_saturated", &DynamicDiagnostics::n_saturated)
      .def_readonly("kinks", &DynamicDiagnostics::kinks)
      .def_readonly("guarded", &DynamicDiagnostics::guarded)
      .def_readonly("contact_limited", &DynamicDiagnostics::contact_limited)
      .def_readonly("contact_speed_limit", &DynamicDiagnostics::contact_speed_limit, "m/s, inf when not evaluated")
      .def_readonly("xi_norm", &DynamicDiagnostics::xi_norm)
      .def_readonly("V", &DynamicDiagnostics::V)
      .def_readonly("phi", &DynamicDiagnostics::phi)
      .def_readonly("dV_dt", &DynamicDiagnostics::dV_dt)
      .def_readonly("violated", &DynamicDiagnostics::violated)
      .def_readonly("violated_index", &DynamicDiagnostics::violated_index);

  py::class_<DynamicController>(m, "DynamicController",
                                "Proposition 2: backstepping on Proposition 1, then computed torque")
      .def(py::init<const RobotModel&, const Scene&, std::optional<BeltZone>, const DynamicControllerParams&>(),
           py::arg("model"), py::arg("scene"), py::arg("belt") = py::none(),
           py::arg("params") = DynamicControllerParams())
      .def(
          "step",
          [](DynamicController& self, NavigationMode mode, const py::object& q, const py::object& qd,
             const py::object& q_d, const py::object& qd_d, const py::object& qdd_d, const py::object& force) {
            const int n = self.dof();
            const Eigen::VectorXd qv = vectorArg(q, n, "q"), qdv = vectorArg(qd, n, "qd"),
                                  q_dv = vectorArg(q_d, n, "q_d"), qd_dv = vectorArg(qd_d, n, "qd_d"),
                                  qdd_dv = vectorArg(qdd_d, n, "qdd_d");
            const Eigen::Vector3d f = vector3Arg(force, "force");
            if (mode == NavigationMode::B && !self.kinematic().navigation().belt()) {
              throw py::value_error("DynamicController.step: mode B needs a belt zone (construct with belt=...)");
            }
            Eigen::VectorXd tau(n);
            const DynamicDiagnostics& d = self.step(mode, qv, qdv, q_dv, qd_dv, qdd_dv, f, tau);
            return py::make_tuple(tau, DynamicDiagnostics(d));
          },
          py::arg("mode"), py::arg("q"), py::arg("qd"), py::arg("q_d"), py::arg("qd_d"), py::arg("qdd_d"),
          py::arg("force") = py::make_tuple(0.0, 0.0, 0.0), "one control period: returns (tau, diagnostics)")
      .def_property_readonly("params", [](const DynamicController& self) { return self.params(); })
      .def_property_readonly("dof", &DynamicController::dof);

  // ------------------------------------------------------------------ task plan
  // Trajectories and paths are immutable: the bindings hand out and take copies.
  py::class_<TaskMove>(m, "TaskMove", "A move in contact: a lifted route, its surface path and the hold at its end.")
      .def(py::init([](const JointTrajectory& path, const SurfacePath& surface_path, double hold) {
             return TaskMove{std::make_shared<const JointTrajectory>(path),
                             std::shared_ptr<const SurfacePath>(surface_path.clone()), hold};
           }),
           py::arg("path"), py::arg("surface_path"), py::arg("hold") = 1.0)
      .def_property_readonly("path", [](const TaskMove& mv) { return JointTrajectory(*mv.path); })
      .def_property_readonly("surface_path", [](const TaskMove& mv) { return mv.surface_path->clone(); })
      .def_readwrite("hold", &TaskMove::hold, "s at the route's end")
      .def_property_readonly("duration", &TaskMove::duration, "the route's duration + hold (s)");
  py::class_<TaskPlan> plan(m, "TaskPlan",
                            "The task sequence: approach (mode A) -> stabilize at q_target -> moves -> track path. "
                            "Keyword-constructible.");
  plan.def(py::init([](const py::kwargs& kw) { return kwConstruct<TaskPlan>(kw); }))
      .def_readwrite("q_target", &TaskPlan::q_target, "destination on g' (rad)")
      .def_readwrite("q_above", &TaskPlan::q_above,
                     "the soft touch-down's hover configuration (rad; empty: touch down where the approach meets the belt)")
      .def_readwrite("above_radius", &TaskPlan::above_radius, "m: within it of the hover point the descent begins")
      .def_readwrite("approach_timeout", &TaskPlan::approach_timeout, "s")
      .def_readwrite("stabilize_duration", &TaskPlan::stabilize_duration, "s")
      .def_property(
          "path",
          [](const TaskPlan& p) -> py::object {
            if (!p.path) return py::none();
            // A copy: pybind11 holders differ between modules' bindings; JointTrajectory is
            // immutable, so a copy is the same reference.
            return py::cast(JointTrajectory(*p.path));
          },
          [](TaskPlan& p, const py::object& traj) {
            if (traj.is_none()) {
              p.path.reset();
            } else {
              p.path = std::make_shared<const JointTrajectory>(traj.cast<const JointTrajectory&>());
            }
          },
          "tracking reference (JointTrajectory starting at q_target), or None")
      .def_property(
          "surface_path",
          [](const TaskPlan& p) -> py::object {
            if (!p.surface_path) return py::none();
            return py::cast(p.surface_path->clone());  // paths are immutable: a copy is the same path
          },
          [](TaskPlan& p, const py::object& path) {
            if (path.is_none()) {
              p.surface_path.reset();
            } else {
              p.surface_path = std::shared_ptr<const SurfacePath>(path.cast<const SurfacePath&>().clone());
            }
          },
          "the SurfacePath lifted into `path` (the task-space target of Track), or None")
      .def_readwrite("path_parameter", &TaskPlan::path_parameter,
                     "u of the path at every sample of `path` (LiftedPath.u_samples), or empty: the smoothstep")
      .def_readwrite("moves", &TaskPlan::moves, "moves in contact after the stabilization (a list of TaskMove)")
      .def_property_readonly("moves_duration", &TaskPlan::movesDuration, "every move with its hold (s)")
      .def_readwrite("track_settle", &TaskPlan::track_settle, "s")
      .def_readwrite("path_laps", &TaskPlan::path_laps, "times the (closed) path is tracked back to back, >= 1")
      .def_property_readonly("track_duration", &TaskPlan::trackDuration, "path_laps x the path's duration (s)")
      .def("validate", &TaskPlan::validate, py::arg("dof"))
      .def("__repr__", [](const TaskPlan& p) {
        std::ostringstream o;
        o << "<TaskPlan approach_timeout=" << p.approach_timeout << " stabilize_duration=" << p.stabilize_duration
          << " path=" << (p.path ? std::to_string(p.path->duration()) + " s" : std::string("None"))
          << " track_settle=" << p.track_settle << ">";
        return o.str();
      });
}

}  // namespace surfctl::python
