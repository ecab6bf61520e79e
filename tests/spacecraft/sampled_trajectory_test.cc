// ctopt/spacecraft/sampled_trajectory.hpp: the discrete trajectory the MEKF returns answers only at
// its sample times (within 1e-9 s) and rejects malformed samples, naming what was expected.
#include "ctopt/spacecraft/sampled_trajectory.hpp"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "common/expect_error.hpp"

namespace ctopt::spacecraft {
namespace {

using test_support::expect_invalid;

TEST(SampledTrajectory, LooksUpSampleTimesOnly) {
  const S3 a = S3::exp(Eigen::Vector3d(0.1, 0.0, 0.0)), b = S3::exp(Eigen::Vector3d(0.0, 0.2, 0.0));
  const SampledTrajectory x({0.0, 1.0, 2.5}, {a, b, a});
  EXPECT_EQ(x.t_begin(), 0.0);
  EXPECT_EQ(x.t_end(), 2.5);
  EXPECT_EQ(x.sample_times(), (std::vector<double>{0.0, 1.0, 2.5}));
  EXPECT_EQ(x.attitude(1.0 + 5e-10).coeffs(), b.coeffs());
  EXPECT_EQ(x.attitude(1.0 - 5e-10).coeffs(), b.coeffs());
  EXPECT_EQ(x.attitude(2.5).coeffs(), a.coeffs());
  expect_invalid([&] { (void)x.attitude(1.0 + 2e-9); },
                 "SampledTrajectory::attitude: t = 1.000000002 s is not a sample time (the nearest is 1 s), "
                 "expected one of the 3 sample times in [0, 2.5] s within 1e-9 s");
  expect_invalid([&] { (void)x.attitude(-1.0); }, "t = -1 s is not a sample time (the nearest is 0 s)");
  expect_invalid([&] { (void)x.attitude(7.0); }, "t = 7 s is not a sample time (the nearest is 2.5 s)");
  expect_invalid([&] { (void)x.attitude(1.8); }, "t = 1.8 s is not a sample time (the nearest is 2.5 s)");
  expect_invalid([&] { (void)x.attitude(std::nan("")); }, "t = nan s is not a sample time");
}

TEST(SampledTrajectory, RejectsMalformedSamples) {
  const S3 a;
  expect_invalid([&] { SampledTrajectory({0.0, 1.0}, {a}); },
                 "SampledTrajectory: 2 times but 1 attitudes, expected one attitude per time");
  expect_invalid([&] { SampledTrajectory({}, {}); }, "SampledTrajectory: no samples, expected at least one");
  expect_invalid([&] { SampledTrajectory({0.0, 1.0, 1.0}, {a, a, a}); },
                 "SampledTrajectory: time 2 = 1 s, expected finite times in strictly increasing order (the "
                 "previous one is 1 s)");
  expect_invalid([&] { SampledTrajectory({std::nan("")}, {a}); },
                 "SampledTrajectory: time 0 = nan s, expected finite times in strictly increasing order");
}

}  // namespace
}  // namespace ctopt::spacecraft
