#pragma once
// SIGINT, SIGTERM and SIGHUP turned into a stop request: while a SignalStopScope
// lives, the handler stores the signal number in a lock-free atomic (the only thing
// an async-signal-safe handler may do) and a StopToken built from token_flag() stops
// the run at the next step (src/run/stop_token.hpp). The scope restores the previous
// handlers when it ends. A second signal while the first is being handled is
// remembered as the first. SIGKILL cannot be caught: the time history's periodic
// flushes keep its .partial readable (src/io/hdf5_output.hpp).
#include <atomic>

namespace cosim::app {

class SignalStopScope {
 public:
  SignalStopScope();
  ~SignalStopScope();
  SignalStopScope(const SignalStopScope&) = delete;
  SignalStopScope& operator=(const SignalStopScope&) = delete;

  // The flag the handler sets (0 until a signal arrives).
  static const std::atomic<int>* token_flag();
};

// "SIGINT" / "SIGTERM" / "SIGHUP" / "signal N".
const char* signal_name(int signal_number);
// The exit status of a run stopped by signal_number: 128 + the number (130, 143, 129).
int signal_exit_code(int signal_number);

}  // namespace cosim::app
