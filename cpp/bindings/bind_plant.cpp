// Plants: OdePlant (the ODE physics with the compliant surface and the force sensor),
// its options, events and sensor reading, and DoubleIntegratorPlant (q̈ = y).
//
// State and readings come back as numpy copies (a reading stays valid after the next
// step). Wrong array lengths are ValueErrors naming the argument and the expected
// length; NaN/inf entries and out-of-range options are ValueErrors from the C++ checks
// (std::invalid_argument), and a rejected call leaves the plant unchanged.
#include <pybind11/stl.h>

#include <sstream>
#include <string>
#include <typeinfo>
#include <vector>

#include "array_checks.hpp"
#include "bindings.hpp"
#include "surfctl/plant/double_integrator_plant.hpp"
#include "surfctl/plant/ode_plant.hpp"

namespace surfctl::python {

namespace {


/// Set each keyword as an attribute of `obj` (a bound struct), rejecting names the class
/// does not have: a typo is a TypeError, not a silently ignored option.
void applyKeywords(py::object& obj, const py::kwargs& kwargs, const char* what) {
  const py::object cls = py::type::of(obj);
  for (const auto& item : kwargs) {
    const std::string key = py::str(item.first);
    if (key.rfind('_', 0) == 0 || !py::hasattr(cls, key.c_str())) {
      throw py::type_error(std::string(what) + "() got an unexpected keyword argument '" + key + "'");
    }
    obj.attr(key.c_str()) = item.second;
  }
}

const char* eventTypeName(PlantEventType t) {
  switch (t) {
    case PlantEventType::LinkObstacleCollision: return "LINK_OBSTACLE_COLLISION";
    case PlantEventType::LinkSurfaceCollision: return "LINK_SURFACE_COLLISION";
    case PlantEventType::TipObstacleCollision: return "TIP_OBSTACLE_COLLISION";
    case PlantEventType::LinkLinkCollision: return "LINK_LINK_COLLISION";
    case PlantEventType::NonFiniteState: return "NON_FINITE_STATE";
  }
  return "?";
}

void bindOptions(py::module_& m) {
  py::enum_<GyroscopicTerm>(m, "GyroscopicTerm",
                            "MIDPOINT: the energy-keeping midpoint rule (default); ODE_IMPLICIT: ODE's own step")
      .value("MIDPOINT", GyroscopicTerm::Midpoint)
      .value("ODE_IMPLICIT", GyroscopicTerm::OdeImplicit);
  py::class_<OdePlantOptions>(m, "OdePlantOptions",
                              "Options of OdePlant; keyword-constructible, e.g. OdePlantOptions(stiffness=500.0). "
                              "Validated when the plant is built.")
      .def(py::init([](const py::kwargs& kwargs) {
        py::object obj = py::cast(OdePlantOptions(), py::return_value_policy::move);
        applyKeywords(obj, kwargs, "OdePlantOptions");
        return obj.cast<OdePlantOptions>();
      }))
      .def_readwrite("stiffness", &OdePlantOptions::stiffness, "K_e (N/m), > 0")
      .def_readwrite("damping", &OdePlantOptions::damping, "c_e (N s/m), >= 0")
      .def_readwrite("tip_radius", &OdePlantOptions::tip_radius, "r_tip (m), > 0")
      .def_readwrite("period", &OdePlantOptions::period, "control period T (s), > 0")
      .def_readwrite("substeps", &OdePlantOptions::substeps, "ODE steps per period, >= 1")
      .def_readwrite("friction", &OdePlantOptions::friction, "Coulomb mu, >= 0 (0: frictionless)")
      .def_readwrite("quick_step", &OdePlantOptions::quick_step, "dWorldQuickStep instead of dWorldStep")
      .def_readwrite("quick_step_iterations", &OdePlantOptions::quick_step_iterations)
      .def_readwrite("joint_damping", &OdePlantOptions::joint_damping, "viscous joint damping, >= 0")
      .def_readwrite("joint_erp", &OdePlantOptions::joint_erp, "ODE ERP of the joint constraints, (0, 1]")
      .def_readwrite("gyroscopic", &OdePlantOptions::gyroscopic, "how the bodies' gyroscopic torque is integrated")
      .def_readwrite("noise_seed", &OdePlantOptions::noise_seed, "seed of the plant's own randomness (QuickStep's constraint order)")
      .def_readwrite("force_filter_cutoff", &OdePlantOptions::force_filter_cutoff, "low-pass cutoff (Hz), 0 = off")
      .def("__repr__", [](const OdePlantOptions& o) {
        std::ostringstream s;
        s << "OdePlantOptions(stiffness=" << o.stiffness << ", damping=" << o.damping << ", tip_radius=" << o.tip_radius
          << ", period=" << o.period << ", substeps=" << o.substeps << ", friction=" << o.friction
          << ", quick_step=" << (o.quick_step ? "True" : "False") << ", joint_damping=" << o.joint_damping
          << ", force_filter_cutoff=" << o.force_filter_cutoff << ")";
        return s.str();
      });
}

void bindSensorAndEvents(py::module_& m) {
  py::enum_<PlantEventType>(m, "PlantEventType")
      .value("LINK_OBSTACLE_COLLISION", PlantEventType::LinkObstacleCollision)
      .value("LINK_SURFACE_COLLISION", PlantEventType::LinkSurfaceCollision)
      .value("TIP_OBSTACLE_COLLISION", PlantEventType::TipObstacleCollision)
      .value("LINK_LINK_COLLISION", PlantEventType::LinkLinkCollision)
      .value("NON_FINITE_STATE", PlantEventType::NonFiniteState);

  py::class_<PlantEvent>(m, "PlantEvent",
                         "A touching pair in one control period: body_sphere -1 is the tool tip; other is the "
                         "obstacle index, -1 for the surface, or the other body sphere")
      .def_readonly("type", &PlantEvent::type)
      .def_readonly("step", &PlantEvent::step)
      .def_readonly("substep", &PlantEvent::substep)
      .def_readonly("body_sphere", &PlantEvent::body_sphere)
      .def_readonly("other", &PlantEvent::other)
      .def_readonly("depth", &PlantEvent::depth)
      .def("__repr__", [](const PlantEvent& e) {
        std::ostringstream s;
        s << "<PlantEvent " << eventTypeName(e.type) << " step=" << e.step << " substep=" << e.substep
          << " body_sphere=" << e.body_sphere << " other=" << e.other << " depth=" << e.depth << ">";
        return s.str();
      });

  py::class_<ForceSensorReading>(m, "ForceSensorReading",
                                 "The force sensor after a period: force/torque the tool applies to the surface "
                                 "(world frame, mean over the sub-steps), normal_force > 0 when pressing")
      .def_property_readonly("force", [](const ForceSensorReading& s) { return Eigen::Vector3d(s.force); })
      .def_property_readonly("torque", [](const ForceSensorReading& s) { return Eigen::Vector3d(s.torque); })
      .def_readonly("normal_force", &ForceSensorReading::normal_force)
      .def_property_readonly("force_true", [](const ForceSensorReading& s) { return Eigen::Vector3d(s.force_true); })
      .def_property_readonly("torque_true", [](const ForceSensorReading& s) { return Eigen::Vector3d(s.torque_true); })
      .def_readonly("normal_force_true", &ForceSensorReading::normal_force_true)
      .def_property_readonly("normal", [](const ForceSensorReading& s) { return Eigen::Vector3d(s.normal); })
      .def_readonly("penetration", &ForceSensorReading::penetration)
      .def_readonly("gap", &ForceSensorReading::gap)
      .def_readonly("in_contact", &ForceSensorReading::in_contact)
      .def_readonly("contact_substeps", &ForceSensorReading::contact_substeps);
}

std::vector<PlantEvent> eventList(const OdePlant& p) { return std::vector<PlantEvent>(p.events(), p.events() + p.eventCount()); }

void bindOdePlant(py::module_& m) {
  py::class_<OdePlant>(m, "OdePlant",
                       "The ODE plant: the model's links as ODE bodies and hinges, joint torques held for one "
                       "control period over `substeps` ODE steps, the surface as a soft contact of stiffness K_e, "
                       "and a force sensor. Options come from `options` (an OdePlantOptions), then from the "
                       "keywords (stiffness, damping, tip_radius, period, substeps, friction, ...).")
      .def(py::init([](const RobotModel& model, const Surface& surface, const py::object& stiffness,
                       const py::object& options, const std::vector<BodySphere>& body_spheres,
                       const std::vector<EllipsoidObstacle>& obstacles, const py::kwargs& kwargs) {
             py::object opt = options.is_none() ? py::cast(OdePlantOptions(), py::return_value_policy::move)
                                                : py::cast(options.cast<OdePlantOptions>(), py::return_value_policy::move);
             if (!stiffness.is_none()) opt.attr("stiffness") = stiffness;
             applyKeywords(opt, kwargs, "OdePlant");
             return std::make_unique<OdePlant>(model, surface, opt.cast<OdePlantOptions>(), body_spheres, obstacles);
           }),
           py::arg("model"), py::arg("surface"), py::arg("stiffness") = py::none(), py::kw_only(),
           py::arg("options") = py::none(), py::arg("body_spheres") = std::vector<BodySphere>(),
           py::arg("obstacles") = std::vector<EllipsoidObstacle>())
      .def_property_readonly("dof", &OdePlant::dof)
      .def_property_readonly("options", [](const OdePlant& p) { return p.options(); })
      .def_property_readonly("period", &OdePlant::period)
      .def_property_readonly("substeps", &OdePlant::substeps)
      .def_property_readonly("substep_size", &OdePlant::substepSize)
      .def_property_readonly("body_spheres", &OdePlant::bodySpheres)
      .def_property_readonly("obstacle_count", &OdePlant::obstacleCount)
      .def(
          "set_state",
          [](OdePlant& p, const py::object& q, const py::object& qd) {
            p.setState(vectorArg(q, p.dof(), "q"), vectorArg(qd, p.dof(), "qd"));
          },
          py::arg("q"), py::arg("qd"), "place the bodies by forward kinematics; resets the sensor and events")
      .def(
          "step", [](OdePlant& p, const py::object& tau) { p.step(vectorArg(tau, p.dof(), "tau")); }, py::arg("tau"),
          "one control period with the joint torques held")
      .def_property_readonly("q", [](const OdePlant& p) { return Eigen::VectorXd(p.q()); })
      .def_property_readonly("qd", [](const OdePlant& p) { return Eigen::VectorXd(p.qd()); })
      .def_property_readonly("time", &OdePlant::time)
      .def_property_readonly("step_count", &OdePlant::stepCount)
      .def_property_readonly("force_sensor", [](const OdePlant& p) { return p.forceSensor(); })
      .def_property_readonly("contact_force", [](const OdePlant& p) { return Eigen::Vector3d(p.contactForce()); },
                             "force the tool applies to the surface (N, world), mean over the last period")
      .def_property_readonly("contact_wrench", [](const OdePlant& p) { return Eigen::Matrix<double, 6, 1>(p.contactWrench()); },
                             "(force, torque about the tool point), world frame")
      .def_property_readonly("normal_force", &OdePlant::normalForce, "N, > 0 when pressing")
      .def_property_readonly("penetration", &OdePlant::penetration, "m, >= 0, at the end of the period")
      .def_property_readonly("in_contact", &OdePlant::inContact)
      .def_property_readonly("max_velocity_ratios", [](const OdePlant& p) { return Eigen::VectorXd(p.maxVelocityRatios()); },
                             "per joint, max over the last period's sub-steps of |qd_i| / u_max,i")
      .def_property_readonly("events", &eventList, "events of the last period (list of PlantEvent)")
      .def_property_readonly("total_event_count", &OdePlant::totalEventCount)
      .def_property_readonly("body_count", &OdePlant::bodyCount)
      .def(
          "body_pose",
          [](const OdePlant& p, int body) {
            if (body < 0 || body >= p.bodyCount()) {
              throw py::index_error("body " + std::to_string(body) + " outside [0, " + std::to_string(p.bodyCount()) + ")");
            }
            return Eigen::Matrix4d(p.bodyPose(body).matrix());
          },
          py::arg("body"), "4x4 world pose of an ODE body frame (at the COM, link axes)")
      .def(
          "body_link",
          [](const OdePlant& p, int body) {
            if (body < 0 || body >= p.bodyCount()) throw py::index_error("body " + std::to_string(body) + " out of range");
            return p.bodyLink(body);
          },
          py::arg("body"))
      .def_property_readonly("tip_position", &OdePlant::tipPosition)
      .def_property_readonly("kinetic_energy", &OdePlant::kineticEnergy)
      .def_property_readonly("potential_energy", &OdePlant::potentialEnergy)
      .def("__repr__", [](const OdePlant& p) {
        std::ostringstream s;
        s << "<OdePlant dof=" << p.dof() << " K_e=" << p.options().stiffness << " t=" << p.time() << ">";
        return s.str();
      });
}

void bindDoubleIntegrator(py::module_& m) {
  py::class_<DoubleIntegratorPlant>(m, "DoubleIntegratorPlant",
                                    "q'' = y, integrated exactly over each period with y held")
      .def(py::init<int, double>(), py::arg("dof"), py::arg("period") = 0.0025)
      .def_property_readonly("dof", &DoubleIntegratorPlant::dof)
      .def_property_readonly("period", &DoubleIntegratorPlant::period)
      .def(
          "set_state",
          [](DoubleIntegratorPlant& p, const py::object& q, const py::object& qd) {
            p.setState(vectorArg(q, p.dof(), "q"), vectorArg(qd, p.dof(), "qd"));
          },
          py::arg("q"), py::arg("qd"))
      .def(
          "step", [](DoubleIntegratorPlant& p, const py::object& y) { p.step(vectorArg(y, p.dof(), "y")); },
          py::arg("y"), "one period with the joint accelerations y held")
      .def_property_readonly("q", [](const DoubleIntegratorPlant& p) { return Eigen::VectorXd(p.q()); })
      .def_property_readonly("qd", [](const DoubleIntegratorPlant& p) { return Eigen::VectorXd(p.qd()); })
      .def_property_readonly("time", &DoubleIntegratorPlant::time)
      .def_property_readonly("step_count", &DoubleIntegratorPlant::stepCount)
      .def_property_readonly("max_velocity_ratios",
                             [](const DoubleIntegratorPlant& p) { return Eigen::VectorXd(p.maxVelocityRatios()); },
                             "per joint, max over the last period of |qd_i| / u_max,i (0 without limits)");
}

}  // namespace

void bind_plant(py::module_& m) {
  bindOptions(m);
  bindSensorAndEvents(m);
  bindOdePlant(m);
  bindDoubleIntegrator(m);
}

}  // namespace surfctl::python
