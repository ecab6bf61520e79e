// Davenport's q-method (ctopt/spacecraft/qmethod.hpp).
#include "ctopt/spacecraft/qmethod.hpp"

#include <cmath>
#include <string>

#include <Eigen/Eigenvalues>

#include "ctopt/core/error.hpp"
#include "ctopt/core/format.hpp"

namespace ctopt::spacecraft {

S3 davenport_q_method(std::span<const VectorObservation> observations) {
  if (observations.size() < 2) {
    throw InvalidArgument("davenport_q_method: " + std::to_string(observations.size()) +
                          " observations, expected at least 2 non-parallel ones");
  }
  Eigen::Matrix3d B = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < observations.size(); ++i) {
    const VectorObservation& o = observations[i];
    const double nb = o.body.norm(), nr = o.reference.norm();
    if (!o.body.allFinite() || !o.reference.allFinite() || !(nb > 0.0) || !(nr > 0.0)) {
      throw InvalidArgument("davenport_q_method: observation " + std::to_string(i) + " has body vector " +
                            format_values(o.body) + " and reference " + format_values(o.reference) +
                            ", expected finite non-zero vectors");
    }
    if (!std::isfinite(o.weight) || !(o.weight > 0.0)) {
      throw InvalidArgument("davenport_q_method: observation " + std::to_string(i) + " has weight " +
                            format_double(o.weight) + ", expected a finite value > 0");
    }
    B += o.weight * (o.body / nb) * (o.reference / nr).transpose();
  }
  const double sigma = B.trace();
  const Eigen::Vector3d z(B(1, 2) - B(2, 1), B(2, 0) - B(0, 2), B(0, 1) - B(1, 0));
  Eigen::Matrix4d K;
  K.topLeftCorner<3, 3>() = B + B.transpose() - sigma * Eigen::Matrix3d::Identity();
  K.topRightCorner<3, 1>() = z;
  K.bottomLeftCorner<1, 3>() = z.transpose();
  K(3, 3) = sigma;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eig(K);  // eigenvalues ascending
  const Eigen::Vector4d lambda = eig.eigenvalues();
  const double scale = std::max(std::abs(lambda(3)), 1e-300);
  if (!(lambda(3) - lambda(2) > 1e-10 * scale)) {
    throw InvalidArgument("davenport_q_method: the observations do not determine the attitude (largest "
                          "eigenvalues " + format_double(lambda(3)) + " and " + format_double(lambda(2)) +
                          " of K coincide: all directions parallel?), expected at least two non-parallel directions");
  }
  Eigen::Vector4d q = eig.eigenvectors().col(3);
  q.head<3>() = -q.head<3>();  // Shuster's quaternion is the inverse of ours
  if (q(3) < 0.0) q = -q;
  return S3::project(q);
}

}  // namespace ctopt::spacecraft
