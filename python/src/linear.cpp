// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// tron.LinearProblem: the linear problem format of DESIGN.md section 4 (docs/problem-format.md)
// from keyword arguments or JSON. The arguments fill an io::LinearProblemSpec, which the io
// layer validates and turns into the problem, so every error is the CLI's, naming the field by
// its JSON path (`stage.Q: ...`).
#include <pybind11/stl.h>

#include <cmath>
#include <set>

#include "arrays.hpp"
#include "holders.hpp"
#include "tron/io/linear_problem.hpp"

namespace tron::python {

namespace {

struct LinearProblemHolder final : ProblemHolder {
  io::LinearProblemSpec spec;

  /// Builds problem and constraints from the spec (ValueError with the CLI's message when the
  /// spec is invalid). Every constraint, the control bounds included, goes to the augmented
  /// Lagrangian, as in `tron solve`; the problem carries the control bounds too.
  void build() {
    const std::string reason = spec.validate();
    if (!reason.empty()) throw py::value_error(reason);
    problem = std::make_shared<const ocp::Problem>(io::to_problem(spec));
    constraints = spec.constraints.empty()
                      ? nullptr
                      : std::make_shared<const ocp::Constraints>(io::to_constraints(spec, true));
  }

  /// The constraints of a LinearProblem are its spec's (to_json() writes them).
  void add_constraint(const ocp::Constraint&, bool, int) override {
    throw py::type_error("LinearProblem: the constraints are those of the linear format: pass "
                         "constraints= (or read them with from_json)");
  }
  void clear_constraints() override {
    throw py::type_error("LinearProblem: the constraints are those of the linear format: pass "
                         "constraints= (or read them with from_json)");
  }

