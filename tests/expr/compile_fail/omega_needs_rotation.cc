// Expected to fail: the angular rate leaves (here the angular jerk) are defined for rotation
// splines (S3, SO3) only, not for SE3.
#include "ctopt/expr/spline.hpp"
#include "ctopt/lie/se3.hpp"

int main() {
  using Leaf = ctopt::expr::GroupSplineAt<ctopt::SE3, 2, ctopt::expr::SplineQuantity::kJerkBody>;
  return static_cast<int>(sizeof(Leaf));
}
