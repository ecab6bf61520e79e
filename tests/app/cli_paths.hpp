// tests/app/cli_paths.hpp — the built `ctopt` program and the app/ source folder, for the CLI tests.
//
// Defined in cli_paths.cc, which tests/app/CMakeLists.txt generates into the build folder: as
// compile definitions of the test files themselves these paths made every such object differ from
// clone to clone, so ccache never reused them in a fresh clone (docs/BUILDING.md, "Objects that
// named the checkout").
#pragma once

namespace ctopt::test_support {

/// The `ctopt` program of this build (CMake's $<TARGET_FILE:ctopt_cli>).
const char* cli_path();
/// The folder of the `ctopt` program's sources, app/ of the checkout.
const char* app_source_dir();

}  // namespace ctopt::test_support
