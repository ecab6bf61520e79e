// CSV input and output of the IMU module (ctopt/imu/csv.hpp).
#include "ctopt/imu/csv.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <istream>
#include <limits>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "ctopt/core/error.hpp"
#include "ctopt/core/format.hpp"

namespace ctopt::imu {

namespace {

constexpr std::size_t kColumns = 10;
constexpr std::array<const char*, kColumns> kColumnNames = {"t",  "gx", "gy", "gz", "ax",
                                                            "ay", "az", "mx", "my", "mz"};

std::string_view trim(std::string_view s) {
  const auto space = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
  while (!s.empty() && space(s.front())) s.remove_prefix(1);
  while (!s.empty() && space(s.back())) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split_fields(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    fields.push_back(trim(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
    if (comma == std::string_view::npos) return fields;
    start = comma + 1;
  }
}

/// The text quoted for a message, shortened if long.
std::string quoted(std::string_view s) {
  constexpr std::size_t kMax = 60;
  std::string out(1, '\'');
  out.append(s.substr(0, kMax));
  if (s.size() > kMax) out.append("...");
  out.push_back('\'');
  return out;
}

enum class NumberStatus { kOk, kEmpty, kNotANumber, kNotFinite };

NumberStatus parse_number(std::string_view text, double& value) {
  if (text.empty()) return NumberStatus::kEmpty;
  if (text.front() == '+') {  // from_chars takes no '+'; accept one, not "+-1" or "++1"
    text.remove_prefix(1);
    if (text.empty() || text.front() == '+' || text.front() == '-') return NumberStatus::kNotANumber;
  }
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value, std::chars_format::general);
  if (ptr != end) return NumberStatus::kNotANumber;
  if (ec == std::errc::result_out_of_range) return NumberStatus::kNotFinite;  // e.g. 1e999
  if (ec != std::errc()) return NumberStatus::kNotANumber;
  return std::isfinite(value) ? NumberStatus::kOk : NumberStatus::kNotFinite;
}

std::string g17(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", x);
  return buffer;
}

/// Appends `part` to `to`, after `separator` unless `to` is empty (built with append: GCC 12 has a
/// -Wrestrict false positive on "x" + std::string).
void join(std::string& to, std::string_view separator, std::string_view part) {
  if (!to.empty()) to.append(separator);
  to.append(part);
}

/// Strips a trailing '\r' (CRLF files) in place.
void strip_cr(std::string& line) {
  if (!line.empty() && line.back() == '\r') line.pop_back();
}

}  // namespace

ImuRecording read_imu_csv(std::istream& in, const std::string& source_name, BadDataPolicy bad_samples) {
  // kSkip: non-finite numbers and repeated times are bad readings, left to the estimators' screening.
  const bool keep_bad = bad_samples == BadDataPolicy::kSkip;
  const std::string expected_rows =
      keep_bad ? std::string("rows of ") + std::to_string(kColumns) + " numbers " + kImuCsvHeader +
                     " (s, rad/s, m/s^2, any unit) with non-decreasing t"
               : std::string("rows of ") + std::to_string(kColumns) + " finite numbers " + kImuCsvHeader +
                     " (s, rad/s, m/s^2, any unit) with strictly increasing t";
  std::string line;
  std::size_t line_number = 0;
  // The header: the first non-blank line.
  bool have_header = false;
  while (std::getline(in, line)) {
    ++line_number;
    strip_cr(line);
    if (line_number == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);  // UTF-8 byte-order mark
    if (trim(line).empty()) continue;
    have_header = true;
    break;
  }
  if (!have_header)
    throw ParseError(source_name + ": empty input, expected the header row " + kImuCsvHeader +
                     " and at least two sample rows");
  {
    std::string normalized;
    for (const std::string_view f : split_fields(line)) join(normalized, ",", f);
    if (normalized != kImuCsvHeader)
      throw ParseError(source_name + ": line " + std::to_string(line_number) + ": header " + quoted(trim(line)) +
                       " found, expected the header row " + kImuCsvHeader +
                       " (time s, gyro rad/s, accelerometer m/s^2, magnetometer any unit)");
  }

  ImuRecording rec;
  std::vector<std::string> bad;  // one entry per bad line (the first kMaxReportedLines are kept)
  std::size_t bad_count = 0;
  std::optional<double> previous_t;
  std::size_t previous_t_line = 0;
  std::size_t rows = 0;
  while (std::getline(in, line)) {
    ++line_number;
    strip_cr(line);
    if (trim(line).empty()) continue;
    ++rows;
    const std::vector<std::string_view> fields = split_fields(line);
    std::string problem;
    if (fields.size() != kColumns) {
      problem = std::to_string(fields.size()) + (fields.size() == 1 ? " column" : " columns") + " " +
                quoted(trim(line)) + ", expected " + std::to_string(kColumns) + " (" + kImuCsvHeader + ")";
    } else {
      std::array<double, kColumns> v{};
      bool t_ok = false;
      for (std::size_t c = 0; c < kColumns; ++c) {
        const NumberStatus status = parse_number(fields[c], v[c]);
        std::string what;
        switch (status) {
          case NumberStatus::kOk:
            if (c == 0) t_ok = true;
            continue;
          case NumberStatus::kEmpty:
            what = std::string("column ") + kColumnNames[c] + " is empty, expected a finite number";
            break;
          case NumberStatus::kNotANumber:
            what = std::string("column ") + kColumnNames[c] + " " + quoted(fields[c]) +
                   " is not a number, expected a finite decimal number";
            break;
          case NumberStatus::kNotFinite:
            if (keep_bad) {  // "nan", "inf", "1e999": a bad reading (ctopt/imu/screening.hpp)
              if (std::isfinite(v[c])) v[c] = std::numeric_limits<double>::quiet_NaN();  // out of range
              continue;
            }
            what = std::string("column ") + kColumnNames[c] + " " + quoted(fields[c]) +
                   " is not finite, expected a finite number";
            break;
        }
        join(problem, "; ", what);
      }
      if (t_ok) {
        if (keep_bad && previous_t && v[0] < *previous_t)
          join(problem, "; ",
               "time t = " + format_double(v[0]) + " s is before t = " + format_double(*previous_t) + " s of line " +
                   std::to_string(previous_t_line) + ", expected non-decreasing times");
        if (!keep_bad && previous_t && !(v[0] > *previous_t))
          join(problem, "; ",
               "time t = " + format_double(v[0]) + " s is not after t = " + format_double(*previous_t) +
                   " s of line " + std::to_string(previous_t_line) + ", expected strictly increasing times");
        previous_t = v[0];
        previous_t_line = line_number;
      }
      if (problem.empty()) {
        ImuSample s;
        s.t = v[0];
        s.gyro = Eigen::Vector3d(v[1], v[2], v[3]);
        s.accel = Eigen::Vector3d(v[4], v[5], v[6]);
        s.mag = Eigen::Vector3d(v[7], v[8], v[9]);
        rec.samples.push_back(s);
      }
    }
    if (!problem.empty()) {
      ++bad_count;
      if (bad.size() < kMaxReportedLines) bad.push_back("line " + std::to_string(line_number) + ": " + problem);
    }
  }
  if (in.bad()) throw ParseError(source_name + ": read error after line " + std::to_string(line_number));
  if (bad_count > 0) {
    std::string message = source_name + ": " + std::to_string(bad_count) + " bad " +
                          (bad_count == 1 ? "line" : "lines") + " of " + std::to_string(rows) +
                          " rows, expected " + expected_rows + ":";
    for (const std::string& b : bad) message += "\n  " + b;
    if (bad_count > bad.size())
      message += "\n  ... and " + std::to_string(bad_count - bad.size()) + " more bad " +
                 (bad_count - bad.size() == 1 ? "line" : "lines");
    throw ParseError(message);
  }
  if (rec.samples.empty())
    throw ParseError(source_name + ": header only, no sample rows, expected at least two " + expected_rows);
  if (rec.samples.size() < 2)
    throw ParseError(source_name + ": 1 sample (line " + std::to_string(previous_t_line) +
                     "), expected at least two samples");
  return rec;
}

ImuRecording read_imu_csv_file(const std::string& path, BadDataPolicy bad_samples) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ParseError("cannot open the IMU recording '" + path + "' for reading");
  return read_imu_csv(in, path, bad_samples);
}

void write_imu_csv(std::ostream& out, const ImuRecording& recording) {
  out << kImuCsvHeader << "\n";
  for (const ImuSample& s : recording.samples) {
    out << g17(s.t);
    for (const Eigen::Vector3d* v : {&s.gyro, &s.accel, &s.mag})
      for (int i = 0; i < 3; ++i) out << "," << g17((*v)(i));
    out << "\n";
  }
}

void write_orientation_csv(std::ostream& out, const ImuRecording& rec, const std::vector<S3>& attitude) {
  if (attitude.size() != rec.size())
    throw InvalidArgument("write_orientation_csv: " + std::to_string(attitude.size()) + " attitudes for " +
                          std::to_string(rec.size()) + " samples, expected one attitude per sample");
  out << kOrientationCsvHeader << "\n";
  for (std::size_t k = 0; k < rec.size(); ++k) {
    const S3::Ambient& q = attitude[k].coeffs();
    out << g17(rec.samples[k].t) << "," << g17(q(0)) << "," << g17(q(1)) << "," << g17(q(2)) << "," << g17(q(3))
        << "\n";
  }
}

}  // namespace ctopt::imu
