#include "ctopt/core/json.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <system_error>

#include "ctopt/core/error.hpp"
#include "ctopt/core/format.hpp"

namespace ctopt {

// ---- JsonValue -------------------------------------------------------------------------------

JsonValue::JsonValue(Object o) {
  for (std::size_t i = 0; i < o.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (o[i].first == o[j].first)
        throw InvalidArgument("JsonValue: duplicate object key \"" + o[i].first + "\"");
  data_ = std::move(o);
}

JsonValue JsonValue::number_array(const std::vector<double>& xs) {
  Array a;
  a.reserve(xs.size());
  for (double x : xs) a.emplace_back(x);
  return JsonValue(std::move(a));
}

const char* json_type_name(JsonValue::Type type) {
  switch (type) {
    case JsonValue::Type::kNull: return "null";
    case JsonValue::Type::kBool: return "boolean";
    case JsonValue::Type::kNumber: return "number";
    case JsonValue::Type::kString: return "string";
    case JsonValue::Type::kArray: return "array";
    case JsonValue::Type::kObject: return "object";
  }
  return "?";
}

namespace {
std::string with_article(const char* noun) {
  return (noun[0] == 'a' || noun[0] == 'o' ? "an " : "a ") + std::string(noun);
}
[[noreturn]] void wrong_type(JsonValue::Type actual, const char* expected) {
  throw InvalidArgument("JsonValue: value is " + with_article(json_type_name(actual)) +
                        ", expected " + with_article(expected));
}
}  // namespace

bool JsonValue::as_bool() const {
  if (!is_bool()) wrong_type(type(), "boolean");
  return std::get<bool>(data_);
}
double JsonValue::as_number() const {
  if (!is_number()) wrong_type(type(), "number");
  return std::get<double>(data_);
}
const std::string& JsonValue::as_string() const {
  if (!is_string()) wrong_type(type(), "string");
  return std::get<std::string>(data_);
}
const JsonValue::Array& JsonValue::as_array() const {
  if (!is_array()) wrong_type(type(), "array");
  return std::get<Array>(data_);
}
const JsonValue::Object& JsonValue::as_object() const {
  if (!is_object()) wrong_type(type(), "object");
  return std::get<Object>(data_);
}

const JsonValue* JsonValue::find(std::string_view key) const {
  for (const auto& [k, v] : as_object())
    if (k == key) return &v;
  return nullptr;
}

// ---- parser ----------------------------------------------------------------------------------

namespace {

class Parser {
 public:
  Parser(std::string_view text, std::string_view source) : text_(text), source_(source) {}

  JsonValue parse_document() {
    skip_whitespace();
    JsonValue v = parse_value(0);
    skip_whitespace();
    if (pos_ != text_.size()) fail(describe_here(), "end of input after the top-level value");
    return v;
  }

 private:
  std::string_view text_;
  std::string_view source_;
  std::size_t pos_ = 0;
  int line_ = 1;
  int column_ = 1;

  [[noreturn]] void fail(const std::string& found, const std::string& expected) const {
    fail_at(line_, column_, found, expected);
  }
  [[noreturn]] void fail_at(int line, int column, const std::string& found,
                            const std::string& expected) const {
    throw ParseError(std::string(source_) + ":" + std::to_string(line) + ":" +
                     std::to_string(column) + ": " + found + ", expected " + expected);
  }

  bool at_end() const { return pos_ >= text_.size(); }
  char peek() const { return text_[pos_]; }

  /// Human-readable description of the character at the current position.
  std::string describe_here() const {
    if (at_end()) return "end of input";
    const auto c = static_cast<unsigned char>(peek());
    if (c >= 0x20 && c < 0x7f) return std::string("character '") + static_cast<char>(c) + "'";
    static const char* kHex = "0123456789abcdef";
    return std::string("byte 0x") + kHex[c >> 4] + kHex[c & 15];
  }

  void advance() {
    if (text_[pos_] == '\n') {
      ++line_;
      column_ = 1;
    } else {
      ++column_;
    }
    ++pos_;
  }

  void skip_whitespace() {
    while (!at_end()) {
      const char c = peek();
      if (c == ' ' || c == '\t' || c == '\n' || c == '\r')
        advance();
      else
        break;
    }
  }

  void expect_literal(std::string_view word) {
    const int line = line_, column = column_;
    for (char c : word) {
      if (at_end() || peek() != c)
        fail_at(line, column, at_end() ? "end of input inside a literal" : describe_here(),
                "the literal '" + std::string(word) + "'");
      advance();
    }
  }

  JsonValue parse_value(int depth) {
    if (at_end()) fail("end of input", "a value (object, array, string, number, true, false, null)");
    const int line = line_, column = column_;
    JsonValue v;
    switch (peek()) {
      case '{': v = parse_object(depth + 1); break;
      case '[': v = parse_array(depth + 1); break;
      case '"': v = JsonValue(parse_string()); break;
      case 't': expect_literal("true"); v = JsonValue(true); break;
      case 'f': expect_literal("false"); v = JsonValue(false); break;
      case 'n': expect_literal("null"); break;
      default:
        if (peek() == '-' || (peek() >= '0' && peek() <= '9')) {
          v = JsonValue(parse_number());
        } else {
          fail(describe_here(), "a value (object, array, string, number, true, false, null)");
        }
    }
    v.set_position(line, column);
    return v;
  }

  void check_depth(int depth) const {
    if (depth > JsonValue::kMaxDepth)
      fail("nesting depth " + std::to_string(depth),
           "at most " + std::to_string(JsonValue::kMaxDepth) + " nested arrays/objects");
  }

  JsonValue parse_array(int depth) {
    check_depth(depth);
    advance();  // '['
    JsonValue::Array elements;
    skip_whitespace();
    if (!at_end() && peek() == ']') {
      advance();
      return JsonValue(std::move(elements));
    }
    for (;;) {
      skip_whitespace();
      elements.push_back(parse_value(depth));
      skip_whitespace();
      if (at_end()) fail("end of input inside an array", "',' or ']'");
      if (peek() == ',') {
        advance();
        skip_whitespace();
        if (!at_end() && peek() == ']') fail("']' after ','", "a value (no trailing commas)");
        continue;
      }
      if (peek() == ']') {
        advance();
        return JsonValue(std::move(elements));
      }
      fail(describe_here(), "',' or ']' in an array");
    }
  }

  JsonValue parse_object(int depth) {
    check_depth(depth);
    advance();  // '{'
    JsonValue::Object members;
    skip_whitespace();
    if (!at_end() && peek() == '}') {
      advance();
      return JsonValue(std::move(members));
    }
    for (;;) {
      skip_whitespace();
      if (at_end()) fail("end of input inside an object", "a member name (a string)");
      if (peek() != '"') {
        if (peek() == '}') fail("'}' after ','", "a member name (no trailing commas)");
        fail(describe_here(), "a member name (a string in double quotes)");
      }
      const int key_line = line_, key_column = column_;
      std::string key = parse_string();
      for (const auto& m : members)
        if (m.first == key)
          fail_at(key_line, key_column, "duplicate key \"" + key + "\"",
                  "each member name at most once per object");
      skip_whitespace();
      if (at_end()) fail("end of input inside an object", "':' after the member name");
      if (peek() != ':') fail(describe_here(), "':' after the member name \"" + key + "\"");
      advance();
      skip_whitespace();
      JsonValue value = parse_value(depth);
      members.emplace_back(std::move(key), std::move(value));
      skip_whitespace();
      if (at_end()) fail("end of input inside an object", "',' or '}'");
      if (peek() == ',') {
        advance();
        continue;
      }
      if (peek() == '}') {
        advance();
        return JsonValue(std::move(members));
      }
      fail(describe_here(), "',' or '}' in an object");
    }
  }

  static void append_utf8(std::string& out, unsigned cp) {
    if (cp < 0x80) {
      out += static_cast<char>(cp);
    } else if (cp < 0x800) {
      out += static_cast<char>(0xC0 | (cp >> 6));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    } else if (cp < 0x10000) {
      out += static_cast<char>(0xE0 | (cp >> 12));
      out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    } else {
      out += static_cast<char>(0xF0 | (cp >> 18));
      out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
      out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    }
  }

  unsigned parse_hex4() {
    unsigned value = 0;
    for (int i = 0; i < 4; ++i) {
      if (at_end()) fail("end of input in a \\u escape", "4 hexadecimal digits");
      const char c = peek();
      unsigned d;
      if (c >= '0' && c <= '9')
        d = static_cast<unsigned>(c - '0');
      else if (c >= 'a' && c <= 'f')
        d = static_cast<unsigned>(c - 'a' + 10);
      else if (c >= 'A' && c <= 'F')
        d = static_cast<unsigned>(c - 'A' + 10);
      else
        fail(describe_here(), "a hexadecimal digit in a \\u escape");
      value = value * 16 + d;
      advance();
    }
    return value;
  }

  std::string parse_string() {
    const int line = line_, column = column_;
    advance();  // opening quote
    std::string out;
    for (;;) {
      if (at_end())
        fail_at(line, column, "unterminated string", "a closing '\"' before the end of input");
      const char c = peek();
      if (c == '"') {
        advance();
        return out;
      }
      if (static_cast<unsigned char>(c) < 0x20)
        fail(describe_here() + " (a raw control character) in a string",
             "an escape such as \\n or \\u00XX");
      if (c != '\\') {
        out += c;
        advance();
        continue;
      }
      advance();  // backslash
      if (at_end()) fail("end of input after '\\'", "an escape character");
      const char e = peek();
      switch (e) {
        case '"': out += '"'; break;
        case '\\': out += '\\'; break;
        case '/': out += '/'; break;
        case 'b': out += '\b'; break;
        case 'f': out += '\f'; break;
        case 'n': out += '\n'; break;
        case 'r': out += '\r'; break;
        case 't': out += '\t'; break;
        case 'u': {
          advance();
          unsigned cp = parse_hex4();
          if (cp >= 0xD800 && cp <= 0xDBFF) {
            if (at_end() || peek() != '\\')
              fail(describe_here() + " after a high surrogate \\u" + hex(cp),
                   "a low surrogate escape \\uDC00..\\uDFFF");
            advance();
            if (at_end() || peek() != 'u')
              fail(describe_here() + " after a high surrogate",
                   "a low surrogate escape \\uDC00..\\uDFFF");
            advance();
            const unsigned low = parse_hex4();
            if (low < 0xDC00 || low > 0xDFFF)
              fail("\\u" + hex(low) + " after a high surrogate",
                   "a low surrogate escape \\uDC00..\\uDFFF");
            cp = 0x10000 + ((cp - 0xD800) << 10) + (low - 0xDC00);
          } else if (cp >= 0xDC00 && cp <= 0xDFFF) {
            fail("unpaired low surrogate \\u" + hex(cp), "a high surrogate \\uD800..\\uDBFF first");
          }
          append_utf8(out, cp);
          continue;  // parse_hex4 already advanced
        }
        default:
          fail("invalid escape '\\" + std::string(1, e) + "'",
               "one of \\\" \\\\ \\/ \\b \\f \\n \\r \\t \\uXXXX");
      }
      advance();
    }
  }

  static std::string hex(unsigned v) {
    static const char* kHex = "0123456789ABCDEF";
    std::string s(4, '0');
    for (int i = 3; i >= 0; --i, v >>= 4) s[static_cast<std::size_t>(i)] = kHex[v & 15];
    return s;
  }

  /// For a syntactically valid JSON number: the decimal exponent of its leading nonzero digit
  /// (e.g. 2 for 123.4, -3 for 0.00123e0, 301 for 1e301); 0 for zero.
  static long decimal_magnitude(std::string_view token) {
    std::size_t i = token.front() == '-' ? 1 : 0;
    long int_digits = 0, leading_fraction_zeros = 0;
    bool nonzero_seen = false;
    for (; i < token.size() && token[i] >= '0' && token[i] <= '9'; ++i) {
      if (token[i] != '0') nonzero_seen = true;
      if (nonzero_seen) ++int_digits;
    }
    if (i < token.size() && token[i] == '.') {
      for (++i; i < token.size() && token[i] >= '0' && token[i] <= '9'; ++i) {
        if (nonzero_seen) continue;
        if (token[i] != '0')
          nonzero_seen = true;
        else
          ++leading_fraction_zeros;
      }
    }
    if (!nonzero_seen) return 0;
    long exponent = 0;
    if (i < token.size() && (token[i] == 'e' || token[i] == 'E')) {
      ++i;
      const bool negative = token[i] == '-';
      if (token[i] == '+' || token[i] == '-') ++i;
      for (; i < token.size(); ++i) {
        exponent = exponent * 10 + (token[i] - '0');
        if (exponent > 100000) break;  // far outside the range either way
      }
      if (negative) exponent = -exponent;
    }
    const long lead = int_digits > 0 ? int_digits - 1 : -(leading_fraction_zeros + 1);
    return lead + exponent;
  }

  bool digit_here() const { return !at_end() && peek() >= '0' && peek() <= '9'; }

  double parse_number() {
    const int line = line_, column = column_;
    const std::size_t start = pos_;
    if (peek() == '-') advance();
    if (!digit_here()) fail(describe_here() + " after '-'", "a digit");
    if (peek() == '0') {
      advance();
      if (digit_here())
        fail_at(line, column, "a number with a leading zero", "no leading zeros (JSON numbers)");
    } else {
      while (digit_here()) advance();
    }
    if (!at_end() && peek() == '.') {
      advance();
      if (!digit_here()) fail(describe_here() + " after the decimal point", "a digit");
      while (digit_here()) advance();
    }
    if (!at_end() && (peek() == 'e' || peek() == 'E')) {
      advance();
      if (!at_end() && (peek() == '+' || peek() == '-')) advance();
      if (!digit_here()) fail(describe_here() + " in the exponent", "a digit");
      while (digit_here()) advance();
    }
    const std::string_view token = text_.substr(start, pos_ - start);
    double value = 0.0;
    const auto result = std::from_chars(token.data(), token.data() + token.size(), value);
    if (result.ec == std::errc::result_out_of_range) {
      // from_chars reports overflow and underflow alike (leaving value unset): tell them apart
      // by the decimal exponent of the leading significant digit.
      if (decimal_magnitude(token) > 0)
        fail_at(line, column, "number " + std::string(token) + " out of the range of double",
                "a magnitude below 1.8e308");
      value = token.front() == '-' ? -0.0 : 0.0;  // underflow: rounds to zero
    } else if (result.ec != std::errc() || result.ptr != token.data() + token.size()) {
      fail_at(line, column, "malformed number " + std::string(token), "a JSON number");
    }
    return value;
  }
};

}  // namespace

JsonValue parse_json(std::string_view text, std::string_view source_name) {
  return Parser(text, source_name).parse_document();
}

std::string read_text_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ParseError("cannot open '" + path + "' for reading");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw ParseError("error while reading '" + path + "'");
  return buffer.str();
}

JsonValue load_json_file(const std::string& path) { return parse_json(read_text_file(path), path); }

// ---- writer ----------------------------------------------------------------------------------

namespace {

void write_string(std::string& out, const std::string& s) {
  static const char* kHex = "0123456789abcdef";
  out += '"';
  for (char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    switch (ch) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\b': out += "\\b"; break;
      case '\f': out += "\\f"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      default:
        if (c < 0x20) {
          out += "\\u00";
          out += kHex[c >> 4];
          out += kHex[c & 15];
        } else {
          out += ch;
        }
    }
  }
  out += '"';
}

bool is_scalar(const JsonValue& v) { return !v.is_array() && !v.is_object(); }

void newline(std::string& out, int indent, int level) {
  out += '\n';
  out.append(static_cast<std::size_t>(indent * level), ' ');
}

void write_value(std::string& out, const JsonValue& v, int indent, int level) {
  switch (v.type()) {
    case JsonValue::Type::kNull: out += "null"; return;
    case JsonValue::Type::kBool: out += v.as_bool() ? "true" : "false"; return;
    case JsonValue::Type::kNumber: {
      const double x = v.as_number();
      if (!std::isfinite(x))
        throw InvalidArgument("write_json: number " + format_double(x) +
                              " cannot be written, expected a finite number (JSON has no NaN/inf)");
      out += format_double(x);
      return;
    }
    case JsonValue::Type::kString: write_string(out, v.as_string()); return;
    case JsonValue::Type::kArray: {
      const auto& a = v.as_array();
      bool inline_array = indent < 0;
      if (!inline_array) {
        inline_array = true;
        for (const auto& e : a) inline_array = inline_array && is_scalar(e);
      }
      out += '[';
      for (std::size_t i = 0; i < a.size(); ++i) {
        if (i) out += indent < 0 ? "," : (inline_array ? ", " : ",");
        if (!inline_array) newline(out, indent, level + 1);
        write_value(out, a[i], indent, level + 1);
      }
      if (!inline_array && !a.empty()) newline(out, indent, level);
      out += ']';
      return;
    }
    case JsonValue::Type::kObject: {
      const auto& o = v.as_object();
      out += '{';
      for (std::size_t i = 0; i < o.size(); ++i) {
        if (i) out += ',';
        if (indent >= 0) newline(out, indent, level + 1);
        write_string(out, o[i].first);
        out += indent < 0 ? ":" : ": ";
        write_value(out, o[i].second, indent, level + 1);
      }
      if (indent >= 0 && !o.empty()) newline(out, indent, level);
      out += '}';
      return;
    }
  }
}

}  // namespace

std::string write_json(const JsonValue& value, int indent) {
  std::string out;
  write_value(out, value, indent, 0);
  if (indent >= 0) out += '\n';
  return out;
}

void save_json_file(const std::string& path, const JsonValue& value, int indent) {
  const std::string text = write_json(value, indent);
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  if (!file) throw InvalidArgument("cannot open '" + path + "' for writing");
  file << text;
  file.flush();
  if (!file) throw InvalidArgument("error while writing '" + path + "'");
}

}  // namespace ctopt
