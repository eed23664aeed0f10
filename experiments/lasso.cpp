// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The lasso experiment: data, objective, the three methods, result files and figures.
#include "experiments/lasso.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "experiments/output.hpp"
#include "tron/core/tron.hpp"
#include "tron/solvers/newton.hpp"
#include "tron/solvers/subgradient.hpp"

namespace tron::experiments {

std::string default_lasso_data_path() { return source_path("experiments/data/lasso_X_y.csv"); }

LassoData read_lasso_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(path + ": cannot open the lasso data file");
  std::string line;
  if (!std::getline(in, line)) throw std::invalid_argument(path + ": empty file");
  std::vector<double> values;
  std::size_t columns = 0, rows = 0;
  int line_number = 1;
  while (std::getline(in, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    std::size_t count = 0;
    std::stringstream cells(line);
    std::string cell;
    while (std::getline(cells, cell, ',')) {
      char* end = nullptr;
      const double v = std::strtod(cell.c_str(), &end);
      if (end == cell.c_str() || *end != '\0' || !std::isfinite(v)) {
        throw std::invalid_argument(path + ":" + std::to_string(line_number) + ": '" + cell +
                                    "' is not a finite number");
      }
      values.push_back(v);
      ++count;
    }
    if (rows == 0) columns = count;
    if (count != columns) {
      throw std::invalid_argument(path + ":" + std::to_string(line_number) + ": " +
                                  std::to_string(count) + " columns, expected " +
                                  std::to_string(columns));
    }
    ++rows;
  }
  if (rows == 0 || columns < 2) {
    throw std::invalid_argument(path + ": need at least one row of at least 2 columns");
  }
  LassoData data;
  const Eigen::Index n = static_cast<Eigen::Index>(columns) - 1;
  data.X.resize(static_cast<Eigen::Index>(rows), n);
  data.y.resize(static_cast<Eigen::Index>(rows));
  for (std::size_t r = 0; r < rows; ++r) {
    for (Eigen::Index c = 0; c < n; ++c) data.X(r, c) = values[r * columns + c];
    data.y[r] = values[r * columns + columns - 1];
  }
  return data;
}

core::StructuredObjective make_lasso_objective(const LassoData& data, double rho) {
  if (data.X.rows() != data.y.size() || data.X.rows() == 0) {
    throw std::invalid_argument("make_lasso_objective: X has " + std::to_string(data.X.rows()) +
                                " rows and y " + std::to_string(data.y.size()) + " entries");
  }
  const double N = static_cast<double>(data.X.rows());
  const Eigen::MatrixXd A = data.X.transpose() * data.X / N;
  const Eigen::VectorXd b = data.X.transpose() * data.y / N;
  core::StructuredObjective F(static_cast<int>(data.X.cols()));
  // w'Aw - 2b'w + c = 1/2 w'(2A)w + (-2b)'w + c.
  F.set_smooth(std::make_unique<core::QuadraticFunction>(2.0 * A, -2.0 * b,
                                                         data.y.squaredNorm() / N));
  F.add_l1(Eigen::VectorXd::Constant(data.X.cols(), rho));
  return F;
}

core::SolveResult solve_lasso(const core::StructuredObjective& objective,
                              const std::string& solver,
                              const LassoSettings& s,
                              std::ostream* log,
                              core::IterationCallback callback) {
  const Eigen::VectorXd w0 = Eigen::VectorXd::Constant(objective.dimension(), s.w_initial);
  if (solver == "tron") {
    core::TronOptions o;
    o.max_iterations = s.iterations;
    o.schedule.eta_initial = s.eta_initial;
    o.schedule.eta_decrease = s.eta_decrease;
    o.schedule.eta_min = std::min(o.schedule.eta_min, s.eta_initial);
    o.initial_theta = Eigen::Vector2d::Constant(s.theta_initial);
    o.stationarity_tolerance = 0.0;  // all 100 iterations, as in the paper's figure
    o.log = log;
    o.callback = std::move(callback);
    core::Tron tron(objective, o);
    return tron.solve(w0);
  }
  if (solver == "newton") {
    solvers::NonsmoothNewtonOptions o;
    o.max_iterations = s.iterations;
    o.armijo = s.newton_armijo;
    o.backtrack = s.newton_backtrack;
    o.log = log;
    o.callback = std::move(callback);
    solvers::NonsmoothNewton newton(objective, o);
    return newton.solve(w0);
  }
  if (solver == "subgradient") {
    solvers::SubgradientOptions o;
    o.max_iterations = s.iterations;
    o.step_initial = s.subgradient_step;
    o.log = log;
    o.callback = std::move(callback);
    solvers::Subgradient method(objective, o);
    return method.solve(w0);
  }
  throw std::invalid_argument("lasso: unknown solver '" + solver +
                              "' (known: tron, newton, subgradient)");
}

nlohmann::json lasso_result_json(const core::SolveResult& r,
                                 const core::StructuredObjective& objective) {
  nlohmann::json j;
  j["task"] = "lasso";
  j["solver"] = r.solver;
  j["status"] = std::string(core::to_string(r.status));
  j["message"] = r.message;
  j["objective"] = json_number(r.objective);
  j["initial_objective"] = json_number(r.initial_objective);
  j["iterations"] = r.iterations;
  j["inner_iterations"] = r.inner_iterations;
  j["line_search_steps"] = r.line_search_steps;
  j["time_s"] = json_number(r.time_s);
  j["setup_time_s"] = json_number(r.setup_time_s);
  j["stationarity"] = json_number(r.stationarity);
  nlohmann::json w = nlohmann::json::array();
  for (Eigen::Index i = 0; i < r.y.size(); ++i) w.push_back(json_number(r.y[i]));
  j["w"] = w;
  // theta per max-term (one per coordinate), from a flat column of duals.
  auto duals_json = [&](const Eigen::Ref<const Eigen::VectorXd>& flat) {
    nlohmann::json terms = nlohmann::json::array();
    for (int i = 0; i < objective.num_terms(); ++i) {
      nlohmann::json term = nlohmann::json::array();
      for (int p = 0; p < objective.num_pieces(i); ++p) {
        term.push_back(json_number(flat[objective.piece_offset(i) + p]));
      }
      terms.push_back(term);
    }
    return terms;
  };
  if (!r.theta.empty()) {
    Eigen::VectorXd flat(objective.total_pieces());
    for (int i = 0; i < objective.num_terms(); ++i) {
      flat.segment(objective.piece_offset(i), objective.num_pieces(i)) = r.theta[i];
    }
    j["theta"] = duals_json(flat);
  }
  nlohmann::json history = nlohmann::json::array();
  for (std::size_t k = 0; k < r.history.size(); ++k) {
    nlohmann::json h = history_entry(r.history[k]);
    if (static_cast<Eigen::Index>(k) < r.theta_history.cols()) {
      h["theta"] = duals_json(r.theta_history.col(static_cast<Eigen::Index>(k)));
    }
    history.push_back(h);
  }
  j["history"] = history;
  return j;
}

std::vector<SummaryRow> run_lasso(const RunOptions& options) {
  const std::string data_path =
      options.data_path.empty() ? default_lasso_data_path() : options.data_path;
  const LassoData data = read_lasso_csv(data_path);
  const core::StructuredObjective objective = make_lasso_objective(data, LassoSettings{}.rho);
  const std::string dir = options.out_dir + "/lasso";
  std::vector<SummaryRow> rows;
  for (const char* name : {"tron", "newton", "subgradient"}) {
    const std::string solver = name;
    if (!options.wants(solver)) continue;
    if (options.stopped()) break;  // an interrupt: start no further method
    core::SolveResult r =
        solve_lasso(objective, solver, LassoSettings{}, options.log, options.stop_callback());
    options.mark_interrupted(r);
    write_text_file(dir + "/" + solver + ".json", lasso_result_json(r, objective).dump(1) + "\n");
    SummaryRow row;
    row.task = "lasso";
    row.solver = solver;
    row.status = std::string(core::to_string(r.status));
    row.objective = r.objective;
    row.time_s = r.time_s;
    row.outer_iterations = r.iterations;
    row.inner_iterations = r.inner_iterations;
    row.sparsity = count_sparsity(r.y);
    rows.push_back(row);
    if (options.progress != nullptr) {
      char text[200];
      std::snprintf(text, sizeof(text), "lasso  %-12s %-16s objective %.11f  %4d its  %.2e s\n",
                    solver.c_str(), row.status.c_str(), r.objective, r.iterations, r.time_s);
      *options.progress << text;
    }
  }
  if (options.figures && !rows.empty() && !options.stopped()) {
    if (run_figure_script(source_path("scripts/plot_lasso.py"), {dir}, options.progress) &&
        options.progress != nullptr) {
      *options.progress << "lasso  figures " << dir << "/objective.png, " << dir
                        << "/duals.png\n";
    }
  }
  return rows;
}

}  // namespace tron::experiments
