// python/src/arrays.cc — see arrays.hpp.
#include "arrays.hpp"

#include <algorithm>

#include "ctopt/core/error.hpp"

namespace ctopt::python {

namespace py = pybind11;

DoubleArray as_double_array(const py::handle& object, std::string_view name) {
  if (py::isinstance<py::str>(object) || py::isinstance<py::bytes>(object) || object.is_none())
    throw InvalidArgument(std::string(name) + ": expected an array of numbers, got " +
                          std::string(py::str(py::type::of(object).attr("__name__"))));
  DoubleArray a = DoubleArray::ensure(object);
  if (!a) {
    PyErr_Clear();
    throw InvalidArgument(std::string(name) + ": expected an array of numbers, got " +
                          std::string(py::str(py::type::of(object).attr("__name__"))));
  }
  return a;
}

std::string shape_text(const py::array& array) {
  std::string text = "(";
  for (py::ssize_t i = 0; i < array.ndim(); ++i) {
    if (i > 0) text += ", ";
    text += std::to_string(array.shape(i));
  }
  if (array.ndim() == 1) text += ",";
  return text + ")";
}

DoubleArray vector_argument(const py::handle& object, std::string_view name, py::ssize_t length, bool allow_scalar) {
  DoubleArray a = as_double_array(object, name);
  if (allow_scalar && a.ndim() == 0) return a;
  const std::string expected = length >= 0 ? "(" + std::to_string(length) + ",)" : std::string("(N,)");
  if (a.ndim() != 1 || (length >= 0 && a.shape(0) != length))
    throw InvalidArgument(std::string(name) + ": expected shape " + expected + ", got " + shape_text(a));
  return a;
}

DoubleArray matrix_argument(const py::handle& object, std::string_view name, py::ssize_t columns, py::ssize_t rows) {
  DoubleArray a = as_double_array(object, name);
  if (a.ndim() != 2 || a.shape(1) != columns || (rows >= 0 && a.shape(0) != rows))
    throw InvalidArgument(std::string(name) + ": expected shape (" + (rows >= 0 ? std::to_string(rows) : "N") + ", " +
                          std::to_string(columns) + "), got " + shape_text(a));
  return a;
}

DoubleArray new_array(std::vector<py::ssize_t> shape) { return DoubleArray(std::move(shape)); }

DoubleArray vector_result(const std::vector<double>& x) {
  DoubleArray a(static_cast<py::ssize_t>(x.size()));
  std::copy(x.begin(), x.end(), a.mutable_data());
  return a;
}

}  // namespace ctopt::python
