// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the tron authors
// SIGINT: a flag for the first signal, _exit for the second. The handler only touches a
// lock-free atomic and calls write(2) and _exit(2), which are async-signal-safe.
#include "interrupt.hpp"

#include <unistd.h>

#include <atomic>
#include <csignal>
#include <utility>

namespace tron::apps {
namespace {

std::atomic<int> g_interrupts{0};
static_assert(std::atomic<int>::is_always_lock_free, "the SIGINT flag must be lock-free");

struct sigaction g_previous;

void write_stderr(const char* text, std::size_t size) {
  const ssize_t ignored = ::write(STDERR_FILENO, text, size);
  (void)ignored;
}

extern "C" void on_sigint(int /*signal*/) {
  if (g_interrupts.fetch_add(1) == 0) {
    static const char kFirst[] =
        "\ntron: interrupt: stopping at the end of this iteration (Ctrl-C again to quit now)\n";
    write_stderr(kFirst, sizeof kFirst - 1);
    return;
  }
  static const char kSecond[] = "\ntron: interrupted again: quitting now\n";
  write_stderr(kSecond, sizeof kSecond - 1);
  ::_exit(kInterruptedExitCode);
}

}  // namespace

InterruptScope::InterruptScope() {
  g_interrupts.store(0);
  struct sigaction action {};
  action.sa_handler = on_sigint;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;
  sigaction(SIGINT, &action, &g_previous);
}

InterruptScope::~InterruptScope() { sigaction(SIGINT, &g_previous, nullptr); }

bool interrupt_requested() { return g_interrupts.load() > 0; }

core::IterationCallback stop_on_interrupt(core::IterationCallback next) {
  return [next = std::move(next)](const core::IterationRecord& record) {
    if (interrupt_requested()) return false;
    return next ? next(record) : true;
  };
}

core::Status interrupted_status(core::Status status) {
  if (!interrupt_requested()) return status;
  if (status == core::Status::kUserStop) return core::Status::kInterrupted;
  return status;
}

}  // namespace tron::apps
