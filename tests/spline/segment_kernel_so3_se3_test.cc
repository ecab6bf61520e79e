// SegmentKernel<SO3, O> and SegmentKernel<SE3, O> at orders 2, 3, 4, 5, 7, 10, 16 (properties in
// segment_kernel_property.hpp); two groups to a translation unit, which share its headers
// (docs/BUILDING.md, "The typed suites two groups to a file").
#include "ctopt/lie/so3.hpp"
#include "ctopt/lie/se3.hpp"
#include "segment_kernel_property.hpp"

#define CTOPT_KERNEL_CASES ::testing::Types<CTOPT_KERNEL_ORDERS(ctopt::SO3), CTOPT_KERNEL_ORDERS(ctopt::SE3)>
#include "segment_kernel_suite.hpp"
