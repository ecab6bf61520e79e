// `ctopt eval`: evaluates a spline file at the times of a text file and prints CSV.
#include <cmath>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "cli_support.hpp"
#include "command.hpp"
#include "times_file.hpp"
#include "ctopt/core/error.hpp"
#include "ctopt/core/format.hpp"
#include "ctopt/core/json.hpp"
#include "ctopt/lie/rn.hpp"
#include "ctopt/lie/s3.hpp"
#include "ctopt/lie/se3.hpp"
#include "ctopt/lie/so3.hpp"
#include "ctopt/spline/spline_file.hpp"

namespace ctopt::app {

namespace {

constexpr const char* kEvalUsage = "ctopt eval --spline FILE --times FILE [--what LIST]";

constexpr const char* kEvalDescription =
    R"(Evaluates the spline stored in a spline file at every time listed in a times file and
prints CSV on standard output: a header row, then one row per time, in file order.
)";

constexpr const char* kWhatDescription =
    R"(comma-separated quantities, printed in this order (default: value):
  value           S3: qx,qy,qz,qw (q = [eps; eta], vector part first)
                  R3: x1,x2,x3
                  SO3: r00,r10,r20,r01,...,r22 (matrix entries, column-major)
                  SE3: m00,m10,m20,m30,m01,...,m33 (column-major)
  omega_body      S3 only: omega_body_x,_y,_z = -2 W(dq/dt q^-1)   (Eq. 36)
  omega_inertial  S3 only: omega_inertial_x,_y,_z = -2 W(q^-1 dq/dt) (Eq. 35)
  alpha_body      S3 only: alpha_body_x,_y,_z = -2 W(d2q/dt2 q^-1) (Eq. 37)
(q = q_BI maps inertial to body coordinates; rad/s and rad/s^2 if t is in s.))";

constexpr const char* kEvalFooter = R"(Every row starts with the column t. Numbers are printed with full double precision (the
shortest decimal that reads back to the same double).

spline file (JSON), for example
  {"group": "S3", "order": 4,
   "knots": [0, 1, 2, 3, 4, 5, 6, 7, 8, 9],
   "control_vertices": [[0, 0, 0, 1], [0, 0, 0.0998334166468, 0.995004165278], ...]}
  group             "S3" (vertices [x, y, z, w], unit norm within 1e-8), "R3" (vertices [x, y, z]),
                    "SO3" (9 numbers, column-major rotation matrix), "SE3" (16 numbers,
                    column-major 4x4 transform)
  order             B-spline order O = degree + 1, 2 ... 16
  knots             all I knots, nondecreasing, I >= 2 O
  control_vertices  exactly K = I - O vertices
  The spline is defined for t in [t_O, t_{I-O+1}] (the O-th knot to the (I-O+1)-th knot).

times file (text)
  one time per line, as a decimal or exponent number (e.g. 12, -0.5, 1.5e3; no leading '+'
  or hexadecimal, "nan"/"inf" are rejected); leading and
  trailing spaces are ignored, blank lines are skipped, and '#' starts a comment that runs to
  the end of the line. Times may come in any order. Every time must lie in the valid range.

exit status: 0 on success; 1 if a file cannot be read or is invalid, or a time is bad or out
of range (a message on standard error names the file, the line and the problem; nothing is
printed on standard output); 2 for a usage error (unknown option, missing or repeated option,
unknown --what item).
)";

enum class Quantity { kValue, kOmegaBody, kOmegaInertial, kAlphaBody };

struct Options {
  std::string spline_path;
  std::string times_path;
  std::vector<Quantity> what{Quantity::kValue};
};

/// The --what list, or the usage message for a bad one (as the second member).
std::pair<std::vector<Quantity>, std::string> parse_what(const std::string& list) {
  std::vector<Quantity> out;
  if (list.empty()) return {out, "option --what needs a non-empty value"};
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = list.find(',', start);
    const std::string item = list.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (item == "value")
      out.push_back(Quantity::kValue);
    else if (item == "omega_body")
      out.push_back(Quantity::kOmegaBody);
    else if (item == "omega_inertial")
      out.push_back(Quantity::kOmegaInertial);
    else if (item == "alpha_body")
      out.push_back(Quantity::kAlphaBody);
    else
      return {out, "unknown --what item '" + item +
                       "', expected a comma-separated list of value, omega_body, omega_inertial, "
                       "alpha_body"};
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return {out, ""};
}

/// Defines the options of `ctopt eval` on `app`, bound to the strings given.
void define_options(CLI::App& app, std::string& spline, std::string& times, std::string& what) {
  configure_command(app, kEvalUsage, 18);
  app.description(kEvalDescription);
  app.footer(kEvalFooter);
  app.add_option("--spline", spline, "the spline file (JSON, format below)")
      ->option_text("FILE")
      ->check(path_check("--spline"));
  app.add_option("--times", times, "the times file (text, format below)")
      ->option_text("FILE")
      ->check(path_check("--times"));
  app.add_option("--what", what, kWhatDescription)
      ->option_text("LIST")
      ->check(text_check([](const std::string& text) { return parse_what(text).second; }));
  app.set_help_flag("-h,--help", "this text");  // again, to list it last
}

