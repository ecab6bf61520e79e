// Expressions versus hand-fused residuals (seed paper Eq. 44 and Eq. 47), value and all Jacobians,
// for spline orders 2, 4, 6, 8.
//
//   bearing: e = y − normalize(C_SB Rot_{q(t)}(b_I))          (Eq. 44, sun-sensor model h = normalize)
//   gyro:    e = ϖ − (ω_b(t) + b(t)), b an R³ spline          (Eq. 47)
//
// Both versions implement ctopt::ResidualFunction and are called through the same virtual
// interface with the same parameter pointers; both use the allocation-free spline kernel of
// ctopt/spline/segment_kernel.hpp (the hand-fused one calls it directly, chains the residual's
// Jacobian into one seed by hand and runs one reverse sweep). BM_*Ratio times both in interleaved batches (thread CPU time) and reports
// ratio = t_expression / t_hand.
#include <ctime>
#include <memory>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>
#include <boost/hana.hpp>

#include "ctopt/expr.hpp"
#include "ctopt/expr/residual.hpp"
#include "ctopt/expr/spline.hpp"
#include "ctopt/spline/segment_kernel.hpp"

namespace {

namespace hana = boost::hana;
using namespace ctopt;
using namespace ctopt::expr;

/// A spline problem fixture: knots, S3 vertices, bias vertices, the measurement time.
template <int O>
struct Setup {
  KnotSequence knots = KnotSequence::uniform(0.0, 20.0, 1.0, O);
  std::vector<double> q, b;
  double t = 7.3;
  Eigen::Vector3d y, b_I, w_meas;
  Eigen::Matrix3d C_SB;
  Setup() {
    std::mt19937 rng(5);
    std::normal_distribution<double> n(0.0, 1.0);
    const int K = knots.num_control_vertices();
    S3 g = S3::identity();
    for (int k = 0; k < K; ++k) {
      g = S3::exp(0.2 * Eigen::Vector3d(n(rng), n(rng), n(rng))) * g;
      q.insert(q.end(), g.coeffs().data(), g.coeffs().data() + 4);
      for (int i = 0; i < 3; ++i) b.push_back(1e-3 * n(rng));
    }
    y = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
    b_I = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
    w_meas = Eigen::Vector3d(n(rng), n(rng), n(rng)) * 0.01;
    C_SB = S3::exp(Eigen::Vector3d(0.1, 0.2, -0.1)).rotation_matrix();
  }
  int first_vertex() const { return knots.segment(t); }
};

template <int O>
std::shared_ptr<const ResidualFunction> bearing_expression(Setup<O>& s) {
  const GroupSplineVariables<S3, O> q(s.knots, s.q.data(), "q");
  return make_residual_block(s.y - normalize(s.C_SB * rotate(q.value(s.t), s.b_I))).function;
}

template <int O>
std::shared_ptr<const ResidualFunction> gyro_expression(Setup<O>& s) {
  const GroupSplineVariables<S3, O> q(s.knots, s.q.data(), "q");
  const VectorSplineVariables<3, O> b(s.knots, s.b.data(), "b");
  return make_residual_block(s.w_meas - (q.angular_velocity_body(s.t) + b.value(s.t))).function;
}

/// Hand-fused Eq. (44): kernel value + tangent Jacobian, then the chain written out.
template <int O>
class HandBearing final : public ResidualFunction {
 public:
  explicit HandBearing(const Setup<O>& s)
      : beta_(cumulative_basis<O>(s.knots, s.t).beta), y_(s.y), b_(s.b_I), C_SB_(s.C_SB) {}
  int residual_dim() const override { return 3; }
  bool evaluate(const double* const* p, double* r, double* const* jac) const override {
    std::array<S3, O> g;
    for (int j = 0; j < O; ++j) g[j] = S3::from_coeffs(Eigen::Map<const Eigen::Vector4d>(p[j]));
    SegmentKernel<S3, O> k;
    k.compute(g, beta_, SegmentLevel::kValue, jac != nullptr);
    const Eigen::Vector3d rb = k.value().act(b_);
    const Eigen::Vector3d v = C_SB_ * rb;
    const double n = v.norm();
    const Eigen::Vector3d u = v / n;
    Eigen::Map<Eigen::Vector3d> out(r);
    out = y_ - u;
    if (jac) {
      const Eigen::Matrix3d A = ((u * u.transpose() - Eigen::Matrix3d::Identity()) / n) * C_SB_ * (-2.0 * skew(rb));
      SegmentSeeds<3, 3> seeds;
      seeds.value = A;
      std::array<Eigen::Matrix3d, O> vert;
      k.backward(seeds, vert);
      for (int j = 0; j < O; ++j) {
        if (jac[j]) Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(jac[j], 3, 3) = vert[j];
      }
    }
    return true;
  }

