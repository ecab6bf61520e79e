#include "ctopt/spline/angular_velocity.hpp"

#include <string>

#include "ctopt/core/error.hpp"

namespace ctopt {

Eigen::Vector3d angular_velocity_body(const S3& q, const S3::Ambient& q_dot) {
  return -2.0 * S3::algebra_product(q_dot, q.inverse().coeffs()).head<3>();
}

Eigen::Vector3d angular_velocity_inertial(const S3& q, const S3::Ambient& q_dot) {
  return -2.0 * S3::algebra_product(q.inverse().coeffs(), q_dot).head<3>();
}

Eigen::Vector3d angular_acceleration_body(const S3& q, const S3::Ambient& q_ddot) {
  return -2.0 * S3::algebra_product(q_ddot, q.inverse().coeffs()).head<3>();
}

namespace detail {

void angular_rate_jacobian_factors(const S3& q, const S3::Ambient& x_dot, bool body,
                                   Eigen::Matrix<double, 3, 4>& A, Eigen::Matrix<double, 3, 4>& B) {
  const S3::Ambient q_inv = q.inverse().coeffs();
  Eigen::Matrix4d conj = Eigen::Matrix4d::Identity();  // ∂(q⁻¹) = conj ∂q for unit q
  conj.topLeftCorner<3, 3>() *= -1.0;
  if (body) {  // −2 W(ẋ q⁻¹) = −2 W (q⁻¹)^R ẋ = −2 W ẋ^L q⁻¹
    A = -2.0 * S3::W() * S3::right_matrix(q_inv);
    B = -2.0 * S3::W() * S3::left_matrix(x_dot) * conj;
  } else {  // −2 W(q⁻¹ ẋ) = −2 W (q⁻¹)^L ẋ = −2 W ẋ^R q⁻¹
    A = -2.0 * S3::W() * S3::left_matrix(q_inv);
    B = -2.0 * S3::W() * S3::right_matrix(x_dot) * conj;
  }
}

void check_evaluation(int num_derivatives, int num_jacobians, int needed_derivatives,
                      int needed_jacobians, const char* what) {
  if (num_derivatives < needed_derivatives || num_jacobians < needed_jacobians) {
    throw InvalidArgument(std::string(what) + ": the spline evaluation has derivatives = " +
                          std::to_string(num_derivatives) + ", jacobians = " +
                          std::to_string(num_jacobians) + ", expected derivatives >= " +
                          std::to_string(needed_derivatives) + " and jacobians >= " +
                          std::to_string(needed_jacobians) + " in the SplineRequest");
  }
}

}  // namespace detail
}  // namespace ctopt