  /// The bounds go into the spec (a side without a finite entry is left out), so that
  /// to_json() and the solve see the same problem.
  void set_control_bounds(const Eigen::VectorXd& u_min, const Eigen::VectorXd& u_max) override {
    auto side = [](const Eigen::VectorXd& v) {
      return v.array().isFinite().any() ? v : Eigen::VectorXd();
    };
    io::LinearProblemSpec previous = spec;
    spec.constraints.u_min = side(u_min);
    spec.constraints.u_max = side(u_max);
    try {
      build();
    } catch (...) {
      spec = std::move(previous);
      throw;
    }
  }
};

// Arrays of any size (sizes are the spec's validate()'s job, for identical messages); the
// dtype and ndim are checked here. Non-finite entries are left to validate() as well.
Eigen::MatrixXd spec_matrix(py::handle v, const std::string& path) {
  return v.is_none() ? Eigen::MatrixXd() : to_matrix(v, path, kAnySize, kAnySize, false);
}
Eigen::VectorXd spec_vector(py::handle v, const std::string& path) {
  return v.is_none() ? Eigen::VectorXd() : to_vector(v, path, kAnySize, false);
}

std::string join(const std::string& path, std::size_t k) { return path + "[" + std::to_string(k) + "]"; }

std::string type_name(py::handle v) { return py::str(py::type::of(v).attr("__name__")); }

void check_keys(const py::dict& d, const std::string& path, const std::set<std::string>& allowed) {
  for (auto item : d) {
    const std::string key = py::str(item.first);
    if (!allowed.count(key)) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw py::value_error((path.empty() ? key : path + "." + key) +
                            ": unknown field (expected one of: " + list + ")");
    }
  }
}

std::vector<io::AffineMaxTermSpec> spec_max_terms(py::handle value, const std::string& path,
                                                  bool terminal) {
  std::vector<io::AffineMaxTermSpec> terms;
  if (value.is_none()) return terms;
  if (!py::isinstance<py::sequence>(value) || py::isinstance<py::str>(value)) {
    throw py::value_error(path + ": expected a list of max-terms (lists of pieces), got " + type_name(value));
  }
  const auto outer = py::reinterpret_borrow<py::sequence>(value);
  for (std::size_t k = 0; k < outer.size(); ++k) {
    const py::object term = outer[k];
    const std::string term_path = join(path, k);
    if (!py::isinstance<py::sequence>(term) || py::isinstance<py::str>(term) || py::isinstance<py::dict>(term)) {
      throw py::value_error(term_path + ": expected a list of pieces, got " + type_name(term));
    }
    const auto pieces_seq = py::reinterpret_borrow<py::sequence>(term);
    io::AffineMaxTermSpec pieces;
    for (std::size_t j = 0; j < pieces_seq.size(); ++j) {
      const py::object piece = pieces_seq[j];
      const std::string piece_path = join(term_path, j);
      if (!py::isinstance<py::dict>(piece)) {
        throw py::value_error(piece_path + ": expected a dict with ax, au, b, got " + type_name(piece));
      }
      const auto d = py::reinterpret_borrow<py::dict>(piece);
      if (terminal && d.contains("au")) {
        throw py::value_error(piece_path + ".au: not allowed in terminal pieces (the terminal cost depends on x only)");
      }
      check_keys(d, piece_path, terminal ? std::set<std::string>{"ax", "b"} : std::set<std::string>{"ax", "au", "b"});
      io::AffinePiece p;
      if (d.contains("ax")) p.ax = spec_vector(d["ax"], piece_path + ".ax");
      if (d.contains("au")) p.au = spec_vector(d["au"], piece_path + ".au");
      if (d.contains("b")) p.b = to_double(d["b"], piece_path + ".b");
      pieces.push_back(std::move(p));
    }
    terms.push_back(std::move(pieces));
  }
  return terms;
}

// constraints=dict(u_min=, u_max=, x_min=, x_max=, linear=[dict(cx=, cu=, d=)]) as in the JSON
// format; bounds may hold +-inf (no bound: null in the file), checked by the spec's validate().
io::LinearConstraintsSpec spec_constraints(py::handle value) {
  io::LinearConstraintsSpec out;
  if (value.is_none()) return out;
  if (!py::isinstance<py::dict>(value)) {
    throw py::value_error("constraints: expected a dict with u_min, u_max, x_min, x_max, linear, got " +
                          type_name(value));
  }
  const auto d = py::reinterpret_borrow<py::dict>(value);
  check_keys(d, "constraints", {"u_min", "u_max", "x_min", "x_max", "linear"});
  auto get = [&](const char* key) -> py::object {
    return d.contains(key) ? py::object(d[key]) : py::object(py::none());
  };
  out.u_min = spec_vector(get("u_min"), "constraints.u_min");
  out.u_max = spec_vector(get("u_max"), "constraints.u_max");
  out.x_min = spec_vector(get("x_min"), "constraints.x_min");
  out.x_max = spec_vector(get("x_max"), "constraints.x_max");
  const py::object linear = get("linear");
  if (linear.is_none()) return out;
  if (!py::isinstance<py::sequence>(linear) || py::isinstance<py::str>(linear) || py::isinstance<py::dict>(linear)) {
    throw py::value_error("constraints.linear: expected a list of dicts with cx, cu, d, got " + type_name(linear));
  }
  const auto rows = py::reinterpret_borrow<py::sequence>(linear);
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const py::object row = rows[k];
    const std::string path = join("constraints.linear", k);
    if (!py::isinstance<py::dict>(row)) {
      throw py::value_error(path + ": expected a dict with cx, cu, d, got " + type_name(row));
    }
    const auto r = py::reinterpret_borrow<py::dict>(row);
    check_keys(r, path, {"cx", "cu", "d"});
    if (!r.contains("d")) throw py::value_error(path + ".d: missing required field");
    io::LinearConstraintRow spec_row;
    if (r.contains("cx")) spec_row.cx = spec_vector(r["cx"], path + ".cx");
    if (r.contains("cu")) spec_row.cu = spec_vector(r["cu"], path + ".cu");
    spec_row.d = to_double(r["d"], path + ".d");
    out.linear.push_back(std::move(spec_row));
  }
  return out;
}

std::shared_ptr<LinearProblemHolder> holder_from_spec(io::LinearProblemSpec spec, py::handle u0) {
  auto holder = std::make_shared<LinearProblemHolder>();
  holder->spec = std::move(spec);
  holder->build();
  holder->u0 = Eigen::MatrixXd::Zero(holder->problem->control_dim(), holder->problem->horizon());
  holder->name = "linear";
  if (!u0.is_none()) {
    holder->u0 = trajectory_from_numpy(u0, "u0", holder->problem->horizon(), holder->problem->control_dim());
  }
  return holder;
}

