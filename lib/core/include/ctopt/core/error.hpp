/// \file
/// ctopt/core/error.hpp — the exception types every ctopt module throws.
///
/// ctopt reports bad input with exceptions whose message names the offending value and what was
/// expected, e.g. "S3::from_coeffs: quaternion norm 1.3 is not 1 (tolerance 1e-9); use
/// S3::project to normalize". Nothing returns NaN as if it were an answer.
///
///     ctopt::InvalidArgument  a value given by the caller is malformed or out of its valid range
///                             (derives from std::invalid_argument).
///     ctopt::DomainError      a mathematical function is undefined at its argument, e.g. log(-1) in S3
///                             (derives from std::domain_error).
///     ctopt::ParseError       a file or text could not be read; the message names file and line
///                             (derives from std::runtime_error).
#pragma once

#include <stdexcept>
#include <string>

namespace ctopt {

/// A caller-supplied value is malformed, non-finite or outside its valid range.
class InvalidArgument : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// A function is evaluated where it is mathematically undefined (e.g. S3 log at q = -1).
class DomainError : public std::domain_error {
 public:
  using std::domain_error::domain_error;
};

/// A file or text input could not be parsed; the message names the source and the position.
class ParseError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace ctopt
