#include "ctopt/core/json.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <string>

#include <gtest/gtest.h>
#include <unistd.h>

#include "ctopt/core/error.hpp"

namespace ctopt {
namespace {

// Expects parse_json(text, "in.json") to throw ParseError whose message contains `what`.
void expect_parse_error(const std::string& text, const std::string& what) {
  try {
    parse_json(text, "in.json");
    ADD_FAILURE() << "no ParseError for: " << text;
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos)
        << "message: " << e.what() << "\nexpected to contain: " << what;
  }
}

TEST(Json, ParsesEveryKindOfValue) {
  const JsonValue v = parse_json(
      R"( {"a": null, "b": true, "c": false, "d": -12.5e-1, "e": "x\ty", "f": [1, [2], {}], "g": {"h": 0}} )",
      "t");
  ASSERT_TRUE(v.is_object());
  EXPECT_EQ(v.as_object().size(), 7u);
  EXPECT_EQ(v.as_object()[0].first, "a");  // file order kept
  EXPECT_TRUE(v.find("a")->is_null());
  EXPECT_TRUE(v.find("b")->as_bool());
  EXPECT_FALSE(v.find("c")->as_bool());
  EXPECT_EQ(v.find("d")->as_number(), -1.25);
  EXPECT_EQ(v.find("e")->as_string(), "x\ty");
  ASSERT_EQ(v.find("f")->as_array().size(), 3u);
  EXPECT_EQ(v.find("f")->as_array()[1].as_array()[0].as_number(), 2.0);
  EXPECT_TRUE(v.find("f")->as_array()[2].as_object().empty());
  EXPECT_EQ(v.find("g")->find("h")->as_number(), 0.0);
  EXPECT_EQ(v.find("zz"), nullptr);
}

TEST(Json, RecordsLineAndColumnOfValues) {
  const JsonValue v = parse_json("{\n  \"k\": [1,\n    22]\n}", "t");
  EXPECT_EQ(v.line(), 1);
  EXPECT_EQ(v.column(), 1);
  const JsonValue& k = *v.find("k");
  EXPECT_EQ(k.line(), 2);
  EXPECT_EQ(k.column(), 8);
  EXPECT_EQ(k.as_array()[1].line(), 3);
  EXPECT_EQ(k.as_array()[1].column(), 5);
}

TEST(Json, StringEscapesAndUnicode) {
  const JsonValue v =
      parse_json(R"(["\"\\\/\b\f\n\r\t", "\u00e9\u20AC", "\ud83d\ude00", "plain é"])", "t");
  const auto& a = v.as_array();
  EXPECT_EQ(a[0].as_string(), "\"\\/\b\f\n\r\t");
  EXPECT_EQ(a[1].as_string(), "\xc3\xa9\xe2\x82\xac");
  EXPECT_EQ(a[2].as_string(), "\xf0\x9f\x98\x80");
  EXPECT_EQ(a[3].as_string(), "plain \xc3\xa9");
}

TEST(Json, NumbersFollowTheGrammarAndRoundCorrectly) {
  EXPECT_EQ(parse_json("0", "t").as_number(), 0.0);
  EXPECT_TRUE(std::signbit(parse_json("-0", "t").as_number()));
  EXPECT_EQ(parse_json("0.1", "t").as_number(), 0.1);
  EXPECT_EQ(parse_json("1E+2", "t").as_number(), 100.0);
  EXPECT_EQ(parse_json("1e-2", "t").as_number(), 0.01);
  EXPECT_EQ(parse_json("1.7976931348623157e308", "t").as_number(),
            std::numeric_limits<double>::max());
  EXPECT_EQ(parse_json("5e-324", "t").as_number(), std::numeric_limits<double>::denorm_min());
  EXPECT_EQ(parse_json("1e-400", "t").as_number(), 0.0);  // underflow rounds to zero
  EXPECT_EQ(parse_json("0.000000000000000000000000000000000000001e-400", "t").as_number(), 0.0);
}

