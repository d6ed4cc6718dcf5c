#include "src/run/run_loop.hpp"

namespace cosim::app {

RunOutcome run_loop(SceneModel& model, double end_time, std::span<RunObserver* const> observers, StopToken& stop,
                    bool resumed) {
  for (RunObserver* o : observers) {
    if (resumed)
      o->on_resume(model, stop);
    else
      o->on_start(model, stop);
  }
  // The relative slack ends the run at end_time up to rounding of the summed steps
  // instead of taking one more step of ~1e-12 end_time.
  while (!stop.stop_requested() && model.time() < end_time * (1.0 - 1e-12)) {
    model.advance(end_time);
    for (RunObserver* o : observers) o->on_step(model, stop);
  }
  for (RunObserver* o : observers) o->on_finish(model);
  RunOutcome outcome;
  outcome.completed = model.time() >= end_time * (1.0 - 1e-12);
  outcome.stop_reason = outcome.completed ? StopReason::None : stop.reason();
  return outcome;
}

}  // namespace cosim::app