/// Parses the arguments; throws UsageError.
Options parse_options(const std::vector<std::string>& args) {
  CLI::App app;
  std::string spline, times, what;
  define_options(app, spline, times, what);
  parse_arguments(app, args, "eval");
  if (app.count("--spline") == 0) throw UsageError("missing option --spline FILE (see ctopt eval --help)");
  if (app.count("--times") == 0) throw UsageError("missing option --times FILE (see ctopt eval --help)");
  Options o;
  o.spline_path = spline;
  o.times_path = times;
  if (app.count("--what") > 0) o.what = parse_what(what).first;
  return o;
}

std::string help_text() {
  CLI::App app;
  std::string spline, times, what;
  define_options(app, spline, times, what);
  return app.help();
}

/// Column names of `value` for group G (file coordinates).
template <LieGroup G>
std::vector<std::string> value_columns() {
  if constexpr (std::is_same_v<G, S3>) {
    return {"qx", "qy", "qz", "qw"};
  } else {
    std::vector<std::string> names;
    if constexpr (detail::IsRn<G>::value) {
      for (int i = 1; i <= G::kDof; ++i) {
        std::string name = "x";  // (built with += : GCC 12 -Wrestrict false positive on "x" + s)
        name += std::to_string(i);
        names.push_back(name);
      }
    } else {
      const int n = std::is_same_v<G, SO3> ? 3 : 4;
      const char* prefix = std::is_same_v<G, SO3> ? "r" : "m";
      for (int c = 0; c < n; ++c)
        for (int r = 0; r < n; ++r) {
          std::string name = prefix;
          name += std::to_string(r);
          name += std::to_string(c);
          names.push_back(name);
        }
    }
    return names;
  }
}

void append_vector(std::string& row, const std::vector<double>& values) {
  for (double v : values) {
    row += ',';
    row += format_double(v);
  }
}
void append_vector(std::string& row, const Eigen::Vector3d& v) {
  append_vector(row, std::vector<double>{v(0), v(1), v(2)});
}

template <LieGroup G>
std::string evaluate_csv(const SplineFile& file, const Options& options,
                         const std::vector<TimeEntry>& times) {
  const AnySpline<G> spline = spline_from_file<G>(file);
  for (const TimeEntry& e : times)
    if (!spline.knots().contains(e.t))
      throw InvalidArgument(options.times_path + ":" + std::to_string(e.line) + ": time " +
                            format_double(e.t) + " is outside the valid range [" +
                            format_double(spline.t_min()) + ", " + format_double(spline.t_max()) +
                            "] of the spline in '" + options.spline_path + "'");
  std::string csv = "t";
  for (Quantity q : options.what) {
    if (q == Quantity::kValue) {
      for (const std::string& c : value_columns<G>()) {
        csv += ',';
        csv += c;
      }
      continue;
    }
    if constexpr (!std::is_same_v<G, S3>) {
      throw InvalidArgument(
          "--what " + std::string(q == Quantity::kOmegaBody       ? "omega_body"
                                  : q == Quantity::kOmegaInertial ? "omega_inertial"
                                                                  : "alpha_body") +
          " needs a unit-quaternion spline (group S3), but '" + options.spline_path +
          "' has group " + file.group);
    } else {
      const char* prefix = q == Quantity::kOmegaBody       ? "omega_body_"
                           : q == Quantity::kOmegaInertial ? "omega_inertial_"
                                                           : "alpha_body_";
      for (const char* axis : {"x", "y", "z"}) {
        csv += ',';
        csv += prefix;
        csv += axis;
      }
    }
  }
  csv += '\n';
  for (const TimeEntry& e : times) {
    std::string row = format_double(e.t);
    for (Quantity q : options.what) {
      if (q == Quantity::kValue) append_vector(row, spline_file_coordinates(spline.value(e.t)));
      if constexpr (std::is_same_v<G, S3>) {
        if (q == Quantity::kOmegaBody) append_vector(row, spline.angular_velocity_body(e.t));
        if (q == Quantity::kOmegaInertial) append_vector(row, spline.angular_velocity_inertial(e.t));
        if (q == Quantity::kAlphaBody) append_vector(row, spline.angular_acceleration_body(e.t));
      }
    }
    csv += row;
    csv += '\n';
  }
  return csv;
}

}  // namespace

int run_eval(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  if (asks_for_help(args)) {
    out << help_text();
    return 0;
  }
  Options options;
  try {
    options = parse_options(args);
  } catch (const UsageError& e) {
    err << "ctopt eval: " << e.what() << "\n";
    return 2;
  }
  try {
    const SplineFile file = load_spline_file(options.spline_path);
    const std::vector<TimeEntry> times = read_times(options.times_path);
    std::string csv;
    if (file.group == "S3")
      csv = evaluate_csv<S3>(file, options, times);
    else if (file.group == "R3")
      csv = evaluate_csv<R3>(file, options, times);
    else if (file.group == "SO3")
      csv = evaluate_csv<SO3>(file, options, times);
    else if (file.group == "SE3")
      csv = evaluate_csv<SE3>(file, options, times);
    else
      throw InvalidArgument("'" + options.spline_path + "' has group " + file.group +
                            ", which ctopt eval does not evaluate (supported: S3, R3, SO3, SE3)");
    out << csv;
    out.flush();
    return 0;
  } catch (const std::exception& e) {
    err << "ctopt eval: error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace ctopt::app
