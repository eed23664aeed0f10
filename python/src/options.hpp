// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Solver options from Python keyword arguments, by the C++ field names: a table of fields per
// Options struct with a setter (type-checked: TypeError naming the field) and a getter (for
// tron.default_options). Value rules are the C++ validate()'s (ValueError).
#pragma once

#include <pybind11/pybind11.h>

#include <functional>
#include <string>
#include <vector>

namespace tron::python {

namespace py = pybind11;

template <typename Options>
struct OptionField {
  std::string name;
  std::function<void(Options&, py::handle, const std::string& where)> set;
  std::function<py::object(const Options&)> get;
};

template <typename Options>
using OptionTable = std::vector<OptionField<Options>>;

/// Reads an int option (a Python int, not a bool). TypeError naming `where` otherwise.
int option_int(py::handle value, const std::string& where);
/// Reads a float option (a Python int or float, not a bool; inf allowed, NaN refused).
double option_double(py::handle value, const std::string& where);
/// Reads a bool option (a Python bool or numpy bool).
bool option_bool(py::handle value, const std::string& where);

/// Applies `options` (a dict or kwargs) to `target` field by field; TypeError for an unknown
/// name, listing the valid ones. `what` prefixes messages ("solve(solver='tron')").
template <typename Options>
void apply_options(const OptionTable<Options>& table, Options& target, const py::dict& options,
                   const std::string& what) {
  for (auto item : options) {
    const std::string key = py::str(item.first);
    const OptionField<Options>* field = nullptr;
    for (const auto& f : table) {
      if (f.name == key) field = &f;
    }
    if (!field) {
      std::string valid;
      for (const auto& f : table) valid += (valid.empty() ? "" : ", ") + f.name;
      throw py::type_error(what + " got an unexpected keyword argument '" + key +
                           "' (options: " + valid + ")");
    }
    field->set(target, item.second, key);
  }
}

template <typename Options>
py::dict options_to_dict(const OptionTable<Options>& table, const Options& options) {
  py::dict out;
  for (const auto& f : table) out[py::str(f.name)] = f.get(options);
  return out;
}

}  // namespace tron::python
