// python/src/errors.hpp — how ctopt's errors reach Python (docs/PYTHON.md, "Errors").
//
//     ctopt::InvalidArgument, ctopt::DomainError, ctopt::ParseError  → ValueError (bad input)
//     FileError (below: a file that cannot be opened, read or written)  → OSError with errno and
//                                                                         the file name, so
//                                                                         FileNotFoundError etc.
//     SolveError (below: an estimate that did not converge)            → RuntimeError
//     any other std::exception                                          → RuntimeError
//
// The message is always the C++ message, unchanged.
#pragma once

#include <stdexcept>
#include <string>

namespace ctopt::python {

/// A file that cannot be opened, read or written: errno and the path.
class FileError : public std::runtime_error {
 public:
  /// `error` is the errno value, `path` the file, `message` the text (strerror and more).
  FileError(int error, std::string path, const std::string& message)
      : std::runtime_error(message), error_(error), path_(std::move(path)) {}
  /// The errno value.
  int error() const { return error_; }
  /// The file.
  const std::string& path() const { return path_; }

 private:
  int error_;
  std::string path_;
};

/// An estimate whose solve failed or did not converge (RuntimeError in Python).
class SolveError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The whole file at `path`; throws FileError (a directory: EISDIR).
std::string read_file(const std::string& path);

/// Writes `text` to `path` (created or truncated); throws FileError.
void write_file(const std::string& path, const std::string& text);

}  // namespace ctopt::python
