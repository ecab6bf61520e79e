#include "normal_equations.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "ctopt/core/error.hpp"
#include "ctopt/core/format.hpp"

namespace ctopt::detail {
namespace {

// The kernels below add the contribution of a GROUP of ng consecutive residual blocks of the same
// dimension m on the same variable blocks: their weighted residuals lie at r, r + m, …, and their
// Jacobians one after the other, `stride` = m · Σ t doubles apart, with the m × t row-major block
// of a variable at the same offset in each. Every sum runs over the group's rows in order (residual
// by residual, row by row) into a local accumulator that is then added to the partial once, so its
// order is fixed by the chunk's contents alone, never by the thread count.

/// block (ti × tj, column-major) += Σ_g J_g,iᵀ J_g,j.
inline void add_group_product(int ng, int m, std::int64_t stride, int ti, int tj, const double* __restrict ji,
                              const double* __restrict jj, double* __restrict block) {
  for (int c = 0; c < tj; ++c) {
    for (int r = 0; r < ti; ++r) {
      double sum = 0.0;
      for (int g = 0; g < ng; ++g) {
        const double* a = ji + g * stride;
        const double* b = jj + g * stride;
        for (int row = 0; row < m; ++row) sum += a[row * ti + r] * b[row * tj + c];
      }
      block[c * ti + r] += sum;
    }
  }
}

/// The same for 3 × 3 blocks (M > 0: m = M known at compile time). Column c of the block is
/// Σ_rows J_i[row, 0 … 2]ᵀ · J_j[row, c]: rows 0, 1 of each column as one packed pair of sums and
/// row 2 as a scalar sum, so a row of J costs three broadcasts and three packed and three scalar
/// multiply-adds (left to itself the compiler gathers the operands lane by lane at twice the
/// instructions). Every element is summed in the same order either way.
template <int M>
inline void add_group_product_3x3(int ng, int m, std::int64_t stride, const double* __restrict ji,
                                  const double* __restrict jj, double* __restrict block) {
  const int rows = M > 0 ? M : m;
#if defined(__SSE2__)
  __m128d c0 = _mm_setzero_pd(), c1 = _mm_setzero_pd(), c2 = _mm_setzero_pd();
  double s0 = 0.0, s1 = 0.0, s2 = 0.0;
  for (int g = 0; g < ng; ++g) {
    for (int row = 0; row < rows; ++row) {
      const __m128d a01 = _mm_loadu_pd(ji + 3 * row);
      const double a2 = ji[3 * row + 2];
      const double b0 = jj[3 * row], b1 = jj[3 * row + 1], b2 = jj[3 * row + 2];
      c0 = _mm_add_pd(c0, _mm_mul_pd(a01, _mm_set1_pd(b0)));
      c1 = _mm_add_pd(c1, _mm_mul_pd(a01, _mm_set1_pd(b1)));
      c2 = _mm_add_pd(c2, _mm_mul_pd(a01, _mm_set1_pd(b2)));
      s0 += a2 * b0;
      s1 += a2 * b1;
      s2 += a2 * b2;
    }
    ji += stride;
    jj += stride;
  }
  _mm_storeu_pd(block, _mm_add_pd(_mm_loadu_pd(block), c0));
  block[2] += s0;
  _mm_storeu_pd(block + 3, _mm_add_pd(_mm_loadu_pd(block + 3), c1));
  block[5] += s1;
  _mm_storeu_pd(block + 6, _mm_add_pd(_mm_loadu_pd(block + 6), c2));
  block[8] += s2;
#else
  double acc[9] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  for (int g = 0; g < ng; ++g) {
    for (int row = 0; row < rows; ++row) {
      for (int c = 0; c < 3; ++c) {
        for (int r = 0; r < 3; ++r) acc[c * 3 + r] += ji[3 * row + r] * jj[3 * row + c];
      }
    }
    ji += stride;
    jj += stride;
  }
  for (int k = 0; k < 9; ++k) block[k] += acc[k];
#endif
}

/// g (3) += Σ_g J_gᵀ r_g for m × 3 blocks: three sums in registers.
inline void add_group_gradient_3(int ng, int m, std::int64_t stride, const double* __restrict j,
                                 const double* __restrict r, double* __restrict g) {
  double s0 = 0.0, s1 = 0.0, s2 = 0.0;
  for (int k = 0; k < ng; ++k) {
    for (int row = 0; row < m; ++row) {
      const double rv = r[row];
      s0 += j[3 * row] * rv;
      s1 += j[3 * row + 1] * rv;
      s2 += j[3 * row + 2] * rv;
    }
    j += stride;
    r += m;
  }
  g[0] += s0;
  g[1] += s1;
  g[2] += s2;
}

/// g (t) += Σ_g J_gᵀ r_g.
inline void add_group_gradient(int ng, int m, std::int64_t stride, int t, const double* __restrict j,
                               const double* __restrict r, double* __restrict g) {
  for (int a = 0; a < t; ++a) {
    double sum = 0.0;
    for (int k = 0; k < ng; ++k) {
      const double* jk = j + k * stride;
      const double* rk = r + k * m;
      for (int row = 0; row < m; ++row) sum += jk[row * t + a] * rk[row];
    }
    g[a] += sum;
  }
}

/// Dispatches a 3 × 3 block to the kernel with m known at compile time for m = 1, 2, 3.
inline void add_group_product_3x3_any(int ng, int m, std::int64_t stride, const double* ji, const double* jj,
                                      double* block) {
  switch (m) {
    case 1: add_group_product_3x3<1>(ng, m, stride, ji, jj, block); break;
    case 2: add_group_product_3x3<2>(ng, m, stride, ji, jj, block); break;
    case 3: add_group_product_3x3<3>(ng, m, stride, ji, jj, block); break;
    default: add_group_product_3x3<0>(ng, m, stride, ji, jj, block); break;
  }
}

// ---- The groups of accumulate_chunk ----------------------------------------------------------
// A group: a residual block and the ones after it in the chunk's evaluation order of the same
// dimension on the same variable blocks (band order puts the readings of one segment next to each
// other); its residuals lie one after the other in the chunk's scratch, and so do its Jacobians.

/// The parameter blocks of a group's residual blocks, in their order (arrays of the thread's
/// ChunkScratch, max_blocks_per_residual entries each).
struct GroupBlocks {
  int* locals;    // local variable index in the chunk (−1: a constant block)
  int* tangents;  // tangent size (0: a constant block)
  int* offsets;   // first column in a residual block's Jacobian
  int num_blocks = 0;
  int width = 0;     // Σ tangent sizes: the columns of a residual block's Jacobian
  bool all3 = true;  // every variable block is 3-wide
};

/// Reads the parameter blocks of residual block r of chunk c into `group`; true if they are the
/// cached_nb blocks `cached` holds (the slots of the previous group then serve).
bool read_group_blocks(const Program& p, int c, int r, GroupBlocks& group, const int* cached, int cached_nb) {
  // Summed in locals: the stores through the int arrays could alias the int fields of `group`.
  const int nb = p.residual_num_blocks(r);
  int width = 0;
  bool all3 = true;
  bool same = nb == cached_nb;
  for (int k = 0; k < nb; ++k) {
    const int local = p.block_local_var(r, k);
    group.locals[k] = local;
    same = same && cached[k] == local;
    const int t = local < 0 ? 0 : p.var_tangent_size(p.chunk_var(c, local));
    group.tangents[k] = t;
    group.offsets[k] = width;
    width += t;
    all3 = all3 && (local < 0 || t == 3);
  }
  group.num_blocks = nb;
  group.width = width;
  group.all3 = all3;
  return same;
}

/// The number of residual blocks from position q < q_end on (dims: their dimensions from q on)
/// of dimension m on the blocks of `group` (at least 1: the one at q).
int group_size(const Program& p, int q, int q_end, const int* dims, int m, const GroupBlocks& group) {
  int ng = 1;
  while (q + ng < q_end) {
    const int r = p.chunk_residual(q + ng);
    if (p.residual_num_blocks(r) != group.num_blocks) break;
    int k = 0;
    while (k < group.num_blocks && p.block_local_var(r, k) == group.locals[k]) ++k;
    if (k < group.num_blocks || dims[ng] != m) break;
    ++ng;
  }
  return ng;
}

/// slots[a · nb + b]: the slot block of the pair (a, b) of the group's blocks, −1 for a pair with a
/// constant block or below the diagonal (local a > local b); look_up(local_i, local_j) finds it.
/// Copies the group's blocks to `cached`.
template <class LookUp>
void look_up_pair_slots(const GroupBlocks& group, const LookUp& look_up, int* cached, std::int64_t* slots) {
  const int nb = group.num_blocks;
  for (int a = 0; a < nb; ++a) {
    cached[a] = group.locals[a];
    for (int b = 0; b < nb; ++b) {
      const int la = group.locals[a], lb = group.locals[b];
      slots[a * nb + b] = (la < 0 || lb < 0 || la > lb) ? -1 : look_up(la, lb);
    }
  }
}

/// Adds the group's J̃ᵀr̃ to its blocks' gradient partials (partials + gradient_offsets[local]) and
/// its J̃ᵀJ̃ to its pairs' slot blocks (slot_blocks + slots[a · nb + b]); res and jac: the group's
/// residuals and Jacobians in the chunk's scratch.
void add_group(int ng, int m, const GroupBlocks& group, const std::int64_t* slots, const double* res,
               const double* jac, double* partials, const std::int64_t* gradient_offsets, double* slot_blocks) {
  const int nb = group.num_blocks;
  const std::int64_t stride = static_cast<std::int64_t>(m) * group.width;
  for (int a = 0; a < nb; ++a) {
    if (group.locals[a] < 0) continue;
    const int ti = group.tangents[a];
    const double* ja = jac + static_cast<std::int64_t>(m) * group.offsets[a];
    double* const gradient = partials + gradient_offsets[group.locals[a]];
    if (ti == 3) {
      add_group_gradient_3(ng, m, stride, ja, res, gradient);
    } else {
      add_group_gradient(ng, m, stride, ti, ja, res, gradient);
    }
    for (int b = 0; b < nb; ++b) {
      const std::int64_t s = slots[a * nb + b];
      if (s < 0) continue;
      const double* jb = jac + static_cast<std::int64_t>(m) * group.offsets[b];
      if (group.all3) {
        add_group_product_3x3_any(ng, m, stride, ja, jb, slot_blocks + s);
      } else {
        add_group_product(ng, m, stride, ti, group.tangents[b], ja, jb, slot_blocks + s);
      }
    }
  }
}

}  // namespace

NormalEquations::NormalEquations(const Program& program) : program_(&program) {
  lay_out_slots();
  {
    std::vector<std::vector<int>> rows = block_pattern();
    lay_out_columns(rows);
  }  // the pattern's rows freed before the matrix arrays are allocated
  fill_row_indices();
  std::vector<int> slot_entry;       // per slot: its stored block of H
  std::vector<int> chunks_of_entry;  // per stored block: the chunks whose slots touch it
  find_slot_entries(slot_entry, chunks_of_entry);
  assign_slot_targets(slot_entry, chunks_of_entry);
  build_reduction_lists(slot_entry);
  gradient_.assign(static_cast<std::size_t>(program.num_tangent()), 0.0);
  diagonal_.assign(static_cast<std::size_t>(program.num_tangent()), 0.0);
  columns_per_chunk_ = 256;
  num_column_chunks_ = std::max(1, (program.num_variables() + columns_per_chunk_ - 1) / columns_per_chunk_);
}

void NormalEquations::lay_out_slots() {
  const Program& program = *program_;
  row_slot_ptr_.assign(static_cast<std::size_t>(program.total_chunk_vars()) + 1, 0);
  std::vector<std::int64_t> keys;
  for (int c = 0; c < program.num_chunks(); ++c) {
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
}

std::vector<std::vector<int>> NormalEquations::block_pattern() const {
  const Program& program = *program_;
  std::vector<std::vector<int>> rows(static_cast<std::size_t>(program.num_variables()));
  for (int c = 0; c < program.num_chunks(); ++c) {
    const int base = program.chunk_var_base(c);
    for (int l = 0; l < program.chunk_num_vars(c); ++l) {
      const int i = program.chunk_var(c, l);
      for (std::int64_t s = row_slot_ptr_[static_cast<std::size_t>(base + l)]; s < row_slot_ptr_[static_cast<std::size_t>(base + l) + 1]; ++s) {
        rows[static_cast<std::size_t>(program.chunk_var(c, slot_local_column_[static_cast<std::size_t>(s)]))].push_back(i);
      }
    }
  }
  for (std::vector<int>& row_blocks : rows) {
    std::sort(row_blocks.begin(), row_blocks.end());
    row_blocks.erase(std::unique(row_blocks.begin(), row_blocks.end()), row_blocks.end());
  }
  return rows;
}

void NormalEquations::lay_out_columns(const std::vector<std::vector<int>>& rows) {
  const Program& program = *program_;
  const int nv = program.num_variables();
  column_entry_ptr_.assign(static_cast<std::size_t>(nv) + 1, 0);
  for (int j = 0; j < nv; ++j) {
    column_entry_ptr_[static_cast<std::size_t>(j) + 1] =
        column_entry_ptr_[static_cast<std::size_t>(j)] + static_cast<int>(rows[static_cast<std::size_t>(j)].size());
  }
  const int num_entries = column_entry_ptr_.back();
  entry_row_block_.resize(static_cast<std::size_t>(num_entries));
  entry_row_prefix_.resize(static_cast<std::size_t>(num_entries));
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
}

void NormalEquations::fill_row_indices() {
  const Program& program = *program_;
  const auto nnz = static_cast<std::size_t>(matrix_.col_ptr.back());
  matrix_.row_index.resize(nnz);
  matrix_.values.assign(nnz, 0.0);
  for (int j = 0; j < program.num_variables(); ++j) {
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
}

void NormalEquations::find_slot_entries(std::vector<int>& slot_entry, std::vector<int>& chunks_of_entry) {
  const Program& program = *program_;
  auto find_entry = [&](int i, int j) {
    const auto begin = entry_row_block_.begin() + column_entry_ptr_[static_cast<std::size_t>(j)];
    const auto end = entry_row_block_.begin() + column_entry_ptr_[static_cast<std::size_t>(j) + 1];
    return static_cast<int>(std::lower_bound(begin, end, i) - entry_row_block_.begin());
  };
  slot_entry.assign(slot_local_column_.size(), 0);
  chunks_of_entry.assign(entry_row_block_.size(), 0);
  for (int c = 0; c < program.num_chunks(); ++c) {
    const int base = program.chunk_var_base(c);
    for (int l = 0; l < program.chunk_num_vars(c); ++l) {
      const int i = program.chunk_var(c, l);
      for (std::int64_t s = row_slot_ptr_[static_cast<std::size_t>(base + l)]; s < row_slot_ptr_[static_cast<std::size_t>(base + l) + 1]; ++s) {
        const int e = find_entry(i, program.chunk_var(c, slot_local_column_[static_cast<std::size_t>(s)]));
        slot_entry[static_cast<std::size_t>(s)] = e;
        ++chunks_of_entry[static_cast<std::size_t>(e)];
      }
    }
  }
  for (const int count : chunks_of_entry) num_shared_blocks_ += count > 1 ? 1 : 0;
}

void NormalEquations::assign_slot_targets(const std::vector<int>& slot_entry, const std::vector<int>& chunks_of_entry) {
  const Program& program = *program_;
  const int nc = program.num_chunks();
  chunk_gradient_partial_.resize(static_cast<std::size_t>(program.total_chunk_vars()));
  slot_block_.resize(slot_local_column_.size());
  slot_target_.resize(slot_local_column_.size());
  chunk_blocks_size_.assign(static_cast<std::size_t>(nc), 0);
  chunk_partial_ptr_.assign(static_cast<std::size_t>(nc) + 1, 0);
  std::int64_t size = 0;
  for (int c = 0; c < nc; ++c) {
    const int base = program.chunk_var_base(c);
    for (int l = 0; l < program.chunk_num_vars(c); ++l) {
      chunk_gradient_partial_[static_cast<std::size_t>(base + l)] = size;
      size += program.var_tangent_size(program.chunk_var(c, l));
    }
    std::int64_t block = 0;
    for (int l = 0; l < program.chunk_num_vars(c); ++l) {
      const int ti = program.var_tangent_size(program.chunk_var(c, l));
      for (std::int64_t s = row_slot_ptr_[static_cast<std::size_t>(base + l)]; s < row_slot_ptr_[static_cast<std::size_t>(base + l) + 1]; ++s) {
        const auto us = static_cast<std::size_t>(s);
        const std::int64_t len = static_cast<std::int64_t>(ti) * program.var_tangent_size(program.chunk_var(c, slot_local_column_[us]));
        slot_block_[us] = block;
        block += len;
        const int e = slot_entry[us];
        if (chunks_of_entry[static_cast<std::size_t>(e)] > 1) {
          slot_target_[us] = size;
          size += len;
        } else {
          slot_target_[us] = -(static_cast<std::int64_t>(e) + 1);
        }
      }
    }
    chunk_blocks_size_[static_cast<std::size_t>(c)] = block;
    max_chunk_blocks_ = std::max(max_chunk_blocks_, block);
    chunk_partial_ptr_[static_cast<std::size_t>(c) + 1] = size;
  }
  partials_.assign(static_cast<std::size_t>(size), 0.0);
}

void NormalEquations::build_reduction_lists(const std::vector<int>& slot_entry) {
  const Program& program = *program_;
  const int nv = program.num_variables();
  const auto num_entries = static_cast<int>(entry_row_block_.size());
  entry_partial_ptr_.assign(static_cast<std::size_t>(num_entries) + 1, 0);
  gradient_partial_ptr_.assign(static_cast<std::size_t>(nv) + 1, 0);
  // Counting sort: pass 0 counts the partials of each entry and each variable's gradient, pass 1
  // places them.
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
    for (int c = 0; c < program.num_chunks(); ++c) {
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
          const std::int64_t target = slot_target_[static_cast<std::size_t>(s)];
          if (target < 0) continue;  // owned
          const int e = slot_entry[static_cast<std::size_t>(s)];
          if (pass == 0) {
            ++entry_partial_ptr_[static_cast<std::size_t>(e) + 1];
          } else {
            entry_partials_[static_cast<std::size_t>(fill[static_cast<std::size_t>(e)]++)] = target;
          }
        }
      }
    }
  }
}