TEST(Json, WriteParseRoundTripIsExact) {
  std::mt19937 rng(1234);
  std::uniform_real_distribution<double> mantissa(-1.0, 1.0);
  std::uniform_int_distribution<int> exponent(-300, 300);
  JsonValue::Array numbers;
  for (int i = 0; i < 2000; ++i) numbers.emplace_back(std::ldexp(mantissa(rng), exponent(rng)));
  numbers.emplace_back(std::numeric_limits<double>::denorm_min());
  numbers.emplace_back(-0.0);
  numbers.emplace_back(0.1 + 0.2);
  const JsonValue original(JsonValue::Object{
      {"numbers", JsonValue(numbers)},
      {"nested", JsonValue(JsonValue::Array{JsonValue(JsonValue::Array{1, 2}), JsonValue()})},
      {"text", JsonValue("quote \" backslash \\ tab \t ctrl \x01 unicode \xc3\xa9")},
      {"flags", JsonValue(JsonValue::Array{true, false})},
      {"empty_array", JsonValue(JsonValue::Array{})},
      {"empty_object", JsonValue(JsonValue::Object{})},
  });
  for (int indent : {-1, 0, 2, 4}) {
    const std::string text = write_json(original, indent);
    const JsonValue back = parse_json(text, "round trip");
    EXPECT_EQ(back, original) << "indent " << indent;
    const auto& a = back.find("numbers")->as_array();
    for (std::size_t i = 0; i < a.size(); ++i) {
      const double x = numbers[i].as_number(), y = a[i].as_number();
      ASSERT_EQ(std::memcmp(&x, &y, sizeof x), 0) << "bitwise mismatch at " << i;
    }
  }
}

TEST(Json, PrettyOutputKeepsScalarArraysOnOneLine) {
  const JsonValue v(JsonValue::Object{{"group", "S3"},
                                      {"knots", JsonValue::number_array({0.0, 0.5, 1.0})},
                                      {"cv", JsonValue(JsonValue::Array{
                                                 JsonValue::number_array({1.0, 2.0}),
                                                 JsonValue::number_array({3.0, 4.0})})}});
  EXPECT_EQ(write_json(v, 2),
            "{\n  \"group\": \"S3\",\n  \"knots\": [0, 0.5, 1],\n  \"cv\": [\n    [1, 2],\n"
            "    [3, 4]\n  ]\n}\n");
  EXPECT_EQ(write_json(v, -1), R"({"group":"S3","knots":[0,0.5,1],"cv":[[1,2],[3,4]]})");
}

