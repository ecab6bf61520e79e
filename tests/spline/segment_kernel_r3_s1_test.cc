// SegmentKernel<R3, O> and SegmentKernel<S1, O> at orders 2, 3, 4, 5, 7, 10, 16 (properties in
// segment_kernel_property.hpp); two groups to a translation unit, which share its headers
// (docs/BUILDING.md, "The typed suites two groups to a file").
#include "ctopt/lie/rn.hpp"
#include "ctopt/lie/s1.hpp"
#include "segment_kernel_property.hpp"

#define CTOPT_KERNEL_CASES ::testing::Types<CTOPT_KERNEL_ORDERS(ctopt::R3), CTOPT_KERNEL_ORDERS(ctopt::S1)>
#include "segment_kernel_suite.hpp"
