// SegmentKernel<R3, O> and SegmentKernel<S1, O> at orders 2, 3, 4, 5, 7, 10, 16 (properties in
// segment_kernel_property.hpp); two groups to a translation unit, which share its headers
// (docs/BUILDING.md, "The typed suites two groups to a file").
#include "ctopt/lie/rn.hpp"
#include "ctopt/lie/s1.hpp"
#include "segment_kernel_property.hpp"

#define CTOPT_KERNEL_CASES                                                                                  \
  ::testing::Types<ctopt::test::SplineCase<ctopt::R3, 2>, ctopt::test::SplineCase<ctopt::R3, 3>,          \
                   ctopt::test::SplineCase<ctopt::R3, 4>, ctopt::test::SplineCase<ctopt::R3, 5>,          \
                   ctopt::test::SplineCase<ctopt::R3, 7>, ctopt::test::SplineCase<ctopt::R3, 10>,         \
                   ctopt::test::SplineCase<ctopt::R3, 16>, ctopt::test::SplineCase<ctopt::S1, 2>,         \
                   ctopt::test::SplineCase<ctopt::S1, 3>, ctopt::test::SplineCase<ctopt::S1, 4>,          \
                   ctopt::test::SplineCase<ctopt::S1, 5>, ctopt::test::SplineCase<ctopt::S1, 7>,          \
                   ctopt::test::SplineCase<ctopt::S1, 10>, ctopt::test::SplineCase<ctopt::S1, 16>>
#include "segment_kernel_suite.hpp"
