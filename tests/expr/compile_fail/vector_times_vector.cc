// Expected to fail: vector * vector is ambiguous.
#include "ctopt/expr/arithmetic.hpp"
#include "ctopt/expr/variable.hpp"

int main() {
  double x[3] = {};
  const auto a = ctopt::expr::vector_variable<3>(x, "a");
  const auto e = a * a;
  (void)e;
}
