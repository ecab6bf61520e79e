// Fuzz target: the command line of `ctopt attitude` (app/attitude_command.cc and its subcommands)
// with --dry-run appended, so that a valid configuration is checked and printed but not run (a
// subcommand that does not know --dry-run must reject it as a usage error before doing any work).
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
  ctopt::fuzz::run_command(data, size, ctopt::app::run_attitude, "attitude", "--dry-run");
  return 0;
}
