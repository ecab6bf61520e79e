// The streamed normal equations (lib/solver/src/normal_equations.hpp):
//  * H and g are reduced from per-chunk partials: on a problem whose chunks touch many scattered
//    variable blocks (the binary-search slot look-up), on one whose chunks touch few (the dense
//    table), and on one whose residual blocks come in runs on the same blocks (the groups of
//    accumulate_chunk, 3-wide and general), one Gauss–Newton step of a linear least-squares problem
//    equals the solution of the dense normal equations, bit-identically for 1 and 2 threads;
//  * a pass with Jacobians that is not reduced (a rejected candidate) changes only the blocks of H
//    one chunk owns, not g, diag(H) or the shared blocks, and evaluating the accepted point again
//    restores H bit for bit. How the minimizer uses that: candidate_evaluation_test.cc.
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Dense>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "ctopt/solver/solver.hpp"
#include "normal_equations.hpp"  // lib/solver/src: H and g of a pass
#include "program.hpp"  // lib/solver/src: to check which look-up path the chunks take
#include "thread_pool.hpp"
#include "test_residuals.hpp"

namespace ctopt {
namespace {

using test::LambdaResidual;
using test::LinearResidual;
using testing::HasSubstr;

/// A random linear least-squares problem: `num_blocks` blocks of size 1 or 3, a prior on each, then
/// `num_measurements` residuals of dimension 2 or 3 on `per_residual` distinct random blocks,
/// anywhere (scattered: chunks on many blocks) or within a window of 8 (banded: chunks on few);
/// every 7th block constant.
struct LinearProblem {
  std::vector<std::vector<double>> values;
  std::vector<int> sizes;
  std::vector<bool> constant;
  struct Term {
    std::vector<int> blocks;
    std::vector<Eigen::MatrixXd> a;
    Eigen::VectorXd b;
  };
  std::vector<Term> terms;

  LinearProblem() = default;

  /// Readings in runs, as a spline problem has them: `num_blocks` blocks (the first half of size 3,
  /// the rest of sizes 1, 2, 3, 4 in turn; every 7th constant), a prior on each, then for every
  /// window of 4 consecutive blocks a run of 2 … 6 residuals on exactly those blocks, their
  /// dimension 3 for the first half of the run and 1 … 4 after (so a run splits into groups of
  /// equal dimension: NormalEquations::accumulate_chunk sums a group's rows per pair of blocks).
  static LinearProblem runs(int num_blocks, unsigned seed) {
    LinearProblem lp;
    std::mt19937 rng(seed);
    std::normal_distribution<double> normal;
    for (int i = 0; i < num_blocks; ++i) {
      lp.sizes.push_back(i < num_blocks / 2 ? 3 : 1 + i % 4);
      lp.values.emplace_back(static_cast<std::size_t>(lp.sizes.back()));
      for (double& v : lp.values.back()) v = normal(rng);
      lp.constant.push_back(i % 7 == 3);
    }
    auto random = [&](int rows, int cols) {
      Eigen::MatrixXd m(rows, cols);
      for (Eigen::Index k = 0; k < m.size(); ++k) m.data()[k] = normal(rng);
      return m;
    };
    for (int i = 0; i < num_blocks; ++i) {
      const int sz = lp.sizes[static_cast<std::size_t>(i)];
      lp.terms.push_back({{i}, {Eigen::MatrixXd::Identity(sz, sz) + 0.1 * random(sz, sz)}, random(sz, 1)});
    }
    for (int w = 0; w + 4 <= num_blocks; ++w) {
      const int length = 2 + w % 5;
      for (int k = 0; k < length; ++k) {
        Term t;
        const int m = k < length / 2 ? 3 : 1 + (k + w) % 4;
        for (int b = w; b < w + 4; ++b) {
          t.blocks.push_back(b);
          t.a.push_back(random(m, lp.sizes[static_cast<std::size_t>(b)]));
        }
        t.b = random(m, 1);
        lp.terms.push_back(std::move(t));
      }
    }
    return lp;
  }

