// The typed SegmentKernel suite: include once per test executable after defining
// CTOPT_KERNEL_CASES (a ::testing::Types<SplineCase<G, O>...> list).
#pragma once

#include "segment_kernel_property.hpp"

namespace ctopt::test {
namespace {

template <class Case>
class SegmentKernelProperty : public ::testing::Test {};

TYPED_TEST_SUITE(SegmentKernelProperty, CTOPT_KERNEL_CASES);

TYPED_TEST(SegmentKernelProperty, MatchesLieSplineAndFiniteDifferences) {
  check_segment_kernel<typename TypeParam::G, TypeParam::O>(5000 + TypeParam::O);
}

}  // namespace
}  // namespace ctopt::test
