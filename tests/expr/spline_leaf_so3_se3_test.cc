// Group-spline leaves of SO3 and SE3 splines at orders 2, 4, 7 (spline_leaf_property.hpp).
#include "spline_leaf_property.hpp"

namespace ctopt::expr {
namespace {

using namespace ::ctopt::expr::testing;

template <class G_, int O_>
struct LeafCase {
  using G = G_;
  static constexpr int O = O_;
};

template <class Case>
class GroupSplineLeaf : public ::testing::Test {};
using Cases = ::testing::Types<LeafCase<SO3, 2>, LeafCase<SO3, 4>, LeafCase<SO3, 7>, LeafCase<SE3, 2>,
                               LeafCase<SE3, 4>, LeafCase<SE3, 7>>;
TYPED_TEST_SUITE(GroupSplineLeaf, Cases);

TYPED_TEST(GroupSplineLeaf, ValuesDerivativesAndJacobians) {
  check_group_spline_leaves<typename TypeParam::G, TypeParam::O>();
}

}  // namespace
}  // namespace ctopt::expr
