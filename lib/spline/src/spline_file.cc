#include "ctopt/spline/spline_file.hpp"

#include <cmath>
#include <optional>
#include <string>

#include <Eigen/Core>
#include <Eigen/LU>

#include "ctopt/core/error.hpp"
#include "ctopt/core/format.hpp"
#include "ctopt/spline/knot_sequence.hpp"

namespace ctopt {

namespace {

constexpr int kMinFileOrder = 2;
constexpr int kMaxFileOrder = 16;
constexpr const char* kKnownGroups = "S3, SO3, SE3, R1 ... R16";

/// One validation problem: the field, the array index (or -1), the coefficient index (or -1) and
/// the message.
struct Issue {
  std::string field;
  int index = -1;
  int coefficient = -1;
  std::string message;

  std::string location() const {
    std::string s = field;
    for (int i : {index, coefficient}) {
      if (i < 0) continue;
      s += '[';
      s += std::to_string(i);
      s += ']';
    }
    return s;
  }
};

std::optional<int> vertex_size(std::string_view group) {
  if (group == "S3") return 4;
  if (group == "SO3") return 9;
  if (group == "SE3") return 16;
  if (group.size() >= 2 && group.size() <= 3 && group[0] == 'R' && group[1] >= '1' &&
      group[1] <= '9') {
    int n = group[1] - '0';
    if (group.size() == 3) {
      if (group[2] < '0' || group[2] > '9') return std::nullopt;
      n = 10 * n + (group[2] - '0');
    }
    if (n <= 16) return n;
  }
  return std::nullopt;
}

/// Checks the rotation block (column-major 3×3 starting at `offset` with column stride `stride`).
std::optional<std::string> check_rotation(const std::vector<double>& v, int stride) {
  Eigen::Matrix3d c;
  for (int col = 0; col < 3; ++col)
    for (int row = 0; row < 3; ++row)
      c(row, col) = v[static_cast<std::size_t>(col * stride + row)];
  const double deviation = (c.transpose() * c - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (!(deviation <= kSplineFileUnitTolerance))
    return "rotation matrix " + format_values(c) + " is not orthonormal (max |C^T C - 1| = " +
           format_double(deviation) + "), expected orthonormal within " +
           format_double(kSplineFileUnitTolerance);
  const double det = c.determinant();
  if (!(det > 0.0))
    return "rotation matrix " + format_values(c) + " has determinant " + format_double(det) +
           ", expected +1 (a proper rotation, not a reflection)";
  return std::nullopt;
}

std::optional<Issue> check_spline_file(const SplineFile& f) {
  const std::optional<int> size = vertex_size(f.group);
  if (!size)
    return Issue{"group", -1, -1,
                 "unknown group \"" + f.group + "\", expected one of " + kKnownGroups};
  if (f.order < kMinFileOrder || f.order > kMaxFileOrder)
    return Issue{"order", -1, -1,
                 "order " + std::to_string(f.order) + " is not supported, expected an integer in " +
                     std::to_string(kMinFileOrder) + " ... " + std::to_string(kMaxFileOrder)};
  const int num_knots = static_cast<int>(f.knots.size());
  if (num_knots < 2 * f.order)
    return Issue{"knots", -1, -1,
                 "has " + std::to_string(num_knots) + " knots, expected at least 2 * order = " +
                     std::to_string(2 * f.order)};
  for (int i = 0; i < num_knots; ++i) {
    const double t = f.knots[static_cast<std::size_t>(i)];
    if (!std::isfinite(t))
      return Issue{"knots", i, -1, "knot " + format_double(t) + " is not finite"};
    if (i > 0 && t < f.knots[static_cast<std::size_t>(i - 1)])
      return Issue{"knots", i, -1,
                   "knot " + format_double(t) + " is smaller than the previous knot " +
                       format_double(f.knots[static_cast<std::size_t>(i - 1)]) +
                       ", expected nondecreasing knots"};
  }
  try {
    KnotSequence check(f.knots, f.order);  // remaining rules (e.g. a non-empty valid range)
  } catch (const InvalidArgument& e) {
    return Issue{"knots", -1, -1, e.what()};
  }
  const int expected_vertices = num_knots - f.order;
  const int num_vertices = static_cast<int>(f.control_vertices.size());
  if (num_vertices != expected_vertices)
    return Issue{"control_vertices", -1, -1,
                 "has " + std::to_string(num_vertices) + " control vertices, expected K = I - O = " +
                     std::to_string(num_knots) + " - " + std::to_string(f.order) + " = " +
                     std::to_string(expected_vertices)};
  for (int k = 0; k < num_vertices; ++k) {
    const std::vector<double>& v = f.control_vertices[static_cast<std::size_t>(k)];
    if (static_cast<int>(v.size()) != *size)
      return Issue{"control_vertices", k, -1,
                   "has " + std::to_string(v.size()) + " numbers, expected " +
                       std::to_string(*size) + " for group " + f.group};
    for (int c = 0; c < *size; ++c)
      if (!std::isfinite(v[static_cast<std::size_t>(c)]))
        return Issue{"control_vertices", k, c,
                     "coefficient " + format_double(v[static_cast<std::size_t>(c)]) +
                         " is not finite"};
    if (f.group == "S3") {
      const double norm = Eigen::Map<const Eigen::Vector4d>(v.data()).norm();
      if (!(std::abs(norm - 1.0) <= kSplineFileUnitTolerance))
        return Issue{"control_vertices", k, -1,
                     "quaternion " + format_values(Eigen::Map<const Eigen::Vector4d>(v.data())) +
                         " has norm " + format_double(norm) + ", expected 1 within " +
                         format_double(kSplineFileUnitTolerance)};
    } else if (f.group == "SO3") {
      if (auto problem = check_rotation(v, 3)) return Issue{"control_vertices", k, -1, *problem};
    } else if (f.group == "SE3") {
      for (int col = 0; col < 4; ++col) {
        const int idx = 4 * col + 3;
        const double expected = col == 3 ? 1.0 : 0.0;
        if (v[static_cast<std::size_t>(idx)] != expected)
          return Issue{"control_vertices", k, idx,
                       "last-row entry " + format_double(v[static_cast<std::size_t>(idx)]) +
                           " of the 4x4 transform, expected exactly " + format_double(expected) +
                           " (last row 0, 0, 0, 1)"};
      }
      if (auto problem = check_rotation(v, 4)) return Issue{"control_vertices", k, -1, *problem};
    }
  }
  return std::nullopt;
}

// ---- JSON extraction -----------------------------------------------------------------------

class Reader {
 public:
  explicit Reader(std::string_view source) : source_(source) {}

  [[noreturn]] void fail(const JsonValue& at, const std::string& what) const {
    throw ParseError(std::string(source_) + ":" + std::to_string(at.line()) + ":" +
                     std::to_string(at.column()) + ": " + what);
  }

  const JsonValue& expect_type(const JsonValue& v, JsonValue::Type type, const std::string& name,
                               const char* meaning) const {
    if (v.type() != type)
      fail(v, name + ": found " + std::string(json_type_name(v.type())) + ", expected " +
                  json_type_name(type) + " (" + meaning + ")");
    return v;
  }

  double number(const JsonValue& v, const std::string& name, const char* meaning) const {
    return expect_type(v, JsonValue::Type::kNumber, name, meaning).as_number();
  }

  std::vector<double> numbers(const JsonValue& v, const std::string& name,
                              const char* meaning) const {
    const auto& a = expect_type(v, JsonValue::Type::kArray, name, meaning).as_array();
    std::vector<double> out;
    out.reserve(a.size());
    for (std::size_t i = 0; i < a.size(); ++i)
      out.push_back(number(a[i], name + "[" + std::to_string(i) + "]", "a coefficient"));
    return out;
  }

 private:
  std::string_view source_;
};

const JsonValue& locate(const JsonValue& root, const Issue& issue) {
  const JsonValue* v = root.find(issue.field);
  if (issue.index >= 0) v = &v->as_array()[static_cast<std::size_t>(issue.index)];
  if (issue.coefficient >= 0) v = &v->as_array()[static_cast<std::size_t>(issue.coefficient)];
  return *v;
}

}  // namespace

int spline_file_vertex_size(std::string_view group) {
  if (const auto size = vertex_size(group)) return *size;
  throw InvalidArgument("spline file: unknown group \"" + std::string(group) + "\", expected one of " +
                        kKnownGroups);
}

SplineFile parse_spline_json(std::string_view text, std::string_view source_name) {
  const JsonValue root = parse_json(text, source_name);
  const Reader r(source_name);
  r.expect_type(root, JsonValue::Type::kObject, "spline file",
                "an object with group, order, knots, control_vertices");
  for (const auto& [key, value] : root.as_object())
    if (key != "group" && key != "order" && key != "knots" && key != "control_vertices")
      r.fail(value, "unknown field \"" + key +
                        "\", expected only the fields group, order, knots, control_vertices");
  const auto required = [&](const char* key, const char* meaning) -> const JsonValue& {
    const JsonValue* v = root.find(key);
    if (!v) r.fail(root, std::string("missing field \"") + key + "\" (" + meaning + ")");
    return *v;
  };
  SplineFile f;
  const JsonValue& group = required("group", "the Lie group, e.g. \"S3\"");
  f.group = r.expect_type(group, JsonValue::Type::kString, "group", "the Lie group, e.g. \"S3\"")
                .as_string();
  const JsonValue& order = required("order", "the B-spline order, an integer 2 ... 16");
  const double o = r.number(order, "order", "the B-spline order, an integer 2 ... 16");
  if (!(o == std::floor(o)))
    r.fail(order, "order " + format_double(o) + " is not an integer, expected an integer in 2 ... 16");
  if (std::abs(o) > 1e9)
    r.fail(order, "order: order " + format_double(o) +
                      " is not supported, expected an integer in 2 ... 16");
  f.order = static_cast<int>(o);
  f.knots = r.numbers(required("knots", "the list of all knots"), "knots", "the list of all knots");
  const JsonValue& cvs = required("control_vertices", "the list of control vertices");
  const auto& cv_array = r.expect_type(cvs, JsonValue::Type::kArray, "control_vertices",
                                       "a list of control vertices")
                             .as_array();
  for (std::size_t k = 0; k < cv_array.size(); ++k)
    f.control_vertices.push_back(r.numbers(cv_array[k],
                                           "control_vertices[" + std::to_string(k) + "]",
                                           "one control vertex, an array of numbers"));
  if (const auto issue = check_spline_file(f))
    r.fail(locate(root, *issue), issue->location() + ": " + issue->message);
  return f;
}

SplineFile load_spline_file(const std::string& path) {
  return parse_spline_json(read_text_file(path), path);
}

void validate_spline_file(const SplineFile& file, std::string_view where) {
  if (const auto issue = check_spline_file(file))
    throw InvalidArgument(std::string(where) + ": " + issue->location() + ": " + issue->message);
}

JsonValue spline_file_to_json(const SplineFile& file) {
  validate_spline_file(file);
  JsonValue::Array cvs;
  cvs.reserve(file.control_vertices.size());
  for (const auto& v : file.control_vertices) cvs.push_back(JsonValue::number_array(v));
  return JsonValue(JsonValue::Object{{"group", file.group},
                                     {"order", file.order},
                                     {"knots", JsonValue::number_array(file.knots)},
                                     {"control_vertices", JsonValue(std::move(cvs))}});
}

void save_spline_file(const std::string& path, const SplineFile& file) {
  validate_spline_file(file, path);
  save_json_file(path, spline_file_to_json(file), 2);
}

}  // namespace ctopt
