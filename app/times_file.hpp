// app/times_file.hpp — the times file of `ctopt eval`: one time per line.
//
// Format (also in `ctopt eval --help`): one time per line as a decimal or exponent number
// (12, -0.5, 1.5e3; no leading '+', no hexadecimal; "nan" and "inf" are rejected); leading and
// trailing spaces, tabs and a trailing '\r' are ignored, blank lines are skipped, and '#' starts a
// comment that runs to the end of the line. The times keep their file order and their line numbers,
// so that a later error (a time outside the spline's range) can name the line.
//
// Every error throws ctopt::ParseError "<source>:<line>: <what is wrong, what was expected>"; no
// other exception type leaves parse_times (tests/fuzz/times_fuzz.cc checks this).
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace ctopt::app {

/// One time of a times file and the line it came from (1-based).
struct TimeEntry {
  double t;  ///< the time, in the spline's time unit
  int line;  ///< the line of the file it was read from, 1-based
};

/// Parses the text of a times file; `source` (a file name) prefixes every error message.
std::vector<TimeEntry> parse_times(std::string_view text, const std::string& source);

/// Reads and parses the times file at `path` (errors name the path and the line).
std::vector<TimeEntry> read_times(const std::string& path);

}  // namespace ctopt::app
