/// \file
/// ctopt/solver/robust_loss_kind.hpp — a robust loss chosen by name, as settings and command lines
/// choose it.
///
/// Problem modules let their users pick the loss of their measurement residuals by name
/// (`ctopt attitude --loss huber`, `ctopt imu --loss cauchy`); this is the one place that maps names
/// to the losses of ctopt/solver/loss_function.hpp:
///
///     RobustLoss kind = parse_robust_loss("huber");              // throws InvalidArgument if unknown
///     std::shared_ptr<const LossFunction> rho = make_robust_loss(kind, 5.0);  // nullptr for kNone
///     problem.add_residual_block(f, blocks, S, rho, "sun reading at t = 17 s");
///
/// The scale c is in the units of the whitened residual |S r| (multiples of the sensor's σ): Huber
/// is quadratic up to |S r| = c and linear beyond, Cauchy is c² log(1 + s/c²).
#pragma once

#include <memory>
#include <string>

#include "ctopt/solver/loss_function.hpp"

namespace ctopt {

/// A robust loss by name (see header).
enum class RobustLoss {
  kNone,    ///< plain least squares ("none")
  kHuber,   ///< HuberLoss: quadratic up to the scale, linear beyond ("huber")
  kCauchy,  ///< CauchyLoss (Lorentzian), ρ(s) = c² log(1 + s/c²) ("cauchy")
};

/// "none", "huber" or "cauchy".
std::string to_string(RobustLoss loss);

/// Parses "none", "huber" or "cauchy"; throws ctopt::InvalidArgument "robust loss '<text>',
/// expected none, huber or cauchy" otherwise.
RobustLoss parse_robust_loss(const std::string& text);

/// The loss of `kind` at scale c (whitened units, finite and > 0 unless kind is kNone): a
/// HuberLoss(c) or CauchyLoss(c), nullptr for kNone (plain least squares). Throws
/// ctopt::InvalidArgument naming c if it is not finite and > 0 for a robust kind.
std::shared_ptr<const LossFunction> make_robust_loss(RobustLoss kind, double c);

}  // namespace ctopt
