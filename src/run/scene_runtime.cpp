#include "src/run/scene_runtime.hpp"

namespace cosim::app {

SceneRuntime::SceneRuntime(const SceneSpec& spec) : model_(spec), statistics_(model_) {}

SceneRuntime::~SceneRuntime() = default;

void SceneRuntime::attach_history(TimeHistorySink& sink) { recorder_ = std::make_unique<ProbeRecorder>(model_, sink); }

RunOutcome SceneRuntime::run(std::span<RunObserver* const> observers, StopToken& stop, bool resumed) {
  std::vector<RunObserver*> all{&statistics_};
  if (recorder_) all.push_back(recorder_.get());
  all.insert(all.end(), observers.begin(), observers.end());
  return run_loop(model_, model_.spec().simulation.end_time_s, all, stop, resumed);
}

std::vector<StatefulObserver> SceneRuntime::stateful_observers() {
  std::vector<StatefulObserver> out{{"statistics", &statistics_}};
  if (recorder_) out.push_back({"history", recorder_.get()});
  return out;
}

RunOutcome SceneRuntime::run(const std::function<void(const SceneRuntime&)>& after_step) {
  StopToken stop;
  if (!after_step) return run({}, stop);
  CallbackObserver callback([this, &after_step](const SceneModel&) { after_step(*this); });
  RunObserver* observers[] = {&callback};
  return run(observers, stop);
}

}  // namespace cosim::app
