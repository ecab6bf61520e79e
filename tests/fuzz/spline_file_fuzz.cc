// Fuzz target: ctopt::parse_spline_json (ctopt/spline/spline_file.hpp). Property: the text either is a
// valid spline file — and then its JSON, written and parsed again, is the same spline file — or the
// parser throws ctopt::ParseError whose message starts with "<source>:<line>:<column>: ". Anything else is a finding.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "ctopt/core/error.hpp"
#include "ctopt/core/json.hpp"
#include "position.hpp"
#include "ctopt/spline/spline_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  ctopt::SplineFile file;
  try {
    file = ctopt::parse_spline_json(text, "fuzz.json");
  } catch (const ctopt::ParseError& e) {
    if (!ctopt::fuzz::names_line_and_column(e.what(), "fuzz.json")) std::abort();  // source:line:column:
    return 0;
  }
  const std::string written = ctopt::write_json(ctopt::spline_file_to_json(file));
  const ctopt::SplineFile again = ctopt::parse_spline_json(written, "written.json");  // must not throw
  if (ctopt::write_json(ctopt::spline_file_to_json(again)) != written) std::abort();
  return 0;
}
