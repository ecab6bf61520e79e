// ctopt/attitude/weights.hpp: the isotropic square-root information.
#include "ctopt/attitude/weights.hpp"

#include <cmath>
#include <string>

#include "ctopt/core/error.hpp"
#include "ctopt/core/format.hpp"

namespace ctopt::attitude {

Eigen::MatrixXd isotropic_sqrt_information(int n, double sigma) {
  if (n < 1) throw InvalidArgument("isotropic_sqrt_information: dimension " + std::to_string(n) + ", expected >= 1");
  if (!std::isfinite(sigma) || !(sigma > 0.0)) {
    throw InvalidArgument("isotropic_sqrt_information: sigma " + format_double(sigma) + ", expected a finite value > 0");
  }
  return Eigen::MatrixXd::Identity(n, n) / sigma;
}

}  // namespace ctopt::attitude
