// Expected to fail: rotating a 2-vector with a quaternion.
#include "ctopt/expr/group_ops.hpp"
#include "ctopt/expr/variable.hpp"

int main() {
  double q[4] = {0, 0, 0, 1}, x[2] = {};
  const auto e = ctopt::expr::rotate(ctopt::expr::group_variable<ctopt::S3>(q, "q"), ctopt::expr::vector_variable<2>(x, "x"));
  (void)e;
}
