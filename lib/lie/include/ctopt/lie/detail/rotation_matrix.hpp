/// \file
/// ctopt/lie/detail/rotation_matrix.hpp — checks and conversions of 3×3 rotation matrices shared by
/// S3, SO3 and SE3 (implemented in src/rotation_matrix.cc).
///
/// Not part of the public interface: use SO3::from_matrix, SO3::project, S3::from_rotation_matrix,
/// SE3::from_coeffs instead, which call these with their own name in the error messages.
#pragma once

#include <string_view>

#include <Eigen/Core>

namespace ctopt::detail {

/// Throws ctopt::InvalidArgument (message starts with `who`, names the matrix and the violated
/// condition) unless r is finite, max |rᵀr − 1| ≤ tolerance and det r > 0.
void check_rotation_matrix(const Eigen::Matrix3d& r, double tolerance, std::string_view who);

/// The unit quaternion [ε; η] with η ≥ 0 whose rotation matrix (Eq. 32) is r, by Shepperd's method
/// (accurate for every rotation angle including π). r must be a rotation matrix (not checked).
Eigen::Vector4d quaternion_from_rotation_matrix(const Eigen::Matrix3d& r);

/// The rotation matrix nearest to m in the Frobenius norm (U diag(1, 1, det UVᵀ) Vᵀ from the SVD
/// m = U Σ Vᵀ). Throws ctopt::InvalidArgument, starting with `who`, if m is not finite or is zero.
Eigen::Matrix3d nearest_rotation_matrix(const Eigen::Matrix3d& m, std::string_view who);

}  // namespace ctopt::detail
