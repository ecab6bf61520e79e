// The posterior attitude σ, its worst axis and NEES (ctopt/spacecraft/uncertainty.hpp).
#include "ctopt/spacecraft/uncertainty.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "ctopt/core/error.hpp"
#include "ctopt/core/format.hpp"

namespace ctopt::spacecraft {

namespace {
constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;
}

AttitudeUncertainty summarize_attitude_uncertainty(std::span<const AttitudeCovarianceSample> samples,
                                                   const AttitudeTrajectory& estimate) {
  if (samples.empty()) throw InvalidArgument("attitude uncertainty: no covariance sample, expected at least one");
  double sigma_sum = 0.0;
  Eigen::Matrix3d inertial = Eigen::Matrix3d::Zero();
  for (const AttitudeCovarianceSample& s : samples) {
    if (!s.covariance.allFinite()) {
      throw InvalidArgument("attitude uncertainty: the covariance at t = " + format_double(s.t) + " s is not finite");
    }
    const S3 q = estimate.attitude(s.t);
    if (!q.coeffs().allFinite())
      throw DomainError("attitude uncertainty: the estimate at t = " + format_double(s.t) + " s is not finite");
    const Eigen::Matrix3d r = q.rotation_matrix();  // body ← inertial; δθ_I = Rᵀ δθ_B
    sigma_sum += std::sqrt(std::max(0.0, s.covariance.trace()));
    inertial += r.transpose() * s.covariance * r;
  }
  const double n = static_cast<double>(samples.size());
  inertial /= n;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(0.5 * (inertial + inertial.transpose()));
  AttitudeUncertainty out;
  out.sigma_deg = sigma_sum / n * kRadToDeg;
  out.worst_axis_sigma_deg = std::sqrt(std::max(0.0, eig.eigenvalues()(2))) * kRadToDeg;
  out.worst_axis = eig.eigenvectors().col(2).normalized();
  // A sign convention for a readable direction: the largest component positive.
  Eigen::Index largest = 0;
  out.worst_axis.cwiseAbs().maxCoeff(&largest);
  if (out.worst_axis(largest) < 0.0) out.worst_axis = -out.worst_axis;
  return out;
}

std::optional<double> attitude_nees(std::span<const TruthSample> truth, const AttitudeTrajectory& estimate,
                                    std::span<const AttitudeCovarianceSample> samples) {
  double sum = 0.0;
  int count = 0;
  for (const AttitudeCovarianceSample& s : samples) {
    const auto it = std::lower_bound(truth.begin(), truth.end(), s.t - 1e-6,
                                     [](const TruthSample& a, double t) { return a.t < t; });
    if (it == truth.end() || std::abs(it->t - s.t) > 1e-6) continue;
    const Eigen::LLT<Eigen::Matrix3d> llt(s.covariance);
    if (llt.info() != Eigen::Success || !s.covariance.allFinite()) return std::nullopt;
    S3 d = it->attitude * estimate.attitude(s.t).inverse();
    if (d.w() < 0.0) d = S3::from_coeffs(-d.coeffs());  // the shorter rotation (q and −q are one)
    const Eigen::Vector3d e = 2.0 * d.log();  // the rotation vector (S3::exp(φ) rotates by 2|φ|)
    sum += e.dot(llt.solve(e));
    ++count;
  }
  if (count == 0) return std::nullopt;
  return sum / count;
}

}  // namespace ctopt::spacecraft
