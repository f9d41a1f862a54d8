#pragma once
// A stop asked for by SIGTERM or SIGINT: a cluster scheduler's notice before its time limit,
// Ctrl-C. The handler only sets a flag (the one thing a signal handler may safely do, POSIX
// async-signal-safety); long runs poll it at their safe points, the checkpoint hook after each
// solver step (fullmodel/scenes/checkpointer.hpp), and stop there with RunStopped
// (core/error.hpp), writing a restart file first where the run has one (docs/restart.md), as
// GROMACS's mdrun does on the same signals.
namespace beltlab {

/// Installs the handlers of SIGTERM and SIGINT (the command-line program does; a library user
/// chooses). A second signal of the same kind ends the process at once (the default action),
/// for a run that does not reach a safe point soon enough. System calls interrupted by the
/// signal are restarted (SA_RESTART).
void install_stop_handlers();
/// True once SIGTERM or SIGINT arrived (or request_stop was called).
bool stop_requested();
/// The signal that asked for the stop (SIGTERM, SIGINT), 0 if none.
int stop_signal();
/// "SIGTERM", "SIGINT" or "a stop request".
const char* stop_signal_name();
/// Asks for a stop as the signal `signal` would (programs that stop a run themselves).
void request_stop(int signal);
/// Forgets a stop request (a program that runs again after handling one; tests).
void clear_stop_request();

}  // namespace beltlab
