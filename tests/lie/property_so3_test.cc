// Instantiates the generic Lie-group property tests (lie_group_property.hpp) for SO3.
#include "lie_group_property.hpp"

namespace ctopt::lie_test {

INSTANTIATE_TYPED_TEST_SUITE_P(SO3, LieGroupProperty, ::testing::Types<SO3>);

}  // namespace ctopt::lie_test
