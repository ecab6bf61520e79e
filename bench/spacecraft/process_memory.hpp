// bench/spacecraft/process_memory.hpp — the memory figures of this process that the spacecraft
// benchmarks report: resident set size (VmRSS), its peak (VmHWM) and the bytes the C heap has
// handed out (glibc's mallinfo2, allocated minus freed).
//
//     reset_peak_rss();                        // VmHWM := current VmRSS (where the kernel allows it)
//     ... work ...
//     const MemorySnapshot m = memory_snapshot();
//     state.counters["peak_rss_MB"] = m.peak_rss_bytes / 1e6;
//
// RSS counts pages the process touched and still holds: memory freed to malloc but not returned
// to the kernel stays in it, so the peak of one configuration is only clean in a process that ran
// nothing bigger before (bench/run starts one process per scaling size). heap_bytes is exact at the
// moment it is read and is what the per-phase deltas (after simulation, after the problem build,
// after the first evaluation) use. Linux only; on another system, or if /proc cannot be read, the
// RSS figures are 0 (benchmarks report them, nothing asserts on them). Units: bytes.
#pragma once

#include <cstdint>

namespace ctopt::bench {

/// One reading of the process's memory figures (bytes; 0 = not available).
struct MemorySnapshot {
  std::int64_t rss_bytes = 0;       ///< VmRSS: resident now
  std::int64_t peak_rss_bytes = 0;  ///< VmHWM: peak resident since start (or the last reset)
  std::int64_t heap_bytes = 0;      ///< bytes allocated by malloc/new and not yet freed
};

/// Reads /proc/self/status (VmRSS, VmHWM) and mallinfo2().
MemorySnapshot memory_snapshot();

/// Resets the kernel's peak-RSS mark to the current RSS (writes "5" to /proc/self/clear_refs);
/// returns false where that is not possible (then VmHWM keeps the peak since process start).
bool reset_peak_rss();

}  // namespace ctopt::bench
