// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Reader, checker and writer of the linear problem format tron.linear.v1.
#include "tron/io/linear_problem.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>

#include "json_document.hpp"

namespace tron::io {
namespace {

using detail::Json;
using detail::join;

constexpr long long kMaxHorizon = 10'000'000;

std::string format_number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", value);
  return text;
}

std::string format_short(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", value);
  return text;
}

std::string count(int n, const char* singular, const char* plural) {
  return std::to_string(n) + " " + (n == 1 ? singular : plural);
}

// ---- semantic checks shared by the parser and validate() ------------------------------------

// Each check returns the first broken rule as "PATH: message", or an empty string.

std::string check_vector(const Eigen::VectorXd& v, const std::string& path, int size) {
  if (v.size() != size) {
    return path + ": expected " + count(size, "number", "numbers") + ", got " +
           std::to_string(v.size());
  }
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v(i))) return join(path, static_cast<std::size_t>(i)) + ": not a finite number";
  }
  return {};
}

std::string check_optional_vector(const Eigen::VectorXd& v, const std::string& path, int size) {
  return v.size() == 0 ? std::string() : check_vector(v, path, size);
}

std::string check_matrix(const Eigen::MatrixXd& m, const std::string& path, int rows, int cols) {
  if (m.rows() != rows) {
    return path + ": expected " + count(rows, "row", "rows") + ", got " + std::to_string(m.rows());
  }
  if (m.cols() != cols) {
    return path + ": expected " + count(cols, "column", "columns") + ", got " +
           std::to_string(m.cols());
  }
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    for (Eigen::Index c = 0; c < m.cols(); ++c) {
      if (!std::isfinite(m(r, c))) {
        return join(join(path, static_cast<std::size_t>(r)), static_cast<std::size_t>(c)) +
               ": not a finite number";
      }
    }
  }
  return {};
}

// Q must be symmetric (relative 1e-9) and positive semidefinite: the format is for convex
// problems, whose optimum a solver can certify and a user can check.
std::string check_weight_matrix(const Eigen::MatrixXd& q, const std::string& path, int n) {
  if (q.size() == 0) return {};
  if (std::string e = check_matrix(q, path, n, n); !e.empty()) return e;
  const double scale = std::max(1.0, q.cwiseAbs().maxCoeff());
  for (int r = 0; r < n; ++r) {
    for (int c = r + 1; c < n; ++c) {
      if (std::abs(q(r, c) - q(c, r)) > 1e-9 * scale) {
        return path + ": not symmetric (" + path + "[" + std::to_string(r) + "][" +
               std::to_string(c) + "] = " + format_number(q(r, c)) + " but " + path + "[" +
               std::to_string(c) + "][" + std::to_string(r) + "] = " + format_number(q(c, r)) +
               ")";
      }
    }
  }
  const Eigen::MatrixXd symmetric = 0.5 * (q + q.transpose());
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(symmetric, Eigen::EigenvaluesOnly);
  const double smallest = eigen.eigenvalues().minCoeff();
  if (eigen.info() != Eigen::Success || smallest < -1e-10 * scale) {
    return path + ": not positive semidefinite (smallest eigenvalue " + format_short(smallest) +
           "); the linear format describes convex problems";
  }
  return {};
}

std::string check_l1(const Eigen::VectorXd& w, const std::string& path, int size) {
  if (w.size() == 0) return {};
  if (std::string e = check_vector(w, path, size); !e.empty()) return e;
  for (Eigen::Index i = 0; i < w.size(); ++i) {
    if (w(i) < 0.0) {
      return join(path, static_cast<std::size_t>(i)) + ": L1 weight must be >= 0, got " +
             format_number(w(i));
    }
  }
  return {};
}

std::string check_max_terms(const std::vector<AffineMaxTermSpec>& terms,
                            const std::string& path,
                            int n,
                            int m,
                            bool terminal) {
  for (std::size_t k = 0; k < terms.size(); ++k) {
    const std::string term_path = join(path, k);
    if (terms[k].size() < 2) {
      return term_path + ": a max-term needs at least 2 pieces, got " +
             std::to_string(terms[k].size());
    }
    for (std::size_t j = 0; j < terms[k].size(); ++j) {
      const AffinePiece& piece = terms[k][j];
      const std::string piece_path = join(term_path, j);
      if (std::string e = check_optional_vector(piece.ax, join(piece_path, "ax"), n); !e.empty()) {
        return e;
      }
      if (terminal && piece.au.size() != 0) {
        return join(piece_path, "au") +
               ": not allowed in terminal pieces (the terminal cost depends on x only)";
      }
      if (std::string e = check_optional_vector(piece.au, join(piece_path, "au"), m); !e.empty()) {
        return e;
      }
      if (!std::isfinite(piece.b)) return join(piece_path, "b") + ": not a finite number";
    }
  }
  return {};
}

