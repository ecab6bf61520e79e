// app/times_file.cc — see times_file.hpp.
#include "times_file.hpp"

#include <charconv>
#include <cmath>
#include <system_error>

#include "ctopt/core/error.hpp"
#include "ctopt/core/json.hpp"

namespace ctopt::app {

std::vector<TimeEntry> parse_times(std::string_view text, const std::string& source) {
  std::vector<TimeEntry> times;
  int line = 0;
  while (!text.empty()) {
    ++line;
    const std::size_t eol = text.find('\n');
    std::string_view s = text.substr(0, eol);
    text = eol == std::string_view::npos ? std::string_view() : text.substr(eol + 1);
    if (const std::size_t hash = s.find('#'); hash != std::string_view::npos) s = s.substr(0, hash);
    const auto is_space = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
    while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
    while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
    if (s.empty()) continue;
    double t = 0.0;
    const auto r = std::from_chars(s.data(), s.data() + s.size(), t);
    const std::string where = source + ":" + std::to_string(line) + ": ";
    if (r.ec == std::errc::result_out_of_range)
      throw ParseError(where + "time '" + std::string(s) + "' is out of the range of double");
    if (r.ec != std::errc() || r.ptr != s.data() + s.size())
      throw ParseError(where + "'" + std::string(s) +
                       "' is not a number, expected one time per line (e.g. 12.5 or 1e3)");
    if (!std::isfinite(t))
      throw ParseError(where + "time '" + std::string(s) + "' is not finite, expected a finite number");
    times.push_back({t, line});
  }
  return times;
}

std::vector<TimeEntry> read_times(const std::string& path) { return parse_times(read_text_file(path), path); }

}  // namespace ctopt::app