  LinearProblem(int num_blocks, int num_measurements, int per_residual, bool scattered, unsigned seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> normal;
    std::uniform_int_distribution<int> pick(0, num_blocks - 1);
    for (int i = 0; i < num_blocks; ++i) {
      sizes.push_back(i % 4 == 0 ? 3 : 1);
      values.emplace_back(static_cast<std::size_t>(sizes.back()));
      for (double& v : values.back()) v = normal(rng);
      constant.push_back(i % 7 == 3);
    }
    auto random = [&](int rows, int cols) {
      Eigen::MatrixXd m(rows, cols);
      for (Eigen::Index k = 0; k < m.size(); ++k) m.data()[k] = normal(rng);
      return m;
    };
    for (int i = 0; i < num_blocks; ++i) {
      const int s = sizes[static_cast<std::size_t>(i)];
      terms.push_back({{i}, {Eigen::MatrixXd::Identity(s, s) + 0.1 * random(s, s)}, random(s, 1)});
    }
    for (int k = 0; k < num_measurements; ++k) {
      Term t;
      const int m = 2 + k % 2;
      const int window = pick(rng) % (num_blocks - 8);
      while (static_cast<int>(t.blocks.size()) < per_residual) {
        const int b = scattered ? pick(rng) : window + pick(rng) % 8;
        if (std::find(t.blocks.begin(), t.blocks.end(), b) == t.blocks.end()) t.blocks.push_back(b);
      }
      for (const int b : t.blocks) t.a.push_back(random(m, sizes[static_cast<std::size_t>(b)]));
      t.b = random(m, 1);
      terms.push_back(std::move(t));
    }
  }

  Problem problem() {
    Problem p;
    for (std::size_t i = 0; i < values.size(); ++i) {
      const ParameterBlockId id = p.add_parameter_block(values[i].data(), sizes[i]);
      if (constant[i]) p.set_parameter_block_constant(id);
    }
    for (const Term& t : terms) {
      std::vector<ParameterBlockId> ids;
      for (const int b : t.blocks) ids.push_back(ParameterBlockId{b});
      p.add_residual_block(std::make_shared<LinearResidual>(t.a, t.b), ids);
    }
    return p;
  }

