// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// SIGINT handling of the `tron` commands: the first Ctrl-C asks the running solver to stop at
// the end of its current iteration (through its iteration callback), so that the command can
// write the best result so far with status `interrupted`; a second Ctrl-C exits at once.
#pragma once

#include "tron/core/iteration_record.hpp"
#include "tron/core/status.hpp"

namespace tron::apps {

/// Exit code of a command that was interrupted (128 + SIGINT, as shells report it).
inline constexpr int kInterruptedExitCode = 130;

/// Installs the SIGINT handler for its lifetime and restores the previous one on destruction.
/// The first SIGINT sets the flag read by interrupt_requested() and prints one line on stderr;
/// a second SIGINT writes a line and calls _exit(kInterruptedExitCode) (nothing is flushed or
/// written: result files are written atomically, so none is left half-written). Not nestable.
class InterruptScope {
 public:
  InterruptScope();
  ~InterruptScope();
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;
};

/// True once a SIGINT arrived inside an InterruptScope.
bool interrupt_requested();

/// An iteration callback for a solver's options: false (stop) once an interrupt was
/// requested, else `next` (true when empty).
core::IterationCallback stop_on_interrupt(core::IterationCallback next = {});

/// The status to report: kInterrupted when an interrupt was requested and the solver stopped
/// on it (kUserStop); `status` otherwise (a solver that converged in the iteration the signal
/// arrived in says so).
core::Status interrupted_status(core::Status status);

}  // namespace tron::apps