std::string check_bounds(const Eigen::VectorXd& lo,
                         const Eigen::VectorXd& hi,
                         const std::string& lo_path,
                         const std::string& hi_path,
                         int size) {
  for (const auto& [v, path] : {std::pair{&lo, &lo_path}, std::pair{&hi, &hi_path}}) {
    if (v->size() == 0) continue;
    if (v->size() != size) {
      return *path + ": expected " + count(size, "number", "numbers") + ", got " +
             std::to_string(v->size());
    }
    for (Eigen::Index i = 0; i < v->size(); ++i) {
      if (std::isnan((*v)(i))) return join(*path, static_cast<std::size_t>(i)) + ": NaN bound";
    }
  }
  if (lo.size() == 0 || hi.size() == 0) return {};
  for (Eigen::Index i = 0; i < lo.size(); ++i) {
    if (lo(i) > hi(i)) {
      return join(lo_path, static_cast<std::size_t>(i)) + ": " + format_number(lo(i)) + " > " +
             join(hi_path, static_cast<std::size_t>(i)) + " = " + format_number(hi(i)) +
             " (no value satisfies both bounds)";
    }
  }
  return {};
}

std::string check_constraints(const LinearConstraintsSpec& c, int n, int m) {
  if (std::string e = check_bounds(c.u_min, c.u_max, "constraints.u_min", "constraints.u_max", m);
      !e.empty()) {
    return e;
  }
  if (std::string e = check_bounds(c.x_min, c.x_max, "constraints.x_min", "constraints.x_max", n);
      !e.empty()) {
    return e;
  }
  for (std::size_t k = 0; k < c.linear.size(); ++k) {
    const std::string path = join("constraints.linear", k);
    const LinearConstraintRow& row = c.linear[k];
    if (std::string e = check_optional_vector(row.cx, join(path, "cx"), n); !e.empty()) return e;
    if (std::string e = check_optional_vector(row.cu, join(path, "cu"), m); !e.empty()) return e;
    if (!std::isfinite(row.d)) return join(path, "d") + ": not a finite number";
    const bool zero = (row.cx.size() == 0 || row.cx.isZero(0.0)) &&
                      (row.cu.size() == 0 || row.cu.isZero(0.0));
    if (zero && row.d < 0.0) {
      return path + ": cx and cu are zero and d = " + format_number(row.d) +
             " < 0: no trajectory satisfies 0 <= d";
    }
  }
  return {};
}

// ---- the parser ------------------------------------------------------------------------------

// An array of `size` numbers or nulls; null is -inf (lower bounds) or +inf (upper bounds).
Eigen::VectorXd read_bounds(const Json& value, const std::string& path, int size, double missing) {
  if (!value.is_array()) {
    detail::fail(path, "expected an array of numbers (or null for no bound), got " +
                           detail::type_word(value));
  }
  if (static_cast<int>(value.size()) != size) {
    detail::fail(path, "expected " + count(size, "number", "numbers") + ", got " +
                           std::to_string(value.size()));
  }
  Eigen::VectorXd v(size);
  for (int i = 0; i < size; ++i) {
    const Json& entry = value[static_cast<std::size_t>(i)];
    v(i) = entry.is_null() ? missing : detail::read_number(entry, join(path, static_cast<std::size_t>(i)));
  }
  return v;
}

