#include "bindings.hpp"

PYBIND11_MODULE(_core, m) {
  m.doc() = "surfctl C++ core (kinematics, dynamics, geometry, controllers, plants)";
#ifdef SURFCTL_VERSION
  m.attr("__version__") = SURFCTL_VERSION;
#endif
  surfctl::python::bind_model(m);
  surfctl::python::bind_geometry(m);
  surfctl::python::bind_bspline(m);
  surfctl::python::bind_navigation(m);
  surfctl::python::bind_control(m);
  surfctl::python::bind_plant(m);
  surfctl::python::bind_simulation(m);
  surfctl::python::bind_reference(m);
}