  /// The minimizer from the dense normal equations (variable blocks only).
  std::vector<std::vector<double>> dense_solution() const {
    std::vector<int> column(values.size(), -1);
    int n = 0;
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (!constant[i]) {
        column[i] = n;
        n += sizes[i];
      }
    }
    Eigen::MatrixXd h = Eigen::MatrixXd::Zero(n, n);
    Eigen::VectorXd g = Eigen::VectorXd::Zero(n);
    for (const Term& t : terms) {
      Eigen::VectorXd r = -t.b;
      for (std::size_t k = 0; k < t.blocks.size(); ++k) {
        const auto b = static_cast<std::size_t>(t.blocks[k]);
        r += t.a[k] * Eigen::Map<const Eigen::VectorXd>(values[b].data(), sizes[b]);
      }
      for (std::size_t k = 0; k < t.blocks.size(); ++k) {
        const auto bk = static_cast<std::size_t>(t.blocks[k]);
        if (column[bk] < 0) continue;
        g.segment(column[bk], sizes[bk]) += t.a[k].transpose() * r;
        for (std::size_t l = 0; l < t.blocks.size(); ++l) {
          const auto bl = static_cast<std::size_t>(t.blocks[l]);
          if (column[bl] >= 0) h.block(column[bk], column[bl], sizes[bk], sizes[bl]) += t.a[k].transpose() * t.a[l];
        }
      }
    }
    const Eigen::VectorXd delta = h.ldlt().solve(-g);
    std::vector<std::vector<double>> x = values;
    for (std::size_t i = 0; i < values.size(); ++i) {
      for (int a = 0; column[i] >= 0 && a < sizes[i]; ++a) x[i][static_cast<std::size_t>(a)] += delta(column[i] + a);
    }
    return x;
  }
};

/// One Gauss–Newton step on `original`, with 1 and 2 threads, lands on `expected` (the dense
/// normal equations' solution) to 1e-9, and both thread counts give the same bits.
void expect_one_step_gives(const LinearProblem& original, const std::vector<std::vector<double>>& expected) {
  std::vector<std::vector<double>> one_thread;
  for (const int threads : {1, 2}) {
    LinearProblem lp = original;
    Problem p = lp.problem();
    SolverOptions o;
    o.algorithm = Algorithm::kGaussNewton;
    o.max_iterations = 1;
    o.num_threads = threads;
    const Summary s = solve(p, o);
    ASSERT_EQ(s.iterations, 1) << s.full_report();
    double worst = 0.0;
    for (std::size_t i = 0; i < lp.values.size(); ++i) {
      for (std::size_t a = 0; a < lp.values[i].size(); ++a) {
        worst = std::max(worst, std::abs(lp.values[i][a] - expected[i][a]));
      }
    }
    EXPECT_LT(worst, 1e-9) << threads << " threads";
    if (threads == 1) {
      one_thread = lp.values;
    } else {
      for (std::size_t i = 0; i < lp.values.size(); ++i) {
        EXPECT_EQ(std::memcmp(lp.values[i].data(), one_thread[i].data(), sizeof(double) * lp.values[i].size()), 0)
            << "block " << i;
      }
    }
  }
}

void expect_one_step_solves_the_dense_normal_equations(bool scattered) {
  LinearProblem original(scattered ? 800 : 600, 1500, scattered ? 14 : 5, scattered, 17);
  const std::vector<std::vector<double>> expected = original.dense_solution();
  {
    // Banded: every chunk looks its slots up in the dense table; scattered: most chunks touch
    // more than kDenseSlotTableVars blocks (the binary search).
    LinearProblem copy = original;
    const Problem p = copy.problem();
    const detail::Program program(p);
    int dense = 0, sparse = 0;
    for (int c = 0; c < program.num_chunks(); ++c) {
      (program.chunk_num_vars(c) <= detail::kDenseSlotTableVars ? dense : sparse) += 1;
    }
    EXPECT_GE(scattered ? sparse : dense, 4);
    if (!scattered) {
      EXPECT_EQ(sparse, 0);
    }
  }
  expect_one_step_gives(original, expected);
}

TEST(StreamingAssembly, OneGaussNewtonStepSolvesTheDenseNormalEquationsOnScatteredChunks) {
  expect_one_step_solves_the_dense_normal_equations(true);
}

TEST(StreamingAssembly, OneGaussNewtonStepSolvesTheDenseNormalEquationsOnBandedChunks) {
  expect_one_step_solves_the_dense_normal_equations(false);
}

/// The groups accumulate_chunk forms (runs of consecutive residual blocks in evaluation order with
/// the same dimension and the same local variable indices): how many have more than one block, and
/// how many of those have only 3-wide variable blocks.
struct GroupCount {
  int multi = 0;
  int multi_all3 = 0;
};
GroupCount count_groups(const detail::Program& program) {
  GroupCount count;
  for (int c = 0; c < program.num_chunks(); ++c) {
    for (int q = program.chunk_begin(c); q < program.chunk_end(c);) {
      const int r = program.chunk_residual(q);
      const int nb = program.residual_num_blocks(r);
      int ng = 1;
      while (q + ng < program.chunk_end(c)) {
        const int r2 = program.chunk_residual(q + ng);
        bool same = program.residual_num_blocks(r2) == nb && program.residual_dim(r2) == program.residual_dim(r);
        for (int k = 0; same && k < nb; ++k) same = program.block_local_var(r2, k) == program.block_local_var(r, k);
        if (!same) break;
        ++ng;
      }
      if (ng > 1) {
        ++count.multi;
        bool all3 = true;
        for (int k = 0; k < nb; ++k) {
          const int local = program.block_local_var(r, k);
          all3 = all3 && (local < 0 || program.var_tangent_size(program.chunk_var(c, local)) == 3);
        }
        count.multi_all3 += all3 ? 1 : 0;
      }
      q += ng;
    }
  }
  return count;
}

TEST(StreamingAssembly, GroupsOfResidualBlocksOnTheSameVariablesGiveTheDenseNormalEquations) {
  const LinearProblem original = LinearProblem::runs(400, 23);
  const std::vector<std::vector<double>> expected = original.dense_solution();
  {
    LinearProblem copy = original;
    const Problem p = copy.problem();
    const GroupCount groups = count_groups(detail::Program(p));
    EXPECT_GE(groups.multi_all3, 100);                      // the 3 × 3 kernel, rows of several blocks
    EXPECT_GE(groups.multi - groups.multi_all3, 100);       // the general kernel (sizes 1 … 4, constants)
  }
  expect_one_step_gives(original, expected);
}

/// r = Σ_k A_k y_k − b with y_k = x_k + ½ x_k ∘ x_k: the linear residual of y, whose Jacobian
/// J_k = A_k diag(1 + x_k) depends on x, so H does.
class QuadraticResidual final : public ResidualFunction {
 public:
  QuadraticResidual(std::vector<Eigen::MatrixXd> a, Eigen::VectorXd b) : linear_(std::move(a), std::move(b)) {}
  int residual_dim() const override { return linear_.residual_dim(); }
  bool evaluate(const double* const* p, double* r, double* const* j) const override {
    const std::vector<ParameterBlockSize> sizes = linear_.parameter_block_sizes();
    std::vector<Eigen::VectorXd> y(sizes.size());
    std::vector<const double*> py(sizes.size());
    for (std::size_t k = 0; k < sizes.size(); ++k) {
      const Eigen::Map<const Eigen::VectorXd> x(p[k], sizes[k].tangent);
      y[k] = x + 0.5 * x.cwiseProduct(x);
      py[k] = y[k].data();
    }
    if (!linear_.evaluate(py.data(), r, j)) return false;
    for (std::size_t k = 0; j != nullptr && k < sizes.size(); ++k) {
      if (j[k] == nullptr) continue;
      Eigen::Map<test::RowMatrix> jk(j[k], residual_dim(), sizes[k].tangent);
      jk = jk * (Eigen::VectorXd::Ones(sizes[k].tangent) + Eigen::Map<const Eigen::VectorXd>(p[k], sizes[k].tangent)).asDiagonal();
    }
    return true;
  }
  std::vector<ParameterBlockSize> parameter_block_sizes() const override { return linear_.parameter_block_sizes(); }

