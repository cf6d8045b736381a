#pragma once
// Interruption by SIGINT (Ctrl-C) or SIGTERM (a batch system's time limit, `kill`): the programs
// finish the step in progress, save what a resume needs (the checkpoint, when one was asked for),
// and exit with status 128 + signal and a message saying what was kept — a signal never costs
// more than the work since the last checkpoint, and never leaves a half-written file.
// The step drivers (step_driver.hpp, run_loop.cpp) poll the flag at their ticks and stop with
// StopReason::Interrupted; each procedure then saves and throws Interrupted.
#include <stdexcept>
#include <string>

namespace fl {

// Installs the handlers for SIGINT and SIGTERM (they only set a flag). Called once by main().
void install_interrupt_handlers();
// 0, or the number of the first signal received since the handlers were installed.
int interrupt_signal();
// "SIGINT", "SIGTERM", ...
std::string signal_name(int sig);

// Thrown by a procedure that stopped on a signal; what() says what was saved.
struct Interrupted : std::runtime_error {
  int signal;
  Interrupted(int sig, const std::string& what) : std::runtime_error(what), signal(sig) {}
  int exit_status() const { return 128 + signal; }
};

}  // namespace fl