std::int64_t NormalEquations::slot_offset(int c, int local_i, int local_j) const {
  const std::size_t row = static_cast<std::size_t>(program_->chunk_var_base(c) + local_i);
  const auto begin = slot_local_column_.begin() + row_slot_ptr_[row];
  const auto end = slot_local_column_.begin() + row_slot_ptr_[row + 1];
  const auto it = std::lower_bound(begin, end, local_j);
  return slot_block_[static_cast<std::size_t>(it - slot_local_column_.begin())];
}

void NormalEquations::accumulate_chunk(int c, ChunkScratch& scratch) {
  const Program& p = *program_;
  double* const blocks = scratch.chunk_blocks.data();  // the chunk's slot blocks, then flushed
  zero_chunk_sums(c, blocks);
  // Slot look-up: a dense table of the chunk's slots by (local i, local j) for chunks on few
  // variable blocks, else a binary search; either only once per group, and not at all while the
  // groups keep the same variable blocks.
  const int nvc = p.chunk_num_vars(c);
  const bool dense = nvc <= kDenseSlotTableVars && chunk_blocks_size_[static_cast<std::size_t>(c)] <= std::int64_t{2147483647};
  std::int32_t* const table = scratch.slot_table.data();
  if (dense) fill_slot_table(c, table);
  const auto look_up = [&](int local_i, int local_j) {
    return dense ? std::int64_t{table[local_i * nvc + local_j]} : slot_offset(c, local_i, local_j);
  };
  GroupBlocks group{scratch.locals.data(), scratch.tangents.data(), scratch.block_offsets.data(), 0, 0, true};
  int* const cached = scratch.pair_locals.data();  // the blocks the slots in pair_slots are for
  std::int64_t* const slots = scratch.pair_slots.data();
  int cached_nb = -1;
  const double* res = scratch.residuals.data();
  const double* jac = scratch.jacobians.data();
  double* const partials = partials_.data();
  const std::int64_t* const gradient_offsets = chunk_gradient_partial_.data() + p.chunk_var_base(c);
  const int q_begin = p.chunk_begin(c);
  const int q_end = p.chunk_end(c);
  for (int q = q_begin; q < q_end;) {
    const int m = scratch.dims[static_cast<std::size_t>(q - q_begin)];
    const bool same = read_group_blocks(p, c, p.chunk_residual(q), group, cached, cached_nb);
    const int ng = group_size(p, q, q_end, scratch.dims.data() + (q - q_begin), m, group);
    if (!same) {
      look_up_pair_slots(group, look_up, cached, slots);
      cached_nb = group.num_blocks;
    }
    add_group(ng, m, group, slots, res, jac, partials, gradient_offsets, blocks);
    res += static_cast<std::int64_t>(m) * ng;
    jac += static_cast<std::int64_t>(m) * group.width * ng;
    q += ng;
  }
  flush_chunk(c, blocks);
}

