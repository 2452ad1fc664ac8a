// Geometry, freeform: the B-spline patch and its basis (the basis is what the Python
// least-squares fit, python/surfctl/native/bspline_fit.py, builds its design matrices from).
// Registered after bind_geometry, which defines the Surface base class.
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "array_checks.hpp"
#include "bindings.hpp"
#include "surfctl/geometry/bspline_basis.hpp"
#include "surfctl/geometry/bspline_surface.hpp"

namespace surfctl::python {

namespace {

bool isSequence(const py::handle& h) {
  return py::isinstance<py::sequence>(h) && !py::isinstance<py::str>(h) && !py::isinstance<py::bytes>(h);
}

// A nested sequence (or a (rows, cols, 3) array) of points; ragged rows pass through so
// the library names them, a point that is not 3 numbers is named here.
std::vector<std::vector<Eigen::Vector3d>> gridArg(const py::handle& obj) {
  const auto fail = [](const std::string& what) { throw py::value_error("BSplineSurface: " + what); };
  py::object seq = py::reinterpret_borrow<py::object>(obj);
  if (py::isinstance<py::array>(seq)) seq = seq.attr("tolist")();
  if (!isSequence(seq)) fail("control_points is a " + std::string(py::str(py::type::handle_of(obj).attr("__name__"))) +
                             ", expected a grid: rows (along s2) of [x, y, z] points (along s1)");
  std::vector<std::vector<Eigen::Vector3d>> grid;
  const py::sequence rows = seq.cast<py::sequence>();
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const std::string row_name = "control_points[" + std::to_string(r) + "]";
    if (!isSequence(rows[r])) fail(row_name + " is not a sequence, expected a row of [x, y, z] points");
    const py::sequence row = rows[r].cast<py::sequence>();
    grid.emplace_back();
    for (std::size_t c = 0; c < row.size(); ++c) {
      const std::string name = row_name + "[" + std::to_string(c) + "]";
      if (!isSequence(row[c]) || py::len(row[c]) != 3) fail(name + " is not an [x, y, z] point");
      const py::sequence q = row[c].cast<py::sequence>();
      Eigen::Vector3d v;
      for (std::size_t k = 0; k < 3; ++k) {
        try {
          v[static_cast<Eigen::Index>(k)] = q[k].cast<double>();
        } catch (const py::cast_error&) {
          fail(name + "[" + std::to_string(k) + "] is not a number");
        }
      }
      grid.back().push_back(v);
    }
  }
  return grid;
}

}  // namespace

void bind_bspline(py::module_& m) {
  py::class_<BSplineSurface, Surface>(
      m, "BSplineSurface",
      "Tensor-product B-spline patch on clamped uniform knots, (s1, s2) in [0, 1]^2; control_points[r][c]: row r "
      "along s2, column c along s1. The free side is where dg/ds1 x dg/ds2 points (flip_normal reverses it); the "
      "patch is the top face of a slab of the given thickness along -N (docs/geometry.md, B-spline patch).")
      .def(py::init([](const py::object& control_points, int degree, bool flip_normal, double thickness) {
             return BSplineSurface(gridArg(control_points), degree, flip_normal, thickness);
           }),
           py::arg("control_points"), py::arg("degree") = 3, py::arg("flip_normal") = false,
           py::arg("thickness") = BSplineSurface::kDefaultThickness)
      .def_property_readonly("degree", &BSplineSurface::degree)
      .def_property_readonly("flip_normal", &BSplineSurface::flipNormal)
      .def_property_readonly("thickness", &BSplineSurface::thickness)
      .def_property_readonly("shape", [](const BSplineSurface& s) { return py::make_tuple(s.rows(), s.cols()); },
                             "(rows, cols) of the control grid")
      .def_property_readonly(
          "control_points",
          [](const BSplineSurface& s) {
            py::array_t<double> out({s.rows(), s.cols(), 3});
            auto a = out.mutable_unchecked<3>();
            for (int r = 0; r < s.rows(); ++r)
              for (int c = 0; c < s.cols(); ++c)
                for (int k = 0; k < 3; ++k) a(r, c, k) = s.controlPoint(r, c)[k];
            return out;
          },
          "(rows, cols, 3) array")
      .def(
          "derivatives",
          [](const BSplineSurface& s, double s1, double s2) {
            const BSplineDerivatives d = s.derivatives(s1, s2);
            py::dict out;
            out["point"] = Eigen::Vector3d(d.point);
            out["d1"] = Eigen::Vector3d(d.d1);
            out["d2"] = Eigen::Vector3d(d.d2);
            out["d11"] = Eigen::Vector3d(d.d11);
            out["d12"] = Eigen::Vector3d(d.d12);
            out["d22"] = Eigen::Vector3d(d.d22);
            return out;
          },
          py::arg("s1"), py::arg("s2"), "g and its partial derivatives up to order 2 (keys point, d1, d2, d11, d12, d22)")
      .def("principal_curvatures", &BSplineSurface::principalCurvatures, py::arg("s1"), py::arg("s2"),
           "(k1, k2), k1 <= k2; positive where the patch bends away from N")
      .def_static(
          "fit",
          [](py::args args, py::kwargs kwargs) {
            return py::module_::import("surfctl.native.bspline_fit").attr("fit")(*args, **kwargs);
          },
          "BSplineSurface.fit(points, shape=(rows, cols), degree=3, ...): least-squares fit to a measured (m, k, 3) "
          "point grid; returns a BSplineFit (surface, max_error, rms_error, residuals). See surfctl.native.bspline_fit.fit.");

  m.def(
      "bspline_basis_matrix",
      [](int count, int degree, const py::object& params) {
        const ClampedUniformBasis basis(count, degree);
        const Eigen::VectorXd s = py::cast<Eigen::VectorXd>(params);
        Eigen::MatrixXd out = Eigen::MatrixXd::Zero(s.size(), count);
        ClampedUniformBasis::Values v;
        for (Eigen::Index i = 0; i < s.size(); ++i) {
          if (!(s[i] >= 0.0 && s[i] <= 1.0)) {
            throw py::value_error("bspline_basis_matrix: params[" + std::to_string(i) + "] = " +
                                  std::to_string(s[i]) + ", expected a value in [0, 1]");
          }
          const int first = basis.evaluate(s[i], 0, v);
          for (int j = 0; j <= degree; ++j) out(i, first + j) = v[0][static_cast<std::size_t>(j)];
        }
        return out;
      },
      py::arg("count"), py::arg("degree"), py::arg("params"),
      "(len(params), count) matrix of the clamped uniform B-spline basis functions at params");
}

}  // namespace surfctl::python
