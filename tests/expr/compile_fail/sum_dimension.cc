// Expected to fail: adding a 3-vector and a 2-vector.
#include "ctopt/expr/arithmetic.hpp"
#include "ctopt/expr/variable.hpp"

int main() {
  double x[3] = {}, y[2] = {};
  const auto e = ctopt::expr::vector_variable<3>(x, "a") + ctopt::expr::vector_variable<2>(y, "b");
  (void)e;
}