TEST(Json, WritingNonFiniteNumbersThrows) {
  try {
    write_json(JsonValue(JsonValue::Array{1.0, std::numeric_limits<double>::quiet_NaN()}));
    FAIL() << "no exception";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("number nan cannot be written"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(write_json(JsonValue(std::numeric_limits<double>::infinity())), InvalidArgument);
}

TEST(Json, TypedAccessorsNameTheActualType) {
  const JsonValue v = parse_json("[1]", "t");
  try {
    (void)v.as_object();
    FAIL() << "no exception";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("value is an array, expected an object"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW((void)v.as_string(), InvalidArgument);
  EXPECT_THROW((void)v.as_number(), InvalidArgument);
  EXPECT_THROW((void)v.as_bool(), InvalidArgument);
  EXPECT_THROW((void)v.find("x"), InvalidArgument);
  EXPECT_THROW((void)JsonValue(1.0).as_array(), InvalidArgument);
  try {
    JsonValue(JsonValue::Object{{"a", 1}, {"a", 2}});
    FAIL() << "no exception";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("duplicate object key \"a\""), std::string::npos);
  }
}

TEST(Json, ParseErrorsNameSourceLineColumnAndExpectation) {
  expect_parse_error("", "in.json:1:1: end of input, expected a value");
  expect_parse_error("   \n  ", "in.json:2:3: end of input, expected a value");
  expect_parse_error("[1,\n  x]", "in.json:2:3: character 'x', expected a value");
  expect_parse_error("[1 2]", "in.json:1:4: character '2', expected ',' or ']' in an array");
  expect_parse_error("[1,]", "in.json:1:4: ']' after ',', expected a value (no trailing commas)");
  expect_parse_error("[1", "in.json:1:3: end of input inside an array, expected ',' or ']'");
  expect_parse_error("{\"a\":1,}", "in.json:1:8: '}' after ',', expected a member name");
  expect_parse_error("{a:1}", "in.json:1:2: character 'a', expected a member name");
  expect_parse_error("{\"a\" 1}", "in.json:1:6: character '1', expected ':' after the member name");
  expect_parse_error("{\"a\":1 \"b\":2}", "in.json:1:8: character '\"', expected ',' or '}'");
  expect_parse_error("{\"a\":1", "in.json:1:7: end of input inside an object, expected ',' or '}'");
  expect_parse_error("{\"a\"", "in.json:1:5: end of input inside an object, expected ':'");
  expect_parse_error("{", "in.json:1:2: end of input inside an object, expected a member name");
  expect_parse_error("{\"a\":1,\n \"a\":2}",
                     "in.json:2:2: duplicate key \"a\", expected each member name at most once");
  expect_parse_error("[1] [2]", "in.json:1:5: character '[', expected end of input after the");
  expect_parse_error("tru", "in.json:1:1: end of input inside a literal, expected the literal 'true'");
  expect_parse_error("nul1", "in.json:1:1: character '1', expected the literal 'null'");
  expect_parse_error("[fals]", "in.json:1:2: character ']', expected the literal 'false'");
  expect_parse_error("[NaN]", "in.json:1:2: character 'N', expected a value");
  expect_parse_error("[Infinity]", "in.json:1:2: character 'I', expected a value");
  expect_parse_error("+1", "in.json:1:1: character '+', expected a value");
  expect_parse_error("0123", "in.json:1:1: a number with a leading zero, expected no leading zeros");
  expect_parse_error("-", "in.json:1:2: end of input after '-', expected a digit");
  expect_parse_error("-a", "in.json:1:2: character 'a' after '-', expected a digit");
  expect_parse_error("1.", "in.json:1:3: end of input after the decimal point, expected a digit");
  expect_parse_error("1.e3", "in.json:1:3: character 'e' after the decimal point, expected a digit");
  expect_parse_error("1e", "in.json:1:3: end of input in the exponent, expected a digit");
  expect_parse_error("1e+", "in.json:1:4: end of input in the exponent, expected a digit");
  expect_parse_error(".5", "in.json:1:1: character '.', expected a value");
  expect_parse_error("[1e400]", "in.json:1:2: number 1e400 out of the range of double");
  expect_parse_error("-123456e305", "in.json:1:1: number -123456e305 out of the range of double");
  expect_parse_error("\"abc", "in.json:1:1: unterminated string, expected a closing '\"'");
  expect_parse_error("\"a\nb\"", "in.json:1:3: byte 0x0a (a raw control character) in a string");
  expect_parse_error("\"\\x\"", "in.json:1:3: invalid escape '\\x', expected one of");
  expect_parse_error("\"\\", "in.json:1:3: end of input after '\\', expected an escape character");
  expect_parse_error("\"\\u12g4\"", "in.json:1:6: character 'g', expected a hexadecimal digit");
  expect_parse_error("\"\\u12", "in.json:1:6: end of input in a \\u escape, expected 4 hexadecimal");
  expect_parse_error("\"\\ud83d\"", "after a high surrogate \\uD83D, expected a low surrogate");
  expect_parse_error("\"\\ud83dx\"", "in.json:1:8: character 'x' after a high surrogate");
  expect_parse_error("\"\\ud83d\\n\"", "in.json:1:9: character 'n' after a high surrogate");
  expect_parse_error("\"\\ud83d\\u0041\"", "\\u0041 after a high surrogate, expected a low");
  expect_parse_error("\"\\ude00\"", "unpaired low surrogate \\uDE00, expected a high surrogate");
  expect_parse_error("\x01", "in.json:1:1: byte 0x01, expected a value");
  expect_parse_error("[1]\n// comment", "in.json:2:1: character '/', expected end of input");
  expect_parse_error(std::string(JsonValue::kMaxDepth + 1, '['), "nesting depth 257, expected at most 256");
}

TEST(Json, AcceptsMaximumDepth) {
  const std::string text =
      std::string(JsonValue::kMaxDepth, '[') + std::string(JsonValue::kMaxDepth, ']');
  EXPECT_NO_THROW(parse_json(text, "t"));
}

TEST(Json, FilesRoundTripAndMissingFilesAreNamed) {
  const std::string path =
      ::testing::TempDir() + "ctopt_json_test_" + std::to_string(getpid()) + ".json";
  const JsonValue v(JsonValue::Object{{"x", JsonValue::number_array({1.0 / 3.0, -2.0})}});
  save_json_file(path, v);
  EXPECT_EQ(load_json_file(path), v);
  std::remove(path.c_str());
  try {
    load_json_file(path);
    FAIL() << "no exception";
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot open '" + path + "'"), std::string::npos);
  }
  try {
    save_json_file("/nonexistent-dir/x.json", v);
    FAIL() << "no exception";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("cannot open '/nonexistent-dir/x.json' for writing"),
              std::string::npos);
  }
  // A parse error in a file names the file.
  {
    std::FILE* f = std::fopen(path.c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fputs("{\"x\": [1,,2]}", f);
    std::fclose(f);
  }
  try {
    load_json_file(path);
    FAIL() << "no exception";
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ":1:10: character ','"), std::string::npos)
        << e.what();
  }
  std::remove(path.c_str());
}

}  // namespace
}  // namespace ctopt