LinearConstraintsSpec read_constraints(const Json& value, int n, int m) {
  detail::expect_object(value, "constraints");
  detail::check_fields(value, "constraints", {"u_min", "u_max", "x_min", "x_max", "linear"});
  constexpr double kInf = std::numeric_limits<double>::infinity();
  LinearConstraintsSpec c;
  if (value.contains("u_min")) c.u_min = read_bounds(value["u_min"], "constraints.u_min", m, -kInf);
  if (value.contains("u_max")) c.u_max = read_bounds(value["u_max"], "constraints.u_max", m, kInf);
  if (value.contains("x_min")) c.x_min = read_bounds(value["x_min"], "constraints.x_min", n, -kInf);
  if (value.contains("x_max")) c.x_max = read_bounds(value["x_max"], "constraints.x_max", n, kInf);
  if (value.contains("linear")) {
    const Json& rows = value["linear"];
    if (!rows.is_array()) {
      detail::fail("constraints.linear",
                   "expected an array of {cx, cu, d} objects, got " + detail::type_word(rows));
    }
    for (std::size_t k = 0; k < rows.size(); ++k) {
      const std::string path = join("constraints.linear", k);
      const Json& row = rows[k];
      detail::expect_object(row, path);
      detail::check_fields(row, path, {"cx", "cu", "d"});
      LinearConstraintRow r;
      if (row.contains("cx")) r.cx = detail::read_vector(row["cx"], join(path, "cx"), n);
      if (row.contains("cu")) r.cu = detail::read_vector(row["cu"], join(path, "cu"), m);
      if (!row.contains("d")) detail::fail(join(path, "d"), "missing required field");
      r.d = detail::read_number(row["d"], join(path, "d"));
      c.linear.push_back(std::move(r));
    }
  }
  return c;
}


std::vector<AffineMaxTermSpec> read_max_terms(const Json& value,
                                              const std::string& path,
                                              int n,
                                              int m,
                                              bool terminal) {
  if (!value.is_array()) {
    detail::fail(path, "expected an array of max-terms (arrays of pieces), got " +
                           detail::type_word(value));
  }
  std::vector<AffineMaxTermSpec> terms;
  terms.reserve(value.size());
  for (std::size_t k = 0; k < value.size(); ++k) {
    const Json& term = value[k];
    const std::string term_path = join(path, k);
    if (!term.is_array()) {
      detail::fail(term_path, "expected an array of pieces, got " + detail::type_word(term));
    }
    if (term.size() < 2) {
      detail::fail(term_path,
                   "a max-term needs at least 2 pieces, got " + std::to_string(term.size()));
    }
    AffineMaxTermSpec pieces;
    pieces.reserve(term.size());
    for (std::size_t j = 0; j < term.size(); ++j) {
      const Json& piece = term[j];
      const std::string piece_path = join(term_path, j);
      detail::expect_object(piece, piece_path);
      if (terminal && piece.contains("au")) {
        detail::fail(join(piece_path, "au"),
                     "not allowed in terminal pieces (the terminal cost depends on x only)");
      }
      if (terminal) {
        detail::check_fields(piece, piece_path, {"ax", "b"});
      } else {
        detail::check_fields(piece, piece_path, {"ax", "au", "b"});
      }
      AffinePiece p;
      if (piece.contains("ax")) p.ax = detail::read_vector(piece["ax"], join(piece_path, "ax"), n);
      if (piece.contains("au")) p.au = detail::read_vector(piece["au"], join(piece_path, "au"), m);
      if (piece.contains("b")) p.b = detail::read_number(piece["b"], join(piece_path, "b"));
      pieces.push_back(std::move(p));
    }
    terms.push_back(std::move(pieces));
  }
  return terms;
}

const Json& require(const Json& object, std::string_view name) {
  if (!object.contains(name)) detail::fail(std::string(name), "missing required field");
  return object[std::string(name)];
}

int read_horizon(const Json& value) {
  if (value.is_number_unsigned() && value.get<unsigned long long>() >
                                        static_cast<unsigned long long>(kMaxHorizon)) {
    detail::fail("horizon", "expected an integer in [1, " + std::to_string(kMaxHorizon) +
                                "], got " + value.dump());
  }
  if (!value.is_number_integer()) {
    detail::fail("horizon", "expected an integer >= 1, got " +
                                (value.is_number() ? value.dump() : detail::type_word(value)));
  }
  const long long horizon = value.get<long long>();
  if (horizon < 1 || horizon > kMaxHorizon) {
    detail::fail("horizon", "expected an integer in [1, " + std::to_string(kMaxHorizon) +
                                "], got " + std::to_string(horizon));
  }
  return static_cast<int>(horizon);
}

