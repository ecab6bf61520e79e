// The stopping rules of solve() as predicates (lib/solver/src/termination.hpp): each fires exactly
// at its threshold (inclusive or strict as solver_options.hpp says), not short of it, and its
// message names the quantity and the threshold. (The damping limit is tested with the policy
// that holds λ: levenberg_marquardt_policy_test.cc.)
#include <limits>
#include <optional>
#include <string>

#include <gtest/gtest.h>

#include "ctopt/solver/solver_options.hpp"
#include "termination.hpp"  // lib/solver/src

namespace ctopt {
namespace {

using detail::Termination;

TEST(Termination, GradientToleranceFiresAtOrBelowTheTolerance) {
  SolverOptions o;
  o.gradient_tolerance = 1e-6;
  EXPECT_FALSE(detail::gradient_tolerance_reached(2e-6, o).has_value());
  EXPECT_FALSE(detail::gradient_tolerance_reached(std::numeric_limits<double>::quiet_NaN(), o).has_value());
  const std::optional<Termination> stop = detail::gradient_tolerance_reached(1e-6, o);
  ASSERT_TRUE(stop.has_value());
  EXPECT_EQ(stop->reason, TerminationReason::kGradientTolerance);
  EXPECT_EQ(stop->message, "Gradient tolerance reached: |gradient|_inf = 1.00e-06 <= gradient_tolerance = 1.00e-06");
}

TEST(Termination, ParameterToleranceIsRelativeToTheStateNorm) {
  SolverOptions o;
  o.parameter_tolerance = 0.5;
  // |δ| ≤ 0.5 · (|x| + 0.5) = 0.5 · 2.5 = 1.25 for |x| = 2.
  EXPECT_FALSE(detail::parameter_tolerance_reached(1.3, 2.0, o).has_value());
  const std::optional<Termination> stop = detail::parameter_tolerance_reached(1.25, 2.0, o);
  ASSERT_TRUE(stop.has_value());
  EXPECT_EQ(stop->reason, TerminationReason::kParameterTolerance);
  EXPECT_EQ(stop->message,
            "Parameter tolerance reached: |step| = 1.25e+00 <= parameter_tolerance * (|x| + parameter_tolerance) = "
            "1.25e+00 (parameter_tolerance = 5.00e-01)");
  o.parameter_tolerance = 0.0;  // off: only a zero step stops
  EXPECT_FALSE(detail::parameter_tolerance_reached(1e-300, 2.0, o).has_value());
  EXPECT_TRUE(detail::parameter_tolerance_reached(0.0, 2.0, o).has_value());
}

TEST(Termination, FunctionToleranceIsTheRelativeCostChangeOfAnAcceptedStep) {
  SolverOptions o;
  o.function_tolerance = 0.25;
  EXPECT_FALSE(detail::function_tolerance_reached(4.0, 2.9, o).has_value());  // 1.1 > 0.25 · 4
  const std::optional<Termination> stop = detail::function_tolerance_reached(4.0, 3.0, o);
  ASSERT_TRUE(stop.has_value());
  EXPECT_EQ(stop->reason, TerminationReason::kFunctionTolerance);
  EXPECT_EQ(stop->message, "Function tolerance reached: |cost change| / cost = 2.50e-01 <= function_tolerance = 2.50e-01");
  // From a zero cost any accepted step stops, and the relative change is printed as 0.
  const std::optional<Termination> zero = detail::function_tolerance_reached(0.0, 0.0, o);
  ASSERT_TRUE(zero.has_value());
  EXPECT_EQ(zero->message, "Function tolerance reached: |cost change| / cost = 0.00e+00 <= function_tolerance = 2.50e-01");
}

TEST(Termination, MaxIterationsFiresWhenAsManyIterationsAreDone) {
  SolverOptions o;
  o.max_iterations = 5;
  EXPECT_FALSE(detail::max_iterations_reached(4, o).has_value());
  const std::optional<Termination> stop = detail::max_iterations_reached(5, o);
  ASSERT_TRUE(stop.has_value());
  EXPECT_EQ(stop->reason, TerminationReason::kMaxIterations);
  EXPECT_EQ(stop->message, "Maximum number of iterations reached: 5 (max_iterations = 5)");
  o.max_iterations = 0;  // iteration 0 only
  EXPECT_TRUE(detail::max_iterations_reached(0, o).has_value());
}

TEST(Termination, TheWallTimeBudgetIsExhaustedOnlyWhenSetAndExceeded) {
  SolverOptions o;
  EXPECT_FALSE(detail::wall_time_exhausted(1e9, o).has_value());  // no budget
  o.max_wall_time_seconds = 2.0;
  EXPECT_FALSE(detail::wall_time_exhausted(2.0, o).has_value());
  const std::optional<Termination> stop = detail::wall_time_exhausted(2.5, o);
  ASSERT_TRUE(stop.has_value());
  EXPECT_EQ(stop->reason, TerminationReason::kMaxWallTime);
  EXPECT_EQ(stop->message, "Wall-time budget exhausted: 2.50e+00 s > max_wall_time_seconds = 2.00e+00");
}

}  // namespace
}  // namespace ctopt
