// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The experiment table. To add a task: include its header and add a row below.
#include "experiments/registry.hpp"

#include <algorithm>
#include <ostream>
#include <stdexcept>

#include "experiments/diffdrive_hard.hpp"
#include "experiments/lasso.hpp"
#include "experiments/trajectory_runs.hpp"

namespace tron::experiments {

bool RunOptions::wants(const std::string& solver) const {
  return solvers.empty() || std::find(solvers.begin(), solvers.end(), solver) != solvers.end();
}

bool RunOptions::stopped() const { return stop_requested && stop_requested(); }

core::IterationCallback RunOptions::stop_callback() const {
  if (!stop_requested) return {};
  return [stop = stop_requested](const core::IterationRecord&) { return !stop(); };
}

core::Status RunOptions::run_status(core::Status status) const {
  return status == core::Status::kUserStop && stopped() ? core::Status::kInterrupted : status;
}

const std::vector<Experiment>& experiments() {
  static const std::vector<Experiment> table = {
      {"lasso", "2-D lasso of the paper's Fig. 2: TRON, Newton, subgradient",
       {"tron", "newton", "subgradient"}, &run_lasso},
      {"diffdrive", "differential drive among 11 obstacles (Fig. 3): TRON, iLQR",
       {"tron", "tron_paper", "ilqr"}, &run_diffdrive},
      {"needle", "steerable needle on SE(3) (Fig. 4): TRON, iLQR, ADMM",
       {"tron", "tron_paper", "ilqr", "admm"}, &run_needle},
      {"satellite", "satellite rendezvous (Fig. 5): TRON, iLQR, ADMM",
       {"tron", "tron_paper", "ilqr", "admm"}, &run_satellite},
      {"satellite-limited", "satellite with thrust limits |u_i| <= 5e-3: TRON, iLQR, ADMM",
       {"tron", "tron_paper", "ilqr", "admm"}, &run_satellite_limited},
      {"diffdrive-hard", "diff drive with the obstacles as hard constraints: augmented Lagrangian",
       {"tron", "ilqr", "tron_penalty"}, &run_diffdrive_hard},
  };
  return table;
}

const Experiment* find_experiment(std::string_view name) {
  for (const Experiment& e : experiments()) {
    if (e.name == name) return &e;
  }
  return nullptr;
}

std::vector<const Experiment*> select_experiments(const std::string& name,
                                                  const std::vector<std::string>& solvers) {
  std::vector<const Experiment*> selected;
  if (name == "all") {
    for (const Experiment& e : experiments()) selected.push_back(&e);
  } else if (const Experiment* e = find_experiment(name)) {
    selected.push_back(e);
  } else {
    std::string known;
    for (const Experiment& other : experiments()) known += other.name + ", ";
    throw std::invalid_argument("unknown experiment '" + name + "' (known: " + known + "all)");
  }
  for (const std::string& solver : solvers) {
    bool found = false;
    std::string known;
    for (const Experiment* e : selected) {
      for (const std::string& s : e->solvers) {
        found = found || s == solver;
        if (known.find(s) == std::string::npos) known += (known.empty() ? "" : ", ") + s;
      }
    }
    if (!found) {
      throw std::invalid_argument("unknown solver '" + solver + "' for " + name + " (known: " +
                                  known + ")");
    }
  }
  return selected;
}

std::vector<SummaryRow> run_experiments(const std::vector<const Experiment*>& selected,
                                        const RunOptions& options) {
  std::vector<SummaryRow> rows;
  for (const Experiment* e : selected) {
    if (options.stopped()) break;
    if (options.progress != nullptr) *options.progress << "== " << e->name << '\n';
    std::vector<SummaryRow> more = e->run(options);
    rows.insert(rows.end(), more.begin(), more.end());
  }
  const std::string path = options.out_dir + "/summary.md";
  write_summary(path, rows);
  if (options.progress != nullptr) *options.progress << "wrote " << path << '\n';
  return rows;
}

}  // namespace tron::experiments