 private:
  test::LinearResidual linear_;
};

Problem quadratic_problem(LinearProblem& lp) {
  Problem p;
  for (std::size_t i = 0; i < lp.values.size(); ++i) {
    const ParameterBlockId id = p.add_parameter_block(lp.values[i].data(), lp.sizes[i]);
    if (lp.constant[i]) p.set_parameter_block_constant(id);
  }
  for (const LinearProblem::Term& t : lp.terms) {
    std::vector<ParameterBlockId> ids;
    for (const int b : t.blocks) ids.push_back(ParameterBlockId{b});
    p.add_residual_block(std::make_shared<QuadraticResidual>(t.a, t.b), ids);
  }
  return p;
}

/// H's values and g after one evaluation with Jacobians and reduce() by a fresh NormalEquations.
std::pair<std::vector<double>, std::vector<double>> fresh_normal_equations(detail::Program& program) {
  detail::ThreadPool pool(1);
  detail::NormalEquations normal(program);
  EXPECT_TRUE(program.evaluate(&normal, pool).ok);
  normal.reduce(pool);
  return {normal.matrix().values, normal.gradient()};
}

TEST(StreamingAssembly, APassThatIsNotReducedChangesOnlyOwnedBlocksAndTheAcceptedPointRestoresHBitForBit) {
  // A pass with Jacobians that is never reduced (a rejected candidate) writes the blocks of H its
  // chunks own and nothing else: g, diag(H) and the blocks shared by several chunks keep their
  // values. Evaluating the accepted point again restores H bit for bit; the pass after it gives
  // exactly what a fresh assembly gives, and a second reduce() of the same pass changes nothing.
  // Runs of blocks over several chunks, so H has blocks of one chunk and blocks at chunk
  // boundaries (summed from several chunks' partials).
  LinearProblem lp = LinearProblem::runs(400, 29);
  const Problem p = quadratic_problem(lp);
  detail::Program program(p);
  ASSERT_GE(program.num_chunks(), 4);
  detail::ThreadPool pool(2);
  detail::NormalEquations normal(program);
  EXPECT_GT(normal.num_shared_blocks(), 0);

  ASSERT_TRUE(program.evaluate(&normal, pool).ok);
  normal.reduce(pool);
  const std::vector<double> h0 = normal.matrix().values;
  const std::vector<double> g0 = normal.gradient();
  const std::vector<double> d0 = normal.diagonal();
  EXPECT_EQ(h0, fresh_normal_equations(program).first);

  const std::vector<std::vector<double>> x0 = lp.values;
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 0.3);
  for (auto& block : lp.values) {
    for (double& v : block) v += noise(rng);
  }
  ASSERT_TRUE(program.evaluate(&normal, pool).ok);  // a candidate, evaluated with Jacobians, rejected
  EXPECT_EQ(normal.gradient(), g0);
  EXPECT_EQ(normal.diagonal(), d0);
  const std::vector<double>& h_stale = normal.matrix().values;
  std::size_t changed = 0;
  for (std::size_t k = 0; k < h0.size(); ++k) changed += h_stale[k] != h0[k] ? 1 : 0;
  EXPECT_GT(changed, h0.size() / 2);  // the owned blocks, most of a band
  EXPECT_LT(changed, h0.size());      // not the shared ones
  lp.values = x0;  // back at the accepted point: a cost-only pass changes nothing
  ASSERT_TRUE(program.evaluate(nullptr, pool).ok);
  EXPECT_EQ(normal.gradient(), g0);
  ASSERT_TRUE(program.evaluate(&normal, pool).ok);  // what the solver does before using H again
  normal.reduce(pool);
  EXPECT_EQ(normal.matrix().values, h0);
  EXPECT_EQ(normal.gradient(), g0);
  EXPECT_EQ(normal.diagonal(), d0);