LinearProblemSpec spec_from_json(const Json& doc) {
  if (!doc.is_object()) {
    detail::fail("(document)", "expected a JSON object, got " + detail::type_word(doc));
  }
  detail::check_fields(doc, "",
                       {"format", "horizon", "x0", "A", "B", "c", "stage", "terminal", "constraints"});
  if (doc.contains("format")) {
    const Json& format = doc["format"];
    if (!format.is_string() || format.get<std::string>() != kLinearFormat) {
      detail::fail("format", "unsupported format " + format.dump() + " (expected \"" +
                                 std::string(kLinearFormat) + "\")");
    }
  }
  LinearProblemSpec spec;
  spec.horizon = read_horizon(require(doc, "horizon"));
  const Json& x0 = require(doc, "x0");
  const Json& a = require(doc, "A");
  const Json& b = require(doc, "B");
  spec.x0 = detail::read_vector(x0, "x0", -1);
  const int n = spec.state_dim();
  spec.A = detail::read_matrix(a, "A", n, n);
  spec.B = detail::read_matrix(b, "B", n, -1);
  const int m = spec.control_dim();
  if (doc.contains("c")) spec.c = detail::read_vector(doc["c"], "c", n);

  if (doc.contains("stage")) {
    const Json& stage = doc["stage"];
    detail::expect_object(stage, "stage");
    detail::check_fields(stage, "stage", {"Q", "R", "x_ref", "u_ref", "l1_x", "l1_u", "max_terms"});
    LinearStageSpec& s = spec.stage;
    if (stage.contains("Q")) s.Q = detail::read_matrix(stage["Q"], "stage.Q", n, n);
    if (stage.contains("R")) s.R = detail::read_matrix(stage["R"], "stage.R", m, m);
    if (stage.contains("x_ref")) s.x_ref = detail::read_vector(stage["x_ref"], "stage.x_ref", n);
    if (stage.contains("u_ref")) s.u_ref = detail::read_vector(stage["u_ref"], "stage.u_ref", m);
    if (stage.contains("l1_x")) s.l1_x = detail::read_vector(stage["l1_x"], "stage.l1_x", n);
    if (stage.contains("l1_u")) s.l1_u = detail::read_vector(stage["l1_u"], "stage.l1_u", m);
    if (stage.contains("max_terms")) {
      s.max_terms = read_max_terms(stage["max_terms"], "stage.max_terms", n, m, false);
    }
  }
  if (doc.contains("terminal")) {
    const Json& terminal = doc["terminal"];
    detail::expect_object(terminal, "terminal");
    detail::check_fields(terminal, "terminal", {"Q", "x_ref", "l1_x", "max_terms"});
    LinearTerminalSpec& s = spec.terminal;
    if (terminal.contains("Q")) s.Q = detail::read_matrix(terminal["Q"], "terminal.Q", n, n);
    if (terminal.contains("x_ref")) {
      s.x_ref = detail::read_vector(terminal["x_ref"], "terminal.x_ref", n);
    }
    if (terminal.contains("l1_x")) {
      s.l1_x = detail::read_vector(terminal["l1_x"], "terminal.l1_x", n);
    }
    if (terminal.contains("max_terms")) {
      s.max_terms = read_max_terms(terminal["max_terms"], "terminal.max_terms", n, m, true);
    }
  }
  if (doc.contains("constraints")) spec.constraints = read_constraints(doc["constraints"], n, m);
  if (std::string error = spec.validate(); !error.empty()) throw std::invalid_argument(error);
  return spec;
}

Json pieces_to_json(const std::vector<AffineMaxTermSpec>& terms) {
  Json out = Json::array();
  for (const AffineMaxTermSpec& term : terms) {
    Json pieces = Json::array();
    for (const AffinePiece& piece : term) {
      Json p = Json::object();
      if (piece.ax.size() != 0) p["ax"] = detail::to_json(piece.ax);
      if (piece.au.size() != 0) p["au"] = detail::to_json(piece.au);
      if (piece.b != 0.0) p["b"] = piece.b;
      pieces.push_back(std::move(p));
    }
    out.push_back(std::move(pieces));
  }
  return out;
}

}  // namespace

