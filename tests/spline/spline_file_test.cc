#include "ctopt/spline/spline_file.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>

#include <gtest/gtest.h>
#include <unistd.h>

#include "ctopt/core/error.hpp"
#include "ctopt/lie/s3.hpp"

namespace ctopt {
namespace {

SplineFile s3_file(int order = 4, int num_vertices = 6) {
  SplineFile f;
  f.group = "S3";
  f.order = order;
  for (int i = 0; i < num_vertices + order; ++i) f.knots.push_back(0.5 * i);
  std::mt19937 rng(3);
  std::normal_distribution<double> normal(0.0, 0.3);
  for (int k = 0; k < num_vertices; ++k) {
    const S3 q = S3::exp(Eigen::Vector3d(normal(rng), normal(rng), normal(rng)));
    f.control_vertices.push_back({q.coeffs()(0), q.coeffs()(1), q.coeffs()(2), q.coeffs()(3)});
  }
  return f;
}

std::string to_text(const SplineFile& f) { return write_json(spline_file_to_json(f)); }

void expect_parse_error(const std::string& text, const std::string& what) {
  try {
    parse_spline_json(text, "s.json");
    ADD_FAILURE() << "no ParseError for:\n" << text;
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos)
        << "message: " << e.what() << "\nexpected to contain: " << what;
  }
}

void expect_invalid_file(const SplineFile& f, const std::string& what) {
  try {
    validate_spline_file(f, "mine");
    ADD_FAILURE() << "no InvalidArgument";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos)
        << "message: " << e.what() << "\nexpected to contain: " << what;
  }
}

TEST(SplineFile, VertexSizes) {
  EXPECT_EQ(spline_file_vertex_size("S3"), 4);
  EXPECT_EQ(spline_file_vertex_size("SO3"), 9);
  EXPECT_EQ(spline_file_vertex_size("SE3"), 16);
  EXPECT_EQ(spline_file_vertex_size("R1"), 1);
  EXPECT_EQ(spline_file_vertex_size("R3"), 3);
  EXPECT_EQ(spline_file_vertex_size("R16"), 16);
  for (const char* bad : {"R0", "R17", "R", "R01", "s3", "SO2", "R3x", ""}) {
    try {
      spline_file_vertex_size(bad);
      ADD_FAILURE() << bad;
    } catch (const InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find("unknown group \"" + std::string(bad) +
                                           "\", expected one of S3, SO3, SE3, R1 ... R16"),
                std::string::npos)
          << e.what();
    }
  }
}

TEST(SplineFile, TextRoundTripIsBitExact) {
  for (int order : {2, 4, 7, 16}) {
    SplineFile f = s3_file(order, order + 3);
    // Knots with many significant digits.
    for (std::size_t i = 0; i < f.knots.size(); ++i) f.knots[i] = std::sqrt(2.0) * static_cast<double>(i) + 1.0 / 3.0;
    const SplineFile back = parse_spline_json(to_text(f), "round trip");
    EXPECT_EQ(back, f);
    for (std::size_t k = 0; k < f.control_vertices.size(); ++k)
      EXPECT_EQ(std::memcmp(back.control_vertices[k].data(), f.control_vertices[k].data(),
                            4 * sizeof(double)),
                0);
  }
}

TEST(SplineFile, SaveLoadRoundTripAndFormat) {
  const SplineFile f = s3_file();
  const std::string path =
      ::testing::TempDir() + "ctopt_spline_file_test_" + std::to_string(getpid()) + ".json";
  save_spline_file(path, f);
  EXPECT_EQ(load_spline_file(path), f);
  const std::string text = read_text_file(path);
  EXPECT_EQ(text.rfind("{\n  \"group\": \"S3\",\n  \"order\": 4,\n  \"knots\": [0, 0.5, 1,", 0), 0u)
      << text;
  std::remove(path.c_str());
  try {
    load_spline_file(path);
    FAIL();
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot open '" + path + "'"), std::string::npos);
  }
}

TEST(SplineFile, OtherGroupsAreAccepted) {
  SplineFile r3;
  r3.group = "R3";
  r3.order = 2;
  r3.knots = {0, 1, 2, 3, 4};
  r3.control_vertices = {{1, 2, 3}, {-4, 5.5, 1e300}, {0, 0, 0}};
  EXPECT_EQ(parse_spline_json(to_text(r3), "r3"), r3);

  SplineFile so3;
  so3.group = "SO3";
  so3.order = 2;
  so3.knots = {0, 1, 2, 3};
  const double c = std::cos(0.3), s = std::sin(0.3);
  so3.control_vertices = {{1, 0, 0, 0, 1, 0, 0, 0, 1}, {c, s, 0, -s, c, 0, 0, 0, 1}};
  EXPECT_EQ(parse_spline_json(to_text(so3), "so3"), so3);

  SplineFile se3;
  se3.group = "SE3";
  se3.order = 2;
  se3.knots = {0, 1, 2, 3};
  se3.control_vertices = {{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1},
                          {c, s, 0, 0, -s, c, 0, 0, 0, 0, 1, 0, 1, 2, 3, 1}};
  EXPECT_EQ(parse_spline_json(to_text(se3), "se3"), se3);
}

