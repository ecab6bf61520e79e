// Internal: the block-sparse normal equations H = Σ J̃ᵀ J̃, g = Σ J̃ᵀ r̃ of a Program.
//
// Built once per solve: the block pattern (pairs of variable blocks i ≤ j sharing a residual),
// the upper-triangular CSC arrays of H (SymmetricCscMatrix, rows sorted, diagonal last), and for
// every stored block (i, j) the list of contributions (residual r, offsets of J̃_ri and J̃_rj) in
// increasing residual order. assemble() recomputes every stored value from scratch as the sum of
// its contributions in that fixed order, in parallel over block columns; no value is touched by
// two threads and the bits never depend on the thread count. No allocation in assemble().
#pragma once

#include <cstdint>
#include <vector>

#include "ctopt/solver/linear_solver.hpp"
#include "program.hpp"
#include "thread_pool.hpp"

namespace ctopt::detail {

class NormalEquations {
 public:
  explicit NormalEquations(const Program& program);

  /// Fills matrix values (undamped) and gradient g = J̃ᵀ r̃ from buffer.
  void assemble(const EvaluationBuffer& buffer, ThreadPool& pool);

  SymmetricCscMatrix& matrix() { return matrix_; }
  const SymmetricCscMatrix& matrix() const { return matrix_; }
  const std::vector<double>& gradient() const { return gradient_; }
  /// Undamped diagonal of H (after assemble()).
  const std::vector<double>& diagonal() const { return diagonal_; }
  /// Writes diag(H) + λ·D into the matrix (D given per column).
  void set_damped_diagonal(const std::vector<double>& damping);
  /// Index in matrix().values of the diagonal entry of column c.
  std::int64_t diagonal_position(int c) const { return matrix_.col_ptr[static_cast<std::size_t>(c) + 1] - 1; }

 private:
  struct Contribution {
    std::int64_t ji;  // offset of J̃_ri (row block)
    std::int64_t jj;  // offset of J̃_rj (column block)
    int m;
  };
  struct GradientTerm {
    std::int64_t j;   // offset of J̃_ri
    std::int64_t r;   // offset of r̃
    int m;
  };
  void assemble_column(int j, const EvaluationBuffer& buffer);
  /// Blocks up to this many entries (ti · tj) are accumulated on the stack.
  static constexpr int kMaxLocalBlock = 1024;

  const Program* program_;
  SymmetricCscMatrix matrix_;
  std::vector<int> column_entry_ptr_;   // per variable block column j: its entries
  std::vector<int> entry_row_block_;    // row variable block of entry e
  std::vector<int> entry_row_prefix_;   // row position of that block within the column
  std::vector<int> contribution_ptr_;   // per entry
  std::vector<Contribution> contributions_;
  std::vector<int> gradient_ptr_;       // per variable block
  std::vector<GradientTerm> gradient_terms_;
  std::vector<double> gradient_;
  std::vector<double> diagonal_;
  int num_chunks_ = 1;
  int columns_per_chunk_ = 1;
};

}  // namespace ctopt::detail
