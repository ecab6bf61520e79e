// Internal: the block-sparse normal equations H = Σ J̃ᵀ J̃, g = Σ J̃ᵀ r̃ of a Program, assembled
// in a stream from the evaluation, with nothing stored per residual block.
//
// Built once per solve:
//  * the block pattern of H (pairs of variable blocks i ≤ j sharing a residual) and its
//    upper-triangular CSC arrays (SymmetricCscMatrix, rows sorted, diagonal last);
//  * for every evaluation chunk of the Program (fixed runs of residual blocks, see program.hpp)
//    its "slots": the distinct pairs (i, j), i ≤ j, of the chunk's variable blocks that one of its
//    residual blocks touches together, and a partial gradient (t doubles) per variable block of
//    the chunk;
//  * which stored blocks of H are OWNED — touched by the slots of one chunk only, which for the
//    banded problems of continuous-time estimation is all but the blocks near chunk boundaries —
//    and which are SHARED by several chunks; a shared block keeps, per chunk touching it, a
//    persistent partial block (t_i × t_j doubles), and the list of those partials in chunk order.
// Program::evaluate calls accumulate_chunk() for each chunk right after evaluating it, on the
// same thread, while its Jacobians are in that thread's scratch: the chunk's slot blocks are set
// in a per-thread buffer to Σ over its residual blocks of J̃_riᵀ J̃_rj (and its gradient partials
// to Σ J̃_riᵀ r̃_r), taken per GROUP — a run of consecutive residual blocks (in the chunk's
// evaluation order) of the same dimension on the same variable blocks, whose products are summed
// over all the group's rows in registers before being added to the block once (band order makes
// the readings of one segment such a run). Then the chunk writes each owned block straight into
// H's values and copies each shared one to its partial. reduce() sets every shared block of H and
// every entry of g to the sum of its partials in chunk order, in parallel over block columns. No
// value is written by two threads and no sum's order depends on the thread count, so the bits are
// the same for any number of threads. No allocation in accumulate_chunk() or reduce().
//
// So a pass with Jacobians CHANGES H (its owned blocks) before reduce(): after such a pass whose
// candidate is not accepted, H is stale (g and diag(H) are not: they change only in reduce()), and
// the minimizer evaluates the accepted point again to restore it, bit for bit, before H is used
// (minimizer.hpp). What this buys: H is held once. Per-chunk partials of every block, reduced
// after an accepted pass, would be a second copy of H's values (the partials of a band are one
// block per stored block of H); only the shared blocks near chunk boundaries have partials.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ctopt/solver/linear_solver.hpp"
#include "program.hpp"
#include "thread_pool.hpp"

namespace ctopt::detail {

class NormalEquations {
 public:
  explicit NormalEquations(const Program& program);

  /// Sets chunk c's owned blocks of H and its partials from the residuals and Jacobians
  /// Program::evaluate left in scratch (thread-safe for distinct chunks; called by
  /// Program::evaluate; scratch.chunk_blocks must hold scratch_block_size() doubles).
  void accumulate_chunk(int c, ChunkScratch& scratch);
  /// Completes the matrix values (undamped: the shared blocks), the gradient g = J̃ᵀ r̃ and diag(H)
  /// from the last evaluation with Jacobians. After a pass with Jacobians that is not reduced, H is
  /// stale (see the header comment).
  void reduce(ThreadPool& pool);
  /// Doubles of per-thread buffer accumulate_chunk needs (ChunkScratch::chunk_blocks): the largest
  /// chunk's slot blocks.
  std::int64_t scratch_block_size() const { return max_chunk_blocks_; }
  /// Number of stored blocks of H shared by several chunks (the others are owned by one).
  std::int64_t num_shared_blocks() const { return num_shared_blocks_; }

  SymmetricCscMatrix& matrix() { return matrix_; }
  const SymmetricCscMatrix& matrix() const { return matrix_; }
  const std::vector<double>& gradient() const { return gradient_; }
  /// Undamped diagonal of H (after reduce()).
  const std::vector<double>& diagonal() const { return diagonal_; }
  /// Writes diag(H) + λ·D into the matrix (D given per column).
  void set_damped_diagonal(const std::vector<double>& damping);
  /// "" if g and diag(H) are finite (after reduce()), else the first non-finite entry and its
  /// column (finite residuals and Jacobians can still overflow in J̃ᵀJ̃ or J̃ᵀr̃).
  std::string describe_overflow() const;
  /// Index in matrix().values of the diagonal entry of column c.
  std::int64_t diagonal_position(int c) const { return matrix_.col_ptr[static_cast<std::size_t>(c) + 1] - 1; }

  /// Bytes held: H's arrays, g, the slots, the partials and the reduction lists.
  std::int64_t storage_bytes() const;

