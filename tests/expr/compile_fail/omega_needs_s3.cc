// Expected to fail: the angular rate leaves (here the angular jerk) are defined for S3 splines only.
#include "ctopt/expr/spline.hpp"
#include "ctopt/lie/so3.hpp"

int main() {
  using Leaf = ctopt::expr::GroupSplineAt<ctopt::SO3, 2, ctopt::expr::SplineQuantity::kJerkBody>;
  return static_cast<int>(sizeof(Leaf));
}