std::string LinearProblemSpec::validate() const {
  if (horizon < 1) return "horizon: expected an integer >= 1, got " + std::to_string(horizon);
  const int n = state_dim();
  if (n < 1) return "x0: expected at least 1 number, got 0";
  if (std::string e = check_vector(x0, "x0", n); !e.empty()) return e;
  if (std::string e = check_matrix(A, "A", n, n); !e.empty()) return e;
  if (B.rows() != n) {
    return "B: expected " + count(n, "row", "rows") + ", got " + std::to_string(B.rows());
  }
  const int m = control_dim();
  if (m < 1) return "B: expected at least 1 column, got 0";
  if (std::string e = check_matrix(B, "B", n, m); !e.empty()) return e;
  if (std::string e = check_optional_vector(c, "c", n); !e.empty()) return e;

  if (std::string e = check_weight_matrix(stage.Q, "stage.Q", n); !e.empty()) return e;
  if (std::string e = check_weight_matrix(stage.R, "stage.R", m); !e.empty()) return e;
  if (std::string e = check_optional_vector(stage.x_ref, "stage.x_ref", n); !e.empty()) return e;
  if (std::string e = check_optional_vector(stage.u_ref, "stage.u_ref", m); !e.empty()) return e;
  if (std::string e = check_l1(stage.l1_x, "stage.l1_x", n); !e.empty()) return e;
  if (std::string e = check_l1(stage.l1_u, "stage.l1_u", m); !e.empty()) return e;
  if (std::string e = check_max_terms(stage.max_terms, "stage.max_terms", n, m, false); !e.empty()) {
    return e;
  }
  if (std::string e = check_weight_matrix(terminal.Q, "terminal.Q", n); !e.empty()) return e;
  if (std::string e = check_optional_vector(terminal.x_ref, "terminal.x_ref", n); !e.empty()) {
    return e;
  }
  if (std::string e = check_l1(terminal.l1_x, "terminal.l1_x", n); !e.empty()) return e;
  if (std::string e = check_max_terms(terminal.max_terms, "terminal.max_terms", n, m, true);
      !e.empty()) {
    return e;
  }
  return check_constraints(constraints, n, m);
}

LinearProblemSpec parse_linear_problem(std::string_view json_text) {
  return spec_from_json(detail::parse_json(json_text));
}

LinearProblemSpec read_linear_problem(const std::string& path) {
  const std::string text = detail::read_text_file(path);
  try {
    return parse_linear_problem(text);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(path + ": " + e.what());
  }
}

std::string linear_problem_to_json(const LinearProblemSpec& spec) {
  Json doc = Json::object();
  doc["format"] = std::string(kLinearFormat);
  doc["horizon"] = spec.horizon;
  doc["x0"] = detail::to_json(spec.x0);
  doc["A"] = detail::matrix_rows_to_json(spec.A);
  doc["B"] = detail::matrix_rows_to_json(spec.B);
  if (spec.c.size() != 0) doc["c"] = detail::to_json(spec.c);
  Json stage = Json::object();
  const LinearStageSpec& s = spec.stage;
  if (s.Q.size() != 0) stage["Q"] = detail::matrix_rows_to_json(s.Q);
  if (s.R.size() != 0) stage["R"] = detail::matrix_rows_to_json(s.R);
  if (s.x_ref.size() != 0) stage["x_ref"] = detail::to_json(s.x_ref);
  if (s.u_ref.size() != 0) stage["u_ref"] = detail::to_json(s.u_ref);
  if (s.l1_x.size() != 0) stage["l1_x"] = detail::to_json(s.l1_x);
  if (s.l1_u.size() != 0) stage["l1_u"] = detail::to_json(s.l1_u);
  if (!s.max_terms.empty()) stage["max_terms"] = pieces_to_json(s.max_terms);
  doc["stage"] = std::move(stage);
  Json terminal = Json::object();
  const LinearTerminalSpec& f = spec.terminal;
  if (f.Q.size() != 0) terminal["Q"] = detail::matrix_rows_to_json(f.Q);
  if (f.x_ref.size() != 0) terminal["x_ref"] = detail::to_json(f.x_ref);
  if (f.l1_x.size() != 0) terminal["l1_x"] = detail::to_json(f.l1_x);
  if (!f.max_terms.empty()) terminal["max_terms"] = pieces_to_json(f.max_terms);
  doc["terminal"] = std::move(terminal);
  const LinearConstraintsSpec& k = spec.constraints;
  if (!k.empty()) {
    Json constraints = Json::object();
    if (k.u_min.size() != 0) constraints["u_min"] = detail::to_json(k.u_min);
    if (k.u_max.size() != 0) constraints["u_max"] = detail::to_json(k.u_max);
    if (k.x_min.size() != 0) constraints["x_min"] = detail::to_json(k.x_min);
    if (k.x_max.size() != 0) constraints["x_max"] = detail::to_json(k.x_max);
    if (!k.linear.empty()) {
      Json rows = Json::array();
      for (const LinearConstraintRow& row : k.linear) {
        Json r = Json::object();
        if (row.cx.size() != 0) r["cx"] = detail::to_json(row.cx);
        if (row.cu.size() != 0) r["cu"] = detail::to_json(row.cu);
        r["d"] = row.d;
        rows.push_back(std::move(r));
      }
      constraints["linear"] = std::move(rows);
    }
    doc["constraints"] = std::move(constraints);
  }
  return detail::dump_pretty(doc);
}

}  // namespace tron::io
