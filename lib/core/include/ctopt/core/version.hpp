/// \file
/// ctopt/core/version.hpp — the library version.
#pragma once

namespace ctopt {

/// The ctopt version as "major.minor.patch".
const char* version();

}  // namespace ctopt