py::object optional_array(const Eigen::MatrixXd& m) {
  return m.size() == 0 ? py::object(py::none()) : py::object(matrix_to_numpy(m));
}
py::object optional_array(const Eigen::VectorXd& v) {
  return v.size() == 0 ? py::object(py::none()) : py::object(vector_to_numpy(v));
}

// Bounds as arrays (+-inf where the file has null), None where absent.
py::object constraints_to_dict(const io::LinearConstraintsSpec& c) {
  if (c.empty()) return py::none();
  py::dict d;
  d["u_min"] = optional_array(c.u_min);
  d["u_max"] = optional_array(c.u_max);
  d["x_min"] = optional_array(c.x_min);
  d["x_max"] = optional_array(c.x_max);
  py::list rows;
  for (const auto& row : c.linear) {
    py::dict r;
    r["cx"] = optional_array(row.cx);
    r["cu"] = optional_array(row.cu);
    r["d"] = row.d;
    rows.append(r);
  }
  d["linear"] = rows;
  return d;
}

py::list max_terms_to_list(const std::vector<io::AffineMaxTermSpec>& terms, bool terminal) {
  py::list out;
  for (const auto& term : terms) {
    py::list pieces;
    for (const auto& piece : term) {
      py::dict d;
      if (piece.ax.size()) d["ax"] = vector_to_numpy(piece.ax);
      if (!terminal && piece.au.size()) d["au"] = vector_to_numpy(piece.au);
      d["b"] = piece.b;
      pieces.append(d);
    }
    out.append(pieces);
  }
  return out;
}

}  // namespace

