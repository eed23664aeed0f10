// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// `tron run`: placeholder until the experiments land.
#include "commands.hpp"

namespace tron::apps {

void register_run_command(CLI::App& app) {
  auto* run = app.add_subcommand("run", "Run the paper's experiments");
  run->callback([] { throw UsageError("run: not available yet"); });
}

}  // namespace tron::apps
