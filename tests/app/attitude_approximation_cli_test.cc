// Tests of `ctopt attitude approximation` (app/attitude_approximation_command.cc): bad options are
// usage errors naming the option and the expected form; an unwritable --json is a failed run.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "command.hpp"
#include "common/cli_test_support.hpp"

namespace ctopt {
namespace {

using Result = test_support::CommandResult;

Result attitude(const std::vector<std::string>& args) { return test_support::run_command(app::run_attitude, args); }

TEST(AttitudeApproximationCli, BadOptionsAreUsageErrors) {
  const auto expect_usage = [](const std::vector<std::string>& args, const std::string& part) {
    std::vector<std::string> full{"approximation"};
    full.insert(full.end(), args.begin(), args.end());
    const Result r = attitude(full);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find(part), std::string::npos) << r.err;
    EXPECT_EQ(r.out, "");
  };
  expect_usage({"--orders", "1..3"}, "ctopt attitude approximation: --orders 1..3: order 1 is out of range, expected "
                                     "a list like 2..9 or 2,4,6 of spline orders in 2..16");
  expect_usage({"--orders", "2,x"}, "--orders '2,x': 'x' is not valid");
  expect_usage({"--orders", "4..2"}, "'4..2' is not valid");
  expect_usage({"--orders", "2,2"}, "order 2 is given twice");
  expect_usage({"--s-over-n", "0"}, "--s-over-n 0: 0 is out of range, expected S/N values > 0");
  expect_usage({"--s-over-n", "4,,8"}, "empty item in the list");
  expect_usage({"--s-over-n", "0.3", "--durations", "none"},
               "s_over_n[0] = 0.3 gives S = 1.5 segments for 'sinusoid A=10deg' (N = 5 periods)");
  expect_usage({"--amplitudes", "190"}, "--amplitudes 190: 190 is out of range, expected angles in (0, 180] deg");
  expect_usage({"--durations", "25"}, "--durations 25: 25 is out of range, expected durations in (0, 24] h");
  expect_usage({"--amplitudes", "none", "--durations", "none"}, "no trajectories");
  expect_usage({"--threads", "0"}, "--threads 0: out of range");
  expect_usage({"--frobnicate"}, "unknown option '--frobnicate' (see ctopt attitude approximation --help)");
  const Result r = attitude({"approximation", "--orders", "2", "--s-over-n", "4", "--amplitudes", "10", "--durations",
                             "none", "--json", "/nonexistent_dir_ctopt/x.json"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("cannot write --json '/nonexistent_dir_ctopt/x.json': directory"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace ctopt
