// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Solver options from Python keyword arguments, by the C++ field names: a table of fields per
// Options struct, generated from option_lists.hpp, each with a setter (type-checked: TypeError
// naming the field) and a getter (for tron.default_options). Value rules are the C++
// validate()'s (ValueError). An unknown name raises TypeError naming it and the closest valid one.
#pragma once

#include <pybind11/pybind11.h>

#include <functional>
#include <string>
#include <vector>

#include "python_stream.hpp"

namespace tron::solvers {
struct IlqrOptions;
struct TronIlqrOptions;
struct AdmmOptions;
struct AugmentedLagrangianOptions;
}  // namespace tron::solvers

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

/// The valid name closest to `key` by edit distance, or "" when none is close (at most
/// max(2, (|key| + 2) / 3) edits, or `key` a prefix of the name).
std::string closest_name(const std::string& key, const std::vector<std::string>& names);

/// "<what> got an unexpected keyword argument 'key'; did you mean 'closest'? (<noun>: ...)":
/// the message of an unknown keyword.
std::string unknown_keyword_message(const std::string& what, const std::string& key,
                                    const std::vector<std::string>& names,
                                    const std::string& noun = "options");

/// Applies `options` (a dict or kwargs) to `target` field by field; TypeError for an unknown
/// name (unknown_keyword_message). `what` prefixes messages ("solve(solver='tron')").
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
      std::vector<std::string> names;
      for (const auto& f : table) names.push_back(f.name);
      throw py::type_error(unknown_keyword_message(what, key, names));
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

/// What a solve needs beyond the Options struct (Python objects kept alive for its duration),
/// written by the `log` and `callback` fields.
struct SolveExtras {
  LogSink log;
  py::object callback = py::none();
};

/// The keyword tables of the solvers (every field of option_lists.hpp but the Fixed ones).
/// `extras` receives log and callback (null: they are accepted and ignored, as for
/// tron.default_options); `solver` names the solve in messages of the nested dicts.
OptionTable<solvers::IlqrOptions> ilqr_fields(SolveExtras* extras);
OptionTable<solvers::TronIlqrOptions> tron_fields(SolveExtras* extras);
OptionTable<solvers::AdmmOptions> admm_fields(SolveExtras* extras);
/// Problems with constraints: AugmentedLagrangianOptions (the inner method is the `solver`).
OptionTable<solvers::AugmentedLagrangianOptions> constrained_fields(SolveExtras* extras,
                                                                   const std::string& solver);

/// tron._tron._unknown_keyword_message (the constructors' keyword check, python/tron/_keywords.py).
void bind_options(py::module_& m);

/// {"IlqrOptions": [(name, kind), ...], ...}: option_lists.hpp as Python data, for the test
/// that compares it with the C++ headers (tron._testing.option_lists).
py::dict option_lists();

}  // namespace tron::python
