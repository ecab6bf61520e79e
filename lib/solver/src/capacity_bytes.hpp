// Internal: the bytes a vector holds (its capacity), for the storage reports of the Problem and of
// the solver's structures (Problem::storage_bytes, Program / NormalEquations::storage_bytes).
#pragma once

#include <cstdint>
#include <vector>

namespace ctopt::detail {

/// Bytes held by a vector (its capacity).
template <class T>
std::int64_t capacity_bytes(const std::vector<T>& v) {
  return static_cast<std::int64_t>(v.capacity() * sizeof(T));
}

}  // namespace ctopt::detail
