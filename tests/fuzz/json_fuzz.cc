// Fuzz target: ctopt::parse_json (ctopt/core/json.hpp). Property: the text either parses — and then
// writing the value and parsing it again gives the same value — or parse_json throws
// ctopt::ParseError whose message starts with "<source>:<line>:<column>: ". Anything else is a finding.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "ctopt/core/error.hpp"
#include "ctopt/core/json.hpp"
#include "position.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  ctopt::JsonValue value;
  try {
    value = ctopt::parse_json(text, "fuzz.json");
  } catch (const ctopt::ParseError& e) {
    if (!ctopt::fuzz::names_line_and_column(e.what(), "fuzz.json")) std::abort();  // source:line:column:
    return 0;
  }
  const std::string written = ctopt::write_json(value);
  const ctopt::JsonValue again = ctopt::parse_json(written, "written.json");  // must not throw
  if (!(again == value)) std::abort();
  return 0;
}
