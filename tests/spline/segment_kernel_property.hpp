// Property checks of SegmentKernel<G, O> shared by the typed tests (one TU per group set):
// values and ambient derivatives 0 … 3 equal LieSpline; reverse-mode Jacobians of the value and of
// d^k g/dt^k equal LieSpline's (themselves checked against finite differences); the rate w and its
// derivatives ẇ, ẅ equal finite differences in time, and their Jacobians equal central finite
// differences in the left chart of every active vertex; one sweep with several seeds equals the sum
// of separate sweeps; computed from a SegmentCache's increments, everything (values, rates and
// every Jacobian block, at every level, with and without Jacobians) is bit-identical to the
// uncached computation. Fixed seeds.
#pragma once

#include <array>
#include <cstring>
#include <vector>
#include <random>

#include <gtest/gtest.h>

#include "ctopt/spline/basis.hpp"
#include "ctopt/spline/lie_spline_impl.hpp"
#include "ctopt/spline/segment_cache.hpp"
#include "ctopt/spline/segment_kernel.hpp"
#include "lie_spline_property.hpp"

/// The kernel suite's cases of one group G (orders 2, 3, 4, 5, 7, 10, 16), for the
/// CTOPT_KERNEL_CASES list of a file (segment_kernel_suite.hpp).
#define CTOPT_KERNEL_ORDERS(G)                                                                     \
  ::ctopt::test::SplineCase<G, 2>, ::ctopt::test::SplineCase<G, 3>, ::ctopt::test::SplineCase<G, 4>, \
      ::ctopt::test::SplineCase<G, 5>, ::ctopt::test::SplineCase<G, 7>, ::ctopt::test::SplineCase<G, 10>, \
      ::ctopt::test::SplineCase<G, 16>

namespace ctopt::test {

/// The O vertices of `spline` active at t, and the kernel computed from them.
template <class G, int O>
struct KernelAt {
  std::array<G, O> vertices;
  CumulativeBasisValues<O> basis;
  SegmentKernel<G, O> kernel;
};

template <class G, int O>
KernelAt<G, O> kernel_at(const LieSpline<G, O>& spline, double t, SegmentLevel level, bool jacobians) {
  KernelAt<G, O> k;
  k.basis = cumulative_basis<O>(spline.knots(), t);
  for (int j = 0; j < O; ++j) k.vertices[j] = spline.control_vertex(k.basis.first_vertex + j);
  k.kernel.compute(k.vertices, k.basis.beta, level, jacobians);
  return k;
}

/// Rate quantity n (0: w, 1: ẇ, 2: ẅ) of a computed kernel.
template <class G, int O>
typename G::Tangent rate_quantity(const SegmentKernel<G, O>& k, int n) {
  return n == 0 ? k.rate() : n == 1 ? k.rate_derivative() : k.rate_second_derivative();
}

/// Bit-for-bit equality of two fixed-size matrices (no tolerance).
template <class A, class B>
bool bit_equal(const A& a, const B& b) {
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    if (std::memcmp(&a.data()[i], &b.data()[i], sizeof(double)) != 0) return false;
  }
  return true;
}

