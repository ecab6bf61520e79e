// Instantiates the generic Lie-group property tests (lie_group_property.hpp) for Rn<1> and Rn<3>.
#include "lie_group_property.hpp"

namespace ctopt::lie_test {

using RnGroups = ::testing::Types<Rn<1>, Rn<3>>;
INSTANTIATE_TYPED_TEST_SUITE_P(Rn, LieGroupProperty, RnGroups);

}  // namespace ctopt::lie_test
