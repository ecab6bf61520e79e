// Fuzz target: the command line of `ctopt eval` (app/eval_command.cc), run for real on the
// sandbox's spline.json and times.txt.
// Property: tests/fuzz/cli_fuzz_support.hpp (exit 0, 1 or 2 with a message naming the command).
#include <cstddef>
#include <cstdint>

#include "cli_fuzz_support.hpp"
#include "command.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  ctopt::fuzz::enter_sandbox();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ctopt::fuzz::run_command(data, size, ctopt::app::run_eval, "eval");
  return 0;
}
