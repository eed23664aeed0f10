// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// Entry point of the `tron` CLI: sub-commands solve and run. Bad input exits with code 2 and a
// one-line message on stderr; internal errors with code 1.
#include <cstdio>
#include <exception>
#include <stdexcept>

#include "commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"tron: trajectory optimisation with non-smooth costs"};
  app.require_subcommand(1);
  tron::apps::register_solve_command(app);
  tron::apps::register_run_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  } catch (const tron::apps::UsageError& e) {
    std::fprintf(stderr, "tron: %s\n", e.what());
    return 2;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "tron: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tron: internal error: %s\n", e.what());
    return 1;
  }
  return 0;
}
