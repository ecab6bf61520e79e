// Fuzz target: the times file of `ctopt eval` (app/times_file.hpp). Property: the text either parses
// — and then the times written one per line at full precision parse again to the same values (and the
// line numbers increase) — or parse_times throws ctopt::ParseError whose message starts with
// "<source>:<line>: " for a line of the input. Anything else is a finding.
#include <charconv>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>

#include "ctopt/core/error.hpp"
#include "ctopt/core/format.hpp"
#include "times_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  std::vector<ctopt::app::TimeEntry> times;
  try {
    times = ctopt::app::parse_times(text, "fuzz.txt");
  } catch (const ctopt::ParseError& e) {
    const std::string_view what(e.what());
    if (what.substr(0, 9) != "fuzz.txt:") std::abort();
    int line = 0;
    const auto r = std::from_chars(what.data() + 9, what.data() + what.size(), line);
    if (r.ec != std::errc() || line < 1 || std::strncmp(r.ptr, ": ", 2) != 0) std::abort();
    return 0;
  }
  std::string written;
  int previous_line = 0;
  for (const ctopt::app::TimeEntry& e : times) {
    if (e.line <= previous_line) std::abort();
    previous_line = e.line;
    written += ctopt::format_double(e.t) + "\n";
  }
  const std::vector<ctopt::app::TimeEntry> again = ctopt::app::parse_times(written, "written.txt");  // must not throw
  if (again.size() != times.size()) std::abort();
  for (std::size_t k = 0; k < times.size(); ++k) {
    if (again[k].t != times[k].t || again[k].line != static_cast<int>(k) + 1)
      std::abort();
  }
  return 0;
}