// A minimal valid file text with one field replaced.
std::string text_with(const std::string& group, const std::string& order, const std::string& knots,
                      const std::string& cvs) {
  return "{\"group\": " + group + ",\n \"order\": " + order + ",\n \"knots\": " + knots +
         ",\n \"control_vertices\": " + cvs + "}";
}
const std::string kGroup = "\"S3\"";
const std::string kOrder = "2";
const std::string kKnots = "[0, 1, 2, 3]";
const std::string kCvs = "[[0, 0, 0, 1], [0, 0, 0.6, 0.8]]";

TEST(SplineFile, MinimalTextParses) {
  const SplineFile f = parse_spline_json(text_with(kGroup, kOrder, kKnots, kCvs), "s.json");
  EXPECT_EQ(f.group, "S3");
  EXPECT_EQ(f.order, 2);
  EXPECT_EQ(f.knots.size(), 4u);
  EXPECT_EQ(f.control_vertices[1][2], 0.6);
}

TEST(SplineFile, ParseErrorsNamePositionFieldAndProblem) {
  // JSON syntax errors come from the JSON parser, with the source name.
  expect_parse_error("{\"group\": \"S3\",", "s.json:1:16: end of input inside an object");
  expect_parse_error("[1, 2]", "s.json:1:1: spline file: found array, expected object");
  // Missing and unknown fields.
  expect_parse_error("{\"group\": \"S3\", \"order\": 2, \"knots\": [0, 1, 2, 3]}",
                     "s.json:1:1: missing field \"control_vertices\"");
  expect_parse_error("{\"order\": 2, \"knots\": [], \"control_vertices\": []}",
                     "s.json:1:1: missing field \"group\"");
  expect_parse_error("{\"group\": \"S3\", \"knots\": [], \"control_vertices\": []}",
                     "missing field \"order\"");
  expect_parse_error("{\"group\": \"S3\", \"order\": 2, \"control_vertices\": []}",
                     "missing field \"knots\"");
  expect_parse_error("{\"group\": \"S3\", \"colour\": 1}",
                     "s.json:1:27: unknown field \"colour\", expected only the fields group, order");
  // Wrong JSON types.
  expect_parse_error(text_with("3", kOrder, kKnots, kCvs),
                     "s.json:1:11: group: found number, expected string");
  expect_parse_error(text_with(kGroup, "\"4\"", kKnots, kCvs),
                     "s.json:2:11: order: found string, expected number");
  expect_parse_error(text_with(kGroup, kOrder, "{}", kCvs),
                     "s.json:3:11: knots: found object, expected array");
  expect_parse_error(text_with(kGroup, kOrder, "[0, 1, \"2\", 3]", kCvs),
                     "s.json:3:18: knots[2]: found string, expected number");
  expect_parse_error(text_with(kGroup, kOrder, kKnots, "7"),
                     "s.json:4:22: control_vertices: found number, expected array");
  expect_parse_error(text_with(kGroup, kOrder, kKnots, "[[0, 0, 0, 1], 5]"),
                     "s.json:4:37: control_vertices[1]: found number, expected array");
  expect_parse_error(text_with(kGroup, kOrder, kKnots, "[[0, 0, 0, 1], [0, 0, null, 1]]"),
                     "s.json:4:44: control_vertices[1][2]: found null, expected number");
  // Content errors.
  expect_parse_error(text_with("\"S4\"", kOrder, kKnots, kCvs),
                     "s.json:1:11: group: unknown group \"S4\", expected one of S3, SO3, SE3");
  expect_parse_error(text_with(kGroup, "2.5", kKnots, kCvs),
                     "s.json:2:11: order 2.5 is not an integer, expected an integer in 2 ... 16");
  expect_parse_error(text_with(kGroup, "1", kKnots, kCvs),
                     "s.json:2:11: order: order 1 is not supported, expected an integer in 2 ... 16");
  expect_parse_error(text_with(kGroup, "17", kKnots, kCvs), "order 17 is not supported");
  expect_parse_error(text_with(kGroup, "1e20", kKnots, kCvs),
                     "s.json:2:11: order: order 1e+20 is not supported, expected an integer in 2");
  expect_parse_error(text_with(kGroup, kOrder, "[0, 1, 2]", kCvs),
                     "s.json:3:11: knots: has 3 knots, expected at least 2 * order = 4");
  expect_parse_error(text_with(kGroup, kOrder, "[0, 1, 0.5, 3]", kCvs),
                     "s.json:3:18: knots[2]: knot 0.5 is smaller than the previous knot 1, expected "
                     "nondecreasing knots");
  expect_parse_error(text_with(kGroup, kOrder, "[0, 1, 1, 3]", kCvs),
                     "s.json:3:11: knots: ");  // empty valid range [t_O, t_{I-O+1}] = [1, 1]
  expect_parse_error(text_with(kGroup, kOrder, kKnots, "[[0, 0, 0, 1]]"),
                     "s.json:4:22: control_vertices: has 1 control vertices, expected K = I - O = "
                     "4 - 2 = 2");
  expect_parse_error(text_with(kGroup, kOrder, kKnots, "[[0, 0, 0, 1], [0, 0, 1]]"),
                     "s.json:4:37: control_vertices[1]: has 3 numbers, expected 4 for group S3");
  expect_parse_error(text_with(kGroup, kOrder, kKnots, "[[0, 0, 0, 1], [0, 0, 0.6, 0.9]]"),
                     "s.json:4:37: control_vertices[1]: quaternion [0, 0, 0.6, 0.9] has norm "
                     "1.0816653826391966, expected 1 within 1e-08");
  expect_parse_error(text_with("\"R2\"", kOrder, kKnots, "[[0, 0], [1, 2, 3]]"),
                     "control_vertices[1]: has 3 numbers, expected 2 for group R2");
  expect_parse_error(text_with("\"SO3\"", kOrder, kKnots,
                               "[[1, 0, 0, 0, 1, 0, 0, 0, 1], [1, 0, 0, 0, 1, 0, 0, 0, 1.1]]"),
                     "control_vertices[1]: rotation matrix [[1, 0, 0], [0, 1, 0], [0, 0, 1.1]] is "
                     "not orthonormal");
  expect_parse_error(text_with("\"SO3\"", kOrder, kKnots,
                               "[[1, 0, 0, 0, 1, 0, 0, 0, 1], [1, 0, 0, 0, 1, 0, 0, 0, -1]]"),
                     "has determinant -1, expected +1");
  expect_parse_error(text_with("\"SE3\"", kOrder, kKnots,
                               "[[1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1],"
                               " [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0.5, 0, 0, 0, 1]]"),
                     "control_vertices[1][11]: last-row entry 0.5 of the 4x4 transform, expected "
                     "exactly 0");
  expect_parse_error(text_with("\"SE3\"", kOrder, kKnots,
                               "[[1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1],"
                               " [1, 0, 0, 0, 0, 2, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]]"),
                     "control_vertices[1]: rotation matrix [[1, 0, 0], [0, 2, 0], [0, 0, 1]]");
}

