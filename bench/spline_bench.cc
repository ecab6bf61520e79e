// Cost of S3 spline quantities and their Jacobians against the spline order O = 2 … 16.
//
//   Value/O               LieSpline::value(t)                                     (Eq. 12)
//   OmegaEq41/O           LieSpline::evaluate(t, {1, 1}) + J_omega_body_phi      (Eq. 36, 41:
//                         ambient Leibniz recursion, O(O²) small products)
//   OmegaKernel/O         SegmentKernel: rate + one reverse sweep, 3 × 3 seed     (O(O))
//   OmegaKernelCached/O   the same with the vertex-pair increments from a SegmentCache, refreshed
//                         once per kResidualsPerVertex × K evaluations (amortized as in a solve)
//   OmegaOnly/O           SegmentKernel: rate only, no Jacobians (uncached)
//   OmegaOnlyCached/O     the same from a SegmentCache
//   AlphaEq42/O           LieSpline::evaluate(t, {2, 2}) + J_alpha_body_phi      (Eq. 37, 42)
//   AlphaKernel/O         SegmentKernel: ẇ + one reverse sweep
//   Derivative3Leibniz/O  LieSpline::evaluate(t, {3, 3}): J of d³q/dt³ (ambient, 4 × 3 blocks)
//   Derivative3Kernel/O   SegmentKernel: d³q/dt³ + one sweep with the 4 × 4 identity seed
// Every iteration evaluates at the next of 256 fixed random times (so the active segment changes);
// the kernel variants include gathering the O active vertices, as a residual evaluation does.
// Figures and the machine are recorded in docs/PERFORMANCE.md.
#include <array>
#include <random>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <boost/hana.hpp>

#include "ctopt/spline/angular_velocity.hpp"
#include "ctopt/spline/basis.hpp"
#include "ctopt/spline/lie_spline.hpp"
#include "ctopt/spline/segment_cache.hpp"
#include "ctopt/spline/segment_kernel.hpp"

namespace {

namespace hana = boost::hana;
using namespace ctopt;

/// An S3 spline of order O on [0, 50] with unit knot spacing and 256 evaluation times.
template <int O>
struct Fixture {
  LieSpline<S3, O> spline;
  std::vector<double> times;
  std::vector<CumulativeBasisValues<O>> bases;  // precomputed, as a residual stores its basis
  Fixture() : spline(make_spline()) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(spline.t_min(), spline.t_max());
    for (int i = 0; i < 256; ++i) {
      times.push_back(u(rng));
      bases.push_back(cumulative_basis<O>(spline.knots(), times.back()));
    }
  }
  static LieSpline<S3, O> make_spline() {
    KnotSequence knots = KnotSequence::uniform(0.0, 50.0, 1.0, O);
    std::mt19937 rng(7);
    std::normal_distribution<double> n(0.0, 0.2);
    std::vector<S3> v{S3::identity()};
    while (static_cast<int>(v.size()) < knots.num_control_vertices()) {
      v.push_back(S3::exp(Eigen::Vector3d(n(rng), n(rng), n(rng))) * v.back());
    }
    return LieSpline<S3, O>(std::move(knots), std::move(v));
  }
  /// Pointers to the ambient coordinates of every vertex (what a residual reads).
  std::vector<const double*> vertex_memory() const {
    std::vector<const double*> p;
    for (int k = 0; k < spline.num_control_vertices(); ++k) p.push_back(spline.control_vertex(k).coeffs().data());
    return p;
  }
  std::array<S3, O> active(int first) const {
    std::array<S3, O> g;
    for (int j = 0; j < O; ++j) g[j] = spline.control_vertex(first + j);
    return g;
  }
};

template <int O>
void BM_Value(benchmark::State& state) {
  const Fixture<O> f;
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(f.spline.value(f.times[i++ & 255]));
  }
}

template <int O, int kLevel>
void BM_LieSplineJacobian(benchmark::State& state) {
  const Fixture<O> f;
  std::size_t i = 0;
  for (auto _ : state) {
    const double t = f.times[i++ & 255];
    if constexpr (kLevel == 1) {
      const auto e = f.spline.evaluate(t, SplineRequest{1, 1});
      benchmark::DoNotOptimize(J_omega_body_phi(e));
    } else if constexpr (kLevel == 2) {
      const auto e = f.spline.evaluate(t, SplineRequest{2, 2});
      benchmark::DoNotOptimize(J_alpha_body_phi(e));
    } else {
      const auto e = f.spline.evaluate(t, SplineRequest{3, 3});
      benchmark::DoNotOptimize(e.J_derivative[3].blocks[0].data());
    }
  }
}

