#pragma once
// SIGINT / SIGTERM ask the run to stop: the handler only records the signal in an atomic;
// the training loop polls stop_signal() between iterations, checkpoints and exits.

namespace mixme {

// Installs the handlers (idempotent) and clears any recorded signal. A second signal while
// one is recorded ends the process at once (default action).
void install_stop_handlers();
// The signal received since install_stop_handlers(), or 0.
int stop_signal();
// Records sig as if it had been delivered (tests, and MPI rank 0 relaying a stop).
void request_stop(int sig);
// 128 + sig: the shell's exit code for a process ended by sig (130 SIGINT, 143 SIGTERM).
int exit_code_for_signal(int sig);

}  // namespace mixme
