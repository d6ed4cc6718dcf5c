#pragma once
// What watches a run: the run loop (src/run/run_loop.hpp) calls every observer, in the
// order given, once on the initial state, after every step, and once at the end
// (after the last step, or after the step at which a stop was requested). Observers
// read the model; they never change its state. One may end the run early through the
// stop token (a study that has recorded enough).
// A run restarted from a checkpoint (src/run/checkpoint.hpp) calls on_resume instead
// of on_start: the initial state was seen by the run that wrote the checkpoint, and
// each observer's own state (sample clocks, sums, streaks) was restored through
// visit_state, the one description of what an observer carries from step to step.
#include "src/model/scene_model.hpp"
#include "src/run/stop_token.hpp"
#include "state/state_archive.hpp"

namespace cosim::app {

class RunObserver {
 public:
  virtual ~RunObserver() = default;
  virtual void on_start(const SceneModel& /*model*/, StopToken& /*stop*/) {}
  virtual void on_step(const SceneModel& /*model*/, StopToken& /*stop*/) {}
  virtual void on_finish(const SceneModel& /*model*/) {}
  virtual void on_resume(const SceneModel& /*model*/, StopToken& /*stop*/) {}
  // Checkpoint state (state/state_archive.hpp); the default carries none.
  virtual void visit_state(state::StateArchive& /*archive*/) {}
};

}  // namespace cosim::app
