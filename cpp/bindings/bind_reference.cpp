// Reference generation (docs/design.md §2.7; docs/reference.md): the point-stabilization target
// (solve_surface_target, solve_tool_target), paths in (s1, s2) (EllipsePath, RasterPath),
// their lifting to a joint reference (lift_path) and the JointTrajectory it produces.
//
// Scene, BeltZone and the geometry classes are bound elsewhere (bind_geometry.cpp,
// bind_control.cpp); the functions here take them as arguments. Option structs are
// keyword-constructible (`PathLiftingOptions(alpha=0.4)`), an unknown keyword is a
// TypeError. Trajectory arrays cross as (samples, dof) numpy arrays (one row per sample),
// the layout numpy users expect; C++ stores them as dof × samples.
#include <pybind11/stl.h>

#include <sstream>
#include <typeinfo>

#include "array_checks.hpp"
#include "bindings.hpp"
#include "struct_helpers.hpp"
#include "surfctl/geometry/belt_zone.hpp"
#include "surfctl/reference/contact_move.hpp"
#include "surfctl/reference/joint_trajectory.hpp"
#include "surfctl/reference/lead_in_path.hpp"
#include "surfctl/reference/lift_start.hpp"
#include "surfctl/reference/spline_path.hpp"
#include "surfctl/reference/surface_route.hpp"
#include "surfctl/reference/path_border.hpp"
#include "surfctl/reference/path_lifting.hpp"
#include "surfctl/geometry/scene.hpp"
#include "surfctl/reference/surface_ik.hpp"
#include "surfctl/reference/touchdown.hpp"
#include "surfctl/reference/surface_path.hpp"

