/// \file
/// ctopt/solver/residual_block_name.hpp — the name a residual block has in failure messages, given
/// as a string or made only when a message needs it.
///
///     problem.add_residual_block(f, ids, S, nullptr, "sun reading at t = 17 s");       // a string
///
///     // One namer for all the readings of a sensor; each block keeps 8 bytes (its key), and the
///     // text is formatted only if a message names the block:
///     struct ReadingNamer final : ResidualBlockNamer {
///       std::string name(std::int64_t key) const override {
///         return "sun reading at t = " + format_double(ResidualBlockName::key_as_double(key)) + " s";
///       }
///     };
///     const auto namer = std::make_shared<const ReadingNamer>();
///     problem.add_residual_block(f, ids, S, nullptr, ResidualBlockName::at_time(namer, t));
///
/// (ReadingTimeNamer below is that namer for any prefix and suffix.)
///
/// A problem of millions of readings holds millions of names; stored as strings they cost their
/// formatting at build time and about 60 bytes each (Problem::add_residual_block). A lazy name is a
/// shared namer and a 64-bit key per block (an index, or a time through key_of), and the Problem
/// stores a namer once for a run of consecutive blocks that use it.
#pragma once

#include <bit>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>

#include "ctopt/core/format.hpp"

namespace ctopt {

/// Makes the names of residual blocks from their keys, when a message needs them. name() must be
/// thread-safe (const) and deterministic; it is called only on the error paths.
class ResidualBlockNamer {
 public:
  virtual ~ResidualBlockNamer() = default;
  /// The name of the block added with `key`.
  virtual std::string name(std::int64_t key) const = 0;
};

/// Names "<prefix><t><suffix>", t = ResidualBlockName::key_as_double(key) printed by
/// ctopt::format_double: with the prefix "sun reading at t = " and the suffix " s", the block keyed
/// by key_of(17.5) is "sun reading at t = 17.5 s". One per kind of reading.
class ReadingTimeNamer final : public ResidualBlockNamer {
 public:
  /// The text around the time.
  ReadingTimeNamer(std::string prefix, std::string suffix) : prefix_(std::move(prefix)), suffix_(std::move(suffix)) {}
  /// prefix + the time of `key` + suffix.
  std::string name(std::int64_t key) const override;

 private:
  std::string prefix_, suffix_;
};

/// The name of a residual block: none, a string, or a namer and its key (see the header comment).
class ResidualBlockName {
 public:
  /// No name.
  ResidualBlockName() = default;
  /// The name `name` (empty = no name).
  ResidualBlockName(std::string name) : text_(std::move(name)) {}  // NOLINT: implicit by design
  /// The name `name` (null or empty = no name).
  ResidualBlockName(const char* name) : text_(name ? name : "") {}  // NOLINT: implicit by design
  /// The name namer->name(key), made when needed (a null namer = no name).
  static ResidualBlockName lazy(std::shared_ptr<const ResidualBlockNamer> namer, std::int64_t key) {
    ResidualBlockName n;
    n.namer_ = std::move(namer);
    n.key_ = key;
    return n;
  }
  /// A double as a key (its bits): a reading's time, say, given back by key_as_double.
  static std::int64_t key_of(double value) { return std::bit_cast<std::int64_t>(value); }
  /// The double whose bits key_of gave.
  static double key_as_double(std::int64_t key) { return std::bit_cast<double>(key); }
  /// ResidualBlockName::lazy(namer, key_of(t)): the block of a reading at time t.
  static ResidualBlockName at_time(std::shared_ptr<const ResidualBlockNamer> namer, double t) {
    return lazy(std::move(namer), key_of(t));
  }

  /// The string form, or "" for a lazy or no name.
  const std::string& text() const { return text_; }
  /// The namer of a lazy name, or nullptr.
  const std::shared_ptr<const ResidualBlockNamer>& namer() const { return namer_; }
  /// The key of a lazy name.
  std::int64_t key() const { return key_; }
  /// The name as text ("" for none); formats a lazy one.
  std::string str() const { return namer_ ? namer_->name(key_) : text_; }

 private:
  std::string text_;
  std::shared_ptr<const ResidualBlockNamer> namer_;
  std::int64_t key_ = 0;
};

}  // namespace ctopt
