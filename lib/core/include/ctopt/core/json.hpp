/// \file
/// ctopt/core/json.hpp — a small, strict JSON value type with a parser and a writer.
///
/// ctopt stores splines (and later other results) as JSON files. This is our own minimal
/// implementation of RFC 8259, strict on input so that a malformed file is reported instead of
/// half-read:
///
///  * values: null, true, false, numbers, strings, arrays, objects;
///  * numbers follow the JSON grammar exactly (no leading '+', no leading zeros, no "NaN"/"Infinity",
///    no hexadecimal) and are converted to double with std::from_chars (correctly rounded); a number
///    outside the range of double is an error, not infinity;
///  * strings accept the JSON escapes: a backslash followed by a quotation mark, a backslash, a
///    slash, one of `b f n r t`, or `u` and four hex digits (surrogate pairs are combined and the
///    result stored as UTF-8); raw control characters (< 0x20) are rejected;
///  * objects keep their members in file order; a duplicate key is an error;
///  * no comments, no trailing commas, nothing but whitespace after the top-level value;
///  * nesting deeper than JsonValue::kMaxDepth is rejected (protects the recursive parser).
///
/// Every parse error throws ctopt::ParseError with the message
/// `"<source>:<line>:<column>: <what was found>, expected <what was expected>"`
/// where `<source>` is the name given by the caller (usually the file name), lines and columns count
/// from 1 and columns count bytes. Each parsed value remembers its line and column, so that code
/// validating the content (e.g. ctopt/spline/spline_file.hpp) can point at the offending value too.
///
/// The writer prints numbers with full round-trip precision (ctopt::format_double), so
/// parse(write(v)) reproduces every double bit for bit; non-finite numbers cannot be written
/// (ctopt::InvalidArgument). With an indent > 0 the output is pretty-printed, and arrays whose
/// elements are all scalars stay on one line (vectors and knot lists read naturally).
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

namespace ctopt {

/// One JSON value (null, boolean, number, string, array or object) with its source position.
class JsonValue {
 public:
  /// The kind of a JSON value.
  enum class Type { kNull, kBool, kNumber, kString, kArray, kObject };
  /// The elements of an array, in order.
  using Array = std::vector<JsonValue>;
  /// Members in file order (keys are unique).
  using Object = std::vector<std::pair<std::string, JsonValue>>;
  /// Maximum nesting depth of arrays and objects accepted by parse_json.
  static constexpr int kMaxDepth = 256;

  /// null.
  JsonValue() = default;
  /// A boolean.
  JsonValue(bool b) : data_(b) {}  // NOLINT(google-explicit-constructor)
  /// A number.
  JsonValue(double x) : data_(x) {}  // NOLINT(google-explicit-constructor)
  /// A number (int converts exactly).
  JsonValue(int x) : data_(static_cast<double>(x)) {}  // NOLINT(google-explicit-constructor)
  /// A string (UTF-8).
  JsonValue(std::string s) : data_(std::move(s)) {}  // NOLINT(google-explicit-constructor)
  /// A string (UTF-8).
  JsonValue(const char* s) : data_(std::string(s)) {}  // NOLINT(google-explicit-constructor)
  /// An array.
  JsonValue(Array a) : data_(std::move(a)) {}  // NOLINT(google-explicit-constructor)
  /// An object; throws ctopt::InvalidArgument naming the key if a key occurs twice.
  JsonValue(Object o);  // NOLINT(google-explicit-constructor)

  /// An array of numbers.
  static JsonValue number_array(const std::vector<double>& xs);

  /// The kind of value held.
  Type type() const { return static_cast<Type>(data_.index()); }
  bool is_null() const { return type() == Type::kNull; }      ///< true for null
  bool is_bool() const { return type() == Type::kBool; }      ///< true for a boolean
  bool is_number() const { return type() == Type::kNumber; }  ///< true for a number
  bool is_string() const { return type() == Type::kString; }  ///< true for a string
  bool is_array() const { return type() == Type::kArray; }    ///< true for an array
  bool is_object() const { return type() == Type::kObject; }  ///< true for an object

  /// The boolean; throws ctopt::InvalidArgument naming the actual type otherwise (likewise below).
  bool as_bool() const;
  /// The number.
  double as_number() const;
  /// The string.
  const std::string& as_string() const;
  /// The elements of an array.
  const Array& as_array() const;
  /// The members of an object, in file order.
  const Object& as_object() const;

  /// For an object: the member named key, or nullptr if there is none (throws if not an object).
  const JsonValue* find(std::string_view key) const;

  /// Line of the value's first character in the parsed text (1-based; 0 if not parsed).
  int line() const { return line_; }
  /// Column (byte) of the value's first character in the parsed text (1-based; 0 if not parsed).
  int column() const { return column_; }
  /// Sets the source position (used by the parser).
  void set_position(int line, int column) {
    line_ = line;
    column_ = column;
  }

  /// Structural equality (positions are ignored; numbers compare with ==).
  friend bool operator==(const JsonValue& a, const JsonValue& b) { return a.data_ == b.data_; }

 private:
  std::variant<std::nullptr_t, bool, double, std::string, Array, Object> data_{nullptr};
  int line_ = 0;
  int column_ = 0;
};

/// "null", "boolean", "number", "string", "array" or "object".
const char* json_type_name(JsonValue::Type type);

/// Parses one JSON text (see the header comment for the accepted grammar). `source_name` (e.g. the
/// file name) prefixes every error message: throws ctopt::ParseError
/// "<source>:<line>:<column>: <found>, expected <expected>".
JsonValue parse_json(std::string_view text, std::string_view source_name);

/// Reads and parses the file at `path`; throws ctopt::ParseError naming the file if it cannot be
/// read or parsed.
JsonValue load_json_file(const std::string& path);

/// Writes a JSON text. indent < 0: compact, one line; indent ≥ 0: members and non-scalar array
/// elements on their own lines, indented by `indent` spaces per level (scalar arrays stay on one
/// line). Numbers use ctopt::format_double (round-trip exact); throws ctopt::InvalidArgument for a
/// non-finite number. Pretty output ends with a newline.
std::string write_json(const JsonValue& value, int indent = 2);

/// Writes write_json(value, indent) to the file at `path`; throws ctopt::InvalidArgument naming
/// the path if the file cannot be written.
void save_json_file(const std::string& path, const JsonValue& value, int indent = 2);

/// Reads a whole file into a string; throws ctopt::ParseError "cannot open '<path>'..." on failure.
std::string read_text_file(const std::string& path);

}  // namespace ctopt
