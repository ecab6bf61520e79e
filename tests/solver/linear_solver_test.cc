// ctopt/solver/linear_solver.hpp: both backends (Eigen's simplicial LDLT and CHOLMOD, where built)
// solve, refactorize in the same pattern, and report an indefinite matrix instead of throwing.
#include "ctopt/solver/linear_solver.hpp"

#include <algorithm>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

namespace ctopt {
namespace {

/// A random sparse SPD matrix (upper CSC) with its dense counterpart.
SymmetricCscMatrix random_spd(int n, std::mt19937& rng, Eigen::MatrixXd& dense) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  dense = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < std::min(n, i + 4); ++j) dense(i, j) = dense(j, i) = u(rng);
    if (i + 17 < n) dense(i, i + 17) = dense(i + 17, i) = u(rng);
  }
  for (int i = 0; i < n; ++i) dense(i, i) = 10.0 + u(rng);
  SymmetricCscMatrix m;
  m.n = n;
  m.col_ptr.push_back(0);
  for (int c = 0; c < n; ++c) {
    for (int r = 0; r <= c; ++r) {
      if (dense(r, c) != 0.0) {
        m.row_index.push_back(r);
        m.values.push_back(dense(r, c));
      }
    }
    m.col_ptr.push_back(static_cast<int>(m.values.size()));
  }
  return m;
}

TEST(LinearSolver, BackendsSolveAndRefactorizeInTheSamePattern) {
  std::mt19937 rng(1);
  Eigen::MatrixXd dense;
  SymmetricCscMatrix m = random_spd(60, rng, dense);
  std::vector<LinearSolverType> types{LinearSolverType::kEigenSimplicialLDLT};
  if (cholmod_available()) types.push_back(LinearSolverType::kCholmod);
  for (const LinearSolverType type : types) {
    const auto solver = make_linear_solver(type);
    EXPECT_STREQ(solver->name(), to_string(type));
    ASSERT_EQ(solver->analyze(m, nullptr), FactorizationStatus::kSuccess);
    for (int round = 0; round < 3; ++round) {
      for (int c = 0; c < m.n; ++c) {
        m.values[static_cast<std::size_t>(m.col_ptr[static_cast<std::size_t>(c) + 1] - 1)] += 1.0;
        dense(c, c) += 1.0;
      }
      ASSERT_EQ(solver->factorize(m, nullptr), FactorizationStatus::kSuccess);
      Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(m.n, -1.0, 2.0), x(m.n);
      ASSERT_TRUE(solver->solve(b.data(), x.data(), nullptr));
      EXPECT_NEAR((dense * x - b).norm(), 0.0, 1e-12) << to_string(type) << " round " << round;
    }
    // Indefinite values in the same pattern: reported, not thrown; then recover.
    const double saved = m.values[static_cast<std::size_t>(m.col_ptr[6] - 1)];
    m.values[static_cast<std::size_t>(m.col_ptr[6] - 1)] = -50.0;  // diagonal of column 5
    std::string message;
    EXPECT_EQ(solver->factorize(m, &message), FactorizationStatus::kNotPositiveDefinite);
    EXPECT_NE(message.find("not positive definite"), std::string::npos) << message;
    EXPECT_NE(message.find("column 5 of 60"), std::string::npos) << message;
    m.values[static_cast<std::size_t>(m.col_ptr[6] - 1)] = saved;
    EXPECT_EQ(solver->factorize(m, nullptr), FactorizationStatus::kSuccess);
  }
}

}  // namespace
}  // namespace ctopt
