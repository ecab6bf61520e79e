// ctopt/attitude/bad_data_policy.hpp: the names of the policies and the parse errors.
#include "ctopt/attitude/bad_data_policy.hpp"

#include <gtest/gtest.h>

#include "common/expect_error.hpp"

namespace ctopt::attitude {
namespace {

TEST(BadDataPolicy, NamesRoundTrip) {
  for (const BadDataPolicy p : {BadDataPolicy::kSkip, BadDataPolicy::kReject}) {
    EXPECT_EQ(parse_bad_data_policy(to_string(p)), p);
  }
  EXPECT_EQ(to_string(BadDataPolicy::kSkip), "skip");
  EXPECT_EQ(to_string(BadDataPolicy::kReject), "reject");
}

TEST(BadDataPolicy, UnknownNamesAreRejectedWithTheValidOnes) {
  for (const char* text : {"drop", "", "Skip", "skip ", "rejected"}) {
    test_support::expect_invalid([&] { parse_bad_data_policy(text); },
                                 std::string("bad-data policy '") + text + "', expected skip or reject");
  }
}

}  // namespace
}  // namespace ctopt::attitude
