// Reading one sensor's telemetry CSV (ctopt/spacecraft/readings_file.hpp).
#include "ctopt/spacecraft/readings_file.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <limits>
#include <string>
#include <system_error>

#include "ctopt/core/error.hpp"
#include "ctopt/core/format.hpp"
#include "ctopt/core/json.hpp"

namespace ctopt::spacecraft {

namespace {

/// Readings closer than this are at the same time (as screening.hpp's repeated times).
constexpr double kSameTime = 1e-9;

bool is_space(char c) { return c == ' ' || c == '\t'; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

/// One field of a row: its text (trimmed) and its 1-based character column.
struct Field {
  std::string_view text;
  int column = 1;
};

std::vector<Field> split(std::string_view line) {
  std::vector<Field> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    const std::string_view raw = line.substr(start, comma == std::string_view::npos ? line.size() - start : comma - start);
    std::size_t lead = 0;
    while (lead < raw.size() && is_space(raw[lead])) ++lead;
    fields.push_back({trim(raw), static_cast<int>(start + std::min(lead, raw.size())) + 1});
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return fields;
}

/// What a field holds.
enum class NumberKind { kFinite, kNonFinite, kBad };

/// Reads `text` as a number (std::from_chars, a leading '+' accepted): finite, non-finite ("nan",
/// "inf", a value beyond the double range) or not a number at all.
NumberKind read_number(std::string_view text, double& value) {
  if (!text.empty() && text.front() == '+') {
    text.remove_prefix(1);
    if (!text.empty() && (text.front() == '+' || text.front() == '-')) return NumberKind::kBad;
  }
  if (text.empty()) return NumberKind::kBad;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (end != text.data() + text.size()) return NumberKind::kBad;
  if (ec == std::errc::result_out_of_range) {
    // Beyond the range: ±inf (too large) or a tiny number rounded to zero.
    const bool negative = text.front() == '-';
    const std::size_t e = text.find_first_of("eE");
    const bool tiny = e != std::string_view::npos && e + 1 < text.size() && text[e + 1] == '-';
    if (tiny) {
      value = negative ? -0.0 : 0.0;
      return NumberKind::kFinite;
    }
    value = negative ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity();
    return NumberKind::kNonFinite;
  }
  if (ec != std::errc()) return NumberKind::kBad;
  return std::isfinite(value) ? NumberKind::kFinite : NumberKind::kNonFinite;
}

std::vector<std::string> header_names(ReadingsFileKind kind) {
  std::vector<std::string> names;
  for (const Field& f : split(readings_file_header(kind))) names.emplace_back(f.text);
  return names;
}

/// A row's numbers, or why the row was skipped (non-finite) — errors go to `bad`.
struct Row {
  std::array<double, 7> x{};
  int line = 0;
  bool non_finite = false;
};

/// The parse of one file: rows in file order (only rows without a bad-line error).
struct RawFile {
  std::vector<Row> rows;
  int data_rows = 0;
};

class BadLines {
 public:
  explicit BadLines(const std::string& source) : source_(source) {}
  void add(int line, int column, const std::string& what) {
    ++count_;
    if (listed_.size() < kMaxReportedReadingLines)
      listed_.push_back(source_ + ":" + std::to_string(line) + ":" + std::to_string(column) + ": " + what);
  }
  void throw_if_any(const std::string& file_description) const {
    if (count_ == 0) return;
    std::string message = source_ + ": " + std::to_string(count_) + " bad line" + (count_ == 1 ? "" : "s") +
                          " in the " + file_description + ":";
    for (const std::string& l : listed_) message += "\n  " + l;
    if (count_ > listed_.size())
      message += "\n  ... and " + std::to_string(count_ - listed_.size()) + " more bad lines";
    throw ParseError(message);
  }

 private:
  const std::string& source_;
  std::vector<std::string> listed_;
  std::size_t count_ = 0;
};

std::string file_description(ReadingsFileKind kind) {
  switch (kind) {
    case ReadingsFileKind::kGyro: return "gyro file (" + std::string(readings_file_header(kind)) + ")";
    case ReadingsFileKind::kSun: return "sun-sensor file (" + std::string(readings_file_header(kind)) + ")";
    case ReadingsFileKind::kTam: return "magnetometer file (" + std::string(readings_file_header(kind)) + ")";
  }
  return "";
}

RawFile parse_rows(std::string_view text, ReadingsFileKind kind, const std::string& source, BadDataPolicy policy,
                   BadLines& bad) {
  const std::vector<std::string> names = header_names(kind);
  const std::size_t n = names.size();
  const std::string expected_header = readings_file_header(kind);
  RawFile out;
  bool header_seen = false;
  int line_number = 0;
  std::size_t pos = 0;
  while (pos < text.size()) {
    const std::size_t nl = text.find('\n', pos);
    std::string_view line = text.substr(pos, nl == std::string_view::npos ? text.size() - pos : nl - pos);
    pos = nl == std::string_view::npos ? text.size() : nl + 1;
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (trim(line).empty()) continue;
    const std::vector<Field> fields = split(line);
    if (!header_seen) {
      header_seen = true;
      bool match = fields.size() == n;
      for (std::size_t i = 0; match && i < n; ++i) match = fields[i].text == names[i];
      if (!match)
        throw ParseError(source + ":" + std::to_string(line_number) + ":1: header '" + std::string(trim(line)) +
                         "', expected '" + expected_header + "' (the " + file_description(kind) +
                         " layout of ctopt attitude --dump)");
      continue;
    }
    ++out.data_rows;
    if (fields.size() != n) {
      const int column = fields.size() > n ? fields[n].column : static_cast<int>(line.size()) + 1;
      bad.add(line_number, column,
              std::to_string(fields.size()) + " fields, expected " + std::to_string(n) + " (" + expected_header + ")");
      continue;
    }
    Row row;
    row.line = line_number;
    bool row_bad = false;
    for (std::size_t i = 0; i < n; ++i) {
      const NumberKind k = read_number(fields[i].text, row.x[i]);
      if (k == NumberKind::kBad) {
        bad.add(line_number, fields[i].column,
                "column '" + names[i] + "': '" + std::string(fields[i].text) +
                    "' is not a number, expected a decimal number such as 1.5 or -2e-3");
        row_bad = true;
        break;
      }
      if (k == NumberKind::kNonFinite) {
        if (policy == BadDataPolicy::kReject) {
          bad.add(line_number, fields[i].column,
                  "column '" + names[i] + "': '" + std::string(fields[i].text) +
                      "' is not finite, expected a finite number (--bad-readings reject)");
          row_bad = true;
          break;
        }
        row.non_finite = true;
      }
    }
    if (!row_bad) out.rows.push_back(row);
  }
  if (!header_seen)
    throw ParseError(source + ": empty file, expected the header '" + expected_header + "' and one row per reading");
  if (out.data_rows == 0)
    throw ParseError(source + ": no readings after the header '" + expected_header +
                     "', expected one row per reading");
  return out;
}

void note_skipped(ReadingsFileReport& report, int line) {
  if (report.skipped_lines.size() < ReadingsFileReport::kMaxListed) report.skipped_lines.push_back(line);
}

/// The period (median interval) and the gaps of the kept times.
void describe_times(const std::vector<double>& times, ReadingsFileReport& report) {
  if (times.size() < 2) return;
  std::vector<double> steps;
  steps.reserve(times.size() - 1);
  for (std::size_t k = 1; k < times.size(); ++k) steps.push_back(times[k] - times[k - 1]);
  std::vector<double> sorted = steps;
  const auto mid = sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2);
  std::nth_element(sorted.begin(), mid, sorted.end());
  report.period = *mid;
  for (std::size_t k = 0; k < steps.size(); ++k) {
    if (steps[k] > kGapPeriods * report.period) {
      ++report.gaps;
      if (steps[k] > report.longest_gap) {
        report.longest_gap = steps[k];
        report.longest_gap_start = times[k];
      }
    }
  }
}

/// The rows with their time checks (unsorted: bad line; repeated: skipped); `keep(row)` returns
/// false to skip a row for its vectors (zero length), after counting it.
template <class Keep>
std::vector<const Row*> ordered_rows(const RawFile& raw, BadDataPolicy policy, ReadingsFileReport& report,
                                     BadLines& bad, Keep keep) {
  std::vector<const Row*> kept;
  const Row* previous = nullptr;  // the last row with a finite time (kept or not)
  const Row* last_kept = nullptr;
  for (const Row& row : raw.rows) {
    const double t = row.x[0];
    if (std::isfinite(t)) {
      if (previous != nullptr && t < previous->x[0]) {
        bad.add(row.line, 1,
                "t = " + format_double(t) + " s is before the previous reading's t = " + format_double(previous->x[0]) +
                    " s (line " + std::to_string(previous->line) + "), expected times in increasing order");
        continue;
      }
      previous = &row;
    }
    if (row.non_finite) {
      ++report.non_finite;
      note_skipped(report, row.line);
      continue;
    }
    if (last_kept != nullptr && t - last_kept->x[0] <= kSameTime) {
      if (policy == BadDataPolicy::kReject) {
        bad.add(row.line, 1,
                "t = " + format_double(t) + " s repeats the time of line " + std::to_string(last_kept->line) +
                    ", expected a new time (--bad-readings reject)");
        continue;
      }
      ++report.repeated;
      note_skipped(report, row.line);
      continue;
    }
    if (!keep(row)) continue;
    kept.push_back(&row);
    last_kept = &row;
  }
  return kept;
}

}  // namespace

const char* to_string(ReadingsFileKind kind) {
  switch (kind) {
    case ReadingsFileKind::kGyro: return "gyro";
    case ReadingsFileKind::kSun: return "sun";
    case ReadingsFileKind::kTam: return "tam";
  }
  return "gyro";
}

const char* readings_file_header(ReadingsFileKind kind) {
  switch (kind) {
    case ReadingsFileKind::kGyro: return "t,x,y,z";
    case ReadingsFileKind::kSun: return "t,x,y,z,sx,sy,sz";
    case ReadingsFileKind::kTam: return "t,x,y,z,bx,by,bz";
  }
  return "t,x,y,z";
}

std::vector<std::string> ReadingsFileReport::notes() const {
  std::vector<std::string> out;
  if (skipped() > 0) {
    std::string why;
    const auto add = [&why](int count, const char* what) {
      if (count == 0) return;
      why += (why.empty() ? "" : ", ") + std::to_string(count) + " " + what;
    };
    add(non_finite, "non-finite");
    add(repeated, repeated == 1 ? "repeated time" : "repeated times");
    add(zero_vector, zero_vector == 1 ? "zero-length vector" : "zero-length vectors");
    std::string lines;
    for (const int l : skipped_lines) lines += (lines.empty() ? "" : ", ") + std::to_string(l);
    if (static_cast<std::size_t>(skipped()) > skipped_lines.size()) lines += ", ...";
    out.push_back(source + ": skipped " + std::to_string(skipped()) + " of " + std::to_string(rows) + " rows (" + why +
                  "; line" + (skipped() == 1 ? " " : "s ") + lines + ")");
  }
  if (gaps > 0)
    out.push_back(source + ": " + std::to_string(gaps) + " gap" + (gaps == 1 ? "" : "s") + " longer than " +
                  format_double(kGapPeriods) + " periods (" + format_double(kGapPeriods * period) + " s), the longest " +
                  format_double(longest_gap) + " s from t = " + format_double(longest_gap_start) + " s");
  return out;
}

GyroFile parse_gyro_file(std::string_view text, const std::string& source, BadDataPolicy policy) {
  BadLines bad(source);
  const RawFile raw = parse_rows(text, ReadingsFileKind::kGyro, source, policy, bad);
  GyroFile out;
  out.report.source = source;
  out.report.rows = raw.data_rows;
  const std::vector<const Row*> kept = ordered_rows(raw, policy, out.report, bad, [](const Row&) { return true; });
  bad.throw_if_any(file_description(ReadingsFileKind::kGyro));
  out.readings.reserve(kept.size());
  std::vector<double> times;
  times.reserve(kept.size());
  for (const Row* r : kept) {
    out.readings.push_back({r->x[0], Eigen::Vector3d(r->x[1], r->x[2], r->x[3])});
    times.push_back(r->x[0]);
  }
  if (out.readings.empty())
    throw ParseError(source + ": no usable reading (" + std::to_string(out.report.skipped()) + " of " +
                     std::to_string(out.report.rows) + " rows skipped), expected at least one finite row");
  describe_times(times, out.report);
  return out;
}

BearingFile parse_bearing_file(std::string_view text, ReadingsFileKind kind, const std::string& source,
                               BadDataPolicy policy) {
  if (kind == ReadingsFileKind::kGyro)
    throw InvalidArgument("parse_bearing_file: kind gyro, expected sun or tam (use parse_gyro_file)");
  BadLines bad(source);
  const RawFile raw = parse_rows(text, kind, source, policy, bad);
  BearingFile out;
  out.report.source = source;
  out.report.rows = raw.data_rows;
  const std::vector<std::string> names = header_names(kind);
  const std::vector<const Row*> kept = ordered_rows(raw, policy, out.report, bad, [&](const Row& r) {
    const bool measured_zero = r.x[1] == 0.0 && r.x[2] == 0.0 && r.x[3] == 0.0;
    const bool reference_zero = r.x[4] == 0.0 && r.x[5] == 0.0 && r.x[6] == 0.0;
    if (!measured_zero && !reference_zero) return true;
    if (policy == BadDataPolicy::kReject) {
      bad.add(r.line, 1,
              std::string(measured_zero ? "the measured vector (x,y,z)" : "the reference vector (" + names[4] + "," +
                                                                              names[5] + "," + names[6] + ")") +
                  " has length 0, expected a direction (--bad-readings reject)");
      return false;
    }
    ++out.report.zero_vector;
    note_skipped(out.report, r.line);
    return false;
  });
  bad.throw_if_any(file_description(kind));
  out.readings.reserve(kept.size());
  std::vector<double> times;
  times.reserve(kept.size());
  for (const Row* r : kept) {
    out.readings.push_back(
        {r->x[0], Eigen::Vector3d(r->x[1], r->x[2], r->x[3]), Eigen::Vector3d(r->x[4], r->x[5], r->x[6])});
    times.push_back(r->x[0]);
  }
  if (out.readings.empty())
    throw ParseError(source + ": no usable reading (" + std::to_string(out.report.skipped()) + " of " +
                     std::to_string(out.report.rows) + " rows skipped), expected at least one finite row");
  describe_times(times, out.report);
  return out;
}

GyroFile read_gyro_file(const std::string& path, BadDataPolicy policy) {
  return parse_gyro_file(read_text_file(path), path, policy);
}

BearingFile read_bearing_file(const std::string& path, ReadingsFileKind kind, BadDataPolicy policy) {
  return parse_bearing_file(read_text_file(path), kind, path, policy);
}

}  // namespace ctopt::spacecraft
