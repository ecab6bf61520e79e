// ctopt/attitude/bad_data_policy.hpp: the names of the policies.
#include "ctopt/attitude/bad_data_policy.hpp"

#include "ctopt/core/error.hpp"

namespace ctopt::attitude {

std::string to_string(BadDataPolicy policy) { return policy == BadDataPolicy::kSkip ? "skip" : "reject"; }

BadDataPolicy parse_bad_data_policy(const std::string& text) {
  if (text == "skip") return BadDataPolicy::kSkip;
  if (text == "reject") return BadDataPolicy::kReject;
  throw InvalidArgument("bad-data policy '" + text + "', expected skip or reject");
}

}  // namespace ctopt::attitude
