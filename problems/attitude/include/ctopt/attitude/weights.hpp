/// \file
/// ctopt/attitude/weights.hpp — the square-root information of an isotropic noise model.
///
/// Every weighted term of the attitude problems with the same σ on each of its n components
/// (a bearing, a gyro reading, a prior, a random walk's density) is weighted by
///
///     S = (1/σ) 1_n,   Sᵀ S = Σ⁻¹ = σ⁻² 1_n,
///
/// the form expr::make_residual_block takes (the residual it adds is S e).
#pragma once

#include <Eigen/Core>

namespace ctopt::attitude {

/// (1/σ) · 1 (n × n) as a square-root information matrix. Throws ctopt::InvalidArgument naming σ
/// unless it is finite and > 0, and n unless it is ≥ 1.
Eigen::MatrixXd isotropic_sqrt_information(int n, double sigma);

}  // namespace ctopt::attitude
