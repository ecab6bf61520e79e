/// \file
/// ctopt/spacecraft/robust_loss.hpp — the optional robust loss of the spacecraft estimators, for
/// readings with outliers.
///
/// EstimatorSettings::loss and EstimatorSettings::loss_scale (`ctopt attitude --loss K
/// --loss-scale C`). The default, RobustLoss::kNone, is plain least squares (the paper's
/// estimators, unchanged). Otherwise:
///
///  * spline estimators and splVan: every sun, TAM and gyro residual block (J_y, J_ω or J_step) gets
///    the loss ρ of ctopt/solver/loss_function.hpp with scale c = loss_scale on the whitened
///    residual norm |S r| (units of the sensor's σ): Huber is quadratic up to c σ and linear beyond,
///    Cauchy is c² log(1 + s/c²). The priors and the bias random-walk and dynamics integrals keep
///    plain least squares (they are no measurements).
///  * MEKF: ignores the loss. A filter has no loss; an innovation gate was tried and locks out: from
///    the 120° prior the MEKF's covariance becomes small long before its error does, so a gate on
///    the Mahalanobis distance rejects most good readings. On the default run 100× outliers on 1 % of
///    the readings do not raise the MEKF's MADE (its error is its start transient;
///    tests/spacecraft/bad_data_test.cc).
///
/// c = 5 by default: a clean 3-component residual exceeds 5 σ with probability 1.4e-5, so clean
/// runs are all but unchanged (docs/SPACECRAFT.md, "Bad data").
#pragma once

#include <string>

namespace ctopt::spacecraft {

/// The robust loss of the measurement residuals (see header).
enum class RobustLoss {
  kNone,    ///< plain least squares (the default)
  kHuber,   ///< Huber, quadratic up to loss_scale σ, linear beyond
  kCauchy,  ///< Cauchy (Lorentzian), ρ(s) = c² log(1 + s/c²)
};

/// "none", "huber" or "cauchy".
std::string to_string(RobustLoss loss);
/// Parses "none", "huber" or "cauchy"; throws ctopt::InvalidArgument naming the text otherwise.
RobustLoss parse_robust_loss(const std::string& text);

}  // namespace ctopt::spacecraft
