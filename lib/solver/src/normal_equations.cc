#include "normal_equations.hpp"

#include <algorithm>
#include <cstring>

#include "ctopt/core/error.hpp"

namespace ctopt::detail {
namespace {

/// block (ti × tj, column-major) += Jiᵀ Jj for row-major m × ti and m × tj Jacobians. The sum
/// order of every element is fixed (rows in order, then added to the block), so results do not
/// depend on threads.
inline void add_block_product(int m, int ti, int tj, const double* __restrict ji, const double* __restrict jj,
                              double* __restrict block) {
  for (int c = 0; c < tj; ++c) {
    for (int r = 0; r < ti; ++r) {
      double sum = 0.0;
      for (int row = 0; row < m; ++row) sum += ji[row * ti + r] * jj[row * tj + c];
      block[c * ti + r] += sum;
    }
  }
}

/// The same for 3 × 3 blocks, the sums held in registers (M > 0: m = M known at compile time).
template <int M>
inline void add_block_product_3x3(int m, const double* __restrict ji, const double* __restrict jj,
                                  double* __restrict block) {
  const int rows = M > 0 ? M : m;
  double acc[9] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  for (int row = 0; row < rows; ++row) {
    const double* a = ji + 3 * row;
    const double* b = jj + 3 * row;
    for (int c = 0; c < 3; ++c) {
      for (int r = 0; r < 3; ++r) acc[c * 3 + r] += a[r] * b[c];
    }
  }
  for (int k = 0; k < 9; ++k) block[k] += acc[k];
}

/// g (t) += Jᵀ r for a row-major m × t Jacobian.
inline void add_gradient(int m, int t, const double* __restrict j, const double* __restrict r, double* __restrict g) {
  for (int a = 0; a < t; ++a) {
    double sum = 0.0;
    for (int row = 0; row < m; ++row) sum += j[row * t + a] * r[row];
    g[a] += sum;
  }
}

}  // namespace

NormalEquations::NormalEquations(const Program& program) : program_(&program) {
  const int nv = program.num_variables();
  const int nc = program.num_chunks();
  // 1. The slots of every chunk: its distinct pairs (local i ≤ local j) of variable blocks shared
  //    by a residual block (Program::chunk_pairs), sorted, so every chunk variable's row of slots
  //    is sorted by column.
  row_slot_ptr_.assign(static_cast<std::size_t>(program.total_chunk_vars()) + 1, 0);
  std::vector<std::int64_t> keys;
  for (int c = 0; c < nc; ++c) {
    const std::int64_t nvc = program.chunk_num_vars(c);
    program.chunk_pairs(c, keys);
    const int base = program.chunk_var_base(c);
    for (const std::int64_t key : keys) {
      ++row_slot_ptr_[static_cast<std::size_t>(base + key / nvc) + 1];
      slot_local_column_.push_back(static_cast<int>(key % nvc));
    }
  }
  for (std::size_t i = 1; i < row_slot_ptr_.size(); ++i) row_slot_ptr_[i] += row_slot_ptr_[i - 1];
  slot_local_column_.shrink_to_fit();

  // 2. The partials: per chunk its variables' gradient partials, then its slots' blocks.
  chunk_gradient_partial_.resize(static_cast<std::size_t>(program.total_chunk_vars()));
  slot_partial_.resize(slot_local_column_.size());
  chunk_partial_ptr_.assign(static_cast<std::size_t>(nc) + 1, 0);
  std::int64_t size = 0;
  for (int c = 0; c < nc; ++c) {
    const int base = program.chunk_var_base(c);
    for (int l = 0; l < program.chunk_num_vars(c); ++l) {
      chunk_gradient_partial_[static_cast<std::size_t>(base + l)] = size;
      size += program.var_tangent_size(program.chunk_var(c, l));
    }
    for (int l = 0; l < program.chunk_num_vars(c); ++l) {
      const int ti = program.var_tangent_size(program.chunk_var(c, l));
      for (std::int64_t s = row_slot_ptr_[static_cast<std::size_t>(base + l)]; s < row_slot_ptr_[static_cast<std::size_t>(base + l) + 1]; ++s) {
        slot_partial_[static_cast<std::size_t>(s)] = size;
        size += static_cast<std::int64_t>(ti) * program.var_tangent_size(program.chunk_var(c, slot_local_column_[static_cast<std::size_t>(s)]));
      }
    }
    chunk_partial_ptr_[static_cast<std::size_t>(c) + 1] = size;
  }
  partials_.assign(static_cast<std::size_t>(size), 0.0);

  // 3. Block pattern of H: for each column block j the row blocks i <= j (from the slots).
  std::vector<std::vector<int>> rows(static_cast<std::size_t>(nv));
  for (int c = 0; c < nc; ++c) {
    const int base = program.chunk_var_base(c);
    for (int l = 0; l < program.chunk_num_vars(c); ++l) {
      const int i = program.chunk_var(c, l);
      for (std::int64_t s = row_slot_ptr_[static_cast<std::size_t>(base + l)]; s < row_slot_ptr_[static_cast<std::size_t>(base + l) + 1]; ++s) {
        rows[static_cast<std::size_t>(program.chunk_var(c, slot_local_column_[static_cast<std::size_t>(s)]))].push_back(i);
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

  // 4. Scalar CSC layout of the upper triangle.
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
      if (nnz > std::int64_t{2147483647}) {
        throw InvalidArgument("solve: the normal-equation matrix would have more than 2^31 - 1 stored entries");
      }
      matrix_.col_ptr[static_cast<std::size_t>(oj + a) + 1] = static_cast<int>(nnz);
    }
  }
  std::vector<std::vector<int>>().swap(rows);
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

  // 5. Reduction lists: the partials of every entry and of every variable's gradient, filled in
  //    chunk order (counting sort).
  auto find_entry = [&](int i, int j) {
    const auto begin = entry_row_block_.begin() + column_entry_ptr_[static_cast<std::size_t>(j)];
    const auto end = entry_row_block_.begin() + column_entry_ptr_[static_cast<std::size_t>(j) + 1];
    return static_cast<int>(std::lower_bound(begin, end, i) - entry_row_block_.begin());
  };
  entry_partial_ptr_.assign(static_cast<std::size_t>(num_entries) + 1, 0);
  gradient_partial_ptr_.assign(static_cast<std::size_t>(nv) + 1, 0);
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<std::int64_t> fill, gfill;
    if (pass == 1) {
      for (int e = 0; e < num_entries; ++e) entry_partial_ptr_[static_cast<std::size_t>(e) + 1] += entry_partial_ptr_[static_cast<std::size_t>(e)];
      for (int v = 0; v < nv; ++v) gradient_partial_ptr_[static_cast<std::size_t>(v) + 1] += gradient_partial_ptr_[static_cast<std::size_t>(v)];
      entry_partials_.resize(static_cast<std::size_t>(entry_partial_ptr_.back()));
      gradient_partials_.resize(static_cast<std::size_t>(gradient_partial_ptr_.back()));
      fill.assign(entry_partial_ptr_.begin(), entry_partial_ptr_.end() - 1);
      gfill.assign(gradient_partial_ptr_.begin(), gradient_partial_ptr_.end() - 1);
    }
    for (int c = 0; c < nc; ++c) {
      const int base = program.chunk_var_base(c);
      for (int l = 0; l < program.chunk_num_vars(c); ++l) {
        const int i = program.chunk_var(c, l);
        if (pass == 0) {
          ++gradient_partial_ptr_[static_cast<std::size_t>(i) + 1];
        } else {
          gradient_partials_[static_cast<std::size_t>(gfill[static_cast<std::size_t>(i)]++)] =
              chunk_gradient_partial_[static_cast<std::size_t>(base + l)];
        }
        for (std::int64_t s = row_slot_ptr_[static_cast<std::size_t>(base + l)]; s < row_slot_ptr_[static_cast<std::size_t>(base + l) + 1]; ++s) {
          const int e = find_entry(i, program.chunk_var(c, slot_local_column_[static_cast<std::size_t>(s)]));
          if (pass == 0) {
            ++entry_partial_ptr_[static_cast<std::size_t>(e) + 1];
          } else {
            entry_partials_[static_cast<std::size_t>(fill[static_cast<std::size_t>(e)]++)] = slot_partial_[static_cast<std::size_t>(s)];
          }
        }
      }
    }
  }
  gradient_.assign(static_cast<std::size_t>(n), 0.0);
  diagonal_.assign(static_cast<std::size_t>(n), 0.0);
  columns_per_chunk_ = 256;
  num_column_chunks_ = std::max(1, (nv + columns_per_chunk_ - 1) / columns_per_chunk_);
}

std::int64_t NormalEquations::slot_offset(int c, int local_i, int local_j) const {
  const std::size_t row = static_cast<std::size_t>(program_->chunk_var_base(c) + local_i);
  const auto begin = slot_local_column_.begin() + row_slot_ptr_[row];
  const auto end = slot_local_column_.begin() + row_slot_ptr_[row + 1];
  const auto it = std::lower_bound(begin, end, local_j);
  return slot_partial_[static_cast<std::size_t>(it - slot_local_column_.begin())];
}

void NormalEquations::accumulate_chunk(int c, ChunkScratch& scratch) {
  const Program& p = *program_;
  double* const partials = partials_.data();
  const std::int64_t chunk_partial = chunk_partial_ptr_[static_cast<std::size_t>(c)];
  std::fill(partials + chunk_partial, partials + chunk_partial_ptr_[static_cast<std::size_t>(c) + 1], 0.0);
  const int base = p.chunk_var_base(c);
  const int nvc = p.chunk_num_vars(c);
  // Slot look-up: a dense table of the chunk's slots by (local i, local j) for chunks on few
  // variable blocks (only the slots are written: no other pair is ever looked up), else a
  // binary search, skipped while the residual blocks keep the same variables.
  const bool dense = nvc <= kDenseSlotTableVars &&
                     chunk_partial_ptr_[static_cast<std::size_t>(c) + 1] - chunk_partial <= std::int64_t{2147483647};
  std::int32_t* const table = scratch.slot_table.data();
  if (dense) {
    for (int l = 0; l < nvc; ++l) {
      for (std::int64_t s = row_slot_ptr_[static_cast<std::size_t>(base + l)]; s < row_slot_ptr_[static_cast<std::size_t>(base + l) + 1]; ++s) {
        table[l * nvc + slot_local_column_[static_cast<std::size_t>(s)]] =
            static_cast<std::int32_t>(slot_partial_[static_cast<std::size_t>(s)] - chunk_partial);
      }
    }
  }
  const double* res = scratch.residuals.data();
  double* jac = scratch.jacobians.data();
  double** jk = scratch.jacobian_pointers.data();  // reused: this residual's Jacobian blocks
  int* locals = scratch.locals.data();
  int* cached = scratch.pair_locals.data();
  std::int64_t* slots = scratch.pair_slots.data();
  int cached_nb = -1;
  for (int q = p.chunk_begin(c); q < p.chunk_end(c); ++q) {
    const int r = p.chunk_residual(q);
    const int m = p.residual_dim(r);
    const int nb = p.residual_num_blocks(r);
    bool same = nb == cached_nb;
    for (int k = 0; k < nb; ++k) {
      const int local = p.block_local_var(r, k);
      locals[k] = local;
      same = same && cached[k] == local;
      if (local >= 0) {
        const int t = p.var_tangent_size(p.chunk_var(c, local));
        jk[k] = jac;
        jac += static_cast<std::int64_t>(m) * t;
        add_gradient(m, t, jk[k], res, partials + chunk_gradient_partial_[static_cast<std::size_t>(base + local)]);
      }
    }
    if (!same) {
      for (int a = 0; a < nb; ++a) {
        cached[a] = locals[a];
        for (int b = 0; b < nb; ++b) {
          const int la = locals[a], lb = locals[b];
          if (la < 0 || lb < 0 || la > lb) {
            slots[a * nb + b] = -1;
          } else {
            slots[a * nb + b] = dense ? chunk_partial + table[la * nvc + lb] : slot_offset(c, la, lb);
          }
        }
      }
      cached_nb = nb;
    }
    for (int a = 0; a < nb; ++a) {
      if (locals[a] < 0) continue;
      const int ti = p.var_tangent_size(p.chunk_var(c, locals[a]));
      for (int b = 0; b < nb; ++b) {
        const std::int64_t s = slots[a * nb + b];
        if (s < 0) continue;
        const int tj = p.var_tangent_size(p.chunk_var(c, locals[b]));
        if (ti == 3 && tj == 3) {
          switch (m) {
            case 1: add_block_product_3x3<1>(m, jk[a], jk[b], partials + s); break;
            case 2: add_block_product_3x3<2>(m, jk[a], jk[b], partials + s); break;
            case 3: add_block_product_3x3<3>(m, jk[a], jk[b], partials + s); break;
            default: add_block_product_3x3<0>(m, jk[a], jk[b], partials + s); break;
          }
        } else {
          add_block_product(m, ti, tj, jk[a], jk[b], partials + s);
        }
      }
    }
    res += m;
  }
}

void NormalEquations::reduce_column(int j) {
  const Program& p = *program_;
  const double* partials = partials_.data();
  const int tj = p.var_tangent_size(j);
  const int oj = p.var_tangent_offset(j);
  for (int e = column_entry_ptr_[static_cast<std::size_t>(j)]; e < column_entry_ptr_[static_cast<std::size_t>(j) + 1]; ++e) {
    const int i = entry_row_block_[static_cast<std::size_t>(e)];
    const int ti = p.var_tangent_size(i);
    const int prefix = entry_row_prefix_[static_cast<std::size_t>(e)];
    const std::int64_t pb = entry_partial_ptr_[static_cast<std::size_t>(e)];
    const std::int64_t pe = entry_partial_ptr_[static_cast<std::size_t>(e) + 1];
    if (ti * tj > kMaxLocalBlock) {
      // Large blocks: sum each element directly (same fixed order).
      for (int a = 0; a < tj; ++a) {
        double* column = matrix_.values.data() + matrix_.col_ptr[static_cast<std::size_t>(oj + a)] + prefix;
        const int len = (i == j) ? a + 1 : ti;
        for (int b = 0; b < len; ++b) {
          double sum = 0.0;
          for (std::int64_t q = pb; q < pe; ++q) sum += partials[entry_partials_[static_cast<std::size_t>(q)] + a * ti + b];
          column[b] = sum;
        }
      }
      continue;
    }
    double acc[kMaxLocalBlock];
    const int size = ti * tj;
    std::fill(acc, acc + size, 0.0);
    for (std::int64_t q = pb; q < pe; ++q) {
      const double* block = partials + entry_partials_[static_cast<std::size_t>(q)];
      for (int k = 0; k < size; ++k) acc[k] += block[k];
    }
    for (int a = 0; a < tj; ++a) {
      double* column = matrix_.values.data() + matrix_.col_ptr[static_cast<std::size_t>(oj + a)] + prefix;
      const int len = (i == j) ? a + 1 : ti;
      for (int b = 0; b < len; ++b) column[b] = acc[a * ti + b];
    }
  }
  for (int a = 0; a < tj; ++a) {
    double sum = 0.0;
    for (std::int64_t q = gradient_partial_ptr_[static_cast<std::size_t>(j)]; q < gradient_partial_ptr_[static_cast<std::size_t>(j) + 1]; ++q) {
      sum += partials[gradient_partials_[static_cast<std::size_t>(q)] + a];
    }
    gradient_[static_cast<std::size_t>(oj + a)] = sum;
    diagonal_[static_cast<std::size_t>(oj + a)] = matrix_.values[static_cast<std::size_t>(diagonal_position(oj + a))];
  }
}

void NormalEquations::reduce(ThreadPool& pool) {
  const int nv = program_->num_variables();
  pool.parallel_for(num_column_chunks_, [&](int chunk, int) {
    const int begin = chunk * columns_per_chunk_;
    const int end = std::min(nv, begin + columns_per_chunk_);
    for (int j = begin; j < end; ++j) reduce_column(j);
  });
}

void NormalEquations::set_damped_diagonal(const std::vector<double>& damping) {
  for (int c = 0; c < matrix_.n; ++c) {
    matrix_.values[static_cast<std::size_t>(diagonal_position(c))] =
        diagonal_[static_cast<std::size_t>(c)] + damping[static_cast<std::size_t>(c)];
  }
}

std::int64_t NormalEquations::storage_bytes() const {
  return capacity_bytes(matrix_.col_ptr) + capacity_bytes(matrix_.row_index) + capacity_bytes(matrix_.values) +
         capacity_bytes(column_entry_ptr_) + capacity_bytes(entry_row_block_) + capacity_bytes(entry_row_prefix_) +
         capacity_bytes(row_slot_ptr_) + capacity_bytes(slot_local_column_) + capacity_bytes(slot_partial_) +
         capacity_bytes(chunk_gradient_partial_) + capacity_bytes(chunk_partial_ptr_) + capacity_bytes(partials_) +
         capacity_bytes(entry_partial_ptr_) + capacity_bytes(entry_partials_) + capacity_bytes(gradient_partial_ptr_) +
         capacity_bytes(gradient_partials_) + capacity_bytes(gradient_) + capacity_bytes(diagonal_);
}

}  // namespace ctopt::detail