inline void NormalEquations::zero_chunk_sums(int c, double* blocks) {
  const Program& p = *program_;
  const int base = p.chunk_var_base(c);
  const int nvc = p.chunk_num_vars(c);
  // The gradient partials (first in the chunk's range of partials_; its shared blocks' partials
  // are overwritten by the flush) and the slot blocks.
  if (nvc > 0) {
    const std::int64_t last = chunk_gradient_partial_[static_cast<std::size_t>(base + nvc - 1)];
    std::fill(partials_.data() + chunk_partial_ptr_[static_cast<std::size_t>(c)],
              partials_.data() + last + p.var_tangent_size(p.chunk_var(c, nvc - 1)), 0.0);
  }
  std::fill(blocks, blocks + chunk_blocks_size_[static_cast<std::size_t>(c)], 0.0);
}

inline void NormalEquations::fill_slot_table(int c, std::int32_t* table) const {
  // Only the slots are written: no other pair is ever looked up.
  const int base = program_->chunk_var_base(c);
  const int nvc = program_->chunk_num_vars(c);
  for (int l = 0; l < nvc; ++l) {
    for (std::int64_t s = row_slot_ptr_[static_cast<std::size_t>(base + l)]; s < row_slot_ptr_[static_cast<std::size_t>(base + l) + 1]; ++s) {
      table[l * nvc + slot_local_column_[static_cast<std::size_t>(s)]] = static_cast<std::int32_t>(slot_block_[static_cast<std::size_t>(s)]);
    }
  }
}

