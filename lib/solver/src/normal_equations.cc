#include "normal_equations.hpp"

#include <algorithm>

#include "ctopt/core/error.hpp"

namespace ctopt::detail {

NormalEquations::NormalEquations(const Program& program) : program_(&program) {
  const int nv = program.num_variables();
  const int nr = program.num_residual_blocks();
  // 1. Block pattern: for each column block j the row blocks i <= j.
  std::vector<std::vector<int>> rows(static_cast<std::size_t>(nv));
  std::vector<int> vars;
  for (int r = 0; r < nr; ++r) {
    vars.clear();
    for (int k = 0; k < program.residual(r).num_blocks; ++k) {
      const int v = program.block_var(r, k);
      if (v >= 0) vars.push_back(v);
    }
    for (const int a : vars) {
      for (const int b : vars) {
        if (a <= b) rows[static_cast<std::size_t>(b)].push_back(a);
      }
    }
  }
  column_entry_ptr_.assign(static_cast<std::size_t>(nv) + 1, 0);
  for (int j = 0; j < nv; ++j) {
    auto& rj = rows[static_cast<std::size_t>(j)];
    std::sort(rj.begin(), rj.end());
    rj.erase(std::unique(rj.begin(), rj.end()), rj.end());
    column_entry_ptr_[static_cast<std::size_t>(j) + 1] = column_entry_ptr_[static_cast<std::size_t>(j)] + static_cast<int>(rj.size());
  }
  const int num_entries = column_entry_ptr_.back();
  entry_row_block_.resize(static_cast<std::size_t>(num_entries));
  entry_row_prefix_.resize(static_cast<std::size_t>(num_entries));
  // 2. Scalar CSC layout of the upper triangle.
  const int n = program.num_tangent();
  matrix_.n = n;
  matrix_.col_ptr.assign(static_cast<std::size_t>(n) + 1, 0);
  std::int64_t nnz = 0;
  for (int j = 0; j < nv; ++j) {
    int prefix = 0;
    const auto& rj = rows[static_cast<std::size_t>(j)];
    for (std::size_t q = 0; q < rj.size(); ++q) {
      const int e = column_entry_ptr_[static_cast<std::size_t>(j)] + static_cast<int>(q);
      entry_row_block_[static_cast<std::size_t>(e)] = rj[q];
      entry_row_prefix_[static_cast<std::size_t>(e)] = prefix;
      if (rj[q] != j) prefix += program.var_tangent_size(rj[q]);
    }
    const int oj = program.var_tangent_offset(j);
    for (int a = 0; a < program.var_tangent_size(j); ++a) {
      nnz += prefix + a + 1;
      matrix_.col_ptr[static_cast<std::size_t>(oj + a) + 1] = static_cast<int>(nnz);
    }
    if (nnz > std::int64_t{2147483647}) {
      throw InvalidArgument("solve: the normal-equation matrix would have more than 2^31 - 1 stored entries");
    }
  }
  matrix_.row_index.resize(static_cast<std::size_t>(nnz));
  matrix_.values.assign(static_cast<std::size_t>(nnz), 0.0);
  for (int j = 0; j < nv; ++j) {
    const int oj = program.var_tangent_offset(j);
    for (int a = 0; a < program.var_tangent_size(j); ++a) {
      int pos = matrix_.col_ptr[static_cast<std::size_t>(oj + a)];
      for (int e = column_entry_ptr_[static_cast<std::size_t>(j)]; e < column_entry_ptr_[static_cast<std::size_t>(j) + 1]; ++e) {
        const int i = entry_row_block_[static_cast<std::size_t>(e)];
        const int oi = program.var_tangent_offset(i);
        const int len = (i == j) ? a + 1 : program.var_tangent_size(i);
        for (int b = 0; b < len; ++b) matrix_.row_index[static_cast<std::size_t>(pos++)] = oi + b;
      }
    }
  }
  // 3. Contributions per entry (counting sort keeps residual order).
  auto find_entry = [&](int i, int j) {
    const auto begin = entry_row_block_.begin() + column_entry_ptr_[static_cast<std::size_t>(j)];
    const auto end = entry_row_block_.begin() + column_entry_ptr_[static_cast<std::size_t>(j) + 1];
    return static_cast<int>(std::lower_bound(begin, end, i) - entry_row_block_.begin());
  };
  contribution_ptr_.assign(static_cast<std::size_t>(num_entries) + 1, 0);
  gradient_ptr_.assign(static_cast<std::size_t>(nv) + 1, 0);
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<int> fill;
    if (pass == 1) {
      for (int e = 0; e < num_entries; ++e) contribution_ptr_[static_cast<std::size_t>(e) + 1] += contribution_ptr_[static_cast<std::size_t>(e)];
      for (int v = 0; v < nv; ++v) gradient_ptr_[static_cast<std::size_t>(v) + 1] += gradient_ptr_[static_cast<std::size_t>(v)];
      contributions_.resize(static_cast<std::size_t>(contribution_ptr_.back()));
      gradient_terms_.resize(static_cast<std::size_t>(gradient_ptr_.back()));
      fill.assign(contribution_ptr_.begin(), contribution_ptr_.end() - 1);
    }
    std::vector<int> gfill;
    if (pass == 1) gfill.assign(gradient_ptr_.begin(), gradient_ptr_.end() - 1);
    for (int r = 0; r < nr; ++r) {
      const auto& lay = program.residual(r);
      for (int ka = 0; ka < lay.num_blocks; ++ka) {
        const int a = program.block_var(r, ka);
        if (a < 0) continue;
        if (pass == 0) {
          ++gradient_ptr_[static_cast<std::size_t>(a) + 1];
        } else {
          gradient_terms_[static_cast<std::size_t>(gfill[static_cast<std::size_t>(a)]++)] =
              GradientTerm{program.block_jacobian_offset(r, ka), lay.residual_offset, lay.dim};
        }
        for (int kb = 0; kb < lay.num_blocks; ++kb) {
          const int b = program.block_var(r, kb);
          if (b < 0 || a > b) continue;
          const int e = find_entry(a, b);
          if (pass == 0) {
            ++contribution_ptr_[static_cast<std::size_t>(e) + 1];
          } else {
            contributions_[static_cast<std::size_t>(fill[static_cast<std::size_t>(e)]++)] =
                Contribution{program.block_jacobian_offset(r, ka), program.block_jacobian_offset(r, kb), lay.dim};
          }
        }
      }
    }
  }
  gradient_.assign(static_cast<std::size_t>(n), 0.0);
  diagonal_.assign(static_cast<std::size_t>(n), 0.0);
  columns_per_chunk_ = 256;
  num_chunks_ = std::max(1, (nv + columns_per_chunk_ - 1) / columns_per_chunk_);
}

