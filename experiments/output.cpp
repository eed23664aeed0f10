// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// JSON, file and figure-script helpers of the experiment runner.
#include "experiments/output.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <stdexcept>
#include <system_error>

#ifndef TRON_PYTHON
#define TRON_PYTHON ""
#endif
#ifndef TRON_SOURCE_DIR
#define TRON_SOURCE_DIR "."
#endif

namespace tron::experiments {

nlohmann::json json_number(double value) {
  if (!std::isfinite(value)) return nullptr;
  return value;
}

nlohmann::json history_entry(const core::IterationRecord& r) {
  nlohmann::json h;
  h["iter"] = r.iteration;
  h["objective"] = json_number(r.objective);
  h["eta"] = json_number(r.eta);
  h["stationarity"] = json_number(r.stationarity);
  h["inner_iterations"] = r.inner_iterations;
  h["step"] = json_number(r.step_norm);
  h["time_s"] = json_number(r.time_s);
  if (std::isfinite(r.gap)) h["gap"] = r.gap;
  if (std::isfinite(r.rho)) h["rho"] = r.rho;
  if (std::isfinite(r.max_violation)) h["max_violation"] = r.max_violation;
  return h;
}

void write_text_file(const std::string& path, const std::string& text) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  std::error_code ec;
  if (target.has_parent_path()) fs::create_directories(target.parent_path(), ec);
  if (ec) throw std::runtime_error(path + ": cannot create its directory: " + ec.message());
  const fs::path temp = target.string() + ".tmp";
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(path + ": cannot open for writing");
    out << text;
    out.flush();
    if (!out) throw std::runtime_error(path + ": write failed");
  }
  fs::rename(temp, target, ec);
  if (ec) {
    fs::remove(temp, ec);
    throw std::runtime_error(path + ": cannot rename the temporary file into place");
  }
}

std::string python_interpreter() {
  const std::string configured = TRON_PYTHON;
  return configured.empty() ? std::string("/usr/bin/python3") : configured;
}

namespace {
// Single-quotes `s` for /bin/sh.
std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  return out + "'";
}
}  // namespace

bool run_figure_script(const std::string& script,
                       const std::vector<std::string>& args,
                       std::ostream* warnings) {
  std::string command = shell_quote(python_interpreter()) + " " + shell_quote(script);
  for (const std::string& a : args) command += " " + shell_quote(a);
  command += " 2>&1";
  std::string output;
  FILE* pipe = popen(command.c_str(), "r");
  int status = -1;
  if (pipe != nullptr) {
    char buffer[512];
    while (std::fgets(buffer, sizeof(buffer), pipe) != nullptr) output += buffer;
    status = pclose(pipe);
  }
  if (status == 0) return true;
  if (warnings != nullptr) {
    // The script's last line says why (e.g. "matplotlib is not installed").
    while (!output.empty() && (output.back() == '\n' || output.back() == '\r')) output.pop_back();
    const auto nl = output.find_last_of('\n');
    const std::string last = nl == std::string::npos ? output : output.substr(nl + 1);
    *warnings << "warning: figures not made (" << script << "): "
              << (last.empty() ? std::string("cannot run ") + python_interpreter() : last) << '\n';
  }
  return false;
}

std::string source_path(const std::string& relative) {
  return std::string(TRON_SOURCE_DIR) + "/" + relative;
}

}  // namespace tron::experiments