void bind_linear(py::module_& m) {
  py::class_<LinearProblemHolder, ProblemHolder, std::shared_ptr<LinearProblemHolder>>(m, "LinearProblem", R"doc(
A problem of the linear format (the JSON format of `tron solve`, docs/problem-format.md):
x_{t+1} = A x_t + B u_t + c, stage cost (x-x_ref)'Q(x-x_ref) + (u-u_ref)'R(u-u_ref)
+ l1_x'|x| + l1_u'|u| + sum_k max_j(ax_kj'x + au_kj'u + b_kj) (no factor 1/2), terminal cost
terminal = dict(Q=, x_ref=, l1_x=, max_terms=) on x_T. max_terms is a list of max-terms, each a
list of >= 2 pieces dict(ax=, au=, b=). Missing fields are zeros. constraints = dict(u_min=,
u_max=, x_min=, x_max=, linear=[dict(cx=, cu=, d=)]): u_min <= u_t <= u_max (t < T),
x_min <= x_t <= x_max (t = 1..T), cx'x_t + cu'u_t <= d (t < T); bound entries +-inf for no bound;
tron.solve then runs the augmented Lagrangian with the chosen solver inside, as `tron solve`. Errors are ValueError with the
CLI's message, naming the field by its JSON path (e.g. 'stage.Q: expected 3 rows, got 2').)doc")
      .def(py::init([](py::handle A, py::handle B, py::handle x0, int horizon, py::handle c,
                       py::handle Q, py::handle R, py::handle x_ref, py::handle u_ref,
                       py::handle l1_x, py::handle l1_u, py::handle max_terms, py::handle terminal,
                       py::handle constraints, py::handle u0) {
             io::LinearProblemSpec spec;
             spec.horizon = horizon;
             spec.x0 = to_vector(x0, "x0", kAnySize, false);
             spec.A = to_matrix(A, "A", kAnySize, kAnySize, false);
             spec.B = to_matrix(B, "B", kAnySize, kAnySize, false);
             spec.c = spec_vector(c, "c");
             spec.stage.Q = spec_matrix(Q, "stage.Q");
             spec.stage.R = spec_matrix(R, "stage.R");
             spec.stage.x_ref = spec_vector(x_ref, "stage.x_ref");
             spec.stage.u_ref = spec_vector(u_ref, "stage.u_ref");
             spec.stage.l1_x = spec_vector(l1_x, "stage.l1_x");
             spec.stage.l1_u = spec_vector(l1_u, "stage.l1_u");
             spec.stage.max_terms = spec_max_terms(max_terms, "stage.max_terms", false);
             if (!terminal.is_none()) {
               if (!py::isinstance<py::dict>(terminal)) {
                 throw py::value_error("terminal: expected a dict with Q, x_ref, l1_x, max_terms, got " + type_name(terminal));
               }
               const auto d = py::reinterpret_borrow<py::dict>(terminal);
               check_keys(d, "terminal", {"Q", "x_ref", "l1_x", "max_terms"});
               auto get = [&](const char* key) -> py::object {
                 return d.contains(key) ? py::object(d[key]) : py::object(py::none());
               };
               spec.terminal.Q = spec_matrix(get("Q"), "terminal.Q");
               spec.terminal.x_ref = spec_vector(get("x_ref"), "terminal.x_ref");
               spec.terminal.l1_x = spec_vector(get("l1_x"), "terminal.l1_x");
               spec.terminal.max_terms = spec_max_terms(get("max_terms"), "terminal.max_terms", true);
             }
             spec.constraints = spec_constraints(constraints);
             return holder_from_spec(std::move(spec), u0);
           }),
           py::arg("A"), py::arg("B"), py::arg("x0"), py::arg("horizon"), py::kw_only(),
           py::arg("c") = py::none(), py::arg("Q") = py::none(), py::arg("R") = py::none(),
           py::arg("x_ref") = py::none(), py::arg("u_ref") = py::none(), py::arg("l1_x") = py::none(),
           py::arg("l1_u") = py::none(), py::arg("max_terms") = py::none(),
           py::arg("terminal") = py::none(), py::arg("constraints") = py::none(),
           py::arg("u0") = py::none())
      .def_static("from_json", [](py::object source) {
             std::string text;
             if (py::isinstance<py::str>(source)) {
               text = source.cast<std::string>();
               const auto first = text.find_first_not_of(" \t\r\n");
               if (first != std::string::npos && text[first] == '{') {
                 return holder_from_spec(io::parse_linear_problem(text), py::none());
               }
               return holder_from_spec(io::read_linear_problem(text), py::none());
             }
             // pathlib.Path and other os.PathLike objects.
             const std::string path = py::str(py::module_::import("os").attr("fspath")(source));
             return holder_from_spec(io::read_linear_problem(path), py::none());
           }, py::arg("path_or_text"),
           "A LinearProblem from a JSON file (path or os.PathLike) or JSON text (a str starting with '{'), "
           "read by the same reader as `tron solve`.")
      .def("to_json", [](const LinearProblemHolder& p) { return io::linear_problem_to_json(p.spec); },
           "The JSON text of the problem (from_json of it gives the same problem).")
      .def_property_readonly("A", [](const LinearProblemHolder& p) { return matrix_to_numpy(p.spec.A); })
      .def_property_readonly("B", [](const LinearProblemHolder& p) { return matrix_to_numpy(p.spec.B); })
      .def_property_readonly("c", [](const LinearProblemHolder& p) { return optional_array(p.spec.c); })
      .def_property_readonly("stage", [](const LinearProblemHolder& p) {
             py::dict d;
             d["Q"] = optional_array(p.spec.stage.Q);
             d["R"] = optional_array(p.spec.stage.R);
             d["x_ref"] = optional_array(p.spec.stage.x_ref);
             d["u_ref"] = optional_array(p.spec.stage.u_ref);
             d["l1_x"] = optional_array(p.spec.stage.l1_x);
             d["l1_u"] = optional_array(p.spec.stage.l1_u);
             d["max_terms"] = max_terms_to_list(p.spec.stage.max_terms, false);
             return d;
           }, "The stage fields (None where absent), as in the JSON format.")
      .def_property_readonly("terminal", [](const LinearProblemHolder& p) {
             py::dict d;
             d["Q"] = optional_array(p.spec.terminal.Q);
             d["x_ref"] = optional_array(p.spec.terminal.x_ref);
             d["l1_x"] = optional_array(p.spec.terminal.l1_x);
             d["max_terms"] = max_terms_to_list(p.spec.terminal.max_terms, true);
             return d;
           }, "The terminal fields (None where absent), as in the JSON format.")
      .def_property_readonly("constraints", [](const LinearProblemHolder& p) { return constraints_to_dict(p.spec.constraints); },
           "The constraints fields (None where absent; +-inf for null bound entries), or None without constraints.");
}


}  // namespace tron::python
