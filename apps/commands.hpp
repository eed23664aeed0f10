// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// The sub-commands of the `tron` CLI; each registers itself on the app and runs when chosen.
#pragma once

#include <CLI/CLI.hpp>

namespace tron::apps {

/// Thrown for bad user input (files, options): main prints the message and exits with 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// `tron solve PROBLEM.json ...` (apps/solve_command.cpp).
void register_solve_command(CLI::App& app);
/// `tron run EXPERIMENT|all ...` (apps/run_command.cpp).
void register_run_command(CLI::App& app);

}  // namespace tron::apps