inline void NormalEquations::flush_chunk(int c, const double* blocks) {
  // An owned block goes straight into H (store_block), a shared one to its partial.
  const Program& p = *program_;
  const int base = p.chunk_var_base(c);
  for (int l = 0; l < p.chunk_num_vars(c); ++l) {
    const int i = p.chunk_var(c, l);
    const int ti = p.var_tangent_size(i);
    for (std::int64_t s = row_slot_ptr_[static_cast<std::size_t>(base + l)]; s < row_slot_ptr_[static_cast<std::size_t>(base + l) + 1]; ++s) {
      const auto us = static_cast<std::size_t>(s);
      const int j = p.chunk_var(c, slot_local_column_[us]);
      const int tj = p.var_tangent_size(j);
      const double* block = blocks + slot_block_[us];
      const std::int64_t target = slot_target_[us];
      if (target >= 0) {
        std::copy(block, block + static_cast<std::int64_t>(ti) * tj, partials_.data() + target);
        continue;
      }
      store_block(i, j, entry_row_prefix_[static_cast<std::size_t>(-target - 1)], block);
    }
  }
}

void NormalEquations::store_block(int i, int j, int prefix, const double* block) {
  const Program& p = *program_;
  const int ti = p.var_tangent_size(i);
  const int oj = p.var_tangent_offset(j);
  for (int a = 0; a < p.var_tangent_size(j); ++a) {
    double* column = matrix_.values.data() + matrix_.col_ptr[static_cast<std::size_t>(oj + a)] + prefix;
    const int len = (i == j) ? a + 1 : ti;
    for (int b = 0; b < len; ++b) column[b] = 0.0 + block[a * ti + b];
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
    if (pb == pe) continue;  // owned: written by its chunk in accumulate_chunk()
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
    store_block(i, j, prefix, acc);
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

std::string NormalEquations::describe_overflow() const {
  for (int c = 0; c < matrix_.n; ++c) {
    const double g = gradient_[static_cast<std::size_t>(c)];
    const double h = diagonal_[static_cast<std::size_t>(c)];
    if (!std::isfinite(g) || !std::isfinite(h)) {
      return "the normal equations overflow (gradient " + format_double(g) + ", diagonal of H " + format_double(h) +
             " at " + program_->describe_tangent_column(c) + ") although every residual and Jacobian is finite";
    }
  }
  return {};
}

std::int64_t NormalEquations::storage_bytes() const {
  return capacity_bytes(matrix_.col_ptr) + capacity_bytes(matrix_.row_index) + capacity_bytes(matrix_.values) +
         capacity_bytes(column_entry_ptr_) + capacity_bytes(entry_row_block_) + capacity_bytes(entry_row_prefix_) +
         capacity_bytes(row_slot_ptr_) + capacity_bytes(slot_local_column_) + capacity_bytes(slot_block_) + capacity_bytes(slot_target_) +
         capacity_bytes(chunk_blocks_size_) +
         capacity_bytes(chunk_gradient_partial_) + capacity_bytes(chunk_partial_ptr_) + capacity_bytes(partials_) +
         capacity_bytes(entry_partial_ptr_) + capacity_bytes(entry_partials_) + capacity_bytes(gradient_partial_ptr_) +
         capacity_bytes(gradient_partials_) + capacity_bytes(gradient_) + capacity_bytes(diagonal_);
}

}  // namespace ctopt::detail
