// python/src/errors.cc — see errors.hpp.
#include "errors.hpp"

#include <Python.h>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <pybind11/pybind11.h>

#include "bindings.hpp"
#include "ctopt/core/error.hpp"

namespace ctopt::python {

namespace py = pybind11;

namespace {

[[noreturn]] void throw_file_error(int error, const std::string& path, const char* what) {
  if (error == 0) error = EIO;
  throw FileError(error, path, std::string(what) + " '" + path + "': " + std::strerror(error));
}

}  // namespace

std::string read_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw_file_error(EISDIR, path, "cannot read");
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw_file_error(errno, path, "cannot open");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw_file_error(errno, path, "cannot read");
  return buffer.str();
}

void write_file(const std::string& path, const std::string& text) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw_file_error(EISDIR, path, "cannot write");
  errno = 0;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw_file_error(errno, path, "cannot open");
  out << text;
  out.flush();
  if (!out) throw_file_error(errno, path, "cannot write");
}

void bind_errors(py::module_&) {
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const FileError& e) {
      // OSError(errno, message, filename) becomes FileNotFoundError, PermissionError, ... by errno.
      py::object error = py::reinterpret_steal<py::object>(PyObject_CallFunction(
          PyExc_OSError, "isN", e.error(), e.what(), PyUnicode_DecodeFSDefault(e.path().c_str())));
      if (!error) throw py::error_already_set();
      PyErr_SetObject(reinterpret_cast<PyObject*>(Py_TYPE(error.ptr())), error.ptr());
    } catch (const SolveError& e) {
      PyErr_SetString(PyExc_RuntimeError, e.what());
    } catch (const ParseError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const InvalidArgument& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const DomainError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
}

}  // namespace ctopt::python
