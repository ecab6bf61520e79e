// ctopt::SegmentCache: what it stores, when lookup() refuses (stale values, missing Jacobian
// factors, pairs without a logarithm, non-finite vertices, out-of-range indices) and every error
// path. Bit-identity of cached kernels for every group and order is in segment_kernel_property.hpp.
#include <array>
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "common/expect_error.hpp"
#include "ctopt/core/error.hpp"
#include "ctopt/lie/s3.hpp"
#include "ctopt/lie/so3.hpp"
#include "ctopt/spline/segment_cache.hpp"
#include "ctopt/spline/segment_kernel.hpp"

namespace ctopt {
namespace {

using ::ctopt::test_support::expect_throw_with;

/// K random S3 vertices in one contiguous buffer, with their pointers.
struct Vertices {
  std::vector<double> data;
  std::vector<const double*> pointers;
  explicit Vertices(int k, unsigned seed = 3) : data(static_cast<std::size_t>(4 * k)) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> n(0.0, 0.3);
    S3 q = S3::identity();
    for (int i = 0; i < k; ++i) {
      q = S3::exp(Eigen::Vector3d(n(rng), n(rng), n(rng))) * q;
      Eigen::Map<Eigen::Vector4d>(data.data() + 4 * i) = q.coeffs();
    }
    for (int i = 0; i < k; ++i) pointers.push_back(data.data() + 4 * i);
  }
  S3 vertex(int i) const { return S3::from_coeffs(Eigen::Map<const Eigen::Vector4d>(data.data() + 4 * i)); }
  template <int O>
  std::array<const double*, O> active(int first) const {
    std::array<const double*, O> a;
    for (int j = 0; j < O; ++j) a[static_cast<std::size_t>(j)] = pointers[static_cast<std::size_t>(first + j)];
    return a;
  }
};

TEST(SegmentCache, StoresTheIncrementsAndTheirJacobianFactors) {
  const Vertices v(8);
  SegmentCache<S3> cache(8);
  EXPECT_EQ(cache.num_vertices(), 8);
  EXPECT_EQ(cache.num_refreshes(), 0);
  cache.refresh(v.pointers, true);
  EXPECT_EQ(cache.num_refreshes(), 1);
  EXPECT_TRUE(cache.has_jacobians());
  const SegmentIncrement<S3>* inc = cache.lookup<4>(2, v.active<4>(2), true);
  ASSERT_NE(inc, nullptr);
  for (int j = 1; j < 4; ++j) {
    const S3 d = v.vertex(2 + j - 1).inverse() * v.vertex(2 + j);
    EXPECT_TRUE(inc[j - 1].phi.isApprox(d.log(), 1e-15));
    const Eigen::Matrix3d M = S3::exp_jacobian_inverse(d.log()) * v.vertex(2 + j - 1).inverse().adjoint();
    EXPECT_TRUE(inc[j - 1].M.isApprox(M, 1e-15));
  }
}

TEST(SegmentCache, RefusesBeforeTheFirstRefresh) {
  const Vertices v(5);
  const SegmentCache<S3> cache(5);
  EXPECT_EQ(cache.lookup<3>(0, v.active<3>(0), false), nullptr);
}

TEST(SegmentCache, RefusesStaleValuesAndHitsAgainAfterARefresh) {
  Vertices v(6);
  SegmentCache<S3> cache(6);
  cache.refresh(v.pointers, true);
  ASSERT_NE(cache.lookup<3>(1, v.active<3>(1), true), nullptr);
  // The solver moves vertex 2 (inside the active range 1 … 3): the copy no longer matches.
  v.data[4 * 2] = std::nextafter(v.data[4 * 2], 1.0);
  EXPECT_EQ(cache.lookup<3>(1, v.active<3>(1), true), nullptr);
  EXPECT_NE(cache.lookup<2>(3, v.active<2>(3), true), nullptr) << "vertices 3, 4 did not change";
  cache.refresh(v.pointers, true);
  EXPECT_NE(cache.lookup<3>(1, v.active<3>(1), true), nullptr);
}

TEST(SegmentCache, RefusesValuesFromOtherMemoryThatDiffer) {
  const Vertices v(5);
  SegmentCache<S3> cache(5);
  cache.refresh(v.pointers, false);
  // A trial point in another buffer: equal values are accepted, different ones are not.
  std::vector<double> copy = v.data;
  std::array<const double*, 3> values{copy.data() + 4, copy.data() + 8, copy.data() + 12};
  EXPECT_NE(cache.lookup<3>(1, values, false), nullptr);
  copy[9] += 1e-3;
  EXPECT_EQ(cache.lookup<3>(1, values, false), nullptr);
}

TEST(SegmentCache, RefusesJacobiansWhenRefreshedWithout) {
  const Vertices v(5);
  SegmentCache<S3> cache(5);
  cache.refresh(v.pointers, false);
  EXPECT_FALSE(cache.has_jacobians());
  EXPECT_NE(cache.lookup<3>(0, v.active<3>(0), false), nullptr);
  EXPECT_EQ(cache.lookup<3>(0, v.active<3>(0), true), nullptr);
}

TEST(SegmentCache, RefusesOutOfRangeVertexIndices) {
  const Vertices v(5);
  SegmentCache<S3> cache(5);
  cache.refresh(v.pointers, true);
  EXPECT_EQ(cache.lookup<3>(-1, v.active<3>(0), true), nullptr);
  EXPECT_EQ(cache.lookup<3>(3, v.active<3>(2), true), nullptr);  // 3 + 3 > 5
}

TEST(SegmentCache, APairWithoutLogarithmIsNeverHandedOutAndTheKernelReportsIt) {
  Vertices v(5);
  // Vertex 2 = −vertex 1: d = −1 has no logarithm.
  for (int c = 0; c < 4; ++c) v.data[static_cast<std::size_t>(8 + c)] = -v.data[static_cast<std::size_t>(4 + c)];
  SegmentCache<S3> cache(5);
  cache.refresh(v.pointers, true);  // does not throw
  EXPECT_EQ(cache.lookup<3>(0, v.active<3>(0), true), nullptr);
  EXPECT_EQ(cache.lookup<3>(1, v.active<3>(1), true), nullptr);
  EXPECT_NE(cache.lookup<2>(2, v.active<2>(2), true), nullptr) << "pair (2, 3) has a logarithm";
  SegmentKernel<S3, 3> k;
  const std::array<S3, 3> g{v.vertex(0), v.vertex(1), v.vertex(2)};
  expect_throw_with<DomainError>([&] { k.compute(g, Eigen::Matrix<double, 3, 4>::Zero(), SegmentLevel::kRate, true); },
                                 "S3::log: undefined at q = -1");
}

TEST(SegmentCache, ANonFiniteOrNonUnitVertexMakesItsPairsUncacheable) {
  Vertices v(6);
  v.data[4 * 3] = std::nan("");
  v.data[4 * 5 + 3] = 2.0;  // |q| != 1: the leaf's from_coeffs rejects it
  SegmentCache<S3> cache(6);
  cache.refresh(v.pointers, true);
  EXPECT_NE(cache.lookup<3>(0, v.active<3>(0), true), nullptr);
  EXPECT_EQ(cache.lookup<3>(1, v.active<3>(1), true), nullptr);
  EXPECT_EQ(cache.lookup<2>(3, v.active<2>(3), true), nullptr);
  EXPECT_EQ(cache.lookup<2>(4, v.active<2>(4), true), nullptr);
}

TEST(SegmentCache, WorksForOtherGroups) {
  std::vector<double> data;
  for (int k = 0; k < 4; ++k) {
    const Eigen::Matrix3d r = SO3::exp(Eigen::Vector3d(0.1 * k, -0.2, 0.05 * k)).matrix();
    data.insert(data.end(), r.data(), r.data() + 9);
  }
  std::vector<const double*> p{data.data(), data.data() + 9, data.data() + 18, data.data() + 27};
  SegmentCache<SO3> cache(4);
  cache.refresh(p, true);
  const SegmentIncrement<SO3>* inc = cache.lookup<4>(0, {p[0], p[1], p[2], p[3]}, true);
  ASSERT_NE(inc, nullptr);
  const SO3 a = SO3::from_coeffs(Eigen::Map<const Eigen::Matrix<double, 9, 1>>(p[1]));
  const SO3 b = SO3::from_coeffs(Eigen::Map<const Eigen::Matrix<double, 9, 1>>(p[2]));
  EXPECT_TRUE(inc[1].phi.isApprox((a.inverse() * b).log(), 1e-14));
}

TEST(SegmentCache, Errors) {
  expect_throw_with<InvalidArgument>([] { SegmentCache<S3> c(0); }, "SegmentCache: 0 control vertices, expected >= 1");
  const Vertices v(4);
  SegmentCache<S3> cache(5);
  expect_throw_with<InvalidArgument>([&] { cache.refresh(v.pointers, true); },
                                     "SegmentCache::refresh: 4 vertex pointers, expected 5");
  std::vector<const double*> with_null = v.pointers;
  with_null.push_back(nullptr);
  expect_throw_with<InvalidArgument>([&] { cache.refresh(with_null, true); },
                                     "SegmentCache::refresh: vertex pointer 4 is null");
  SegmentKernel<S3, 3> k;
  expect_throw_with<InvalidArgument>(
      [&] { k.compute(S3::identity(), nullptr, Eigen::Matrix<double, 3, 4>::Zero(), SegmentLevel::kRate, true); },
      "SegmentKernel::compute: null increments");
}

}  // namespace
}  // namespace ctopt