namespace surfctl::python {

namespace {

/// An optional configuration: None → empty (no seed), else exactly dof finite values.
Eigen::VectorXd optionalQ(const RobotModel& model, const py::object& q, const char* name) {
  if (q.is_none()) return Eigen::VectorXd();
  Eigen::VectorXd v = vectorArg(q, model.dof(), name);
  model.checkConfiguration(v, name);
  return v;
}

/// dof × count (C++ layout) from a (count, dof) array.
Eigen::MatrixXd samplesArg(const py::object& obj, const char* name, Eigen::Index rows_expected,
                           Eigen::Index dof_expected) {
  py::array_t<double, py::array::c_style | py::array::forcecast> a;
  try {
    a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(obj);
  } catch (const py::error_already_set&) {
  }
  if (!a || a.ndim() != 2 || (rows_expected >= 0 && a.shape(0) != rows_expected) ||
      (dof_expected >= 0 && a.shape(1) != dof_expected)) {
    std::string want = "a 2-D array (samples, dof)";
    if (rows_expected >= 0 && dof_expected >= 0) {
      want = "a 2-D array of shape (" + std::to_string(rows_expected) + ", " + std::to_string(dof_expected) +
             ") (the shape of q)";
    }
    std::string got = a ? ("an array with " + std::to_string(a.ndim()) + " dimensions") : std::string("not an array");
    if (a && a.ndim() == 2) got = "shape (" + std::to_string(a.shape(0)) + ", " + std::to_string(a.shape(1)) + ")";
    throw py::value_error(std::string(name) + " must be " + want + ", got " + got);
  }
  Eigen::MatrixXd M(a.shape(1), a.shape(0));
  for (py::ssize_t k = 0; k < a.shape(0); ++k)
    for (py::ssize_t i = 0; i < a.shape(1); ++i) M(i, k) = a.at(k, i);
  return M;
}

Eigen::MatrixXd rowsPerSample(const Eigen::MatrixXd& m) { return m.transpose(); }

void bindJointTrajectory(py::module_& m) {
  py::class_<JointTrajectory>(m, "JointTrajectory",
                              "Joint reference q_d(t), qd_d(t), qdd_d(t) on a uniform time grid; quintic Hermite "
                              "between samples, at rest outside [start_time, end_time].")
      .def(py::init([](double start_time, double period, const py::object& q, const py::object& qd,
                       const py::object& qdd) {
             Eigen::MatrixXd Q = samplesArg(q, "q", -1, -1);
             Eigen::MatrixXd QD = samplesArg(qd, "qd", Q.cols(), Q.rows());
             Eigen::MatrixXd QDD = samplesArg(qdd, "qdd", Q.cols(), Q.rows());
             return JointTrajectory(start_time, period, std::move(Q), std::move(QD), std::move(QDD));
           }),
           py::arg("start_time"), py::arg("period"), py::arg("q"), py::arg("qd"), py::arg("qdd"),
           "samples at start_time + k*period; q, qd, qdd are (samples, dof) arrays")
      .def_static(
          "constant",
          [](const py::object& q, double start_time) {
            py::array_t<double, py::array::c_style | py::array::forcecast> a =
                py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(q);
            if (!a || a.ndim() != 1 || a.shape(0) < 1) throw py::value_error("q must be a non-empty 1-D array");
            return JointTrajectory::constant(Eigen::Map<const Eigen::VectorXd>(a.data(), a.shape(0)), start_time);
          },
          py::arg("q"), py::arg("start_time") = 0.0, "a reference at rest at q (point stabilization)")
      .def(
          "sample",
          [](const JointTrajectory& self, double t) {
            Eigen::VectorXd q(self.dof()), qd(self.dof()), qdd(self.dof());
            self.sample(t, q, qd, qdd);
            return py::make_tuple(q, qd, qdd);
          },
          py::arg("t"), "(q, qd, qdd) at time t")
      .def_property_readonly("dof", &JointTrajectory::dof)
      .def_property_readonly("sample_count", &JointTrajectory::sampleCount)
      .def_property_readonly("start_time", &JointTrajectory::startTime)
      .def_property_readonly("end_time", &JointTrajectory::endTime)
      .def_property_readonly("duration", &JointTrajectory::duration, "s")
      .def_property_readonly("period", &JointTrajectory::period, "s")
      .def_property_readonly("times",
                             [](const JointTrajectory& self) {
                               Eigen::VectorXd t(self.sampleCount());
                               for (int k = 0; k < self.sampleCount(); ++k) t[k] = self.time(k);
                               return t;
                             })
      .def_property_readonly("q", [](const JointTrajectory& self) { return rowsPerSample(self.positions()); },
                             "(samples, dof)")
      .def_property_readonly("qd", [](const JointTrajectory& self) { return rowsPerSample(self.velocities()); },
                             "(samples, dof)")
      .def_property_readonly("qdd", [](const JointTrajectory& self) { return rowsPerSample(self.accelerations()); },
                             "(samples, dof)")
      .def("__repr__", [](const JointTrajectory& self) {
        std::ostringstream o;
        o << "<JointTrajectory dof=" << self.dof() << " samples=" << self.sampleCount()
          << " duration=" << self.duration() << " s period=" << self.period() << " s>";
        return o.str();
      });
}

}  // namespace

void bind_reference(py::module_& m) {
  bindJointTrajectory(m);

  // ------------------------------------------------------------------ options and results
  py::class_<MarginCostOptions> cost(m, "MarginCostOptions",
                                     "The margin cost the redundancy is spent on (docs/reference.md). "
                                     "Keyword-constructible.");
  cost.def(py::init([](const py::kwargs& kw) { return kwConstruct<MarginCostOptions>(kw); }))
      .def_readwrite("center_weight", &MarginCostOptions::center_weight)
      .def_readwrite("barrier_weight", &MarginCostOptions::barrier_weight)
      .def_readwrite("joint_influence", &MarginCostOptions::joint_influence, "rad")
      .def_readwrite("clearance_influence", &MarginCostOptions::clearance_influence, "m")
      .def_readwrite("singular_influence", &MarginCostOptions::singular_influence, "0 disables the term")
      .def("__repr__", [](const py::object& self) {
        return fieldRepr(self, "MarginCostOptions", {"center_weight", "barrier_weight", "joint_influence",
                                                     "clearance_influence", "singular_influence"});
      });

  py::enum_<TargetSelection>(m, "TargetSelection",
                             "TRAVEL_TIME: the feasible candidate nearest the seed in saturated travel time "
                             "(default); MARGIN: the one with the largest margin score")
      .value("TRAVEL_TIME", TargetSelection::TravelTime)
      .value("MARGIN", TargetSelection::Margin);

  py::class_<SurfaceIkOptions> ik_opts(m, "SurfaceIkOptions", "Options of solve_surface_target. Keyword-constructible.");
  ik_opts.def(py::init([](const py::kwargs& kw) { return kwConstruct<SurfaceIkOptions>(kw); }))
      .def_readwrite("joint_margin", &SurfaceIkOptions::joint_margin, "rad")
      .def_readwrite("clearance_margin", &SurfaceIkOptions::clearance_margin, "m")
      .def_readwrite("position_tolerance", &SurfaceIkOptions::position_tolerance, "m")
      .def_readwrite("axis_tolerance", &SurfaceIkOptions::axis_tolerance, "rad")
      .def_readwrite("optimize_iterations", &SurfaceIkOptions::optimize_iterations)
      .def_readwrite("polish_iterations", &SurfaceIkOptions::polish_iterations)
      .def_readwrite("generated_seeds", &SurfaceIkOptions::generated_seeds)
      .def_readwrite("min_feasible", &SurfaceIkOptions::min_feasible,
                     "fewer feasible candidates than this: more generated seeds, while they improve")
      .def_readwrite("adaptive_batch", &SurfaceIkOptions::adaptive_batch)
      .def_readwrite("max_generated_seeds", &SurfaceIkOptions::max_generated_seeds)
      .def_readwrite("damping", &SurfaceIkOptions::damping)
      .def_readwrite("singular_value_threshold", &SurfaceIkOptions::singular_value_threshold)
      .def_readwrite("max_step", &SurfaceIkOptions::max_step, "rad")
      .def_readwrite("null_space_gain", &SurfaceIkOptions::null_space_gain)
      .def_readwrite("clearance_scale", &SurfaceIkOptions::clearance_scale, "m")
      .def_readwrite("selection", &SurfaceIkOptions::selection)
      .def_readwrite("travel_gain", &SurfaceIkOptions::travel_gain, "0 leaves the travel-time candidate out")
      .def_readwrite("cost", &SurfaceIkOptions::cost)
      .def("__repr__", [](const py::object& self) {
        return fieldRepr(self, "SurfaceIkOptions",
                         {"joint_margin", "clearance_margin", "generated_seeds", "selection", "cost"});
      });

  py::class_<SurfaceIkCandidate>(m, "SurfaceIkCandidate", "One polished candidate of the target solver.")
      .def_readonly("q", &SurfaceIkCandidate::q)
      .def_readonly("seed_index", &SurfaceIkCandidate::seed_index)
      .def_readonly("travel_descent", &SurfaceIkCandidate::travel_descent,
                    "the caller's seed with the travel-time descent")
      .def_readonly("converged", &SurfaceIkCandidate::converged)
      .def_readonly("feasible", &SurfaceIkCandidate::feasible)
      .def_readonly("score", &SurfaceIkCandidate::score)
      .def_readonly("travel_time", &SurfaceIkCandidate::travel_time, "s, from the seed at u_max")
      .def_readonly("min_joint_margin", &SurfaceIkCandidate::min_joint_margin, "rad")
      .def_readonly("min_clearance", &SurfaceIkCandidate::min_clearance, "m");

  py::class_<SurfaceIkResult>(m, "SurfaceIkResult", "A point-stabilization target q_d and its margins.")
      .def_readonly("q", &SurfaceIkResult::q)
      .def_readonly("params", &SurfaceIkResult::params, "(s1, s2) of the target")
      .def_readonly("tip_target", &SurfaceIkResult::tip_target)
      .def_readonly("axis_target", &SurfaceIkResult::axis_target)
      .def_readonly("position_error", &SurfaceIkResult::position_error, "m")
      .def_readonly("axis_error", &SurfaceIkResult::axis_error, "rad")
      .def_readonly("min_joint_margin", &SurfaceIkResult::min_joint_margin, "rad")
      .def_readonly("min_joint_margin_joint", &SurfaceIkResult::min_joint_margin_joint)
      .def_readonly("min_normalized_joint_margin", &SurfaceIkResult::min_normalized_joint_margin)
      .def_readonly("min_clearance", &SurfaceIkResult::min_clearance, "m")
      .def_readonly("min_clearance_pair", &SurfaceIkResult::min_clearance_pair)
      .def_readonly("seed_index", &SurfaceIkResult::seed_index)
      .def_readonly("seeds_tried", &SurfaceIkResult::seeds_tried)
      .def_readonly("feasible_seeds", &SurfaceIkResult::feasible_seeds)
      .def_readonly("travel_descent", &SurfaceIkResult::travel_descent)
      .def_readonly("travel_time", &SurfaceIkResult::travel_time, "s, from the seed at u_max; 0 without a seed")
      .def_readonly("candidates", &SurfaceIkResult::candidates)
      .def("__repr__", [](const SurfaceIkResult& r) {
        std::ostringstream o;
        o << "<SurfaceIkResult position_error=" << r.position_error << " axis_error=" << r.axis_error
          << " min_joint_margin=" << r.min_joint_margin << " min_clearance=" << r.min_clearance << " ('"
          << r.min_clearance_pair << "')>";
        return o.str();
      });

  m.def(
      "solve_surface_target",
      [](const RobotModel& model, const Scene& scene, const BeltZone& belt, const py::object& target,
         const py::object& seed, const py::object& options) {
        py::array_t<double, py::array::c_style | py::array::forcecast> a;
        try {
          a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(target);
        } catch (const py::error_already_set&) {
        }
        const Eigen::VectorXd q_seed = optionalQ(model, seed, "seed");
        const SurfaceIkOptions o = options.is_none() ? SurfaceIkOptions() : options.cast<SurfaceIkOptions>();
        if (a && a.ndim() == 1 && a.shape(0) == 2) {
          return solveSurfaceTarget(model, scene, belt, Eigen::Vector2d(a.at(0), a.at(1)), q_seed, o);
        }
        if (a && a.ndim() == 1 && a.shape(0) == 3) {
          return solveSurfaceTarget(model, scene, belt, Eigen::Vector3d(a.at(0), a.at(1), a.at(2)), q_seed, o);
        }
        throw py::value_error("target must be a 1-D array of length 2 ((s1, s2) on the surface) or 3 (a world "
                              "point, projected onto the surface)");
      },
      py::arg("model"), py::arg("scene"), py::arg("belt"), py::arg("target"), py::arg("seed") = py::none(),
      py::arg("options") = py::none(),
      "q_d with the tip centre on the belt's middle level above the target and the tool axis along -N. "
      "RuntimeError names the condition that failed when no q_d exists.");
  m.def(
      "solve_tool_target",
      [](const RobotModel& model, const Scene& scene, const py::object& tip_point, const py::object& axis,
         const py::object& seed, const py::object& options) {
        const SurfaceIkOptions o = options.is_none() ? SurfaceIkOptions() : options.cast<SurfaceIkOptions>();
        return solveToolTarget(model, scene, vector3Arg(tip_point, "tip_point"), vector3Arg(axis, "axis"),
                               optionalQ(model, seed, "seed"), o);
      },
      py::arg("model"), py::arg("scene"), py::arg("tip_point"), py::arg("axis"), py::arg("seed") = py::none(),
      py::arg("options") = py::none(), "the same solver for any tip point and tool axis (e.g. in free space)");
  m.def(
      "solve_hover_above",
      [](const RobotModel& model, const Scene& scene, const BeltZone& belt, const SurfaceIkResult& contact,
         const py::object& options, const py::object& q) {
        const SurfaceIkOptions o = options.is_none() ? SurfaceIkOptions() : options.cast<SurfaceIkOptions>();
        SurfaceIkResult at = contact;
        if (!q.is_none()) at.q = optionalQ(model, q, "q");
        return solveHoverAbove(model, scene, belt, at, o);
      },
      py::arg("model"), py::arg("scene"), py::arg("belt"), py::arg("contact"), py::arg("options") = py::none(),
      py::arg("q") = py::none(),
      "the hover configuration of a soft touch-down above a contact target (TaskPlan.q_above; docs/force.md); "
      "q: the contact configuration the task uses, when it is not contact.q (another winding)");
  m.def("hover_gap", &hoverGap, py::arg("belt"), "m: how far above the surface the hover tip is");
  m.def("hover_start_problem", &hoverStartProblem, py::arg("model"), py::arg("belt"), py::arg("q0"),
        "why the tool cannot hover from q0 (its tip not outside the belt), or ''");

  // ------------------------------------------------------------------ paths
  py::class_<SurfacePath>(m, "SurfacePath", "A path s(u) in a surface's (s1, s2) parameter space, u in [0, 1].")
      .def("params", &SurfacePath::params, py::arg("u"), "s(u) = (s1, s2)")
      .def("derivative", &SurfacePath::derivative, py::arg("u"), "ds/du")
      .def("second_derivative", &SurfacePath::secondDerivative, py::arg("u"), "d2s/du2")
      .def_property_readonly("closed", &SurfacePath::closed)
      .def("describe", &SurfacePath::describe)
      .def("__repr__", [](const SurfacePath& p) { return "<" + p.describe() + ">"; });

  py::class_<EllipsePath, SurfacePath>(m, "EllipsePath",
                                       "Closed ellipse center + (r1 cos phi, r2 sin phi), phi = start_angle +- 2 pi u")
      .def(py::init([](const py::object& center, const py::object& radii, double start_angle, bool reverse) {
             const Eigen::VectorXd c = vectorArg(center, 2, "center"), r = vectorArg(radii, 2, "radii");
             return EllipsePath(Eigen::Vector2d(c[0], c[1]), Eigen::Vector2d(r[0], r[1]), start_angle, reverse);
           }),
           py::arg("center"), py::arg("radii"), py::arg("start_angle") = 0.0, py::arg("reverse") = false)
      .def_property_readonly("center", [](const EllipsePath& p) { return Eigen::Vector2d(p.center()); })
      .def_property_readonly("radii", [](const EllipsePath& p) { return Eigen::Vector2d(p.radii()); })
      .def_property_readonly("start_angle", &EllipsePath::startAngle)
      .def_property_readonly("reversed", &EllipsePath::reversed);

  py::class_<RasterPath, SurfacePath>(m, "RasterPath",
                                      "Boustrophedon over a rectangle of (s1, s2) with C2 turn-arounds")
      .def(py::init([](const py::object& corner, double width_s1, double height_s2, int passes) {
             const Eigen::VectorXd c = vectorArg(corner, 2, "corner");
             return RasterPath(Eigen::Vector2d(c[0], c[1]), width_s1, height_s2, passes);
           }),
           py::arg("corner"), py::arg("width_s1"), py::arg("height_s2"), py::arg("passes"))
      .def_property_readonly("corner", [](const RasterPath& p) { return Eigen::Vector2d(p.corner()); })
      .def_property_readonly("width_s1", &RasterPath::widthS1)
      .def_property_readonly("height_s2", &RasterPath::heightS2)
      .def_property_readonly("passes", &RasterPath::passes)
      .def_property_readonly("spacing", &RasterPath::spacing)
      .def_property_readonly("turn_length", &RasterPath::turnLength)
      .def_property_readonly("bulge", &RasterPath::bulge)
      .def_property_readonly("length", &RasterPath::length);

  // A path that starts away from the tool: the destination merges onto it (lead_in_path.hpp).
  auto sharedPath = [](const SurfacePath& path) { return std::shared_ptr<const SurfacePath>(path.clone()); };
  py::class_<LeadInPath, SurfacePath>(m, "LeadInPath",
                                      "Destination curve from `from` merging onto `path` by u = merge_fraction")
      .def(py::init([sharedPath](const SurfacePath& path, const py::object& from, double merge_fraction) {
             const Eigen::VectorXd f = vectorArg(from, 2, "from");
             return LeadInPath(sharedPath(path), Eigen::Vector2d(f[0], f[1]), merge_fraction);
           }),
           py::arg("path"), py::arg("from"), py::arg("merge_fraction"))
      .def_property_readonly("path", [](const LeadInPath& p) { return p.path().clone(); })
      .def_property_readonly("from_params", [](const LeadInPath& p) { return Eigen::Vector2d(p.from()); })
      .def_property_readonly("offset", [](const LeadInPath& p) { return Eigen::Vector2d(p.offset()); })
      .def_property_readonly("merge_fraction", &LeadInPath::mergeFraction)
      .def("merged", &LeadInPath::merged, py::arg("u"), "the merge weight b(u) in [0, 1]");
  m.def(
      "destination_path",
      [sharedPath](const SurfacePath& path, const py::object& from, double merge_fraction) {
        const Eigen::VectorXd f = vectorArg(from, 2, "from");
        return destinationPath(sharedPath(path), Eigen::Vector2d(f[0], f[1]), merge_fraction)->clone();
      },
      py::arg("path"), py::arg("from"), py::arg("merge_fraction"),
      "the curve to lift for `path` with the tool at `from`: the path itself, or a LeadInPath onto it");

  // A move in contact: the C² curve through waypoints and the planner around the regions
  // (spline_path.hpp, surface_route.hpp).
  py::class_<SplinePath, SurfacePath>(m, "SplinePath", "Natural cubic spline in (s1, s2) through waypoints")
      .def(py::init([](const std::vector<Eigen::Vector2d>& points) { return SplinePath(points); }),
           py::arg("waypoints"))
      .def_property_readonly("waypoints", &SplinePath::waypoints)
      .def_property_readonly("knots", &SplinePath::knots);
  py::class_<SurfaceRouteOptions> route_opts(m, "SurfaceRouteOptions",
                                             "Options of plan_surface_route. Keyword-constructible.");
  route_opts.def(py::init([](const py::kwargs& kw) { return kwConstruct<SurfaceRouteOptions>(kw); }))
      .def_readwrite("clearance_margin", &SurfaceRouteOptions::clearance_margin, "m")
      .def_readwrite("inflation", &SurfaceRouteOptions::inflation, "m")
      .def_readwrite("cells", &SurfaceRouteOptions::cells)
      .def_readwrite("check_samples", &SurfaceRouteOptions::check_samples);
  py::class_<SurfaceRoute>(m, "SurfaceRoute", "A planned move in contact")
      .def_property_readonly("path", [](const SurfaceRoute& r) { return SplinePath(*r.path); })
      .def_readonly("grid_nodes", &SurfaceRoute::grid_nodes)
      .def_readonly("min_clearance", &SurfaceRoute::min_clearance, "m")
      .def_readonly("min_clearance_what", &SurfaceRoute::min_clearance_what)
      .def_readonly("length", &SurfaceRoute::length, "m");
  m.def(
      "plan_surface_route",
      [](const Scene& scene, const BeltZone& belt, const py::object& from, const py::object& to,
         const SurfaceRouteOptions& options) {
        const Eigen::VectorXd a = vectorArg(from, 2, "from"), b = vectorArg(to, 2, "to");
        return planSurfaceRoute(scene, belt, Eigen::Vector2d(a[0], a[1]), Eigen::Vector2d(b[0], b[1]), options);
      },
      py::arg("scene"), py::arg("belt"), py::arg("from"), py::arg("to"), py::arg("options") = SurfaceRouteOptions(),
      "a C² route in (s1, s2) from `from` to `to` keeping the tip clear of every region and obstacle");

  // ------------------------------------------------------------------ lifting
  py::enum_<TimeScaling>(m, "TimeScaling", "How lift_path spends time along u (docs/reference.md §4)")
      .value("UNIFORM", TimeScaling::Uniform)
      .value("RATE_AWARE", TimeScaling::RateAware);
  py::class_<PathLiftingOptions> lift_opts(m, "PathLiftingOptions", "Options of lift_path. Keyword-constructible.");
  lift_opts.def(py::init([](const py::kwargs& kw) { return kwConstruct<PathLiftingOptions>(kw); }))
      .def_readwrite("alpha", &PathLiftingOptions::alpha, "|qd_d,i| <= alpha u_max,i")
      .def_readwrite("joint_margin", &PathLiftingOptions::joint_margin, "rad")
      .def_readwrite("clearance_margin", &PathLiftingOptions::clearance_margin, "m")
      .def_readwrite("steps", &PathLiftingOptions::steps)
      .def_readwrite("sample_period", &PathLiftingOptions::sample_period, "s")
      .def_readwrite("min_duration", &PathLiftingOptions::min_duration, "s")
      .def_readwrite("rate_weighted", &PathLiftingOptions::rate_weighted)
      .def_readwrite("time_scaling", &PathLiftingOptions::time_scaling)
      .def_readwrite("null_space_gain", &PathLiftingOptions::null_space_gain)
      .def_readwrite("max_null_step", &PathLiftingOptions::max_null_step, "rad per step")
      .def_readwrite("singular_value_threshold", &PathLiftingOptions::singular_value_threshold)
      .def_readwrite("position_tolerance", &PathLiftingOptions::position_tolerance, "m")
      .def_readwrite("axis_tolerance", &PathLiftingOptions::axis_tolerance, "rad")
      .def_readwrite("max_corrections", &PathLiftingOptions::max_corrections)
      .def_readwrite("start_tolerance", &PathLiftingOptions::start_tolerance)
      .def_readwrite("limit_guard", &PathLiftingOptions::limit_guard,
                     "spend the null space on the joint limits first (docs/reference.md)")
      .def_readwrite("limit_guard_floor", &PathLiftingOptions::limit_guard_floor)
      .def_readwrite("cost", &PathLiftingOptions::cost)
      .def("__repr__", [](const py::object& self) {
        return fieldRepr(self, "PathLiftingOptions",
                         {"alpha", "joint_margin", "clearance_margin", "steps", "sample_period", "min_duration"});
      });

  py::class_<LiftedPath>(m, "LiftedPath", "A lifted reference and what was measured on it.")
      .def_readonly("trajectory", &LiftedPath::trajectory)
      .def_readonly("time_scaling", &LiftedPath::time_scaling)
      .def_readonly("u_samples", &LiftedPath::u_samples, "the path's u at every sample of the trajectory")
      .def_readonly("duration", &LiftedPath::duration, "s")
      .def_readonly("alpha", &LiftedPath::alpha)
      .def_readonly("max_velocity_ratio", &LiftedPath::max_velocity_ratio, "max |qd_d,i| / u_max,i")
      .def_readonly("max_velocity_joint", &LiftedPath::max_velocity_joint)
      .def_readonly("min_joint_margin", &LiftedPath::min_joint_margin, "rad")
      .def_readonly("min_joint_margin_joint", &LiftedPath::min_joint_margin_joint)
      .def_readonly("min_joint_margin_u", &LiftedPath::min_joint_margin_u)
      .def_readonly("min_clearance", &LiftedPath::min_clearance, "m")
      .def_readonly("min_clearance_pair", &LiftedPath::min_clearance_pair)
      .def_readonly("min_clearance_u", &LiftedPath::min_clearance_u)
      .def_readonly("min_singular_value", &LiftedPath::min_singular_value)
      .def_readonly("min_singular_value_u", &LiftedPath::min_singular_value_u)
      .def_readonly("max_position_error", &LiftedPath::max_position_error, "m")
      .def_readonly("max_axis_error", &LiftedPath::max_axis_error, "rad")
      .def_readonly("u_nodes", &LiftedPath::u_nodes)
      .def_property_readonly("q_nodes", [](const LiftedPath& p) { return rowsPerSample(p.q_nodes); },
                             "(steps + 1, dof)")
      .def("__repr__", [](const LiftedPath& p) {
        std::ostringstream o;
        o << "<LiftedPath duration=" << p.duration << " s max_velocity_ratio=" << p.max_velocity_ratio
          << " min_joint_margin=" << p.min_joint_margin << " min_clearance=" << p.min_clearance << ">";
        return o.str();
      });

  const auto lift = [](const RobotModel& model, const Scene& scene, const BeltZone& belt, const SurfacePath& path,
                       const py::object& q0, const py::object& options) {
    const PathLiftingOptions o = options.is_none() ? PathLiftingOptions() : options.cast<PathLiftingOptions>();
    Eigen::VectorXd q = vectorArg(q0, model.dof(), "q0");
    model.checkConfiguration(q, "q0");
    return liftPath(model, scene, belt, path, q, o);
  };
  m.def(
      "lift_path",
      [lift](const RobotModel& model, const Scene& scene, const BeltZone& belt, const SurfacePath& path,
             const py::object& q0, const py::object& options) {
        return lift(model, scene, belt, path, q0, options).trajectory;
      },
      py::arg("model"), py::arg("scene"), py::arg("belt"), py::arg("path"), py::arg("q0"),
      py::arg("options") = py::none(),
      "Lift a SurfacePath to a JointTrajectory from q0 (which solves the task at u = 0). RuntimeError names u and "
      "the condition when the path is refused.");
  m.def("lift_path_detailed", lift, py::arg("model"), py::arg("scene"), py::arg("belt"), py::arg("path"),
        py::arg("q0"), py::arg("options") = py::none(), "lift_path, returning a LiftedPath with the measured margins");

  // The start of the lifted reference (lift_start.hpp): the IK's choice, else the best of its
  // candidates and their 2π-equivalents.
  py::class_<LiftStartOptions> start_opts(m, "LiftStartOptions", "Options of choose_lift_start. Keyword-constructible.");
  start_opts.def(py::init([](const py::kwargs& kw) { return kwConstruct<LiftStartOptions>(kw); }))
      .def_readwrite("windings", &LiftStartOptions::windings, "try the 2pi-equivalents of the starts")
      .def_readwrite("max_windings", &LiftStartOptions::max_windings)
      .def_readwrite("probe_steps", &LiftStartOptions::probe_steps)
      .def_readwrite("max_full_lifts", &LiftStartOptions::max_full_lifts)
      .def_readwrite("tie", &LiftStartOptions::tie)
      .def_readwrite("duplicate", &LiftStartOptions::duplicate, "rad");
  py::class_<LiftStart>(m, "LiftStart", "The start a path was lifted from, and the lifted path.")
      .def_readonly("q0", &LiftStart::q0)
      .def_readonly("lifted", &LiftStart::lifted)
      .def_readonly("start", &LiftStart::start, "index into the given starts")
      .def_readonly("windings", &LiftStart::windings, "q0 = starts[start] + 2pi windings")
      .def_readonly("first_choice", &LiftStart::first_choice)
      .def_readonly("limit_guard", &LiftStart::limit_guard)
      .def_readonly("starts_tried", &LiftStart::starts_tried)
      .def_readonly("path_margin", &LiftStart::path_margin);
  m.def("lift_start_candidates", &liftStartCandidates, py::arg("target"),
        "target.q, then the IK's other feasible candidates (duplicates dropped)");
  m.def(
      "choose_lift_start",
      [](const RobotModel& model, const Scene& scene, const BeltZone& belt, const SurfacePath& path,
         const std::vector<Eigen::VectorXd>& starts, const py::object& seed, const py::object& options,
         const py::object& start_options) {
        const PathLiftingOptions o = options.is_none() ? PathLiftingOptions() : options.cast<PathLiftingOptions>();
        const LiftStartOptions so = start_options.is_none() ? LiftStartOptions() : start_options.cast<LiftStartOptions>();
        const Eigen::VectorXd q_seed = seed.is_none() ? Eigen::VectorXd() : vectorArg(seed, model.dof(), "seed");
        return chooseLiftStart(model, scene, belt, path, starts, q_seed, o, so);
      },
      py::arg("model"), py::arg("scene"), py::arg("belt"), py::arg("path"), py::arg("starts"),
      py::arg("seed") = py::none(), py::arg("options") = py::none(), py::arg("start_options") = py::none(),
      "Lift `path` from starts[0] when it lifts, else from the best of the starts and their 2pi-equivalents "
      "(docs/reference.md). RuntimeError names the starts tried and the furthest one's refusal.");

  // A move planned for the whole arm: re-planned around where the body came too close (contact_move.hpp).
  py::class_<RouteKeepOut>(m, "RouteKeepOut", "A ball the route's tip keeps clear of, like a region")
      .def_property_readonly("center", [](const RouteKeepOut& k) { return Eigen::Vector3d(k.center); })
      .def_readonly("radius", &RouteKeepOut::radius, "m")
      .def_readonly("what", &RouteKeepOut::what);
  py::class_<ContactMoveOptions> move_opts(m, "ContactMoveOptions",
                                           "Options of plan_contact_move. Keyword-constructible.");
  move_opts.def(py::init([](const py::kwargs& kw) { return kwConstruct<ContactMoveOptions>(kw); }))
      .def_readwrite("route", &ContactMoveOptions::route)
      .def_readwrite("lifting", &ContactMoveOptions::lifting)
      .def_readwrite("max_replans", &ContactMoveOptions::max_replans)
      .def_readwrite("keep_out_radius", &ContactMoveOptions::keep_out_radius, "m")
      .def_readwrite("keep_out_growth", &ContactMoveOptions::keep_out_growth);
  py::class_<ContactMove>(m, "ContactMove", "A move in contact: its route, the lifted reference, the re-plans")
      .def_readonly("route", &ContactMove::route)
      .def_readonly("lifted", &ContactMove::lifted)
      .def_readonly("replans", &ContactMove::replans)
      .def_readonly("keep_outs", &ContactMove::keep_outs);
  m.def(
      "plan_contact_move",
      [](const RobotModel& model, const Scene& scene, const BeltZone& belt, const py::object& from,
         const py::object& to, const py::object& q0, const ContactMoveOptions& options) {
        const Eigen::VectorXd a = vectorArg(from, 2, "from"), b = vectorArg(to, 2, "to");
        const Eigen::VectorXd q = vectorArg(q0, model.dof(), "q0");
        model.checkConfiguration(q, "q0");
        return planContactMove(model, scene, belt, Eigen::Vector2d(a[0], a[1]), Eigen::Vector2d(b[0], b[1]), q,
                               options);
      },
      py::arg("model"), py::arg("scene"), py::arg("belt"), py::arg("from"), py::arg("to"), py::arg("q0"),
      py::arg("options") = ContactMoveOptions(),
      "plan_surface_route and lift_path, re-planned around where the arm's body came under the clearance margin");

  py::class_<PathClearance>(m, "PathClearance", "Smallest clearance of a path's tip to the regions and obstacles.")
      .def_readonly("min_clearance", &PathClearance::min_clearance, "m")
      .def_readonly("u", &PathClearance::u)
      .def_readonly("what", &PathClearance::what)
      .def("__repr__", [](const PathClearance& c) {
        std::ostringstream o;
        o << "<PathClearance min_clearance=" << c.min_clearance << " u=" << c.u << " (" << c.what << ")>";
        return o.str();
      });
  m.def("path_border_problem", &pathBorderProblem, py::arg("belt"), py::arg("path"), py::arg("samples") = 200,
        "'' when the path keeps the belt's border margin everywhere, else why not (docs/geometry.md, Open surfaces)");
  m.def("path_tip_clearance", &pathTipClearance, py::arg("scene"), py::arg("belt"), py::arg("path"),
        py::arg("samples") = 1000);
  m.def("shrink_ellipse_to_clear", &shrinkEllipseToClear, py::arg("scene"), py::arg("belt"), py::arg("path"),
        py::arg("clearance_margin"), py::arg("samples") = 1000,
        "the largest copy of an EllipsePath, shrunk toward its start point, whose tip clears every region and "
        "obstacle by clearance_margin");
}

}  // namespace surfctl::python