 private:
  Eigen::Matrix<double, O, 4> beta_;
  Eigen::Vector3d y_, b_;
  Eigen::Matrix3d C_SB_;
};

/// Hand-fused Eq. (47): kernel body rate + Jacobian (ω_b = −2 w), bias spline weights.
template <int O>
class HandGyro final : public ResidualFunction {
 public:
  explicit HandGyro(const Setup<O>& s)
      : beta_(cumulative_basis<O>(s.knots, s.t).beta), weights_(basis_values<O>(s.knots, s.t).b.col(0)),
        w_(s.w_meas) {}
  int residual_dim() const override { return 3; }
  bool evaluate(const double* const* p, double* r, double* const* jac) const override {
    std::array<S3, O> g;
    for (int j = 0; j < O; ++j) g[j] = S3::from_coeffs(Eigen::Map<const Eigen::Vector4d>(p[j]));
    SegmentKernel<S3, O> k;
    k.compute(g, beta_, SegmentLevel::kRate, jac != nullptr);
    Eigen::Vector3d bias = Eigen::Vector3d::Zero();
    for (int j = 0; j < O; ++j) bias += weights_(j) * Eigen::Map<const Eigen::Vector3d>(p[O + j]);
    Eigen::Map<Eigen::Vector3d> out(r);
    out = w_ + 2.0 * k.rate() - bias;
    if (jac) {
      SegmentSeeds<3, 3> seeds;
      seeds.rate = 2.0 * Eigen::Matrix3d::Identity();
      std::array<Eigen::Matrix3d, O> vert;
      k.backward(seeds, vert);
      for (int j = 0; j < O; ++j) {
        if (jac[j]) Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(jac[j], 3, 3) = vert[j];
        if (jac[O + j]) {
          Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(jac[O + j], 3, 3) = -weights_(j) * Eigen::Matrix3d::Identity();
        }
      }
    }
    return true;
  }

 private:
  Eigen::Matrix<double, O, 4> beta_;
  Eigen::Matrix<double, O, 1> weights_;
  Eigen::Vector3d w_;
};

/// Parameter and Jacobian buffers in the expression's parameter order (= active q vertices, then b).
template <int O>
struct Buffers {
  std::vector<const double*> params;
  std::vector<std::vector<double>> jac_storage;
  std::vector<double*> jac;
  double r[3];
  Buffers(Setup<O>& s, bool with_bias) {
    const int f = s.first_vertex();
    for (int j = 0; j < O; ++j) params.push_back(s.q.data() + 4 * (f + j));
    if (with_bias)
      for (int j = 0; j < O; ++j) params.push_back(s.b.data() + 3 * (f + j));
    for (std::size_t i = 0; i < params.size(); ++i) jac_storage.emplace_back(9, 0.0);
    for (auto& v : jac_storage) jac.push_back(v.data());
  }
  void run(const ResidualFunction& f) {
    f.evaluate(params.data(), r, jac.data());
    benchmark::DoNotOptimize(r);
    benchmark::DoNotOptimize(jac_storage[0].data());
  }
};

template <int O, bool kGyro, bool kExpression>
void BM_Residual(benchmark::State& state) {
  Setup<O> s;
  const std::shared_ptr<const ResidualFunction> f =
      kExpression ? (kGyro ? gyro_expression<O>(s) : bearing_expression<O>(s))
                  : (kGyro ? std::shared_ptr<const ResidualFunction>(std::make_shared<HandGyro<O>>(s))
                           : std::shared_ptr<const ResidualFunction>(std::make_shared<HandBearing<O>>(s)));
  Buffers<O> buf(s, kGyro);
  for (auto _ : state) buf.run(*f);
}

/// CPU time of this thread (robust against other processes on a loaded machine).
double thread_seconds() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// Times expression and hand-fused versions in interleaved batches (thread CPU time); counter
/// "ratio" = expression / hand.
template <int O, bool kGyro>
void BM_Ratio(benchmark::State& state) {
  Setup<O> s;
  const auto fe = kGyro ? gyro_expression<O>(s) : bearing_expression<O>(s);
  const std::shared_ptr<const ResidualFunction> fh =
      kGyro ? std::shared_ptr<const ResidualFunction>(std::make_shared<HandGyro<O>>(s))
            : std::shared_ptr<const ResidualFunction>(std::make_shared<HandBearing<O>>(s));
  Buffers<O> be(s, kGyro), bh(s, kGyro);
  double te = 0.0, th = 0.0;
  constexpr int kBatch = 2000;
  for (auto _ : state) {
    const double t0 = thread_seconds();
    for (int i = 0; i < kBatch; ++i) be.run(*fe);
    const double t1 = thread_seconds();
    for (int i = 0; i < kBatch; ++i) bh.run(*fh);
    const double t2 = thread_seconds();
    te += t1 - t0;
    th += t2 - t1;
  }
  state.counters["ratio"] = te / th;
  state.counters["expr_ns"] = 1e9 * te / (static_cast<double>(state.iterations()) * kBatch);
  state.counters["hand_ns"] = 1e9 * th / (static_cast<double>(state.iterations()) * kBatch);
}

const bool registered = [] {
  hana::for_each(hana::tuple_c<int, 2, 4, 6, 8>, [](auto order) {
    constexpr int O = decltype(order)::value;
    const std::string o = std::to_string(O);
    benchmark::RegisterBenchmark(("BM_BearingExpression/O" + o).c_str(), BM_Residual<O, false, true>);
    benchmark::RegisterBenchmark(("BM_BearingHand/O" + o).c_str(), BM_Residual<O, false, false>);
    benchmark::RegisterBenchmark(("BM_BearingRatio/O" + o).c_str(), BM_Ratio<O, false>);
    benchmark::RegisterBenchmark(("BM_GyroExpression/O" + o).c_str(), BM_Residual<O, true, true>);
    benchmark::RegisterBenchmark(("BM_GyroHand/O" + o).c_str(), BM_Residual<O, true, false>);
    benchmark::RegisterBenchmark(("BM_GyroRatio/O" + o).c_str(), BM_Ratio<O, true>);
  });
  return true;
}();

}  // namespace
