// Expected to fail: operator+ on group elements.
#include "ctopt/expr/arithmetic.hpp"
#include "ctopt/expr/group_ops.hpp"
#include "ctopt/expr/variable.hpp"

int main() {
  double q[4] = {0, 0, 0, 1};
  const auto g = ctopt::expr::group_variable<ctopt::S3>(q, "q");
  const auto e = g + g;
  (void)e;
}
