// Expected to fail: a fourth time derivative of a group spline (supported: K = 1 … 3).
#include <vector>

#include "ctopt/expr/spline.hpp"

int main() {
  std::vector<double> q(4 * 4, 0.0);
  const ctopt::KnotSequence knots = ctopt::KnotSequence::uniform(0.0, 1.0, 1.0, 2);
  const ctopt::expr::GroupSplineVariables<ctopt::S3, 2> spline(knots, q.data(), "q");
  const auto e = spline.derivative<4>(0.5);
  (void)e;
}