template <int O, int kLevel>
void BM_KernelJacobian(benchmark::State& state) {
  const Fixture<O> f;
  SegmentKernel<S3, O> k;
  std::size_t i = 0;
  for (auto _ : state) {
    const CumulativeBasisValues<O>& b = f.bases[i++ & 255];
    k.compute(f.active(b.first_vertex), b.beta, static_cast<SegmentLevel>(kLevel), true);
    if constexpr (kLevel == 3) {
      SegmentSeeds<4, 3> seeds;
      k.template seed_derivative<4>(3, Eigen::Matrix4d::Identity(), seeds);
      std::array<Eigen::Matrix<double, 4, 3>, O> out;
      k.backward(seeds, out);
      benchmark::DoNotOptimize(out[0].data());
    } else {
      SegmentSeeds<3, 3> seeds;
      (kLevel == 1 ? seeds.rate : seeds.rate_derivative) = -2.0 * Eigen::Matrix3d::Identity();
      std::array<Eigen::Matrix3d, O> out;
      k.backward(seeds, out);
      benchmark::DoNotOptimize(out[0].data());
    }
  }
}

// Readings per control vertex in the default spacecraft problem (gyro, sun and TAM at 1 Hz, 2 s
// knots: 3 × 721 residuals on 365 vertices ≈ 6): one cache refresh per this many evaluations per vertex.
constexpr int kResidualsPerVertex = 6;

/// ω_b with (kJacobians) or without Jacobians, from a SegmentCache refreshed every
/// kResidualsPerVertex × K evaluations (the refresh is inside the timed loop), or uncached.
template <int O, bool kJacobians, bool kCached>
void BM_Omega(benchmark::State& state) {
  const Fixture<O> f;
  const std::vector<const double*> memory = f.vertex_memory();
  SegmentCache<S3> cache(static_cast<int>(memory.size()));
  const long refresh_every = kResidualsPerVertex * static_cast<long>(memory.size());
  SegmentKernel<S3, O> k;
  long i = 0;
  for (auto _ : state) {
    const CumulativeBasisValues<O>& b = f.bases[static_cast<std::size_t>(i & 255)];
    if constexpr (kCached) {
      if (i % refresh_every == 0) cache.refresh(memory, kJacobians);
      std::array<const double*, O> values;
      for (int j = 0; j < O; ++j) values[static_cast<std::size_t>(j)] = memory[static_cast<std::size_t>(b.first_vertex + j)];
      const SegmentIncrement<S3>* inc = cache.lookup<O>(b.first_vertex, values, kJacobians);
      k.compute(S3::from_coeffs(Eigen::Map<const Eigen::Vector4d>(values[0])), inc, b.beta, SegmentLevel::kRate,
                kJacobians);
    } else {
      k.compute(f.active(b.first_vertex), b.beta, SegmentLevel::kRate, kJacobians);
    }
    if constexpr (kJacobians) {
      SegmentSeeds<3, 3> seeds;
      seeds.rate = -2.0 * Eigen::Matrix3d::Identity();
      std::array<Eigen::Matrix3d, O> out;
      k.backward(seeds, out);
      benchmark::DoNotOptimize(out[0].data());
    } else {
      benchmark::DoNotOptimize(k.rate().data());
    }
    ++i;
  }
  if constexpr (kCached) state.counters["refreshes"] = static_cast<double>(cache.num_refreshes());
}

const bool registered = [] {
  hana::for_each(hana::tuple_c<int, 2, 3, 4, 6, 8, 12, 16>, [](auto order) {
    constexpr int O = decltype(order)::value;
    const std::string o = "/O" + std::to_string(O);
    benchmark::RegisterBenchmark(("BM_Value" + o).c_str(), BM_Value<O>);
    benchmark::RegisterBenchmark(("BM_OmegaEq41" + o).c_str(), BM_LieSplineJacobian<O, 1>);
    benchmark::RegisterBenchmark(("BM_OmegaKernel" + o).c_str(), BM_KernelJacobian<O, 1>);
    benchmark::RegisterBenchmark(("BM_OmegaKernelCached" + o).c_str(), BM_Omega<O, true, true>);
    benchmark::RegisterBenchmark(("BM_OmegaOnly" + o).c_str(), BM_Omega<O, false, false>);
    benchmark::RegisterBenchmark(("BM_OmegaOnlyCached" + o).c_str(), BM_Omega<O, false, true>);
    benchmark::RegisterBenchmark(("BM_AlphaEq42" + o).c_str(), BM_LieSplineJacobian<O, 2>);
    benchmark::RegisterBenchmark(("BM_AlphaKernel" + o).c_str(), BM_KernelJacobian<O, 2>);
    benchmark::RegisterBenchmark(("BM_Derivative3Leibniz" + o).c_str(), BM_LieSplineJacobian<O, 3>);
    benchmark::RegisterBenchmark(("BM_Derivative3Kernel" + o).c_str(), BM_KernelJacobian<O, 3>);
  });
  return true;
}();

}  // namespace
