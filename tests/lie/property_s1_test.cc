// Instantiates the generic Lie-group property tests (lie_group_property.hpp) for S1.
#include "lie_group_property.hpp"

namespace ctopt::lie_test {

INSTANTIATE_TYPED_TEST_SUITE_P(S1, LieGroupProperty, ::testing::Types<S1>);

}  // namespace ctopt::lie_test
