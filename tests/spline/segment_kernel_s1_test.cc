// SegmentKernel<S1, O> at orders 2, 3, 4, 5, 7, 10, 16 (properties in segment_kernel_property.hpp).
#include "ctopt/lie/s1.hpp"
#include "segment_kernel_property.hpp"

#define CTOPT_KERNEL_CASES                                                                                  \
  ::testing::Types<ctopt::test::SplineCase<ctopt::S1, 2>, ctopt::test::SplineCase<ctopt::S1, 3>,          \
                   ctopt::test::SplineCase<ctopt::S1, 4>, ctopt::test::SplineCase<ctopt::S1, 5>,          \
                   ctopt::test::SplineCase<ctopt::S1, 7>, ctopt::test::SplineCase<ctopt::S1, 10>,         \
                   ctopt::test::SplineCase<ctopt::S1, 16>>
#include "segment_kernel_suite.hpp"
