// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Writer and reader of the result file tron.result.v1.
#include "tron/io/result_json.hpp"

#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>

#include "json_document.hpp"

namespace tron::io {
namespace {

using detail::Json;
using detail::join;
using detail::number_or_null;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

const std::set<std::string>& standard_fields() {
  static const std::set<std::string> fields = {
      "format", "status", "message", "solver", "objective", "initial_objective", "iterations",
      "inner_iterations", "line_search_steps", "rejected_steps", "time_s", "setup_time_s",
      "time_breakdown_s", "lower_bound", "gap", "stationarity", "max_violation", "x", "u",
      "history", "duals"};
  return fields;
}

Json record_to_json(const core::IterationRecord& r) {
  Json row = Json::object();
  row["iter"] = r.iteration;
  row["objective"] = number_or_null(r.objective);
  row["eta"] = number_or_null(r.eta);
  row["stat"] = number_or_null(r.stationarity);
  row["inner"] = r.inner_iterations;
  row["step"] = number_or_null(r.step_norm);
  row["time_s"] = number_or_null(r.time_s);
  if (std::isfinite(r.lower_bound)) row["lower_bound"] = r.lower_bound;
  if (std::isfinite(r.gap)) row["gap"] = r.gap;
  if (std::isfinite(r.rho)) row["rho"] = r.rho;
  if (std::isfinite(r.max_violation)) row["max_violation"] = r.max_violation;
  return row;
}

Json duals_to_json(const ocp::DualWeights& duals) {
  Json stage = Json::array();
  for (int t = 0; t < duals.horizon(); ++t) {
    Json terms = Json::array();
    for (int i = 0; i < duals.num_stage_terms(); ++i) terms.push_back(detail::to_json(duals.theta(t, i)));
    stage.push_back(std::move(terms));
  }
  Json terminal = Json::array();
  for (int i = 0; i < duals.num_terminal_terms(); ++i) {
    terminal.push_back(detail::to_json(duals.theta(duals.horizon(), i)));
  }
  Json out = Json::object();
  out["stage"] = std::move(stage);
  out["terminal"] = std::move(terminal);
  return out;
}

bool has_duals(const ocp::DualWeights& duals) {
  return duals.horizon() > 0 && duals.flat().size() > 0;
}

// ---- reading -------------------------------------------------------------------------------

double number_or_nan(const Json& value, const std::string& path) {
  if (value.is_null()) return kNaN;
  if (!value.is_number()) detail::fail(path, "expected a number or null, got " + detail::type_word(value));
  return value.get<double>();
}

int read_int(const Json& doc, const char* name, int fallback) {
  if (!doc.contains(name)) return fallback;
  const Json& value = doc[name];
  if (!value.is_number_integer()) {
    detail::fail(name, "expected an integer, got " + detail::type_word(value));
  }
  return value.get<int>();
}

double read_optional(const Json& doc, const char* name) {
  return doc.contains(name) ? number_or_nan(doc[name], name) : kNaN;
}

std::string read_string(const Json& doc, const char* name) {
  if (!doc.contains(name)) return {};
  const Json& value = doc[name];
  if (!value.is_string()) detail::fail(name, "expected a string, got " + detail::type_word(value));
  return value.get<std::string>();
}

// A trajectory: an array of `columns` arrays of equal size (numbers or null) -> size x columns.
Eigen::MatrixXd read_trajectory(const Json& value, const std::string& path) {
  if (!value.is_array()) detail::fail(path, "expected an array of arrays, got " + detail::type_word(value));
  const std::size_t columns = value.size();
  Eigen::Index rows = 0;
  for (std::size_t c = 0; c < columns; ++c) {
    const Json& column = value[c];
    const std::string column_path = join(path, c);
    if (!column.is_array()) {
      detail::fail(column_path, "expected an array of numbers, got " + detail::type_word(column));
    }
    if (c == 0) rows = static_cast<Eigen::Index>(column.size());
    if (static_cast<Eigen::Index>(column.size()) != rows) {
      detail::fail(column_path, "expected " + std::to_string(rows) +
                                    (rows == 1 ? " number, got " : " numbers, got ") +
                                    std::to_string(column.size()));
    }
  }
  Eigen::MatrixXd m(rows, static_cast<Eigen::Index>(columns));
  for (std::size_t c = 0; c < columns; ++c) {
    for (Eigen::Index r = 0; r < rows; ++r) {
      m(r, static_cast<Eigen::Index>(c)) =
          number_or_nan(value[c][static_cast<std::size_t>(r)], join(join(path, c), static_cast<std::size_t>(r)));
    }
  }
  return m;
}

Eigen::VectorXd read_theta(const Json& value, const std::string& path) {
  if (!value.is_array()) detail::fail(path, "expected an array of numbers, got " + detail::type_word(value));
  Eigen::VectorXd theta(static_cast<Eigen::Index>(value.size()));
  for (std::size_t j = 0; j < value.size(); ++j) {
    theta(static_cast<Eigen::Index>(j)) = number_or_nan(value[j], join(path, j));
  }
  return theta;
}

core::Status status_from_string(const std::string& word) {
  for (core::Status s : {core::Status::kNotRun, core::Status::kConverged,
                         core::Status::kMaxIterations, core::Status::kTimeLimit,
                         core::Status::kLineSearchFailed, core::Status::kNumericalError,
                         core::Status::kUserStop, core::Status::kInterrupted,
                         core::Status::kInfeasible}) {
    if (core::to_string(s) == word) return s;
  }
  detail::fail("status", "unknown status \"" + word + "\"");
}

}  // namespace

std::string result_to_json(const solvers::TrajectoryResult& result, const ResultJsonExtras& extras) {
  Json doc = Json::object();
  doc["format"] = kResultFormat;
  doc["status"] = std::string(core::to_string(result.status));
  doc["message"] = result.message;
  doc["solver"] = result.solver;
  doc["objective"] = number_or_null(result.objective);
  doc["initial_objective"] = number_or_null(result.initial_objective);
  if (std::isfinite(result.lower_bound)) doc["lower_bound"] = result.lower_bound;
  if (std::isfinite(result.gap)) doc["gap"] = result.gap;
  if (std::isfinite(result.stationarity)) doc["stationarity"] = result.stationarity;
  if (std::isfinite(result.max_violation)) doc["max_violation"] = result.max_violation;
  doc["iterations"] = result.iterations;
  doc["inner_iterations"] = result.inner_iterations;
  doc["line_search_steps"] = result.line_search_steps;
  doc["rejected_steps"] = result.rejected_steps;
  doc["time_s"] = number_or_null(result.time_s);
  doc["setup_time_s"] = number_or_null(result.setup_time_s);
  Json breakdown = Json::object();
  breakdown["derivatives"] = number_or_null(result.times.derivatives_s);
  breakdown["backward_pass"] = number_or_null(result.times.backward_pass_s);
  breakdown["line_search"] = number_or_null(result.times.line_search_s);
  breakdown["dual_update"] = number_or_null(result.times.dual_update_s);
  doc["time_breakdown_s"] = std::move(breakdown);

  std::set<std::string> extra_names;
  auto claim = [&](const std::string& name) {
    if (name.empty()) throw std::invalid_argument("result extras: empty field name");
    if (standard_fields().count(name) != 0) {
      throw std::invalid_argument("result extras: \"" + name + "\" is a standard field");
    }
    if (!extra_names.insert(name).second) {
      throw std::invalid_argument("result extras: \"" + name + "\" given twice");
    }
  };
  for (const auto& [name, value] : extras.numbers) {
    claim(name);
    doc[name] = number_or_null(value);
  }
  for (const auto& [name, value] : extras.strings) {
    claim(name);
    doc[name] = value;
  }
  if (!extras.json_object.empty()) {
    Json object;
    try {
      object = detail::parse_json(extras.json_object);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("result extras json_object: ") + e.what());
    }
    if (!object.is_object()) {
      throw std::invalid_argument("result extras json_object: expected a JSON object, got " +
                                  detail::type_word(object));
    }
    for (auto it = object.begin(); it != object.end(); ++it) {
      claim(it.key());
      doc[it.key()] = it.value();
    }
  }

