#pragma once
// When a sampled output is due. Samples belong at t_k = k * every (k = 0, 1, ...);
// an explicit run reaches t_k only within a step, so sample k is taken at the first
// step end at or after t_k, and the next due time skips every t_k already passed
// (steps longer than `every` give one sample per step). The relative (1e-9) and
// absolute (1e-15 s) slack keep a step end that lands on t_k up to rounding from
// being deferred by a whole step. The one clock of every sampled output: time
// histories, field snapshots and the studies' probe records.
namespace cosim::app {

class SampleClock {
 public:
  explicit SampleClock(double every_s) : every_(every_s) {}
  // Whether a sample is due at a step end at time t.
  bool due(double t) const { return t >= next_ * (1.0 - 1e-9) - 1e-15; }
  // Records a sample taken at t and advances the due time past it.
  void taken(double t) {
    last_ = t;
    while (next_ <= t * (1.0 + 1e-9) + 1e-15) next_ += every_;
  }
  // The time of the last sample taken (< 0: none yet).
  double last() const { return last_; }
  double every() const { return every_; }

 private:
  double every_;
  double next_ = 0.0;
  double last_ = -1.0;
};

}  // namespace cosim::app
