/// \file
/// ctopt/core/format.hpp — formatting numbers and small vectors for error messages and output.
#pragma once

#include <sstream>
#include <string>

#include <Eigen/Core>

namespace ctopt {

/// Formats a double with full round-trip precision (17 significant digits, shortest form).
std::string format_double(double value);

/// Formats an Eigen vector or matrix as "[a, b, c]" (row-major for matrices: "[[a, b], [c, d]]").
template <class Derived>
std::string format_values(const Eigen::DenseBase<Derived>& m) {
  std::string out = "[";
  if (m.cols() == 1 || m.rows() == 1) {
    for (Eigen::Index i = 0; i < m.size(); ++i) {
      if (i) out += ", ";
      out += format_double(static_cast<double>(m.derived().coeff(i)));
    }
  } else {
    for (Eigen::Index r = 0; r < m.rows(); ++r) {
      if (r) out += ", ";
      out += "[";
      for (Eigen::Index c = 0; c < m.cols(); ++c) {
        if (c) out += ", ";
        out += format_double(static_cast<double>(m.derived().coeff(r, c)));
      }
      out += "]";
    }
  }
  return out + "]";
}

/// True if every coefficient is finite (no NaN, no infinity).
template <class Derived>
bool all_finite(const Eigen::DenseBase<Derived>& m) {
  return m.derived().array().isFinite().all();
}

}  // namespace ctopt
