// app/build_paths.hpp — the paths CMake knows when it configures the build: the plot script in the
// source tree and where `cmake --install` puts it (app/attitude_plot_command.cc looks for it there).
//
// They are defined in one generated file, build_paths.cc in the build folder (from build_paths.cc.in),
// instead of as compile definitions of the files that use them: a definition that holds the
// checkout's path makes the object differ from clone to clone, so ccache could never reuse it in a
// fresh clone (docs/BUILDING.md, "Objects that named the checkout"). The generated file is tiny.
#pragma once

namespace ctopt::app {

/// scripts/plot_results.py in the source tree this program was built from.
const char* plot_script_source_path();
/// <install prefix>/share/ctopt/plot_results.py, where `cmake --install` puts the script.
const char* plot_script_installed_path();

}  // namespace ctopt::app
