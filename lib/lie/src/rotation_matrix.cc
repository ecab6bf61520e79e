#include "ctopt/lie/detail/rotation_matrix.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/LU>
#include <Eigen/SVD>

#include "ctopt/core/error.hpp"
#include "ctopt/core/format.hpp"

namespace ctopt::detail {

void check_rotation_matrix(const Eigen::Matrix3d& r, double tolerance, std::string_view who) {
  // Strings are built only on the error paths: from_coeffs is called per evaluation by users.
  const auto prefix = [who] { return std::string(who); };
  if (!all_finite(r)) {
    throw InvalidArgument(prefix() + ": rotation matrix " + format_values(r) +
                          " has a non-finite entry");
  }
  const double defect = (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (!(defect <= tolerance)) {
    throw InvalidArgument(prefix() + ": matrix " + format_values(r) +
                          " is not orthogonal: max |R^T R - 1| = " + format_double(defect) +
                          ", expected at most " + format_double(tolerance) +
                          " (use project for the nearest rotation)");
  }
  const double det = r.determinant();
  if (!(det > 0.0)) {
    throw InvalidArgument(prefix() + ": matrix " + format_values(r) + " has determinant " +
                          format_double(det) +
                          ", expected +1 (it is a reflection, not a rotation)");
  }
}

Eigen::Vector4d quaternion_from_rotation_matrix(const Eigen::Matrix3d& r) {
  // Shepperd: divide by the largest of 4η², 4ε_x², 4ε_y², 4ε_z² to avoid cancellation.
  const double tr = r.trace();
  Eigen::Vector4d q;  // [x, y, z, w]
  if (tr >= r(0, 0) && tr >= r(1, 1) && tr >= r(2, 2)) {
    const double w = 0.5 * std::sqrt(std::max(0.0, 1.0 + tr));
    const double f = 0.25 / w;
    q << (r(2, 1) - r(1, 2)) * f, (r(0, 2) - r(2, 0)) * f, (r(1, 0) - r(0, 1)) * f, w;
  } else if (r(0, 0) >= r(1, 1) && r(0, 0) >= r(2, 2)) {
    const double x = 0.5 * std::sqrt(std::max(0.0, 1.0 + r(0, 0) - r(1, 1) - r(2, 2)));
    const double f = 0.25 / x;
    q << x, (r(0, 1) + r(1, 0)) * f, (r(0, 2) + r(2, 0)) * f, (r(2, 1) - r(1, 2)) * f;
  } else if (r(1, 1) >= r(2, 2)) {
    const double y = 0.5 * std::sqrt(std::max(0.0, 1.0 - r(0, 0) + r(1, 1) - r(2, 2)));
    const double f = 0.25 / y;
    q << (r(0, 1) + r(1, 0)) * f, y, (r(1, 2) + r(2, 1)) * f, (r(0, 2) - r(2, 0)) * f;
  } else {
    const double z = 0.5 * std::sqrt(std::max(0.0, 1.0 - r(0, 0) - r(1, 1) + r(2, 2)));
    const double f = 0.25 / z;
    q << (r(0, 2) + r(2, 0)) * f, (r(1, 2) + r(2, 1)) * f, z, (r(1, 0) - r(0, 1)) * f;
  }
  if (q(3) < 0.0) q = -q;
  return q / q.norm();
}

Eigen::Matrix3d nearest_rotation_matrix(const Eigen::Matrix3d& m, std::string_view who) {
  const auto prefix = [who] { return std::string(who); };
  if (!all_finite(m)) {
    throw InvalidArgument(prefix() + ": matrix " + format_values(m) + " has a non-finite entry");
  }
  const double norm = m.norm();
  if (!(norm > 1e-150)) {
    throw InvalidArgument(prefix() + ": matrix " + format_values(m) + " has norm " +
                          format_double(norm) + ", no nearest rotation to a zero matrix");
  }
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(m / norm, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
  return svd.matrixU() * d * svd.matrixV().transpose();
}

}  // namespace ctopt::detail
