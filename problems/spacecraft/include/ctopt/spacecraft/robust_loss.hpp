/// \file
/// ctopt/spacecraft/robust_loss.hpp — the optional robust loss of the spacecraft estimators, for
/// readings with outliers.
///
/// EstimatorSettings::loss and EstimatorSettings::loss_scale (`ctopt attitude --loss K
/// --loss-scale C`). The default, RobustLoss::kNone, is plain least squares (the paper's
/// estimators, unchanged). Otherwise:
///
///  * spline estimators and splVan: every sun, TAM and gyro residual block (J_y, J_ω or J_step) gets
///    the loss ρ of ctopt/solver/robust_loss_kind.hpp with scale c = loss_scale on the whitened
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

#include "ctopt/solver/robust_loss_kind.hpp"

namespace ctopt::spacecraft {

using ctopt::parse_robust_loss;  // "none", "huber" or "cauchy" (ctopt/solver/robust_loss_kind.hpp)
using ctopt::RobustLoss;         // the robust loss of the measurement residuals (see header)
using ctopt::to_string;

}  // namespace ctopt::spacecraft
