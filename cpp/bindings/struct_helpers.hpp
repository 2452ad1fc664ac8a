#pragma once
// Helpers for binding plain parameter structs: keyword construction that rejects typos,
// and a repr listing the fields.
#include <pybind11/pybind11.h>

#include <initializer_list>
#include <sstream>
#include <string>

namespace surfctl::python {

namespace py = pybind11;

/// Default-construct T, then set each keyword as an attribute; an unknown or private name
/// is a TypeError naming the class (pybind11 alone would raise an AttributeError that
/// does not say which constructor was called).
template <typename T>
T kwConstruct(const py::kwargs& kwargs) {
  const py::object cls = py::type::of<T>();
  py::object obj = py::cast(T(), py::return_value_policy::move);
  for (const auto& item : kwargs) {
    const std::string key = py::str(item.first);
    if (!py::hasattr(cls, key.c_str()) || key.rfind('_', 0) == 0) {
      throw py::type_error(std::string(py::str(cls.attr("__name__"))) + "() got an unexpected keyword argument '" +
                           key + "'");
    }
    obj.attr(key.c_str()) = item.second;
  }
  return obj.cast<T>();
}

/// repr "Name(field=value, ...)" from a list of attribute names.
inline std::string fieldRepr(const py::object& self, const char* name, std::initializer_list<const char*> fields) {
  std::ostringstream s;
  s << name << "(";
  bool first = true;
  for (const char* f : fields) {
    if (!first) s << ", ";
    first = false;
    s << f << "=" << std::string(py::repr(self.attr(f)));
  }
  s << ")";
  return s.str();
}

}  // namespace surfctl::python
