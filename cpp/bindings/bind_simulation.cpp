// Simulation: the 400 Hz loop (C++) with its options, events and log.
//
// The log comes out as numpy arrays WITHOUT copying: Simulation.log_array(name) is a
// read-only view of the first log.size columns of the C++ buffer, whose base is the
// Simulation itself (the buffer lives as long as any view of it). Eigen matrices are
// column-major dof × capacity, so a matrix field is seen as shape (size, dof) with
// strides (dof·8, 8): one row per step. The buffers are allocated once at construction
// and never move, so a view taken early stays valid (it just does not grow: take a new
// view after stepping).
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cstring>
#include <optional>
#include <sstream>
#include <typeinfo>

#include "array_checks.hpp"
#include "bindings.hpp"
#include "struct_helpers.hpp"
#include "surfctl/simulation/log_digest.hpp"
#include "surfctl/simulation/run_summary.hpp"
#include "surfctl/simulation/simulation.hpp"

namespace surfctl::python {

namespace {

py::array readOnly(py::array a) {
  a.attr("setflags")(py::arg("write") = false);
  return a;
}

template <typename Scalar>
py::array vectorView(const Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& v, int size, const py::handle& owner) {
  return readOnly(py::array(py::dtype::of<Scalar>(), {static_cast<py::ssize_t>(size)},
                            {static_cast<py::ssize_t>(sizeof(Scalar))}, v.data(), owner));
}

template <typename Scalar>
py::array matrixView(const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& m, int size, const py::handle& owner) {
  const auto rows = static_cast<py::ssize_t>(m.rows());
  return readOnly(py::array(py::dtype::of<Scalar>(), {static_cast<py::ssize_t>(size), rows},
                            {static_cast<py::ssize_t>(rows * sizeof(Scalar)), static_cast<py::ssize_t>(sizeof(Scalar))},
                            m.data(), owner));
}

template <typename Scalar>
py::array fieldView(const Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& v, int size, const py::handle& owner) {
  return vectorView(v, size, owner);
}
template <typename Scalar>
py::array fieldView(const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& m, int size, const py::handle& owner) {
  return matrixView(m, size, owner);
}

py::array logArray(const py::object& self_obj, const std::string& name) {
  const Simulation& sim = self_obj.cast<const Simulation&>();
  const SimulationLog& L = sim.log();
  const int n = L.size;
  const py::handle owner = self_obj;
#define SURFCTL_LOG_VIEW(field, type, width, unit, doc) \
  if (name == #field) return fieldView(L.field, n, owner);
  SURFCTL_SIMULATION_LOG_FIELDS(SURFCTL_LOG_VIEW)
#undef SURFCTL_LOG_VIEW
  std::string allowed;
  for (const LogFieldInfo& f : kSimulationLogFields) allowed += std::string(allowed.empty() ? "" : ", ") + f.name;
  throw py::key_error("Simulation.log_array: no log field '" + name + "'; fields: " + allowed);
}

/// The log's field table (log_fields.hpp) as dicts: name, dtype, width (1, 3 or "dof"), unit, doc.
py::list logFieldTable() {
  py::list out;
  for (const LogFieldInfo& f : kSimulationLogFields) {
    py::dict d;
    d["name"] = f.name;
    d["dtype"] = (f.element == LogElement::Double ? py::dtype::of<double>() : py::dtype::of<int>()).attr("name");
    if (f.width == LogWidth::Dof) {
      d["width"] = "dof";
    } else {
      d["width"] = logFieldRows(f.width, 0);
    }
    d["unit"] = f.unit;
    d["doc"] = f.doc;
    out.append(d);
  }
  return out;
}

py::object optionalStep(int step) { return step < 0 ? py::object(py::none()) : py::object(py::int_(step)); }

}  // namespace

void bind_simulation(py::module_& m) {
  m.def("log_fields", &logFieldTable,
        "the log's fields, in order: list of dicts with name, dtype ('float64' or 'int32'), width (1, 3 or 'dof'), "
        "unit and doc");
  py::enum_<PlantKind>(m, "PlantKind")
      .value("ODE", PlantKind::Ode)
      .value("DOUBLE_INTEGRATOR", PlantKind::DoubleIntegrator)
      .value("KINEMATIC", PlantKind::Kinematic);
  py::enum_<ControllerKind>(m, "ControllerKind")
      .value("DYNAMIC", ControllerKind::Dynamic)
      .value("KINEMATIC", ControllerKind::Kinematic);

  // OdePlantOptions is bound by bind_plant.cpp, which module.cpp calls first.

  // ---- faults (docs/robustness.md): keyword-constructible value types
  py::class_<SensorFaults>(m, "SensorFaults",
                           "What the controller reads differs from the truth: Gaussian noise on q, qd, the force; a "
                           "force dropout window; periodic one-sample force spikes. Keyword-constructible.")
      .def(py::init([](const py::kwargs& kw) { return kwConstruct<SensorFaults>(kw); }))
      .def_readwrite("q_noise_std", &SensorFaults::q_noise_std, "rad")
      .def_readwrite("qd_noise_std", &SensorFaults::qd_noise_std, "rad/s")
      .def_readwrite("force_noise_std", &SensorFaults::force_noise_std, "N per component")
      .def_readwrite("seed", &SensorFaults::seed)
      .def_readwrite("force_dropout_start", &SensorFaults::force_dropout_start, "s")
      .def_readwrite("force_dropout_duration", &SensorFaults::force_dropout_duration, "s (0 = none)")
      .def_readwrite("force_spike_start", &SensorFaults::force_spike_start, "s")
      .def_readwrite("force_spike_interval", &SensorFaults::force_spike_interval, "s (0 = none)")
      .def_readwrite("force_spike", &SensorFaults::force_spike, "N, world, added for one period")
      .def("any", &SensorFaults::any);
  py::class_<PlantMismatch>(m, "PlantMismatch",
                            "The plant differs from the controller's model: masses, contact stiffness, surface "
                            "position. Keyword-constructible.")
      .def(py::init([](const py::kwargs& kw) { return kwConstruct<PlantMismatch>(kw); }))
      .def_readwrite("mass_scale", &PlantMismatch::mass_scale)
      .def_readwrite("stiffness_scale", &PlantMismatch::stiffness_scale)
      .def_readwrite("surface_offset", &PlantMismatch::surface_offset, "m, world")
      .def("any", &PlantMismatch::any);
  py::class_<ExternalPush>(m, "ExternalPush",
                           "An external force on a point of the arm for a time window. Keyword-constructible.")
      .def(py::init([](const py::kwargs& kw) { return kwConstruct<ExternalPush>(kw); }))
      .def_readwrite("force", &ExternalPush::force, "N, world")
      .def_readwrite("link", &ExternalPush::link, "link index, -1 = the tool point")
      .def_readwrite("point", &ExternalPush::point, "m, in the link frame")
      .def_readwrite("start", &ExternalPush::start, "s")
      .def_readwrite("duration", &ExternalPush::duration, "s (0 = none)")
      .def("any", &ExternalPush::any);
  py::class_<FaultOptions>(m, "FaultOptions", "sensor, plant and push faults (all off by default)")
      .def(py::init([](const py::kwargs& kw) { return kwConstruct<FaultOptions>(kw); }))
      .def_readwrite("sensor", &FaultOptions::sensor)
      .def_readwrite("plant", &FaultOptions::plant)
      .def_readwrite("push", &FaultOptions::push)
      .def("any", &FaultOptions::any)
      .def("validate", &FaultOptions::validate, py::arg("link_count"));
  py::class_<ForceMonitorOptions>(m, "ForceMonitorOptions",
                                  "Sensed vs predicted (K_e x penetration) normal force in contact; raises "
                                  "force_mismatch after `duration` s outside tolerance + relative_tolerance x predicted")
      .def(py::init([](const py::kwargs& kw) { return kwConstruct<ForceMonitorOptions>(kw); }))
      .def_readwrite("enabled", &ForceMonitorOptions::enabled)
      .def_readwrite("tolerance", &ForceMonitorOptions::tolerance, "N")
      .def_readwrite("relative_tolerance", &ForceMonitorOptions::relative_tolerance)
      .def_readwrite("duration", &ForceMonitorOptions::duration, "s")
      .def_readwrite("stop", &ForceMonitorOptions::stop);

  py::class_<SimulationOptions>(m, "SimulationOptions",
                                "plant (ODE / DOUBLE_INTEGRATOR / KINEMATIC), controller (DYNAMIC / KINEMATIC), ODE "
                                "options (ode.period is the control period for every plant), stop_on_collision, "
                                "max_steps (0 = enough for the task)")
      .def(py::init([](PlantKind plant, ControllerKind controller, const py::object& ode, bool stop_on_collision,
                       int max_steps) {
             SimulationOptions o;
             o.plant = plant;
             o.controller = controller;
             if (!ode.is_none()) o.ode = ode.cast<OdePlantOptions>();
             o.stop_on_collision = stop_on_collision;
             o.max_steps = max_steps;
             return o;
           }),
           py::arg("plant") = PlantKind::Ode, py::arg("controller") = ControllerKind::Dynamic,
           py::arg("ode") = py::none(), py::arg("stop_on_collision") = true, py::arg("max_steps") = 0)
      .def_readwrite("plant", &SimulationOptions::plant)
      .def_readwrite("controller", &SimulationOptions::controller)
      .def_readwrite("ode", &SimulationOptions::ode)
      .def_readwrite("stop_on_collision", &SimulationOptions::stop_on_collision)
      .def_readwrite("max_steps", &SimulationOptions::max_steps)
      .def_readwrite("log_every", &SimulationOptions::log_every, "log one row every n steps (>= 1)")
      .def_readwrite("faults", &SimulationOptions::faults)
      .def_readwrite("force_monitor", &SimulationOptions::force_monitor)
      .def("validate", &SimulationOptions::validate);

  py::enum_<SimEventType>(m, "SimEventType")
      .value("PHASE_CHANGE", SimEventType::PhaseChange)
      .value("MODE_TO_B", SimEventType::ModeToB)
      .value("MODE_TO_A", SimEventType::ModeToA)
      .value("FIRST_CONTACT", SimEventType::FirstContact)
      .value("COLLISION", SimEventType::Collision)
      .value("VELOCITY_LIMIT", SimEventType::VelocityLimit)
      .value("JOINT_LIMIT", SimEventType::JointLimit)
      .value("CLEARANCE_VIOLATION", SimEventType::ClearanceViolation)
      .value("CONTROLLER_FAULT", SimEventType::ControllerFault)
      .value("APPROACH_TIMEOUT", SimEventType::ApproachTimeout)
      .value("NON_FINITE", SimEventType::NonFinite)
      .value("SATURATION", SimEventType::Saturation)
      .value("FORCE_MISMATCH", SimEventType::ForceMismatch)
      .value("FORCE_MISMATCH_CLEARED", SimEventType::ForceMismatchCleared)
      .value("FORCE_UNREACHABLE", SimEventType::ForceUnreachable)
      .value("APPROACH_STALLED", SimEventType::ApproachStalled)
      .value("HOVER_ABANDONED", SimEventType::HoverAbandoned)
      .def_property_readonly("label", [](SimEventType t) { return std::string(toString(t)); });

  py::class_<SimEvent>(m, "SimEvent", "One event of a run: type, step, index (joint/pair/phase...), value, fatal")
      .def_readonly("type", &SimEvent::type)
      .def_property_readonly("name", [](const SimEvent& e) { return std::string(toString(e.type)); },
                             "the type's label, e.g. 'first_contact'")
      .def_readonly("step", &SimEvent::step)
      .def_readonly("index", &SimEvent::index)
      .def_readonly("value", &SimEvent::value)
      .def_readonly("fatal", &SimEvent::fatal)
      .def_readonly("body_sphere", &SimEvent::body_sphere, "collision: the body sphere (-1: the tool tip)")
      .def_readonly("other", &SimEvent::other, "collision: the other body sphere, obstacle index or -1 (surface)")
      .def_readonly("bound", &SimEvent::bound, "force_unreachable: the depth limit, m; approach_stalled: the tool's distance to the destination, m")
      .def("__repr__", [](const SimEvent& e) {
        std::ostringstream o;
        o << "<SimEvent " << toString(e.type) << " step=" << e.step << " index=" << e.index << " value=" << e.value
          << (e.fatal ? " fatal" : "") << ">";
        return o.str();
      });

  py::class_<Simulation>(m, "Simulation",
                         "The 400 Hz loop: sense -> control -> hold -> plant sub-steps -> log. Every buffer is "
                         "allocated at construction; log_array(name) views the log without copying.")
      .def(py::init([](const RobotModel& model, const Scene& scene, const BeltZone& belt, const TaskPlan& plan,
                       const DynamicControllerParams& params, const SimulationOptions& options, const py::object& q0) {
             return new Simulation(model, scene, belt, plan, params, options, vectorArg(q0, model.dof(), "q0"));
           }),
           py::arg("model"), py::arg("scene"), py::arg("belt"), py::arg("plan"), py::arg("params"),
           py::arg("options"), py::arg("q0"))
      .def("step", &Simulation::step, "one control period; False once the run is over (finished or stopped)")
      .def(
          "run",
          [](Simulation& self, const py::object& progress) {
            const bool has_progress = !progress.is_none();
            py::function fn;
            if (has_progress) fn = progress.cast<py::function>();
            // The callback runs every 400 steps; it also lets Ctrl-C interrupt the loop.
            self.run([&](int step, int capacity) {
              if (PyErr_CheckSignals() != 0) throw py::error_already_set();
              if (has_progress) fn(step, capacity);
            });
          },
          py::arg("progress") = py::none(), "step until the end; progress(step, capacity) every 400 steps")
      .def_property_readonly("finished", &Simulation::finished)
      .def_property_readonly(
          "force_work_region_reach",
          [](const Simulation& s) { return s.controller().forceAdaptation().workRegionReach(); },
          "m: the reach of the surface around the contact phases' references (geometry/normal_reach.hpp): the belt "
          "zone's inner offset stays regular there down to it (0 with the force loop off)")
      .def_property_readonly(
          "force_max_depth", [](const Simulation& s) { return s.controller().forceAdaptation().maxDepth(); },
          "m: the belt zone's bound on the adapted depth in the work region, depth_margin * reach - delta")
      .def_property_readonly(
          "force_whole_surface_max_depth",
          [](const Simulation& s) { return s.controller().forceAdaptation().wholeSurfaceMaxDepth(); },
          "m: the bound outside the work region, depth_margin * min(rho_m, the solid's half thickness) - delta")
      .def_property_readonly("stopped", &Simulation::stopped)
      .def_property_readonly("stop_reason", &Simulation::stopReason)
      .def_property_readonly("time", &Simulation::time, "s")
      .def_property_readonly("events", &Simulation::events, "list of SimEvent (a copy)")
      .def_property_readonly("dropped_events", &Simulation::droppedEvents)
      .def_property_readonly("contact_step", [](const Simulation& s) { return optionalStep(s.contactStep()); },
                             "step of the first contact, or None")
      .def_property_readonly("mode_switch_step", [](const Simulation& s) { return optionalStep(s.modeSwitchStep()); },
                             "step of the first switch to mode B, or None")
      .def("clearance_pair_name",
           [](const Simulation& s, int i) {
             if (i < 0 || i >= s.clearancePairCount()) {
               throw py::index_error("clearance pair " + std::to_string(i) + " out of range [0, " +
                                     std::to_string(s.clearancePairCount()) + ")");
             }
             return s.clearancePairName(i);
           },
           py::arg("i"))
      .def_property_readonly("clearance_pair_count", &Simulation::clearancePairCount)
      .def("collision_description", &Simulation::collisionDescription, py::arg("event"),
           "what a collision event touched: \"link 'link2' and link 'link5'\"")
      .def_property_readonly("options", [](const Simulation& s) { return s.options(); })
      .def_property_readonly("log_size", [](const Simulation& s) { return s.log().size; })
      .def_property_readonly("log_capacity", [](const Simulation& s) { return s.log().capacity; })
      .def_property_readonly("max_steps", &Simulation::maxSteps, "steps the run may take")
      .def_property_readonly("step_count", &Simulation::stepCount, "steps taken")
      .def_property_readonly_static("log_fields",
                                    [](const py::object&) {
                                      std::vector<std::string> names;
                                      for (const LogFieldInfo& f : kSimulationLogFields) names.emplace_back(f.name);
                                      return names;
                                    })
      .def(
          "log_digest", [](const Simulation& self) { return logDigest(self).toString(); },
          "the run's digest (logDigest: every log column but the wall clock, every event, how it ended), "
          "e.g. '4893f7a8e2285a0c rows=10363 events=22'")
      .def("log_array", &logArray, py::arg("name"),
           "read-only numpy view of the log field (no copy): (size,) or (size, n); the Simulation is its base")
      .def(
          "summary",
          [](const Simulation& self, double desired_force, double max_force, std::optional<bool> body_model_complete) {
            SummaryOptions options;
            options.desired_force = desired_force;
            options.max_force = max_force;
            options.body_model = !body_model_complete ? BodyModelStatus::Unknown
                                 : *body_model_complete ? BodyModelStatus::Complete
                                                        : BodyModelStatus::Incomplete;
            const RunSummary s = summarizeRun(self, options);
            py::dict out;
            out["max_joint_velocity_ratio"] = s.max_joint_velocity_ratio;
            out["min_joint_limit_margin"] = s.min_joint_limit_margin;
            out["min_obstacle_clearance"] = s.min_obstacle_clearance;
            out["min_region_clearance"] = s.min_region_clearance;
            out["collisions"] = s.collisions;
            out["dropped_events"] = s.dropped_events;
            out["contact_step"] = s.contact_step;
            out["max_normal_force"] = s.max_normal_force;
            out["max_force"] = s.max_force;
            out["contact_force_error_rms"] = s.contact_force_error_rms;
            out["contact_force_worst_motion"] = s.contact_force_worst_motion;
            out["transfer_force_error_rms"] = s.transfer_force_error_rms;
            out["stabilize_arrival_time"] = s.stabilize_arrival_time;
            out["stabilize_final_position_error"] = s.stabilize_final_position_error;
            out["stabilize_force_mean"] = s.stabilize_force_mean;
            out["stabilize_force_error_rms"] = s.stabilize_force_error_rms;
            out["force_settling_time"] = s.force_settling_time;
            py::list moves;
            for (const MoveSummary& m : s.moves) {
              py::dict d;
              d["complete"] = m.complete;
              d["final_position_error"] = m.final_position_error;
              moves.append(d);
            }
            out["moves"] = moves;
            out["track_error_initial"] = s.track_error_initial;
            out["track_error_max_second_half"] = s.track_error_max_second_half;
            out["track_force_mean"] = s.track_force_mean;
            out["track_force_error_rms"] = s.track_force_error_rms;
            out["track_path_coverage"] = s.track_path_coverage;
            out["stages"] = s.stages;
            out["stages_completed"] = s.stages_completed;
            out["sim_time"] = s.sim_time;
            py::list claims;
            for (const Claim& c : s.claims) {
              py::dict d;
              d["name"] = c.name;
              d["threshold"] = c.threshold;
              d["value"] = c.value;
              d["passed"] = c.passed;
              d["status"] = toString(c.status);
              if (!c.note.empty()) d["note"] = c.note;
              claims.append(d);
            }
            out["claims"] = claims;
            out["passed"] = s.passed;
            if (body_model_complete) {
              out["body_model_complete"] = *body_model_complete;
            } else {
              out["body_model_complete"] = py::none();
            }
            return out;
          },
          py::arg("desired_force"), py::arg("max_force") = 0.0, py::arg("body_model_complete") = py::none(),
          "the C++ summary of the run against its claims (RunSummary; NaN for a stage not completed); "
          "max_force 0 = 1.5 desired_force; body_model_complete None = not known (fails the body's claims)");
}

}  // namespace surfctl::python
