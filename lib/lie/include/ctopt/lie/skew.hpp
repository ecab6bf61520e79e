/// \file
/// ctopt/lie/skew.hpp — the cross-product matrix a^× and its inverse.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace ctopt {

/// The matrix a^× with a^× x = a × x for all x (notation of Eq. 28).
template <class Derived>
Eigen::Matrix3d skew(const Eigen::MatrixBase<Derived>& a) {
  Eigen::Matrix3d m;
  m << 0.0, -a(2), a(1),  //
      a(2), 0.0, -a(0),   //
      -a(1), a(0), 0.0;
  return m;
}

/// The vector a of a skew-symmetric part: unskew(a^×) = a; for a general M it returns the
/// vector of (M - Mᵀ)/2.
template <class Derived>
Eigen::Vector3d unskew(const Eigen::MatrixBase<Derived>& m) {
  return 0.5 * Eigen::Vector3d(m(2, 1) - m(1, 2), m(0, 2) - m(2, 0), m(1, 0) - m(0, 1));
}

}  // namespace ctopt
