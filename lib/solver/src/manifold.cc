#include "ctopt/solver/manifold.hpp"

#include <string>

#include "ctopt/core/error.hpp"

namespace ctopt {

EuclideanManifold::EuclideanManifold(int n) : n_(n) {
  if (n < 1) {
    throw InvalidArgument("EuclideanManifold: size " + std::to_string(n) + " is not >= 1");
  }
}

void EuclideanManifold::plus(const double* x, const double* delta, double* x_plus) const {
  for (int i = 0; i < n_; ++i) x_plus[i] = x[i] + delta[i];
}

}  // namespace ctopt
