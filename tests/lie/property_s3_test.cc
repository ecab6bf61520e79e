// Instantiates the generic Lie-group property tests (lie_group_property.hpp) for S3.
#include "lie_group_property.hpp"

namespace ctopt::lie_test {

INSTANTIATE_TYPED_TEST_SUITE_P(S3, LieGroupProperty, ::testing::Types<S3>);

}  // namespace ctopt::lie_test
