// SegmentKernel<SO3, O> at orders 2, 3, 4, 5, 7, 10, 16 (properties in segment_kernel_property.hpp).
#include "ctopt/lie/so3.hpp"
#include "segment_kernel_property.hpp"

#define CTOPT_KERNEL_CASES                                                                                  \
  ::testing::Types<ctopt::test::SplineCase<ctopt::SO3, 2>, ctopt::test::SplineCase<ctopt::SO3, 3>,          \
                   ctopt::test::SplineCase<ctopt::SO3, 4>, ctopt::test::SplineCase<ctopt::SO3, 5>,          \
                   ctopt::test::SplineCase<ctopt::SO3, 7>, ctopt::test::SplineCase<ctopt::SO3, 10>,         \
                   ctopt::test::SplineCase<ctopt::SO3, 16>>
#include "segment_kernel_suite.hpp"
