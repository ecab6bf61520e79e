#include "ctopt/core/version.hpp"

namespace ctopt {

const char* version() { return CTOPT_VERSION_STRING; }

}  // namespace ctopt
