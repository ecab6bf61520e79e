/// \file
/// ctopt/attitude/bad_data_policy.hpp — what an estimator does with bad input data.
///
/// Data from real sensors have non-finite values (how loggers write "no value") and repeated time
/// stamps. Every estimator of the attitude problems screens its input first and, per this policy,
/// either leaves such a reading out and reports it (kSkip) or refuses the data with a
/// ctopt::InvalidArgument naming the reading (kReject). What counts as bad and what a report holds
/// is the module's (ctopt/spacecraft/screening.hpp, ctopt/imu/screening.hpp); the policy and its
/// names ("skip", "reject") are one for both.
#pragma once

#include <string>

namespace ctopt::attitude {

/// What an estimator does with a non-finite reading or a repeated time (see header).
enum class BadDataPolicy {
  kSkip,    ///< leave the reading out and report it
  kReject,  ///< throw ctopt::InvalidArgument naming the reading
};

/// "skip" or "reject".
std::string to_string(BadDataPolicy policy);

/// Parses "skip" or "reject"; throws ctopt::InvalidArgument naming the text otherwise.
BadDataPolicy parse_bad_data_policy(const std::string& text);

}  // namespace ctopt::attitude
