/// \file
/// ctopt/expr/print.hpp — expressions as readable infix text, for debugging residuals.
///
/// to_string(e) prints e in infix form, e.g. "(y - normalize(C_SB * rotate(q(t=12.5), b_I)))":
/// variables and named constants by name, unnamed constants by value, shared subexpressions by name
/// (or in [brackets]). operator<< does the same.
#pragma once

#include <ostream>
#include <sstream>
#include <string>

#include "ctopt/expr/node.hpp"

namespace ctopt::expr {

/// The infix text of an expression.
template <Expression E>
std::string to_string(const E& e) {
  std::ostringstream os;
  e.print(os);
  return os.str();
}

/// Writes the infix text of an expression.
template <Expression E>
std::ostream& operator<<(std::ostream& os, const E& e) {
  e.print(os);
  return os;
}

}  // namespace ctopt::expr
