// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The table of the paper's experiments behind `tron run`: name -> run function. Adding an
// experiment is one #include and one row in registry.cpp.
#pragma once

#include <functional>
#include <iosfwd>
#include <string>
#include <string_view>
#include <vector>

#include "experiments/summary.hpp"
#include "tron/core/iteration_record.hpp"
#include "tron/core/status.hpp"

namespace tron::experiments {

/// What `tron run` passes to an experiment.
struct RunOptions {
  /// Results go to out_dir/<experiment>/<solver>.json (+ figures); summary.md to out_dir.
  std::string out_dir = "results";
  /// Solvers to run; empty = all of the experiment's. Names an experiment does not have are
  /// skipped by it (the CLI rejects names no selected experiment has).
  std::vector<std::string> solvers;
  /// Fewer iterations for a smoke test (each experiment says what it shortens).
  bool quick = false;
  /// Data file override (lasso: the CSV); empty = the experiment's in-repo default.
  std::string data_path;
  /// Make the figures (runs the scripts/ plot script; a failure only warns).
  bool figures = true;
  /// One line per solver run and warnings (null = silent); not owned.
  std::ostream* progress = nullptr;
  /// Iteration logs of the solvers (null = none); not owned.
  std::ostream* log = nullptr;
  /// Asked after every outer iteration of every solver and before every solver run and
  /// experiment (`tron run` answers from SIGINT, apps/interrupt.hpp). Once it returns true the
  /// running solver stops at the end of its iteration, its best iterate is written with status
  /// `interrupted`, and no further solver run, figure or experiment starts; summary.md lists
  /// the runs made. Empty = never.
  std::function<bool()> stop_requested;

  /// True when `solver` is selected (solvers empty or containing it).
  bool wants(const std::string& solver) const;
  /// True once stop_requested() said so.
  bool stopped() const;
  /// The iteration callback for a solver's options: false (stop) once stopped().
  core::IterationCallback stop_callback() const;
  /// The status to report for a solver run: kInterrupted when stopped() and the solver stopped
  /// on it (kUserStop); `status` otherwise (a run that converged in the iteration the request
  /// came in says so).
  core::Status run_status(core::Status status) const;
  /// Applies run_status() to a result (status and message).
  template <typename Result>
  void mark_interrupted(Result& result) const {
    const core::Status status = run_status(result.status);
    if (status == core::Status::kInterrupted && result.status != status) {
      result.status = status;
      result.message = "interrupted; " + result.message;
    }
  }
};

/// Runs one experiment: writes its files and returns one summary row per solver run.
/// Throws std::invalid_argument for bad input (e.g. an unreadable data file).
using RunFunction = std::vector<SummaryRow> (*)(const RunOptions&);

/// One row of the table.
struct Experiment {
  std::string name;                  ///< as typed after `tron run`
  std::string description;           ///< one line for --help
  std::vector<std::string> solvers;  ///< solver names it runs, in order
  RunFunction run;
};

/// Every experiment, in the order `tron run all` runs them.
const std::vector<Experiment>& experiments();

/// The experiment called `name`, or null.
const Experiment* find_experiment(std::string_view name);

/// The experiments `name` selects (an experiment's name, or "all" for every one, in order),
/// after checking that each of `solvers` is run by at least one of them. Throws
/// std::invalid_argument for an unknown experiment or solver, naming the known ones. The
/// selection rule of `tron run` and tron.run.
std::vector<const Experiment*> select_experiments(const std::string& name,
                                                  const std::vector<std::string>& solvers);

/// Runs the experiments in order and writes out_dir/summary.md with all their rows. Once
/// options.stopped(), the remaining experiments are not started (the summary has the rows
/// made so far).
std::vector<SummaryRow> run_experiments(const std::vector<const Experiment*>& selected,
                                        const RunOptions& options);

}  // namespace tron::experiments
