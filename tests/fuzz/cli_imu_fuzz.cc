// Fuzz target: the command line of `ctopt imu` (app/imu_command.cc) with --dry-run appended: the
// options are checked and the --input file is read (the sandbox's imu.csv, or a made-up name that
// must fail cleanly), nothing is estimated or written.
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
  ctopt::fuzz::run_command(data, size, ctopt::app::run_imu, "imu", "--dry-run");
  return 0;
}