TEST(SplineFile, ValidateNamesFieldIndexAndProblem) {
  SplineFile f = s3_file();
  EXPECT_NO_THROW(validate_spline_file(f));
  {
    SplineFile g = f;
    g.knots[3] = std::nan("");
    expect_invalid_file(g, "mine: knots[3]: knot nan is not finite");
  }
  {
    SplineFile g = f;
    g.control_vertices[2][1] = INFINITY;
    expect_invalid_file(g, "mine: control_vertices[2][1]: coefficient inf is not finite");
  }
  {
    SplineFile g = f;
    g.control_vertices[4] = {0.0, 0.0, 0.0, 0.0};
    expect_invalid_file(g, "mine: control_vertices[4]: quaternion [0, 0, 0, 0] has norm 0");
  }
  {
    SplineFile g = f;
    g.control_vertices.pop_back();
    expect_invalid_file(g, "mine: control_vertices: has 5 control vertices, expected K = I - O = 10 - 4 = 6");
  }
  {
    SplineFile g = f;
    g.group = "SO(3)";
    expect_invalid_file(g, "mine: group: unknown group \"SO(3)\"");
  }
  {
    SplineFile g = f;
    g.order = 0;
    expect_invalid_file(g, "mine: order: order 0 is not supported");
  }
  // save_spline_file validates first and names the path.
  SplineFile g = f;
  g.order = 40;
  try {
    save_spline_file("/tmp/never-written.json", g);
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("/tmp/never-written.json: order: order 40"),
              std::string::npos)
        << e.what();
  }
  try {
    save_spline_file("/nonexistent-dir/s.json", f);
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("cannot open '/nonexistent-dir/s.json' for writing"),
              std::string::npos);
  }
}

}  // namespace
}  // namespace ctopt
