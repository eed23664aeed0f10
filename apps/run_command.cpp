// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// `tron run EXPERIMENT|all [--solver NAME ...] [--out DIR] [--quick] [--data PATH]`: runs the
// paper's experiments through the table in experiments/registry.hpp, writes
// DIR/EXPERIMENT/SOLVER.json, the figures and DIR/summary.md, and prints progress. Ctrl-C
// stops the running solver at the end of its iteration, writes its best iterate with status
// `interrupted`, starts nothing more and exits with 130 (apps/interrupt.hpp).
#include <cstdlib>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "commands.hpp"
#include "interrupt.hpp"
#include "experiments/registry.hpp"

namespace tron::apps {
namespace {

struct RunArguments {
  std::string experiment;
  std::vector<std::string> solvers;
  std::string out_dir = "results";
  std::string data_path;
  bool quick = false;
  bool quiet = false;
  bool verbose = false;
  bool no_figures = false;
};

std::string known_experiments() {
  std::string names;
  for (const experiments::Experiment& e : experiments::experiments()) names += e.name + ", ";
  return names + "all";
}

void run(const RunArguments& args) {
  std::vector<const experiments::Experiment*> selected;
  try {
    selected = experiments::select_experiments(args.experiment, args.solvers);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("run: ") + e.what());
  }
  experiments::RunOptions options;
  options.out_dir = args.out_dir;
  options.solvers = args.solvers;
  options.quick = args.quick;
  options.data_path = args.data_path;
  options.figures = !args.no_figures;
  options.progress = args.quiet ? nullptr : &std::cout;
  options.log = args.verbose ? &std::cout : nullptr;
  // The iteration log reaches a pipe (| tee, a test) row by row, not in 4 KiB blocks.
  if (args.verbose) std::cout << std::unitbuf;
  InterruptScope interrupt_scope;
  options.stop_requested = interrupt_requested;
  const auto rows = experiments::run_experiments(selected, options);
  if (interrupt_requested()) {
    if (!args.quiet) {
      std::cout << "interrupted: " << rows.size()
                << " solver runs written, the remaining ones not started\n";
    }
    std::cout.flush();
    std::exit(kInterruptedExitCode);
  }
  if (!args.quiet) std::cout << "ran " << rows.size() << " solver runs\n";
}

}  // namespace

void register_run_command(CLI::App& app) {
  auto args = std::make_shared<RunArguments>();
  auto* cmd = app.add_subcommand("run", "Run the paper's experiments (" + known_experiments() +
                                            "), write results, figures and a summary");
  cmd->add_option("experiment", args->experiment, "Experiment name, or all")->required();
  cmd->add_option("--solver", args->solvers, "Only these solvers (repeatable)");
  cmd->add_option("--out", args->out_dir, "Output directory (default: results)");
  cmd->add_flag("--quick", args->quick, "Shorter runs for a smoke test");
  cmd->add_option("--data", args->data_path, "Data file override (lasso: the CSV)");
  cmd->add_flag("--quiet", args->quiet, "No progress output");
  cmd->add_flag("--verbose", args->verbose, "Print every solver's iteration log");
  cmd->add_flag("--no-figures", args->no_figures, "Do not run the plot scripts");
  cmd->callback([args] { run(*args); });
}

}  // namespace tron::apps
