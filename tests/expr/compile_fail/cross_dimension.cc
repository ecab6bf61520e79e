// Expected to fail: cross product of 4-vectors.
#include "ctopt/expr/variable.hpp"
#include "ctopt/expr/vector_functions.hpp"

int main() {
  double x[4] = {};
  const auto a = ctopt::expr::vector_variable<4>(x, "a");
  const auto e = ctopt::expr::cross(a, a);
  (void)e;
}
