#pragma once
// When a sampled output is due. Samples belong at t_k = k * every (k = 0, 1, ...);
// an explicit run reaches t_k only within a step, so sample k is taken at the first
// step end at or after t_k, and the next due time skips every t_k already passed
// (steps longer than `every` give one sample per step). The relative (1e-9) and
// absolute (1e-15 s) slack keep a step end that lands on t_k up to rounding from
// being deferred by a whole step. The one clock of every sampled output: time
// histories, field snapshots and the studies' probe records.
//
// The next due time is computed from the sample count, next = k * every with
// k = floor(t / every) + 1 after a sample at t, never by adding `every` to the last
// due time: an interval far below the step (1e-20 s against 1e-6 s steps) would take
// 1e14 additions per step, and below the rounding of t (next + every == next) the
// addition never advances at all. k is a double: it only has to exceed t / every,
// which it does by at least one unit of rounding even above 2^53.
#include <cmath>

#include "state/state_archive.hpp"

namespace cosim::app {

class SampleClock {
 public:
  explicit SampleClock(double every_s) : every_(every_s) {}
  // Whether a sample is due at a step end at time t.
  bool due(double t) const { return t >= next_ * (1.0 - 1e-9) - 1e-15; }
  // Records a sample taken at t and advances the due time past it.
  void taken(double t) {
    last_ = t;
    const double passed = std::floor((t * (1.0 + 1e-9) + 1e-15) / every_);
    count_ = std::fmax(count_ + 1.0, passed + 1.0);
    // Past t by more than the slack of due(): an interval below the rounding of t
    // would otherwise be due again at the same step end.
    next_ = std::fmax(count_ * every_, t * (1.0 + 2e-9) + 2e-15);
  }
  // The time of the last sample taken (< 0: none yet).
  double last() const { return last_; }
  double every() const { return every_; }
  // Checkpoint state: the count, the next due time and the last sample (the interval
  // is the scene's; a restart that changes it samples on at the new one).
  void visit_state(state::StateArchive& a) {
    a.value("count", count_);
    a.value("next", next_);
    a.value("last", last_);
  }

 private:
  double every_;
  double count_ = 0.0;  // k of the next due time t_k
  double next_ = 0.0;
  double last_ = -1.0;
};

}  // namespace cosim::app