/// The kernel from a SegmentCache of the whole spline equals the uncached kernel bit for bit.
template <class G, int O>
void check_cached_kernel_is_bit_identical(const LieSpline<G, O>& spline, double t) {
  constexpr int D = G::kDof;
  std::vector<const double*> memory;
  for (int k = 0; k < spline.num_control_vertices(); ++k) memory.push_back(spline.control_vertex(k).coeffs().data());
  SegmentCache<G> cache(spline.num_control_vertices());
  for (const bool jacobians : {false, true}) {
    cache.refresh(memory, jacobians);
    for (int lv = 0; lv <= 3; ++lv) {
      const auto level = static_cast<SegmentLevel>(lv);
      const KernelAt<G, O> ka = kernel_at(spline, t, level, jacobians);
      std::array<const double*, O> values;
      for (int j = 0; j < O; ++j) values[j] = memory[static_cast<std::size_t>(ka.basis.first_vertex + j)];
      const SegmentIncrement<G>* inc = cache.template lookup<O>(ka.basis.first_vertex, values, jacobians);
      ASSERT_NE(inc, nullptr) << "lookup missed, level " << lv;
      SegmentKernel<G, O> kc;
      kc.compute(ka.vertices[0], inc, ka.basis.beta, level, jacobians);
      EXPECT_TRUE(bit_equal(kc.value().coeffs(), ka.kernel.value().coeffs())) << "value, level " << lv;
      for (int n = 0; n <= lv; ++n) {
        EXPECT_TRUE(bit_equal(kc.derivative(n), ka.kernel.derivative(n))) << "derivative " << n << ", level " << lv;
      }
      if (!jacobians) continue;
      SegmentSeeds<D, D> seeds;
      seeds.value.setIdentity();
      if (lv >= 1) seeds.rate.setIdentity();
      if (lv >= 2) seeds.rate_derivative.setIdentity();
      if (lv >= 3) seeds.rate_second_derivative.setIdentity();
      std::array<Eigen::Matrix<double, D, D>, O> oc, ou;
      kc.backward(seeds, oc);
      ka.kernel.backward(seeds, ou);
      for (int j = 0; j < O; ++j) EXPECT_TRUE(bit_equal(oc[j], ou[j])) << "Jacobian block " << j << ", level " << lv;
    }
  }
}

