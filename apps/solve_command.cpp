// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// `tron solve`: placeholder until the linear problem format lands.
#include "commands.hpp"

namespace tron::apps {

void register_solve_command(CLI::App& app) {
  auto* solve = app.add_subcommand("solve", "Solve a problem file (linear problem format)");
  solve->callback([] { throw UsageError("solve: not available yet"); });
}

}  // namespace tron::apps
