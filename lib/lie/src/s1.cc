#include "ctopt/lie/s1.hpp"

#include <cmath>
#include <numbers>
#include <ostream>
#include <string>

#include "ctopt/core/error.hpp"
#include "ctopt/core/format.hpp"

namespace ctopt {

template class GenericJacobians<S1, 2, 1>;

S1 S1::from_coeffs(const Ambient& z, double tolerance) {
  if (!all_finite(z)) {
    throw InvalidArgument("S1::from_coeffs: complex number " + format_values(z) +
                          " has a non-finite coefficient");
  }
  const double n = z.norm();
  if (!(std::abs(n - 1.0) <= tolerance)) {
    throw InvalidArgument("S1::from_coeffs: complex number " + format_values(z) + " has modulus " +
                          format_double(n) + ", expected 1 within " + format_double(tolerance) +
                          " (use S1::project to normalize)");
  }
  return S1(z, Unchecked{});
}

S1 S1::project(const Ambient& z) {
  if (!all_finite(z)) {
    throw InvalidArgument("S1::project: complex number " + format_values(z) +
                          " has a non-finite coefficient");
  }
  const double n = z.norm();
  if (!(n > 1e-150)) {
    throw InvalidArgument("S1::project: complex number " + format_values(z) + " has modulus " +
                          format_double(n) + ", cannot normalize zero");
  }
  return S1(z / n, Unchecked{});
}

S1 S1::from_angle(double angle) { return exp(Tangent(angle)); }

double S1::angle() const {
  const double a = std::atan2(z_(0), z_(1));
  return a == -std::numbers::pi ? std::numbers::pi : a;  // (−π, π]: atan2(−0, −1) = −π
}

Eigen::Matrix2d S1::rotation_matrix() const {
  Eigen::Matrix2d r;
  r << z_(1), -z_(0), z_(0), z_(1);
  return r;
}

S1 S1::exp(const Tangent& phi) {
  if (!std::isfinite(phi(0))) {
    throw InvalidArgument("S1::exp: angle " + format_double(phi(0)) + " is not finite");
  }
  return S1(Ambient(std::sin(phi(0)), std::cos(phi(0))), Unchecked{});
}

std::ostream& operator<<(std::ostream& os, const S1& z) {
  return os << "S1" << format_values(z.coeffs());
}

}  // namespace ctopt
