// Tests of the B-spline basis (Eq. 10) and the cumulative basis (Eq. 11): an independent recursive
// Cox–de Boor evaluation, partition of unity, derivatives against finite differences in time,
// repeated knots, fixed-size vs runtime-order versions, error paths.
#include "ctopt/spline/basis.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/expect_error.hpp"

#include "ctopt/core/error.hpp"

namespace ctopt {
namespace {

// Textbook recursive definition (0-based): B_{j,1} = 1 on [u_j, u_{j+1}), B_{j,O} by the
// Cox–de Boor recursion with 0/0 := 0. Order here is the number of coefficients (degree + 1).
double reference_basis(const std::vector<double>& u, int j, int order, double t, int interval) {
  if (order == 1) return j == interval ? 1.0 : 0.0;
  double value = 0.0;
  const double d1 = u[j + order - 1] - u[j];
  const double d2 = u[j + order] - u[j + 1];
  if (d1 > 0) value += (t - u[j]) / d1 * reference_basis(u, j, order - 1, t, interval);
  if (d2 > 0) value += (u[j + order] - t) / d2 * reference_basis(u, j + 1, order - 1, t, interval);
  return value;
}

std::vector<double> random_knots(std::mt19937& rng, int order, int num_segments, bool repeats) {
  std::uniform_real_distribution<double> gap(0.2, 1.5);
  std::bernoulli_distribution repeat(0.25);
  std::vector<double> u;
  double t = -3.0;
  const int n = num_segments + 2 * order - 1;
  for (int k = 0; k < n; ++k) {
    if (k > 0 && !(repeats && repeat(rng))) t += gap(rng);
    u.push_back(t);
  }
  return u;
}

// Valid times inside non-empty knot intervals, away from the knots (for finite differences).
std::vector<double> sample_times(std::mt19937& rng, const KnotSequence& k, int count) {
  std::uniform_real_distribution<double> unit(0.02, 0.98);
  std::vector<double> times;
  const int first = k.order() - 1, last = k.num_knots() - k.order() - 1;
  while (static_cast<int>(times.size()) < count) {
    const int i = std::uniform_int_distribution<int>(first, last)(rng);
    const double a = k.knots()[i], b = k.knots()[i + 1];
    if (b > a) times.push_back(a + unit(rng) * (b - a));
  }
  return times;
}

class BasisTest : public ::testing::TestWithParam<int> {};

TEST_P(BasisTest, MatchesRecursiveDefinitionAndPartitionOfUnity) {
  const int order = GetParam();
  std::mt19937 rng(1234 + order);
  for (bool repeats : {false, true}) {
    const KnotSequence k(random_knots(rng, order, 6, repeats), order);
    for (double t : sample_times(rng, k, 20)) {
      const DynamicBasisValues v = basis_values(k, t);
      const int interval = k.knot_interval(t);
      EXPECT_EQ(v.first_vertex, interval - (order - 1));
      EXPECT_EQ(v.first_vertex, k.segment(t));
      for (int j = 0; j < order; ++j) {
        EXPECT_NEAR(v.b(j, 0), reference_basis(k.knots(), v.first_vertex + j, order, t, interval),
                    1e-12);
        EXPECT_GE(v.b(j, 0), -1e-15);
      }
      // The O active functions sum to 1 and the other ones vanish.
      EXPECT_NEAR(v.b.col(0).sum(), 1.0, 1e-13);
      for (int d = 1; d < 4; ++d) EXPECT_NEAR(v.b.col(d).sum(), 0.0, 1e-9);
      if (v.first_vertex > 0) {
        EXPECT_EQ(reference_basis(k.knots(), v.first_vertex - 1, order, t, interval), 0.0);
      }
    }
  }
}

TEST_P(BasisTest, DerivativesMatchFiniteDifferences) {
  const int order = GetParam();
  std::mt19937 rng(99 + order);
  for (bool repeats : {false, true}) {
    const KnotSequence k(random_knots(rng, order, 5, repeats), order);
    for (double t : sample_times(rng, k, 10)) {
      const int interval = k.knot_interval(t);
      const double h = 1e-4 * (k.knots()[interval + 1] - k.knots()[interval]);
      const Eigen::MatrixXd b = basis_values(k, t).b;
      // Evaluate the same polynomial pieces at t ± h (same interval; h is small).
      const Eigen::MatrixXd bp = basis_values(k, t + h).b, bm = basis_values(k, t - h).b;
      for (int d = 1; d < 4; ++d) {
        const Eigen::VectorXd fd = (bp.col(d - 1) - bm.col(d - 1)) / (2 * h);
        const double scale = 1.0 + b.col(d).cwiseAbs().maxCoeff() + b.col(d - 1).cwiseAbs().maxCoeff();
        EXPECT_LT((fd - b.col(d)).cwiseAbs().maxCoeff(), 1e-5 * scale * (1 + 1e3 * (d == 3)))
            << "order " << order << " derivative " << d << " t " << t;
      }
      if (order <= 3) {
        EXPECT_EQ(b.col(3).cwiseAbs().maxCoeff(), 0.0);
      }
      if (order == 2) {
        EXPECT_EQ(b.col(2).cwiseAbs().maxCoeff(), 0.0);
      }
    }
  }
}

TEST_P(BasisTest, CumulativeBasisDefinition) {
  const int order = GetParam();
  std::mt19937 rng(7 + order);
  const KnotSequence k(random_knots(rng, order, 4, true), order);
  for (double t : sample_times(rng, k, 10)) {
    const DynamicBasisValues b = basis_values(k, t);
    const DynamicCumulativeBasisValues c = cumulative_basis(k, t);
    EXPECT_EQ(c.first_vertex, b.first_vertex);
    EXPECT_EQ(c.beta(0, 0), 1.0);
    for (int d = 1; d < 4; ++d) EXPECT_EQ(c.beta(0, d), 0.0);
    for (int j = 1; j < order; ++j) {
      for (int d = 0; d < 4; ++d) {
        EXPECT_NEAR(c.beta(j, d), b.b.col(d).tail(order - j).sum(), 1e-10);
      }
      EXPECT_GE(c.beta(j, 0), -1e-15);
      EXPECT_LE(c.beta(j, 0), 1.0 + 1e-15);
      if (j > 1) {
        EXPECT_LE(c.beta(j, 0), c.beta(j - 1, 0) + 1e-15);  // nonincreasing in j
      }
    }
    // First derivative formula after Eq. (11): β' = (O−1)/(t_{i+j} − t_{s(i)+j}) B_{s(i)+j,O−1}.
    const int interval = k.knot_interval(t);
    for (int j = 1; j < order; ++j) {
      const int m = b.first_vertex + j;
      const double den = k.knots()[interval + j] - k.knots()[m];
      const double expected =
          den > 0 ? (order - 1) / den * reference_basis(k.knots(), m, order - 1, t, interval) : 0.0;
      EXPECT_NEAR(c.beta(j, 1), expected, 1e-9 * (1 + std::abs(expected)));
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Orders, BasisTest, ::testing::Range(2, 17));

TEST(Basis, FixedSizeEqualsRuntimeOrder) {
  std::mt19937 rng(5);
  const KnotSequence k(random_knots(rng, 5, 4, true), 5);
  for (double t : sample_times(rng, k, 10)) {
    const BasisValues<5> b = basis_values<5>(k, t);
    const CumulativeBasisValues<5> c = cumulative_basis<5>(k, t);
    EXPECT_EQ(b.first_vertex, basis_values(k, t).first_vertex);
    EXPECT_EQ(c.first_vertex, b.first_vertex);
    EXPECT_EQ(Eigen::MatrixXd(b.b), basis_values(k, t).b);
    EXPECT_EQ(Eigen::MatrixXd(c.beta), cumulative_basis(k, t).beta);
  }
}

TEST(Basis, UniformCubicKnownValues) {
  // Uniform cubic B-spline at the start of a segment: weights 1/6, 4/6, 1/6, 0.
  const KnotSequence k = KnotSequence::uniform(0.0, 3.0, 1.0, 4);
  const BasisValues<4> b = basis_values<4>(k, 1.0);
  EXPECT_EQ(b.first_vertex, 1);
  EXPECT_NEAR(b.b(0, 0), 1.0 / 6, 1e-15);
  EXPECT_NEAR(b.b(1, 0), 4.0 / 6, 1e-15);
  EXPECT_NEAR(b.b(2, 0), 1.0 / 6, 1e-15);
  EXPECT_NEAR(b.b(3, 0), 0.0, 1e-15);
  EXPECT_NEAR(b.b(0, 1), -0.5, 1e-14);
  EXPECT_NEAR(b.b(2, 1), 0.5, 1e-14);
  EXPECT_NEAR(b.b(0, 3), -1.0, 1e-13);
  EXPECT_NEAR(b.b(3, 3), 1.0 / 6 * 6, 1e-13);
  // Closed end t == t_max: left limit of the last segment (weights 0, 1/6, 4/6, 1/6).
  const BasisValues<4> e = basis_values<4>(k, 3.0);
  EXPECT_EQ(e.first_vertex, k.num_control_vertices() - 4);
  EXPECT_NEAR(e.b(3, 0), 1.0 / 6, 1e-15);
  EXPECT_NEAR(e.b(0, 0), 0.0, 1e-15);
}

TEST(Basis, RepeatedInteriorKnotMakesInterpolatingKink) {
  // Order 3 with an interior knot of multiplicity 2 = degree: the spline interpolates the vertex
  // at that knot (basis function is 1 there) — continuity C0 only.
  const KnotSequence k({0, 1, 2, 3, 3, 4, 5, 6}, 3);  // valid [2, 4]
  const DynamicBasisValues b = basis_values(k, 3.0);
  EXPECT_EQ(b.first_vertex, 2);  // knot interval 4 = [3, 4), active vertices 2, 3, 4
  EXPECT_NEAR(b.b(0, 0), 1.0, 1e-15);
  const DynamicBasisValues left = basis_values(k, 3.0 - 1e-12);
  EXPECT_EQ(left.first_vertex, 0);  // knot interval 2 = [2, 3), active vertices 0, 1, 2
  EXPECT_NEAR(left.b(2, 0), 1.0, 1e-9);
  // The derivative jumps across the double knot (C0 only).
  EXPECT_GT(std::abs(left.b(2, 1) - b.b(0, 1)), 0.5);
}

using test_support::expect_invalid;

TEST(BasisErrors, OutOfRangeAndWrongOrder) {
  const KnotSequence k = KnotSequence::uniform(0.0, 1.0, 0.5, 4);
  expect_invalid([&] { basis_values<4>(k, -0.5); }, "t = -0.5 is outside the valid range [0, 1]");
  expect_invalid([&] { cumulative_basis<4>(k, 1.5); }, "t = 1.5 is outside the valid range [0, 1]");
  expect_invalid([&] { basis_values(k, std::nan("")); }, "t = nan is outside");
  expect_invalid([&] { cumulative_basis(k, 2.0); }, "t = 2 is outside");
  expect_invalid([&] { basis_values<3>(k, 0.5); },
                 "basis_values: knot sequence of order 4, expected order 3");
  expect_invalid([&] { cumulative_basis<5>(k, 0.5); },
                 "cumulative_basis: knot sequence of order 4, expected order 5");
}

}  // namespace
}  // namespace ctopt
