/// \file
/// ctopt/spacecraft/qmethod.hpp — Davenport's q-method: the attitude that best aligns weighted
/// vector observations (Wahba's problem), used to initialize the spline estimators when both bearing
/// sensors are available (Section IV.E, strategy 1).
///
/// Given pairs (b_i, r_i) of unit vectors with b_i ≈ C(q) r_i (body = C(q_BI) · inertial) and
/// weights a_i > 0, the q-method maximizes Σ a_i b_iᵀ C(q) r_i. With B = Σ a_i b_i r_iᵀ, S = B + Bᵀ,
/// σ = tr B, z = [B23 − B32, B31 − B13, B12 − B21]ᵀ and
///
///     K = [[S − σ 1, z], [zᵀ, σ]],
///
/// the eigenvector of K's largest eigenvalue is the optimal quaternion in the convention of Shuster
/// (attitude matrix (η² − |ε|²)1 + 2εεᵀ − 2η ε^×), which is our C(q⁻¹) (docs/CONVENTIONS.md:
/// C(q) = (η² − |ε|²)1 + 2εεᵀ + 2η ε^×); we return its conjugate, so that b_i ≈ C(q) r_i.
/// The vectors are normalized first; the result has η ≥ 0.
///
/// Errors (ctopt::InvalidArgument naming the index and value): fewer than two pairs, a zero or
/// non-finite vector, a weight that is not finite and > 0, and observations that do not determine
/// the attitude (all vectors parallel: the two largest eigenvalues of K coincide).
#pragma once

#include <span>

#include <Eigen/Core>

#include "ctopt/lie/s3.hpp"

namespace ctopt::spacecraft {

/// One vector observation: the measured direction in the body frame, the known direction in the
/// inertial frame, and the weight (1/σ² of the direction's angular error).
struct VectorObservation {
  Eigen::Vector3d body = Eigen::Vector3d::Zero();       ///< measured direction, body frame
  Eigen::Vector3d reference = Eigen::Vector3d::Zero();  ///< known direction, inertial frame
  double weight = 1.0;                                  ///< 1/σ², σ the direction's angular error (rad)
};

/// The q-method's optimal q_BI for the observations (see header).
S3 davenport_q_method(std::span<const VectorObservation> observations);

}  // namespace ctopt::spacecraft
