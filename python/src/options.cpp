// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The keyword tables of the solvers' options, generated from option_lists.hpp (one field maker
// per kind), the typed readers, and the unknown-keyword message with its closest valid name.
#include "options.hpp"

#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>

#include "arrays.hpp"
#include "option_lists.hpp"

namespace tron::python {

// ---------------------------------------------------------------------------- readers

int option_int(py::handle value, const std::string& where) {
  if (py::isinstance<py::bool_>(value) || !py::isinstance<py::int_>(value)) {
    // numpy integers are not Python ints but index-able.
    if (!py::isinstance<py::bool_>(value) && PyIndex_Check(value.ptr())) {
      return py::int_(py::reinterpret_borrow<py::object>(value));
    }
    throw py::type_error(where + ": expected an int, got " +
                         std::string(py::str(py::type::of(value).attr("__name__"))));
  }
  return value.cast<int>();
}

double option_double(py::handle value, const std::string& where) {
  const bool number = (py::isinstance<py::float_>(value) || py::isinstance<py::int_>(value) ||
                       PyFloat_Check(value.ptr()) || PyIndex_Check(value.ptr()) ||
                       py::hasattr(value, "__float__")) &&
                      !py::isinstance<py::bool_>(value) && !py::isinstance<py::str>(value);
  if (!number) {
    throw py::type_error(where + ": expected a float, got " +
                         std::string(py::str(py::type::of(value).attr("__name__"))));
  }
  const double v = py::float_(py::reinterpret_borrow<py::object>(value));
  if (std::isnan(v)) throw py::value_error(where + ": must not be NaN");
  return v;
}

bool option_bool(py::handle value, const std::string& where) {
  if (py::isinstance<py::bool_>(value)) return value.cast<bool>();
  if (py::hasattr(value, "dtype") && std::string(py::str(value.attr("dtype"))) == "bool") {
    return py::bool_(py::reinterpret_borrow<py::object>(value));
  }
  throw py::type_error(where + ": expected a bool, got " +
                       std::string(py::str(py::type::of(value).attr("__name__"))));
}

// ---------------------------------------------------------------------------- unknown names

namespace {

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

}  // namespace

std::string closest_name(const std::string& key, const std::vector<std::string>& names) {
  const std::size_t limit = std::max<std::size_t>(2, (key.size() + 2) / 3);
  std::string best;
  std::size_t best_distance = limit + 1;
  for (const auto& name : names) {
    std::size_t d = edit_distance(key, name);
    if (!key.empty() && name.compare(0, key.size(), key) == 0) d = std::min(d, limit);
    if (d < best_distance) {
      best_distance = d;
      best = name;
    }
  }
  return best;
}

std::string unknown_keyword_message(const std::string& what, const std::string& key,
                                    const std::vector<std::string>& names, const std::string& noun) {
  std::string message = what + " got an unexpected keyword argument '" + key + "'";
  const std::string closest = closest_name(key, names);
  if (!closest.empty()) message += "; did you mean '" + closest + "'?";
  std::string valid;
  for (const auto& name : names) valid += (valid.empty() ? "" : ", ") + name;
  return message + " (" + noun + ": " + valid + ")";
}

// ---------------------------------------------------------------------------- field makers

namespace {

// Where a table is used: its solve's extras (null for default_options) and the solver named in
// the messages of nested dicts.
struct TableContext {
  SolveExtras* extras = nullptr;
  std::string solver;
  bool nested = false;  // inside `inner` / `admm`: no reporting fields
};

template <typename O>
void add_field(OptionTable<O>& table, OptionField<O> field) {
  table.push_back(std::move(field));
}

template <typename O, typename T>
void add_int(OptionTable<O>& table, const char* name, T O::*member) {
  add_field<O>(table, {name, [member](O& o, py::handle v, const std::string& w) { o.*member = option_int(v, w); },
                       [member](const O& o) -> py::object { return py::int_(o.*member); }});
}

template <typename O>
void add_double(OptionTable<O>& table, const char* name, double O::*member) {
  add_field<O>(table, {name, [member](O& o, py::handle v, const std::string& w) { o.*member = option_double(v, w); },
                       [member](const O& o) -> py::object { return py::float_(o.*member); }});
}

template <typename O>
void add_bool(OptionTable<O>& table, const char* name, bool O::*member) {
  add_field<O>(table, {name, [member](O& o, py::handle v, const std::string& w) { o.*member = option_bool(v, w); },
                       [member](const O& o) -> py::object { return py::bool_(o.*member); }});
}

template <typename O>
void add_vector(OptionTable<O>& table, const char* name, Eigen::VectorXd O::*member) {
  add_field<O>(table, {name,
                       [member](O& o, py::handle v, const std::string& w) {
                         o.*member = v.is_none() ? Eigen::VectorXd() : to_vector(v, w, kAnySize);
                       },
                       [member](const O& o) -> py::object {
                         if ((o.*member).size() == 0) return py::none();
                         return vector_to_numpy(o.*member);
                       }});
}

OptionTable<solvers::IlqrOptions> ilqr_table(const TableContext& context);
OptionTable<solvers::AdmmOptions> admm_table(const TableContext& context);
OptionTable<core::ScheduleOptions> schedule_table(const TableContext& context);

// A nested Options struct given as a dict of its fields (`inner`, `admm`).
template <typename O, typename Nested, typename Table>
void add_nested(OptionTable<O>& table, const char* name, Nested O::*member, const TableContext& context,
                Table make_table, const char* type_name) {
  TableContext nested{nullptr, context.solver, true};
  add_field<O>(table,
               {name,
                [member, nested, make_table, type_name, label = std::string(name)](
                    O& o, py::handle v, const std::string& w) {
                  if (!py::isinstance<py::dict>(v)) {
                    throw py::type_error(w + ": expected a dict of " + type_name + " fields");
                  }
                  apply_options(make_table(nested), o.*member, py::reinterpret_borrow<py::dict>(v),
                                "solve(solver='" + nested.solver + "') option '" + label + "'");
                },
                [member, nested, make_table](const O& o) -> py::object {
                  return options_to_dict(make_table(nested), o.*member);
                }});
}

template <typename O>
void add_log(OptionTable<O>& table, const char* name, const TableContext& context) {
  if (context.nested) return;
  SolveExtras* extras = context.extras;
  add_field<O>(table, {name,
                       [extras](O&, py::handle v, const std::string& w) {
                         if (extras) extras->log.set(v, w);
                       },
                       [](const O&) -> py::object { return py::none(); }});
}

template <typename O>
void add_callback(OptionTable<O>& table, const char* name, const TableContext& context) {
  if (context.nested) return;
  SolveExtras* extras = context.extras;
  add_field<O>(table, {name,
                       [extras](O&, py::handle v, const std::string& w) {
                         if (!v.is_none() && !PyCallable_Check(v.ptr())) {
                           throw py::type_error(w + ": expected a callable or None");
                         }
                         if (extras) extras->callback = py::reinterpret_borrow<py::object>(v);
                       },
                       [](const O&) -> py::object { return py::none(); }});
}

// One X-macro entry -> one add_* call (Fixed fields are not keywords).
#define TRON_PYTHON_FIELD_Int(type, name) add_int(table, #name, &O::name);
#define TRON_PYTHON_FIELD_Double(type, name) add_double(table, #name, &O::name);
#define TRON_PYTHON_FIELD_Bool(type, name) add_bool(table, #name, &O::name);
#define TRON_PYTHON_FIELD_Vector(type, name) add_vector(table, #name, &O::name);
#define TRON_PYTHON_FIELD_Ilqr(type, name) \
  add_nested(table, #name, &O::name, context, &ilqr_table, "IlqrOptions");
#define TRON_PYTHON_FIELD_Admm(type, name) \
  add_nested(table, #name, &O::name, context, &admm_table, "AdmmOptions");
#define TRON_PYTHON_FIELD_Schedule(type, name) \
  add_nested(table, #name, &O::name, context, &schedule_table, "ScheduleOptions");
#define TRON_PYTHON_FIELD_Verbosity(type, name) \
  if (!context.nested) add_int(table, #name, &O::name);
#define TRON_PYTHON_FIELD_Log(type, name) add_log(table, #name, context);
#define TRON_PYTHON_FIELD_Callback(type, name) add_callback(table, #name, context);
#define TRON_PYTHON_FIELD_Fixed(type, name)
#define TRON_PYTHON_FIELD(kind, type, name) TRON_PYTHON_FIELD_##kind(type, name)

OptionTable<core::ScheduleOptions> schedule_table([[maybe_unused]] const TableContext& context) {
  using O = core::ScheduleOptions;
  OptionTable<O> table;
  TRON_PYTHON_SCHEDULE_OPTIONS(TRON_PYTHON_FIELD)
  return table;
}

OptionTable<solvers::IlqrOptions> ilqr_table(const TableContext& context) {
  using O = solvers::IlqrOptions;
  OptionTable<O> table;
  TRON_PYTHON_ILQR_OPTIONS(TRON_PYTHON_FIELD)
  return table;
}

OptionTable<solvers::TronIlqrOptions> tron_table(const TableContext& context) {
  using O = solvers::TronIlqrOptions;
  OptionTable<O> table;
  TRON_PYTHON_TRON_OPTIONS(TRON_PYTHON_FIELD)
  return table;
}

OptionTable<solvers::AdmmOptions> admm_table(const TableContext& context) {
  using O = solvers::AdmmOptions;
  OptionTable<O> table;
  TRON_PYTHON_ADMM_OPTIONS(TRON_PYTHON_FIELD)
  return table;
}

OptionTable<solvers::AugmentedLagrangianOptions> augmented_lagrangian_table(const TableContext& context) {
  using O = solvers::AugmentedLagrangianOptions;
  OptionTable<O> table;
  TRON_PYTHON_AUGMENTED_LAGRANGIAN_OPTIONS(TRON_PYTHON_FIELD)
  return table;
}

#undef TRON_PYTHON_FIELD

}  // namespace

OptionTable<solvers::IlqrOptions> ilqr_fields(SolveExtras* extras) {
  return ilqr_table({extras, "ilqr", false});
}

OptionTable<solvers::TronIlqrOptions> tron_fields(SolveExtras* extras) {
  return tron_table({extras, "tron", false});
}

OptionTable<solvers::AdmmOptions> admm_fields(SolveExtras* extras) {
  return admm_table({extras, "admm", false});
}

OptionTable<solvers::AugmentedLagrangianOptions> constrained_fields(SolveExtras* extras,
                                                                   const std::string& solver) {
  return augmented_lagrangian_table({extras, solver, false});
}

void bind_options(py::module_& m) {
  m.def("_unknown_keyword_message", &unknown_keyword_message, py::arg("what"), py::arg("key"), py::arg("names"),
        py::arg("noun") = "options",
        "The TypeError message of an unknown keyword, naming the closest valid name (tron._keywords).");
}

py::dict option_lists() {
  py::dict out;
#define TRON_PYTHON_LIST_ENTRY(kind, type, name) fields.append(py::make_tuple(#name, #kind, #type));
#define TRON_PYTHON_LIST(Struct, LIST) \
  {                                    \
    py::list fields;                   \
    LIST(TRON_PYTHON_LIST_ENTRY)       \
    out[#Struct] = fields;             \
  }
  TRON_PYTHON_LIST(ScheduleOptions, TRON_PYTHON_SCHEDULE_OPTIONS)
  TRON_PYTHON_LIST(IlqrOptions, TRON_PYTHON_ILQR_OPTIONS)
  TRON_PYTHON_LIST(TronIlqrOptions, TRON_PYTHON_TRON_OPTIONS)
  TRON_PYTHON_LIST(AdmmOptions, TRON_PYTHON_ADMM_OPTIONS)
  TRON_PYTHON_LIST(AugmentedLagrangianOptions, TRON_PYTHON_AUGMENTED_LAGRANGIAN_OPTIONS)
#undef TRON_PYTHON_LIST
#undef TRON_PYTHON_LIST_ENTRY
  return out;
}

}  // namespace tron::python