namespace {

/// block (ti × tj, column-major) += Jiᵀ Jj for row-major m × ti and m × tj Jacobians. The sum
/// order of every element is fixed (rows in order), so results do not depend on threads.
template <int Ti, int Tj>
inline void add_block_product(int m, int ti, int tj, const double* ji, const double* jj, double* block) {
  const int ti_ = Ti > 0 ? Ti : ti;
  const int tj_ = Tj > 0 ? Tj : tj;
  for (int row = 0; row < m; ++row) {
    const double* a = ji + row * ti_;
    const double* b = jj + row * tj_;
    for (int c = 0; c < tj_; ++c) {
      const double bc = b[c];
      for (int r = 0; r < ti_; ++r) block[c * ti_ + r] += a[r] * bc;
    }
  }
}

}  // namespace

void NormalEquations::assemble_column(int j, const EvaluationBuffer& buffer) {
  const Program& p = *program_;
  const double* jac = buffer.jacobians.data();
  const int tj = p.var_tangent_size(j);
  const int oj = p.var_tangent_offset(j);
  for (int e = column_entry_ptr_[static_cast<std::size_t>(j)]; e < column_entry_ptr_[static_cast<std::size_t>(j) + 1]; ++e) {
    const int i = entry_row_block_[static_cast<std::size_t>(e)];
    const int ti = p.var_tangent_size(i);
    const int prefix = entry_row_prefix_[static_cast<std::size_t>(e)];
    const int cb = contribution_ptr_[static_cast<std::size_t>(e)];
    const int ce = contribution_ptr_[static_cast<std::size_t>(e) + 1];
    if (ti * tj > kMaxLocalBlock) {
      // Large blocks: sum each element directly (same fixed order).
      for (int a = 0; a < tj; ++a) {
        double* column = matrix_.values.data() + matrix_.col_ptr[static_cast<std::size_t>(oj + a)] + prefix;
        const int len = (i == j) ? a + 1 : ti;
        for (int b = 0; b < len; ++b) {
          double sum = 0.0;
          for (int c = cb; c < ce; ++c) {
            const Contribution& k = contributions_[static_cast<std::size_t>(c)];
            for (int row = 0; row < k.m; ++row) sum += jac[k.ji + row * ti + b] * jac[k.jj + row * tj + a];
          }
          column[b] = sum;
        }
      }
      continue;
    }
    double acc[kMaxLocalBlock];
    std::fill(acc, acc + ti * tj, 0.0);
    if (ti == 3 && tj == 3) {
      for (int c = cb; c < ce; ++c) {
        const Contribution& k = contributions_[static_cast<std::size_t>(c)];
        add_block_product<3, 3>(k.m, 3, 3, jac + k.ji, jac + k.jj, acc);
      }
    } else {
      for (int c = cb; c < ce; ++c) {
        const Contribution& k = contributions_[static_cast<std::size_t>(c)];
        add_block_product<0, 0>(k.m, ti, tj, jac + k.ji, jac + k.jj, acc);
      }
    }
    for (int a = 0; a < tj; ++a) {
      double* column = matrix_.values.data() + matrix_.col_ptr[static_cast<std::size_t>(oj + a)] + prefix;
      const int len = (i == j) ? a + 1 : ti;
      for (int b = 0; b < len; ++b) column[b] = acc[a * ti + b];
    }
  }
  // gradient of block j
  const double* res = buffer.residuals.data();
  for (int a = 0; a < tj; ++a) {
    double sum = 0.0;
    for (int g = gradient_ptr_[static_cast<std::size_t>(j)]; g < gradient_ptr_[static_cast<std::size_t>(j) + 1]; ++g) {
      const GradientTerm& t = gradient_terms_[static_cast<std::size_t>(g)];
      for (int row = 0; row < t.m; ++row) sum += jac[t.j + row * tj + a] * res[t.r + row];
    }
    gradient_[static_cast<std::size_t>(oj + a)] = sum;
    diagonal_[static_cast<std::size_t>(oj + a)] = matrix_.values[static_cast<std::size_t>(diagonal_position(oj + a))];
  }
}

void NormalEquations::assemble(const EvaluationBuffer& buffer, ThreadPool& pool) {
  const int nv = program_->num_variables();
  pool.parallel_for(num_chunks_, [&](int chunk, int) {
    const int begin = chunk * columns_per_chunk_;
    const int end = std::min(nv, begin + columns_per_chunk_);
    for (int j = begin; j < end; ++j) assemble_column(j, buffer);
  });
}

void NormalEquations::set_damped_diagonal(const std::vector<double>& damping) {
  for (int c = 0; c < matrix_.n; ++c) {
    matrix_.values[static_cast<std::size_t>(diagonal_position(c))] =
        diagonal_[static_cast<std::size_t>(c)] + damping[static_cast<std::size_t>(c)];
  }
}

}  // namespace ctopt::detail
