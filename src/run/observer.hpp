#pragma once
// What watches a run: the run loop (src/run/run_loop.hpp) calls every observer, in the
// order given, once on the initial state, after every step, and once at the end
// (after the last step, or after the step at which a stop was requested). Observers
// read the model; they never change its state. One may end the run early through the
// stop token (a study that has recorded enough).
#include "src/model/scene_model.hpp"
#include "src/run/stop_token.hpp"

namespace cosim::app {

class RunObserver {
 public:
  virtual ~RunObserver() = default;
  virtual void on_start(const SceneModel& /*model*/, StopToken& /*stop*/) {}
  virtual void on_step(const SceneModel& /*model*/, StopToken& /*stop*/) {}
  virtual void on_finish(const SceneModel& /*model*/) {}
};

}  // namespace cosim::app
