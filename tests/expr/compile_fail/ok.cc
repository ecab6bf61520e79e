// Control case: well-formed expressions compile with the same command line as the failure cases.
#include "ctopt/expr/arithmetic.hpp"
#include "ctopt/expr/group_ops.hpp"
#include "ctopt/expr/spline.hpp"
#include "ctopt/expr/variable.hpp"
#include "ctopt/expr/vector_functions.hpp"

int main() {
  double x[3] = {1, 2, 3}, q[4] = {0, 0, 0, 1};
  const auto a = ctopt::expr::vector_variable<3>(x, "a");
  const auto g = ctopt::expr::group_variable<ctopt::S3>(q, "q");
  const auto e = Eigen::Matrix3d::Identity() * (a + ctopt::expr::rotate(g, a)) - ctopt::expr::cross(a, a);
  (void)e;
  // The spline leaves the spline snippets misuse, used correctly.
  double vertices[4 * 4] = {};
  const ctopt::KnotSequence knots = ctopt::KnotSequence::uniform(0.0, 1.0, 1.0, 2);
  const ctopt::expr::GroupSplineVariables<ctopt::S3, 2> spline(knots, vertices, "q");
  const auto jerk = spline.derivative<3>(0.5) + spline.derivative<1>(0.5);
  (void)jerk;
  (void)sizeof(ctopt::expr::GroupSplineAt<ctopt::S3, 2, ctopt::expr::SplineQuantity::kJerkBody>);
  (void)sizeof(ctopt::expr::GroupSplineAt<ctopt::SO3, 2, ctopt::expr::SplineQuantity::kJerkBody>);
  return 0;
}
