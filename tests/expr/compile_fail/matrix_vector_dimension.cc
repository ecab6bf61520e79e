// Expected to fail: a 3 x 3 matrix times a 4-vector.
#include "ctopt/expr/arithmetic.hpp"
#include "ctopt/expr/variable.hpp"

int main() {
  double x[4] = {};
  const auto e = Eigen::Matrix3d::Identity() * ctopt::expr::vector_variable<4>(x, "a");
  (void)e;
}
