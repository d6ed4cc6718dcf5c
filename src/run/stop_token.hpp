#pragma once
// A request to end a run early, checked by the run loop after every step: an
// observer that has what it needs (a study's record is long enough), a run guard
// that sees the run going wrong (src/run/run_guards.hpp), or a signal, asks for a
// stop; the loop then ends after the current step and reports why, with every
// observer finished as for a complete run. Safe to request from a signal handler or
// another thread (a lock-free atomic).
//
// Signals: a token may watch a signal flag (src/run/signal_stop.hpp): a plain
// lock-free atomic that the handler sets to the signal number, which is all a
// handler may safely do. stop_requested() polls it, so the run stops at the next step.
#include <atomic>

namespace cosim::app {

enum class StopReason : int {
  None = 0,       // not requested
  Requested = 1,  // an observer or the caller asked for it
  Signal = 2,     // SIGINT / SIGTERM / SIGHUP
  Guard = 3,      // a run guard fired (src/run/run_guards.hpp); it holds the error
};

class StopToken {
 public:
  StopToken() = default;
  // Also stops when *signal_flag becomes non-zero (the signal number); the flag must
  // outlive the token.
  explicit StopToken(const std::atomic<int>* signal_flag) : signal_flag_(signal_flag) {}

  void request(StopReason reason = StopReason::Requested) {
    int expected = 0;
    reason_.compare_exchange_strong(expected, static_cast<int>(reason));
  }
  bool stop_requested() const { return reason() != StopReason::None; }
  StopReason reason() const {
    const int own = reason_.load(std::memory_order_relaxed);
    if (own != 0) return static_cast<StopReason>(own);
    return signal() != 0 ? StopReason::Signal : StopReason::None;
  }
  // The signal that stopped the run (0: none).
  int signal() const { return signal_flag_ ? signal_flag_->load(std::memory_order_relaxed) : 0; }

 private:
  std::atomic<int> reason_{0};
  const std::atomic<int>* signal_flag_ = nullptr;
  static_assert(std::atomic<int>::is_always_lock_free);
};

}  // namespace cosim::app
