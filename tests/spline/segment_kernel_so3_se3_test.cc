// SegmentKernel<SO3, O> and SegmentKernel<SE3, O> at orders 2, 3, 4, 5, 7, 10, 16 (properties in
// segment_kernel_property.hpp); two groups to a translation unit, which share its headers
// (docs/BUILDING.md, "The typed suites two groups to a file").
#include "ctopt/lie/so3.hpp"
#include "ctopt/lie/se3.hpp"
#include "segment_kernel_property.hpp"

#define CTOPT_KERNEL_CASES                                                                                  \
  ::testing::Types<ctopt::test::SplineCase<ctopt::SO3, 2>, ctopt::test::SplineCase<ctopt::SO3, 3>,          \
                   ctopt::test::SplineCase<ctopt::SO3, 4>, ctopt::test::SplineCase<ctopt::SO3, 5>,          \
                   ctopt::test::SplineCase<ctopt::SO3, 7>, ctopt::test::SplineCase<ctopt::SO3, 10>,         \
                   ctopt::test::SplineCase<ctopt::SO3, 16>, ctopt::test::SplineCase<ctopt::SE3, 2>,         \
                   ctopt::test::SplineCase<ctopt::SE3, 3>, ctopt::test::SplineCase<ctopt::SE3, 4>,          \
                   ctopt::test::SplineCase<ctopt::SE3, 5>, ctopt::test::SplineCase<ctopt::SE3, 7>,          \
                   ctopt::test::SplineCase<ctopt::SE3, 10>, ctopt::test::SplineCase<ctopt::SE3, 16>>
#include "segment_kernel_suite.hpp"
