// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// std::ostream onto a Python file-like object (sys.stdout by default), for the solvers' iteration
// logs and `tron.run`'s progress: whole lines are written under the GIL, which the solve itself
// may have released; a failing write is parked like a callback error (callbacks.hpp).
#pragma once

#include <pybind11/pybind11.h>

#include <memory>
#include <ostream>
#include <streambuf>
#include <string>

#include "callbacks.hpp"

namespace tron::python {

namespace py = pybind11;

/// A streambuf that writes complete lines to a Python file-like object (sys.stdout by default),
/// taking the GIL for each line; errors are parked like callback errors.
class PythonLineBuffer final : public std::streambuf {
 public:
  explicit PythonLineBuffer(py::object target) : target_(std::move(target)) {}
  ~PythonLineBuffer() override {
    flush_line();
    py::gil_scoped_acquire gil;
    target_ = py::object();
  }

 protected:
  int_type overflow(int_type ch) override {
    if (ch == traits_type::eof()) return traits_type::not_eof(ch);
    line_.push_back(static_cast<char>(ch));
    if (ch == '\n') flush_line();
    return ch;
  }
  std::streamsize xsputn(const char* s, std::streamsize count) override {
    for (std::streamsize k = 0; k < count; ++k) overflow(traits_type::to_int_type(s[k]));
    return count;
  }
  int sync() override {
    flush_line();
    return 0;
  }

 private:
  void flush_line() {
    if (line_.empty()) return;
    guarded_call([&] { target_.attr("write")(line_); });
    line_.clear();
  }

  py::object target_;
  std::string line_;
};

/// The log option: None/False (silent), True (sys.stdout) or an object with write(str).
struct LogSink {
  std::unique_ptr<PythonLineBuffer> buffer;
  std::unique_ptr<std::ostream> stream;

  void set(py::handle value, const std::string& where) {
    buffer.reset();
    stream.reset();
    if (value.is_none() || (py::isinstance<py::bool_>(value) && !value.cast<bool>())) return;
    py::object target;
    if (py::isinstance<py::bool_>(value)) {
      target = py::module_::import("sys").attr("stdout");
    } else if (py::hasattr(value, "write")) {
      target = py::reinterpret_borrow<py::object>(value);
    } else {
      throw py::type_error(where + ": expected None, a bool or an object with write(str)");
    }
    buffer = std::make_unique<PythonLineBuffer>(target);
    stream = std::make_unique<std::ostream>(buffer.get());
  }
};

}  // namespace tron::python
