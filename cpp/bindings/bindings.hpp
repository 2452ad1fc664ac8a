#pragma once
// The pybind11 module surfctl._core is split one file per layer (docs/architecture.md); each file defines
// one bind_* function that module.cpp calls. No logic lives in the bindings: they
// convert arguments and forward to the C++ library.
#include <pybind11/pybind11.h>

#include "surfctl/model/robot_model.hpp"

namespace surfctl::python {
void bind_model(pybind11::module_& m);
void bind_geometry(pybind11::module_& m);
void bind_bspline(pybind11::module_& m);  // after bind_geometry (Surface)
void bind_navigation(pybind11::module_& m);
void bind_control(pybind11::module_& m);
void bind_plant(pybind11::module_& m);
void bind_simulation(pybind11::module_& m);
void bind_reference(pybind11::module_& m);

/// A RobotData for `model` as it is now, owned by the binding: Python's model methods
/// take q and return fresh arrays, so one workspace per thread serves them all. It is
/// rebuilt when the model (or its revision) differs from the last call's. Valid until
/// the next call (the GIL serializes the calls).
RobotData& scratchData(const RobotModel& model);
}  // namespace surfctl::python
