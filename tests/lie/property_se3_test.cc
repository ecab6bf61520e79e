// Instantiates the generic Lie-group property tests (lie_group_property.hpp) for SE3.
#include "lie_group_property.hpp"

namespace ctopt::lie_test {

INSTANTIATE_TYPED_TEST_SUITE_P(SE3, LieGroupProperty, ::testing::Types<SE3>);

}  // namespace ctopt::lie_test
