// python/src/arrays.hpp — numpy arrays in and out of the bindings, with the messages of docs/PYTHON.md:
// every shape or type error names the argument, the shape expected and the shape given
// ("gyr: expected shape (N, 3), got (5, 4)").
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

namespace ctopt::python {

/// A C-contiguous array of doubles (what the views below return and the results are).
using DoubleArray = pybind11::array_t<double, pybind11::array::c_style | pybind11::array::forcecast>;

/// `object` as a C-contiguous array of doubles (a copy only if needed); throws
/// ctopt::InvalidArgument "<name>: expected an array of numbers, got <type>" if it does not convert.
DoubleArray as_double_array(const pybind11::handle& object, std::string_view name);

/// "(5, 4)".
std::string shape_text(const pybind11::array& array);

/// A 1-D array (a scalar counts as one element if `allow_scalar`); throws ctopt::InvalidArgument
/// naming the argument, "expected shape (N,)" and the shape given, or the length expected if
/// `length` ≥ 0.
DoubleArray vector_argument(const pybind11::handle& object, std::string_view name, pybind11::ssize_t length = -1,
                            bool allow_scalar = false);

/// A 2-D array of `columns` columns (and `rows` rows if ≥ 0); throws like vector_argument.
DoubleArray matrix_argument(const pybind11::handle& object, std::string_view name, pybind11::ssize_t columns,
                            pybind11::ssize_t rows = -1);

/// The elements of a C-contiguous array.
inline std::span<const double> values(const DoubleArray& a) {
  return {a.data(), static_cast<std::size_t>(a.size())};
}

/// A new uninitialized array of the given shape.
DoubleArray new_array(std::vector<pybind11::ssize_t> shape);

/// A new 1-D array with a copy of `x`.
DoubleArray vector_result(const std::vector<double>& x);

}  // namespace ctopt::python
