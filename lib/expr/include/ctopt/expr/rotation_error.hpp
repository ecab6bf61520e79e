/// \file
/// ctopt/expr/rotation_error.hpp — the error between a measured rotation and a predicted one, as
/// the rotation vector of the left-chart difference.
///
///     auto e = expr::rotation_measurement_error(reading.q_SI, q_SB * q.value(reading.t));
///     // S3:  e = 2 log(q̃ q̂⁻¹)   (S3::exp(φ) rotates by 2|φ|, so 2 log is the rotation vector, rad)
///     // SO3: e = log(R̃ R̂ᵀ)
///
/// Every rotation reading (a star tracker, a rotation prior, a visual-odometry increment) has this
/// error; written by hand it needs two details that this function does:
///  * the factor 2 for S3, so that e is the rotation vector in rad and its σ is the sensor's angle σ;
///  * the sign association for S3. q and −q are the same rotation, but log is not invariant under
///    the sign: 2 log(q̃ q̂⁻¹) is small only if q̃ and q̂ lie in the same hemisphere. The measured
///    quaternion is therefore taken with the sign of the prediction's value NOW, evaluated from the
///    design variables' memory when the error is built (so build it after the variables hold their
///    initial values); the solver then moves the estimate continuously and the error stays smooth.
/// SO3 needs no association: a rotation matrix has one sign.
#pragma once

#include <string>
#include <type_traits>
#include <utility>

#include "ctopt/expr/constant.hpp"
#include "ctopt/expr/group_ops.hpp"
#include "ctopt/expr/linearize.hpp"
#include "ctopt/expr/node.hpp"
#include "ctopt/lie/s3.hpp"
#include "ctopt/lie/so3.hpp"

namespace ctopt::expr {

/// The measured quaternion with the sign of `predicted` (both [ε; η]): −measured if their dot
/// product is negative, else measured itself.
inline S3 associate_sign(const S3& measured, const S3& predicted) {
  return measured.coeffs().dot(predicted.coeffs()) < 0.0 ? S3::from_coeffs(-measured.coeffs()) : measured;
}

/// e = 2 log(q̃ q̂⁻¹) for an S3 prediction q̂ (an expression) and a measured q̃, with q̃'s sign
/// associated to q̂'s current value (see the header comment); `name` labels q̃ in the printed
/// expression. The rotation vector of the error, rad, in the left chart (q̃ = exp(e/2) q̂).
template <Expression E>
  requires std::is_same_v<value_t<E>, S3>
auto rotation_measurement_error(const S3& measured, E&& predicted, std::string name = "q~") {
  const S3 associated = associate_sign(measured, evaluate(predicted));
  return 2.0 * log(constant(associated, std::move(name)) * inverse(std::forward<E>(predicted)));
}

/// e = log(R̃ R̂ᵀ) for an SO3 prediction R̂ (an expression) and a measured R̃: the rotation vector
/// of the error, rad, in the left chart (R̃ = exp(e) R̂). No sign to associate.
template <Expression E>
  requires std::is_same_v<value_t<E>, SO3>
auto rotation_measurement_error(const SO3& measured, E&& predicted, std::string name = "R~") {
  return log(constant(measured, std::move(name)) * inverse(std::forward<E>(predicted)));
}

}  // namespace ctopt::expr
