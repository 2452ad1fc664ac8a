// Navigation: the navigation functions φ_A and φ_B (their modes, forms and factors), their
// parameters and one evaluation's result (a copy, valid after the next call).
//
// NavigationParams is keyword-constructible (`NavigationParams(kappa=3.0)`); every field is
// a read-write attribute, and an unknown keyword is a TypeError naming it.
#include <cmath>

#include <pybind11/stl.h>

#include "array_checks.hpp"
#include "bindings.hpp"
#include "struct_helpers.hpp"
#include "surfctl/navigation/navigation_function.hpp"

namespace surfctl::python {

void bind_navigation(py::module_& m) {
  py::enum_<NavigationMode>(m, "NavigationMode", "A: reach the surface; B: move on it (inside the belt zone)")
      .value("A", NavigationMode::A)
      .value("B", NavigationMode::B);
  py::enum_<NavigationForm>(m, "NavigationForm",
                            "RIMON_KODITSCHEK: phi = gamma/(gamma^k + beta)^(1/k) (default); PAPER: as printed")
      .value("RIMON_KODITSCHEK", NavigationForm::RimonKoditschek)
      .value("PAPER", NavigationForm::Paper);
  py::enum_<NavigationFactor>(m, "NavigationFactor", "Which factor of beta (for logs and invalid evaluations)")
      .value("NONE", NavigationFactor::None)
      .value("WORKSPACE", NavigationFactor::Workspace)
      .value("JOINT_LIMITS", NavigationFactor::JointLimits)
      .value("SINGULARITY", NavigationFactor::Singularity)
      .value("OBSTACLE", NavigationFactor::Obstacle)
      .value("BELT", NavigationFactor::Belt)
      .value("BORDER", NavigationFactor::Border)
      .value("HOVER", NavigationFactor::Hover)
      .value("DENOMINATOR", NavigationFactor::Denominator)
      .def_property_readonly("description", [](NavigationFactor f) { return std::string(toString(f)); });

  py::class_<NavigationParams> nav_params(m, "NavigationParams",
                                          "Navigation function parameters (docs/design.md §3); keyword-constructible.");
  nav_params
      .def(py::init([](const py::kwargs& kw) { return kwConstruct<NavigationParams>(kw); }))
      .def_readwrite("form", &NavigationParams::form)
      .def_readwrite("kappa", &NavigationParams::kappa)
      .def_readwrite("log_reshape", &NavigationParams::log_reshape)
      .def_readwrite("w_h", &NavigationParams::w_h, "1/m^2")
      .def_readwrite("obstacle_influence", &NavigationParams::obstacle_influence, "m")
      .def_readwrite("joint_limit_influence", &NavigationParams::joint_limit_influence)
      .def_readwrite("workspace_margin", &NavigationParams::workspace_margin)
      .def_readwrite("singularity_avoidance", &NavigationParams::singularity_avoidance)
      .def_readwrite("manipulability_floor", &NavigationParams::manipulability_floor, "m^6")
      .def_readwrite("manipulability_range", &NavigationParams::manipulability_range, "m^6")
      .def("validate", &NavigationParams::validate)
      .def("copy", [](const NavigationParams& p) { return NavigationParams(p); })
      .def("__repr__", [](const py::object& self) {
        return fieldRepr(self, "NavigationParams",
                         {"form", "kappa", "log_reshape", "w_h", "obstacle_influence", "joint_limit_influence",
                          "workspace_margin", "singularity_avoidance", "manipulability_floor",
                          "manipulability_range"});
      });

  // ------------------------------------------------------------------ navigation function
  py::class_<NavigationEvaluation>(m, "NavigationEvaluation", "One evaluation of the navigation function (a copy).")
      .def_readonly("valid", &NavigationEvaluation::valid)
      .def_readonly("violated", &NavigationEvaluation::violated)
      .def_readonly("violated_index", &NavigationEvaluation::violated_index)
      .def_readonly("value_finite", &NavigationEvaluation::value_finite)
      .def_readonly("V", &NavigationEvaluation::V)
      .def_readonly("phi", &NavigationEvaluation::phi)
      .def_readonly("gamma", &NavigationEvaluation::gamma)
      .def_readonly("beta", &NavigationEvaluation::beta)
      .def_readonly("dV_dt", &NavigationEvaluation::dV_dt)
      .def_readonly("grad", &NavigationEvaluation::grad, "grad_z V")
      .def_readonly("beta_workspace", &NavigationEvaluation::beta_workspace)
      .def_readonly("beta_joint_limits", &NavigationEvaluation::beta_joint_limits)
      .def_readonly("beta_singularity", &NavigationEvaluation::beta_singularity)
      .def_readonly("beta_belt", &NavigationEvaluation::beta_belt)
      .def_readonly("beta_obstacle_min", &NavigationEvaluation::beta_obstacle_min)
      .def_readonly("beta_obstacle_argmin", &NavigationEvaluation::beta_obstacle_argmin)
      .def_readonly("manipulability", &NavigationEvaluation::manipulability)
      .def_readonly("h", &NavigationEvaluation::h)
      .def_readonly("min_clearance", &NavigationEvaluation::min_clearance)
      .def_readonly("min_clearance_pair", &NavigationEvaluation::min_clearance_pair)
      .def("__repr__", [](const NavigationEvaluation& e) {
        std::ostringstream o;
        o << "<NavigationEvaluation valid=" << (e.valid ? "True" : "False") << " V=" << e.V << " phi=" << e.phi
          << " violated=" << toString(e.violated) << ">";
        return o.str();
      });

  py::class_<NavigationFunction>(m, "NavigationFunction",
                                 "phi_A / phi_B with analytic gradient and dV/dt (docs/design.md §3). Owns copies of the "
                                 "model and the scene.")
      .def(py::init<const RobotModel&, const Scene&, std::optional<BeltZone>, const NavigationParams&>(),
           py::arg("model"), py::arg("scene"), py::arg("belt") = py::none(),
           py::arg("params") = NavigationParams())
      .def(
          "evaluate",
          [](NavigationFunction& self, NavigationMode mode, const py::object& q, const py::object& q_d,
             const py::object& qd_d) {
            const RobotModel& model = self.model();
            const Eigen::VectorXd qv = configurationArg(model, q, "q"), qdv = configurationArg(model, q_d, "q_d"),
                                  qddv = configurationArg(model, qd_d, "qd_d");
            if (mode == NavigationMode::B && !self.belt()) {
              throw py::value_error("NavigationFunction.evaluate: mode B needs a belt zone (construct with belt=...)");
            }
            return NavigationEvaluation(self.evaluate(mode, qv, qdv, qddv));
          },
          py::arg("mode"), py::arg("q"), py::arg("q_d"), py::arg("qd_d"),
          "V, phi, grad_z V, dV/dt and the factors at q for the destination (q_d, qd_d)")
      .def_property(
          "hover_barrier", &NavigationFunction::hoverBarrier,
          [](NavigationFunction& self, double d) {
            if (!std::isfinite(d) || d < 0.0) {
              throw py::value_error("NavigationFunction.hover_barrier: got " + std::to_string(d) +
                                    ", expected a finite influence distance >= 0 (0: no barrier)");
            }
            self.setHoverBarrier(d);
          },
          "d_H (m) of the hover barrier beta_H of mode A (0: none; docs/navigation.md §1)")
      .def_property_readonly("last", [](const NavigationFunction& self) { return NavigationEvaluation(self.last()); })
      .def_property_readonly("params", [](const NavigationFunction& self) { return self.params(); })
      .def_property_readonly("dof", &NavigationFunction::dof)
      .def_property_readonly("clearance_pair_count", [](const NavigationFunction& self) {
        return self.clearances().size();
      })
      .def(
          "clearance_pair_name",
          [](const NavigationFunction& self, int i) {
            if (i < 0 || i >= self.clearances().size()) throw py::index_error("clearance pair index out of range");
            return self.clearances().describe(i);
          },
          py::arg("i"))
      .def(
          "obstacle_factor",
          [](const NavigationFunction& self, int k) {
            if (k < 0 || k >= self.clearances().size()) throw py::index_error("clearance pair index out of range");
            return self.obstacleFactor(k);
          },
          py::arg("k"), "squashed factor s_d(c_k) of clearance pair k at the last evaluation");

}

}  // namespace surfctl::python
