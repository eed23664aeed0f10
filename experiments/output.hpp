// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Shared helpers of the experiment runner: JSON for iteration histories, atomic file writes,
// and running the figure scripts with Debian's python (TRON_PYTHON) without failing the run.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tron/core/iteration_record.hpp"

namespace tron::experiments {

/// A number for JSON: non-finite values become null.
nlohmann::json json_number(double value);

/// One history entry {iter, objective, eta, stationarity, inner_iterations, step, time_s}
/// (plus gap / rho / max_violation when finite).
nlohmann::json history_entry(const core::IterationRecord& record);

/// Writes `text` to `path` through a temporary file and a rename, creating parent
/// directories. Throws std::runtime_error naming the path on failure.
void write_text_file(const std::string& path, const std::string& text);

/// The interpreter for figure scripts: the TRON_PYTHON compile definition, else
/// /usr/bin/python3 (Debian's, which has numpy and matplotlib).
std::string python_interpreter();

/// Runs `python_interpreter() script args...`. Returns true on success; on failure (no python,
/// no matplotlib, script error) writes a one-line warning to `warnings` (if non-null) and
/// returns false: a missing figure never fails a run.
bool run_figure_script(const std::string& script,
                       const std::vector<std::string>& args,
                       std::ostream* warnings);

/// Absolute path of a file in the source tree (TRON_SOURCE_DIR compile definition).
std::string source_path(const std::string& relative);

}  // namespace tron::experiments
