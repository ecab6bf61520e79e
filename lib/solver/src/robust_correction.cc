#include "ctopt/solver/robust_correction.hpp"

#include <cmath>

namespace ctopt {

RobustCorrection::RobustCorrection(double s, const double rho[3]) {
  if (!(rho[1] > 0.0) || !std::isfinite(rho[1])) {
    sqrt_rho1 = 0.0;
    residual_scaling = 0.0;
    alpha_sq_norm = 0.0;
    return;
  }
  sqrt_rho1 = std::sqrt(rho[1]);
  residual_scaling = sqrt_rho1;
  alpha_sq_norm = 0.0;
  if (s == 0.0 || rho[2] == 0.0) return;
  const double d = 1.0 + 2.0 * s * rho[2] / rho[1];
  if (!(d > kMinCurvatureFactor) || !std::isfinite(d)) return;
  const double sqrt_d = std::sqrt(d);  // = 1 − α, computed directly for accuracy
  const double alpha = 1.0 - sqrt_d;
  residual_scaling = sqrt_rho1 / sqrt_d;
  alpha_sq_norm = alpha / s;
}

void RobustCorrection::correct_jacobian(int m, int n, const double* residual, double* jacobian) const {
  if (alpha_sq_norm == 0.0) {
    for (int k = 0; k < m * n; ++k) jacobian[k] *= sqrt_rho1;
    return;
  }
  for (int c = 0; c < n; ++c) {
    double rtj = 0.0;  // (rᵀ J)_c
    for (int i = 0; i < m; ++i) rtj += residual[i] * jacobian[i * n + c];
    const double f = alpha_sq_norm * rtj;
    for (int i = 0; i < m; ++i) {
      jacobian[i * n + c] = sqrt_rho1 * (jacobian[i * n + c] - f * residual[i]);
    }
  }
}

void RobustCorrection::correct_residual(int m, double* residual) const {
  for (int i = 0; i < m; ++i) residual[i] *= residual_scaling;
}

}  // namespace ctopt
