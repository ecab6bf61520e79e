// Results are bit-identical for any thread count (parallel evaluation into per-residual storage,
// assembly summed in a fixed order).
#include <cmath>
#include <cstring>
#include <memory>
#include <random>

#include <gtest/gtest.h>

#include "ctopt/solver/solver.hpp"
#include "test_residuals.hpp"

namespace ctopt {
namespace {

/// Banded nonlinear problem: blocks of 3, each residual touches 4 consecutive blocks,
/// r = A(x) with sin/exp terms, a Cauchy loss on every other residual.
class BandResidual final : public ResidualFunction {
 public:
  BandResidual(Eigen::Matrix<double, 2, 12> a, Eigen::Vector2d y) : a_(a), y_(y) {}
  int residual_dim() const override { return 2; }
  bool evaluate(const double* const* p, double* r, double* const* j) const override {
    Eigen::Matrix<double, 12, 1> x;
    for (int k = 0; k < 4; ++k) x.segment<3>(3 * k) = Eigen::Map<const Eigen::Vector3d>(p[k]);
    const Eigen::Matrix<double, 12, 1> sx = x.array().sin();
    Eigen::Map<Eigen::Vector2d>{r} = a_ * sx - y_;
    if (j) {
      for (int k = 0; k < 4; ++k) {
        if (!j[k]) continue;
        Eigen::Map<Eigen::Matrix<double, 2, 3, Eigen::RowMajor>> jk(j[k]);
        for (int c = 0; c < 3; ++c) jk.col(c) = a_.col(3 * k + c) * std::cos(x(3 * k + c));
      }
    }
    return true;
  }

 private:
  Eigen::Matrix<double, 2, 12> a_;
  Eigen::Vector2d y_;
};

struct BandProblem {
  std::vector<double> x;
  Problem problem;
  explicit BandProblem(int n) : x(static_cast<std::size_t>(3 * n)) {
    std::mt19937 rng(2024);
    std::normal_distribution<double> n01(0.0, 1.0);
    for (double& v : x) v = 0.3 * n01(rng);
    std::vector<ParameterBlockId> ids;
    for (int i = 0; i < n; ++i) ids.push_back(problem.add_parameter_block(x.data() + 3 * i, 3));
    const auto cauchy = std::make_shared<CauchyLoss>(0.5);
    for (int i = 0; i + 3 < n; ++i) {
      Eigen::Matrix<double, 2, 12> a;
      for (int e = 0; e < a.size(); ++e) a.data()[e] = n01(rng);
      const Eigen::Vector2d y(n01(rng), n01(rng));
      problem.add_residual_block(std::make_shared<BandResidual>(a, y),
                                 {ids[static_cast<std::size_t>(i)], ids[static_cast<std::size_t>(i) + 1],
                                  ids[static_cast<std::size_t>(i) + 2], ids[static_cast<std::size_t>(i) + 3]},
                                 Eigen::Matrix2d::Identity() * 1.5, i % 2 ? cauchy : nullptr);
    }
    // A prior keeps the problem well posed.
    for (int i = 0; i < n; ++i) {
      problem.add_residual_block(
          std::make_shared<test::LinearResidual>(std::vector<Eigen::MatrixXd>{Eigen::MatrixXd::Identity(3, 3)},
                                                 Eigen::VectorXd::Zero(3)),
          {ids[static_cast<std::size_t>(i)]}, Eigen::MatrixXd::Identity(3, 3) * 0.1);
    }
  }
};

TEST(Determinism, BitIdenticalForOneAndSeveralThreads) {
  const int n = 3000;  // > one evaluation and assembly chunk
  BandProblem one(n), three(n), four(n);
  std::vector<double> costs1, costs3, costs4;
  auto run = [](BandProblem& b, int threads, std::vector<double>& costs) {
    SolverOptions o;
    o.num_threads = threads;
    o.max_iterations = 8;
    o.callbacks.push_back([&](const IterationSummary& it) {
      costs.push_back(it.cost);
      return CallbackReturn::kContinue;
    });
    return solve(b.problem, o);
  };
  const Summary s1 = run(one, 1, costs1);
  const Summary s3 = run(three, 3, costs3);
  const Summary s4 = run(four, 4, costs4);
  EXPECT_EQ(s1.iterations, s3.iterations);
  EXPECT_GE(s1.successful_iterations, 3) << s1.full_report();
  ASSERT_EQ(costs1.size(), costs3.size());
  EXPECT_EQ(std::memcmp(costs1.data(), costs3.data(), sizeof(double) * costs1.size()), 0);
  EXPECT_EQ(std::memcmp(costs1.data(), costs4.data(), sizeof(double) * costs1.size()), 0);
  EXPECT_EQ(std::memcmp(one.x.data(), three.x.data(), sizeof(double) * one.x.size()), 0);
  EXPECT_EQ(std::memcmp(one.x.data(), four.x.data(), sizeof(double) * one.x.size()), 0);
  EXPECT_LT(s1.final_cost, s1.initial_cost);
}

TEST(Determinism, ExceptionInAResidualPropagatesFromWorkerThreads) {
  std::vector<double> x(600, 1.0);
  Problem p;
  class Throwing final : public ResidualFunction {
   public:
    int residual_dim() const override { return 1; }
    bool evaluate(const double* const* v, double* r, double* const*) const override {
      if (v[0][0] > 5.0) throw std::runtime_error("residual threw");
      r[0] = v[0][0];
      return true;
    }
  };
  const auto f = std::make_shared<Throwing>();
  for (std::size_t i = 0; i < x.size(); ++i) p.add_residual_block(f, {p.add_parameter_block(&x[i], 1)});
  x[599] = 6.0;
  SolverOptions o;
  o.num_threads = 3;
  test::expect_throw_with<std::runtime_error>([&] { solve(p, o); }, "residual threw");
}

}  // namespace
}  // namespace ctopt
