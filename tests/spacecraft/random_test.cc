// ctopt/spacecraft/random.hpp: the simulator's random numbers — SplitMix64 and xoshiro256** against
// the reference algorithms, distinct stream seeds, and the moments of the uniform, normal, unit-vector
// and quaternion draws (fixed seeds; tolerances about 4–5 standard errors).
#include "ctopt/spacecraft/random.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

namespace ctopt::spacecraft {
namespace {

TEST(SpacecraftRandom, SplitMix64AndXoshiroMatchTheReferenceAlgorithms) {
  // splitmix64 from state 0: the published first outputs.
  std::uint64_t state = 0;
  EXPECT_EQ(splitmix64_next(state), 0xE220A8397B1DCDAFULL);
  EXPECT_EQ(splitmix64_next(state), 0x6E789E6AA1B965F4ULL);
  // xoshiro256** seeded by four splitmix64 outputs from 0 (values from an independent transcription
  // of the reference C code); pins the generator, hence every simulated run.
  Random rng(std::uint64_t{0});
  EXPECT_EQ(rng.next_u64(), 0x99EC5F36CB75F2B4ULL);
  EXPECT_EQ(rng.next_u64(), 0xBF6E1F784956452AULL);
  EXPECT_EQ(rng.next_u64(), 0x1A5F849D4933E6E0ULL);
}

TEST(SpacecraftRandom, StreamSeedsAreDistinct) {
  std::vector<std::uint64_t> seeds;
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    for (std::uint64_t stream = 1; stream <= 7; ++stream) seeds.push_back(stream_seed(seed, stream));
  }
  std::sort(seeds.begin(), seeds.end());
  EXPECT_EQ(std::adjacent_find(seeds.begin(), seeds.end()), seeds.end());
  EXPECT_EQ(stream_seed(3, RandomStream::kGyroNoise), stream_seed(3, 4));
  Random a(5, RandomStream::kSunNoise), b(5, RandomStream::kTamNoise), c(5, RandomStream::kSunNoise);
  const double xa = a.normal(), xb = b.normal(), xc = c.normal();
  EXPECT_NE(xa, xb);
  EXPECT_EQ(xa, xc);
}

TEST(SpacecraftRandom, UniformAndNormalMoments) {
  Random rng(11, RandomStream::kProcessNoise);
  const int n = 200000;
  double su = 0.0, suu = 0.0, sn = 0.0, snn = 0.0, s4 = 0.0;
  for (int i = 0; i < n; ++i) {
    const double u = rng.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    su += u;
    suu += u * u;
    const double x = rng.normal();
    sn += x;
    snn += x * x;
    s4 += x * x * x * x;
  }
  EXPECT_NEAR(su / n, 0.5, 4.0 * std::sqrt(1.0 / 12.0 / n));
  EXPECT_NEAR(suu / n - (su / n) * (su / n), 1.0 / 12.0, 2e-3 / 12.0 * 4.0);
  EXPECT_NEAR(sn / n, 0.0, 4.0 / std::sqrt(n));
  EXPECT_NEAR(snn / n, 1.0, 4.0 * std::sqrt(2.0 / n));
  EXPECT_NEAR(s4 / n, 3.0, 4.0 * std::sqrt(96.0 / n));  // Var(x⁴) = 105 − 9
}

TEST(SpacecraftRandom, UnitVectorsAndQuaternionsAreUniform) {
  Random rng(13, RandomStream::kInitialState);
  const int n = 30000;
  Eigen::Vector3d m3 = Eigen::Vector3d::Zero();
  Eigen::Matrix3d c3 = Eigen::Matrix3d::Zero();
  Eigen::Vector4d m4 = Eigen::Vector4d::Zero();
  Eigen::Matrix4d c4 = Eigen::Matrix4d::Zero();
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d v = rng.unit_vector();
    ASSERT_NEAR(v.norm(), 1.0, 1e-15);
    m3 += v;
    c3 += v * v.transpose();
    const Eigen::Vector4d q = rng.unit_quaternion();
    ASSERT_NEAR(q.norm(), 1.0, 1e-15);
    m4 += q;
    c4 += q * q.transpose();
  }
  // Uniform on S² / S³: zero mean (each coordinate within 5 standard errors), second moments
  // 1/3 · 1 and 1/4 · 1.
  EXPECT_LT((m3 / n).cwiseAbs().maxCoeff(), 5.0 * std::sqrt(1.0 / 3.0 / n));
  // The standard errors of the second moments are below 0.3/√n (e.g. √(1/5 − 1/9) for x² on S²).
  const double second_moment_tolerance = 5.0 * 0.3 / std::sqrt(double(n));
  EXPECT_LT((c3 / n - Eigen::Matrix3d::Identity() / 3.0).cwiseAbs().maxCoeff(), second_moment_tolerance);
  EXPECT_LT((m4 / n).cwiseAbs().maxCoeff(), 5.0 * std::sqrt(1.0 / 4.0 / n));
  EXPECT_LT((c4 / n - Eigen::Matrix4d::Identity() / 4.0).cwiseAbs().maxCoeff(), second_moment_tolerance);
}

}  // namespace
}  // namespace ctopt::spacecraft
