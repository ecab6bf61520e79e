#include "ctopt/solver/loss_function.hpp"

#include <cmath>
#include <string>

#include "ctopt/core/error.hpp"
#include "ctopt/core/format.hpp"

namespace ctopt {
namespace {

void check_positive(const char* what, const char* name, double v) {
  if (!std::isfinite(v) || !(v > 0.0)) {
    throw InvalidArgument(std::string(what) + ": " + name + " = " + format_double(v) +
                          " must be finite and > 0");
  }
}

}  // namespace

void TrivialLoss::evaluate(double s, double rho[3]) const {
  rho[0] = s;
  rho[1] = 1.0;
  rho[2] = 0.0;
}

HuberLoss::HuberLoss(double a) : a_(a), b_(a * a) { check_positive("HuberLoss", "threshold a", a); }

void HuberLoss::evaluate(double s, double rho[3]) const {
  if (s > b_) {
    const double r = std::sqrt(s);  // |r| > a
    rho[0] = 2.0 * a_ * r - b_;
    rho[1] = a_ / r;
    rho[2] = -0.5 * rho[1] / s;
  } else {
    rho[0] = s;
    rho[1] = 1.0;
    rho[2] = 0.0;
  }
}

CauchyLoss::CauchyLoss(double b) : sqrt_b_(b), b_(b * b), inv_b_(1.0 / (b * b)) {
  check_positive("CauchyLoss", "scale b", b);
}

void CauchyLoss::evaluate(double s, double rho[3]) const {
  const double sum = 1.0 + s * inv_b_;
  const double inv = 1.0 / sum;
  rho[0] = b_ * std::log1p(s * inv_b_);
  rho[1] = inv;
  rho[2] = -inv_b_ * inv * inv;
}

}  // namespace ctopt