 private:
  // The phases of the constructor, in order.
  /// 1. The slots of every chunk: its distinct pairs (local i ≤ local j) of variable blocks shared
  ///    by a residual block (Program::chunk_pairs), sorted, so every chunk variable's row of slots
  ///    is sorted by column (row_slot_ptr_, slot_local_column_).
  void lay_out_slots();
  /// 2. The block pattern of H from the slots: for each block column j its row blocks i ≤ j, sorted.
  std::vector<std::vector<int>> block_pattern() const;
  /// 3. The stored blocks of H (column_entry_ptr_, entry_row_block_, entry_row_prefix_) and the
  ///    scalar CSC column pointers of its upper triangle; throws if H would have 2³¹ or more entries.
  void lay_out_columns(const std::vector<std::vector<int>>& rows);
  /// 4. The CSC row indices (and zero values) of the upper triangle.
  void fill_row_indices();
  /// 5. The stored block of H of every slot, and how many chunks touch each stored block
  ///    (num_shared_blocks_: those touched by more than one).
  void find_slot_entries(std::vector<int>& slot_entry, std::vector<int>& chunks_of_entry);
  /// 6. Where each slot's block goes: per chunk its slot blocks in the thread's buffer (in slot
  ///    order); in partials_ its variables' gradient partials, then the partials of its shared blocks.
  void assign_slot_targets(const std::vector<int>& slot_entry, const std::vector<int>& chunks_of_entry);
  /// 7. The reduction lists: the partials of every shared block and of every variable's gradient,
  ///    in chunk order (an owned block has none).
  void build_reduction_lists(const std::vector<int>& slot_entry);

  // The parts of accumulate_chunk (inline: defined and used in normal_equations.cc only, where the
  // compiler folds them into accumulate_chunk as they were written there).
  /// Zeroes chunk c's gradient partials and its slot blocks (`blocks`, the thread's buffer).
  inline void zero_chunk_sums(int c, double* blocks);
  /// table[local i · nvc + local j]: the slot block of each slot of chunk c.
  inline void fill_slot_table(int c, std::int32_t* table) const;
  /// Writes chunk c's owned slot blocks into H and copies its shared ones to their partials.
  inline void flush_chunk(int c, const double* blocks);
  /// Offset in the chunk's slot-block buffer of the slot (local_i, local_j) of chunk c
  /// (local_i ≤ local_j).
  std::int64_t slot_offset(int c, int local_i, int local_j) const;
  void reduce_column(int j);
  /// Writes the column-major t_i × t_j block into the stored block (i, j) of H whose rows start at
  /// `prefix` in its columns (the upper triangle only for i = j). "0.0 +": a sum over one partial
  /// keeps the bits the reduction gave it (−0 becomes +0; a sum is never −0).
  void store_block(int i, int j, int prefix, const double* block);
  /// Blocks up to this many entries (ti · tj) are summed on the stack in reduce().
  static constexpr int kMaxLocalBlock = 1024;

  const Program* program_;
  SymmetricCscMatrix matrix_;
  std::vector<int> column_entry_ptr_;   // per variable block column j: its entries
  std::vector<int> entry_row_block_;    // row variable block of entry e
  std::vector<int> entry_row_prefix_;   // row position of that block within the column
  // Slots: per chunk variable (flat over all chunks, Program::chunk_var_base) the range of its row
  // of slots; per slot the local column, the block's offset in the chunk's slot-block buffer and
  // where it goes: ≥ 0 its partial's offset in partials_ (a shared block), < 0 −(e + 1) for the
  // owned stored block e of H.
  std::vector<std::int64_t> row_slot_ptr_;
  std::vector<int> slot_local_column_;
  std::vector<std::int64_t> slot_block_;
  std::vector<std::int64_t> slot_target_;
  std::vector<std::int64_t> chunk_blocks_size_;       // per chunk: doubles of its slot blocks
  std::vector<std::int64_t> chunk_gradient_partial_;  // per chunk variable
  std::vector<std::int64_t> chunk_partial_ptr_;       // per chunk + 1: its range of partials_
  std::vector<double> partials_;                      // gradient partials, partials of shared blocks
  std::int64_t max_chunk_blocks_ = 1;
  std::int64_t num_shared_blocks_ = 0;
  // Reduction lists, in chunk order (empty for an owned block).
  std::vector<std::int64_t> entry_partial_ptr_;       // per entry + 1
  std::vector<std::int64_t> entry_partials_;
  std::vector<std::int64_t> gradient_partial_ptr_;    // per variable block + 1
  std::vector<std::int64_t> gradient_partials_;
  std::vector<double> gradient_;
  std::vector<double> diagonal_;
  int num_column_chunks_ = 1;
  int columns_per_chunk_ = 1;
};

}  // namespace ctopt::detail
