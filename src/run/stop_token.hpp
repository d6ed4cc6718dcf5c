#pragma once
// A request to end a run early, checked by the run loop after every step: an
// observer that has what it needs (a study's record is long enough), or a signal
// handler, asks for a stop; the loop then ends after the current step and reports
// why, with every observer finished as for a complete run. Safe to request from a
// signal handler or another thread (a lock-free atomic).
#include <atomic>

namespace cosim::app {

enum class StopReason : int {
  None = 0,       // not requested
  Requested = 1,  // an observer or the caller asked for it
  Signal = 2,     // SIGINT / SIGTERM / SIGHUP
};

class StopToken {
 public:
  void request(StopReason reason = StopReason::Requested) {
    int expected = 0;
    reason_.compare_exchange_strong(expected, static_cast<int>(reason));
  }
  bool stop_requested() const { return reason_.load(std::memory_order_relaxed) != 0; }
  StopReason reason() const { return static_cast<StopReason>(reason_.load(std::memory_order_relaxed)); }

 private:
  std::atomic<int> reason_{0};
  static_assert(std::atomic<int>::is_always_lock_free);
};

}  // namespace cosim::app
