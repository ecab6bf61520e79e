// Reads the memory figures of bench/spacecraft/process_memory.hpp.
#include "process_memory.hpp"

#include <fstream>
#include <sstream>
#include <string>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace ctopt::bench {

namespace {

/// The value of a "Name:   1234 kB" line of /proc/self/status in bytes, 0 if absent.
std::int64_t status_kilobytes(const std::string& status, const std::string& key) {
  const std::size_t pos = status.find("\n" + key + ":");
  if (pos == std::string::npos) return 0;
  std::istringstream line(status.substr(pos + key.size() + 2));
  std::int64_t kb = 0;
  line >> kb;
  return kb * 1024;
}

}  // namespace

MemorySnapshot memory_snapshot() {
  MemorySnapshot m;
  std::ifstream file("/proc/self/status");
  if (file) {
    std::ostringstream text;
    text << "\n" << file.rdbuf();
    m.rss_bytes = status_kilobytes(text.str(), "VmRSS");
    m.peak_rss_bytes = status_kilobytes(text.str(), "VmHWM");
  }
#if defined(__GLIBC__)
  const struct mallinfo2 info = mallinfo2();
  m.heap_bytes = static_cast<std::int64_t>(info.uordblks + info.hblkhd);
#endif
  return m;
}

bool reset_peak_rss() {
  std::ofstream file("/proc/self/clear_refs");
  if (!file) return false;
  file << "5\n";
  file.flush();
  return static_cast<bool>(file);
}

}  // namespace ctopt::bench