template <class G, int O>
void check_segment_kernel(unsigned seed) {
  constexpr int D = G::kDof;
  constexpr int A = G::kAmbientDim;
  std::mt19937 rng(seed);
  const LieSpline<G, O> spline = random_spline<G, O>(rng);
  for (double t : random_times(rng, spline.knots(), 3)) {
    const auto e = spline.evaluate(t, SplineRequest{3, 3});
    const KernelAt<G, O> ka = kernel_at(spline, t, SegmentLevel::kRateSecondDerivative, true);
    const SegmentKernel<G, O>& k = ka.kernel;
    ASSERT_EQ(ka.basis.first_vertex, e.first_vertex);

    check_cached_kernel_is_bit_identical(spline, t);

    // Values: the same spline as LieSpline (Eq. 12, 15–17).
    EXPECT_TRUE(near_rel(k.value().coeffs(), e.value.coeffs(), 1e-13));
    for (int n = 0; n <= 3; ++n) {
      EXPECT_TRUE(near_rel(k.derivative(n), e.derivatives[n], 1e-11)) << "derivative " << n << " t=" << t;
    }

    // Value Jacobian (tangent chart): identity seed on the value.
    {
      SegmentSeeds<D, D> seeds;
      seeds.value.setIdentity();
      std::array<Eigen::Matrix<double, D, D>, O> out;
      k.backward(seeds, out);
      for (int j = 0; j < O; ++j) {
        EXPECT_TRUE(near_rel(out[j], e.J_value_phi.blocks[j], 1e-12)) << "J_value block " << j;
      }
    }
    // Ambient Jacobians of d^n g/dt^n: identity seed on the ambient coefficients.
    for (int n = 0; n <= 3; ++n) {
      SegmentSeeds<A, D> seeds;
      k.template seed_derivative<A>(n, Eigen::Matrix<double, A, A>::Identity(), seeds);
      std::array<Eigen::Matrix<double, A, D>, O> out;
      k.backward(seeds, out);
      for (int j = 0; j < O; ++j) {
        EXPECT_TRUE(near_rel(out[j], e.J_derivative[n].blocks[j], 1e-10))
            << "J_derivative " << n << " block " << j << " t=" << t;
      }
    }

    // Rates vs finite differences in time: ẇ = dw/dt, ẅ = dẇ/dt.
    const double ht = 1e-5;
    const KernelAt<G, O> kp = kernel_at(spline, t + ht, SegmentLevel::kRateSecondDerivative, false);
    const KernelAt<G, O> km = kernel_at(spline, t - ht, SegmentLevel::kRateSecondDerivative, false);
    for (int n = 1; n <= 2; ++n) {
      const typename G::Tangent fd = (rate_quantity(kp.kernel, n - 1) - rate_quantity(km.kernel, n - 1)) / (2 * ht);
      EXPECT_TRUE(near_rel(rate_quantity(k, n), fd, 1e-6)) << "rate derivative " << n << " t=" << t;
    }
    // ġ = hat(w) g ties the rate to LieSpline's derivative.
    EXPECT_TRUE(near_rel(G::algebra_product(G::hat(k.rate()), k.value().coeffs()), e.derivatives[1], 1e-12));

    // Rate Jacobians vs central finite differences in the left chart of each active vertex.
    for (int n = 0; n <= 2; ++n) {
      SegmentSeeds<D, D> seeds;
      (n == 0 ? seeds.rate : n == 1 ? seeds.rate_derivative : seeds.rate_second_derivative).setIdentity();
      std::array<Eigen::Matrix<double, D, D>, O> out;
      k.backward(seeds, out);
      const double h = 1e-6;
      for (int j = 0; j < O; ++j) {
        Eigen::Matrix<double, D, D> fd;
        for (int c = 0; c < D; ++c) {
          typename G::Tangent dv = G::Tangent::Zero();
          dv(c) = h;
          std::array<G, O> gp = ka.vertices, gm = ka.vertices;
          gp[j] = G::exp(dv) * gp[j];
          gm[j] = G::exp(-dv) * gm[j];
          SegmentKernel<G, O> kpl, kmi;
          kpl.compute(gp, ka.basis.beta, SegmentLevel::kRateSecondDerivative, false);
          kmi.compute(gm, ka.basis.beta, SegmentLevel::kRateSecondDerivative, false);
          fd.col(c) = (rate_quantity(kpl, n) - rate_quantity(kmi, n)) / (2 * h);
        }
        EXPECT_TRUE(near_rel(out[j], fd, 1e-6)) << "J rate " << n << " block " << j << " t=" << t;
      }
    }

    // One sweep with all seeds = the sum of four sweeps (R = 2 rows of random adjoints).
    {
      std::uniform_real_distribution<double> u(-1, 1);
      SegmentSeeds<2, D> all;
      std::array<SegmentSeeds<2, D>, 4> single;
      Eigen::Matrix<double, 2, D>* parts[4] = {&all.value, &all.rate, &all.rate_derivative,
                                               &all.rate_second_derivative};
      for (int p = 0; p < 4; ++p) {
        *parts[p] = Eigen::Matrix<double, 2, D>::NullaryExpr([&] { return u(rng); });
        Eigen::Matrix<double, 2, D>* target[4] = {&single[p].value, &single[p].rate, &single[p].rate_derivative,
                                                  &single[p].rate_second_derivative};
        *target[p] = *parts[p];
      }
      std::array<Eigen::Matrix<double, 2, D>, O> out_all, sum, tmp;
      k.backward(all, out_all);
      for (auto& b : sum) b.setZero();
      for (int p = 0; p < 4; ++p) {
        k.backward(single[p], tmp);
        for (int j = 0; j < O; ++j) sum[j] += tmp[j];
      }
      for (int j = 0; j < O; ++j) EXPECT_TRUE(near_rel(out_all[j], sum[j], 1e-12)) << "linearity block " << j;
    }

    // A lower level computes the same lower-order quantities and Jacobians.
    const KernelAt<G, O> k1 = kernel_at(spline, t, SegmentLevel::kRate, true);
    EXPECT_TRUE(near_rel(k1.kernel.rate(), k.rate(), 1e-14));
    SegmentSeeds<D, D> rate_seed;
    rate_seed.rate.setIdentity();
    std::array<Eigen::Matrix<double, D, D>, O> o1, o3;
    k1.kernel.backward(rate_seed, o1);
    k.backward(rate_seed, o3);
    for (int j = 0; j < O; ++j) EXPECT_TRUE(near_rel(o1[j], o3[j], 1e-13));
  }
}

}  // namespace ctopt::test