  doc["x"] = detail::matrix_columns_to_json(result.x);
  doc["u"] = detail::matrix_columns_to_json(result.u);
  if (extras.history) {
    Json history = Json::array();
    for (const core::IterationRecord& r : result.history) history.push_back(record_to_json(r));
    doc["history"] = std::move(history);
  }
  if (extras.duals && has_duals(result.duals)) doc["duals"] = duals_to_json(result.duals);
  return detail::dump_pretty(doc);
}

void write_result_json(const std::string& path,
                       const solvers::TrajectoryResult& result,
                       const ResultJsonExtras& extras) {
  detail::write_file_atomically(path, result_to_json(result, extras));
}

ResultFile parse_result_json(const std::string& json_text) {
  const Json doc = detail::parse_json(json_text);
  detail::expect_object(doc, "(document)");
  for (const char* name : {"status", "objective", "x", "u"}) {
    if (!doc.contains(name)) detail::fail(name, "missing required field");
  }
  ResultFile file;
  solvers::TrajectoryResult& r = file.result;
  r.status = status_from_string(read_string(doc, "status"));
  r.message = read_string(doc, "message");
  r.solver = read_string(doc, "solver");
  r.objective = read_optional(doc, "objective");
  r.initial_objective = read_optional(doc, "initial_objective");
  r.lower_bound = read_optional(doc, "lower_bound");
  r.gap = read_optional(doc, "gap");
  r.stationarity = read_optional(doc, "stationarity");
  r.max_violation = read_optional(doc, "max_violation");
  r.iterations = read_int(doc, "iterations", 0);
  r.inner_iterations = read_int(doc, "inner_iterations", 0);
  r.line_search_steps = read_int(doc, "line_search_steps", 0);
  r.rejected_steps = read_int(doc, "rejected_steps", 0);
  r.time_s = read_optional(doc, "time_s");
  r.setup_time_s = read_optional(doc, "setup_time_s");
  r.x = read_trajectory(doc["x"], "x");
  r.u = read_trajectory(doc["u"], "u");
  if (doc.contains("history")) {
    const Json& history = doc["history"];
    if (!history.is_array()) detail::fail("history", "expected an array, got " + detail::type_word(history));
    for (std::size_t k = 0; k < history.size(); ++k) {
      const Json& row = history[k];
      const std::string path = join("history", k);
      detail::expect_object(row, path);
      core::IterationRecord record;
      auto get = [&](const char* name) {
        return row.contains(name) ? number_or_nan(row[name], join(path, name)) : kNaN;
      };
      const double iter = get("iter");
      const double inner = get("inner");
      record.iteration = std::isfinite(iter) ? static_cast<int>(iter) : 0;
      record.inner_iterations = std::isfinite(inner) ? static_cast<int>(inner) : 0;
      record.objective = get("objective");
      record.eta = get("eta");
      record.stationarity = get("stat");
      record.step_norm = get("step");
      record.time_s = get("time_s");
      record.lower_bound = get("lower_bound");
      record.gap = get("gap");
      record.rho = get("rho");
      record.max_violation = get("max_violation");
      r.history.push_back(record);
    }
  }
  if (doc.contains("duals")) {
    const Json& duals = doc["duals"];
    detail::expect_object(duals, "duals");
    if (duals.contains("stage")) {
      const Json& stage = duals["stage"];
      if (!stage.is_array()) detail::fail("duals.stage", "expected an array, got " + detail::type_word(stage));
      for (std::size_t t = 0; t < stage.size(); ++t) {
        const Json& terms = stage[t];
        const std::string path = join("duals.stage", t);
        if (!terms.is_array()) detail::fail(path, "expected an array, got " + detail::type_word(terms));
        std::vector<Eigen::VectorXd> step;
        for (std::size_t i = 0; i < terms.size(); ++i) step.push_back(read_theta(terms[i], join(path, i)));
        file.stage_duals.push_back(std::move(step));
      }
    }
    if (duals.contains("terminal")) {
      const Json& terminal = duals["terminal"];
      if (!terminal.is_array()) {
        detail::fail("duals.terminal", "expected an array, got " + detail::type_word(terminal));
      }
      for (std::size_t i = 0; i < terminal.size(); ++i) {
        file.terminal_duals.push_back(read_theta(terminal[i], join("duals.terminal", i)));
      }
    }
  }
  for (auto it = doc.begin(); it != doc.end(); ++it) {
    if (standard_fields().count(it.key()) == 0 && (it.value().is_number() || it.value().is_null())) {
      file.numbers.emplace_back(it.key(), number_or_nan(it.value(), it.key()));
    }
  }
  return file;
}

ResultFile read_result_json(const std::string& path) {
  const std::string text = detail::read_text_file(path);
  try {
    return parse_result_json(text);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(path + ": " + e.what());
  }
}

}  // namespace tron::io
