#pragma once
// An observer that acts at the sample times of a SampleClock (src/run/sample_clock.hpp):
// on the initial state, at the first step end at or after each k * every, and on the
// final state when the last step end was not a sample time (optional: a study that
// only wants the regular grid turns it off).
#include "src/run/observer.hpp"
#include "src/run/sample_clock.hpp"

namespace cosim::app {

class SampledObserver : public RunObserver {
 public:
  explicit SampledObserver(double every_s, bool sample_final_state = true)
      : clock_(every_s), sample_final_state_(sample_final_state) {}

  void on_start(const SceneModel& model, StopToken& stop) override { take(model, stop); }
  void on_step(const SceneModel& model, StopToken& stop) override {
    if (clock_.due(model.time())) take(model, stop);
  }
  void on_finish(const SceneModel& model) override {
    if (!sample_final_state_ || clock_.last() >= model.time()) return;
    StopToken ignored;  // the run is over: a stop request means nothing now
    take(model, ignored);
  }
  void visit_state(state::StateArchive& archive) override {
    state::StateGroup group(archive, "clock");
    clock_.visit_state(archive);
  }

 protected:
  // One sample of the state at model.time().
  virtual void sample(const SceneModel& model, StopToken& stop) = 0;

 private:
  void take(const SceneModel& model, StopToken& stop) {
    sample(model, stop);
    clock_.taken(model.time());
  }
  SampleClock clock_;
  bool sample_final_state_;
};

}  // namespace cosim::app
