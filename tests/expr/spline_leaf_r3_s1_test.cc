// Group-spline leaves of R3 and S1 splines at orders 2, 4, 7 (spline_leaf_property.hpp).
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
using Cases = ::testing::Types<LeafCase<R3, 2>, LeafCase<R3, 4>, LeafCase<R3, 7>, LeafCase<S1, 2>,
                               LeafCase<S1, 4>, LeafCase<S1, 7>>;
TYPED_TEST_SUITE(GroupSplineLeaf, Cases);

TYPED_TEST(GroupSplineLeaf, ValuesDerivativesAndJacobians) {
  check_group_spline_leaves<typename TypeParam::G, TypeParam::O>();
}

}  // namespace
}  // namespace ctopt::expr
