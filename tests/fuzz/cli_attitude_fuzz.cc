// Fuzz target: the command line of `ctopt attitude` (app/attitude_command.cc and its subcommands)
// with --dry-run appended, so that a valid configuration is checked and printed but not run (a
// subcommand that does not know --dry-run must reject it as a usage error before doing any work).
// Property: tests/fuzz/cli_fuzz_support.hpp (exit 0, 1 or 2 with a message naming the command).
#include <cstddef>
#include <cstdint>
#include <sstream>

#include "cli_fuzz_support.hpp"
#include "command.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  ctopt::fuzz::enter_sandbox();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> args = ctopt::fuzz::arguments_from_bytes(data, size);
  args.emplace_back("--dry-run");
  std::ostringstream out, err;
  const int code = ctopt::app::run_attitude(args, out, err);
  ctopt::fuzz::check_exit(code, out.str(), err.str(), "attitude");
  return 0;
}
