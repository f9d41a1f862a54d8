#include "stop_request.hpp"

#include <csignal>

namespace beltlab {

namespace {
// Written by the handler, read by the solver's thread: a lock-free atomic of sig_atomic_t size
// (volatile sig_atomic_t is what C and POSIX guarantee a handler may write).
volatile std::sig_atomic_t g_stop_signal = 0;

extern "C" void on_stop_signal(int sig) {
  g_stop_signal = sig;
}
}  // namespace

void install_stop_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  // SA_RESETHAND: the second signal gets the default action (ends the process).
  sa.sa_flags = SA_RESTART | SA_RESETHAND;
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGINT, &sa, nullptr);
}

bool stop_requested() {
  return g_stop_signal != 0;
}

int stop_signal() {
  return g_stop_signal;
}

const char* stop_signal_name() {
  switch (g_stop_signal) {
    case SIGTERM:
      return "SIGTERM";
    case SIGINT:
      return "SIGINT";
    default:
      return "a stop request";
  }
}

void request_stop(int signal) {
  g_stop_signal = signal;
}

void clear_stop_request() {
  g_stop_signal = 0;
}

}  // namespace beltlab
