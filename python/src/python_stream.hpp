// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// std::ostream onto a Python file-like object (sys.stdout by default), for the solvers' iteration
// logs and `tron.run`'s progress: whole lines are written under the GIL, which the solve itself
// may have released; a failing write is parked like a callback error (callbacks.hpp).
#pragma once

#include <pybind11/pybind11.h>

#include <initializer_list>
#include <memory>
#include <optional>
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

/// Runs `body` (a C++ solve or experiment run; returns a default-constructible value) inside a
/// CallbackError scope, without the GIL when `release_gil` (problems without Python parts),
/// then closes `sinks` (their last line written) and re-raises the first exception that a
/// Python callback, log or signal handler raised meanwhile. The common tail of tron.solve and
/// tron.run.
template <typename Body>
auto call_cpp(bool release_gil, std::initializer_list<LogSink*> sinks, Body&& body) {
  CallbackError::Scope scope;
  decltype(body()) out{};
  {
    std::optional<py::gil_scoped_release> release;
    if (release_gil) release.emplace();
    out = body();
  }
  for (LogSink* sink : sinks) *sink = LogSink();
  CallbackError::rethrow_if_pending();
  return out;
}

}  // namespace tron::python