  for (auto& block : lp.values) {
    for (double& v : block) v += noise(rng);
  }
  ASSERT_TRUE(program.evaluate(&normal, pool).ok);  // accepted this time
  normal.reduce(pool);
  const auto [h1, g1] = fresh_normal_equations(program);
  EXPECT_NE(h1, h0);
  EXPECT_EQ(normal.matrix().values, h1);
  EXPECT_EQ(normal.gradient(), g1);
  normal.reduce(pool);
  EXPECT_EQ(normal.matrix().values, h1);
  EXPECT_EQ(normal.gradient(), g1);
}

TEST(StreamingAssembly, TheFirstFailingBlockOfLowestIndexIsNamedAlthoughChunksAreInBandOrder) {
  // Blocks 0 … 599; residual k touches block 599 − k (so the evaluation order, by block, is the
  // reverse of the index order); residuals 100 and 400 are NaN at the start.
  std::vector<double> x(600, 1.0);
  Problem p;
  for (double& v : x) p.add_parameter_block(&v, 1);
  for (int k = 0; k < 600; ++k) {
    const bool bad = k == 100 || k == 400;
    p.add_residual_block(std::make_shared<LambdaResidual>(1, 1,
                                                          [bad](const double* v, double* r, double* j) {
                                                            r[0] = bad ? std::nan("") : v[0] - 2.0;
                                                            if (j) j[0] = 1.0;
                                                            return true;
                                                          }),
                         {ParameterBlockId{599 - k}}, {}, nullptr, "reading " + std::to_string(k));
  }
  const Summary s = solve(p);
  EXPECT_EQ(s.termination_reason, TerminationReason::kInvalidInitialPoint);
  EXPECT_THAT(s.message, HasSubstr("residual block 100 ('reading 100'): residual[0] = nan is not finite at the initial "
                                   "point (iteration 0)"));
}

}  // namespace
}  // namespace ctopt
