#pragma once
// A scene built and ready to run with the observers every run has: the run
// statistics (src/run/statistics.hpp) and, when a sink is attached, the probe and
// energy time histories (src/run/probe_recorder.hpp). The convenience most callers
// want; the parts (SceneModel, run_loop, the observers) are usable on their own.
#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "src/model/scene_model.hpp"
#include "src/run/checkpoint.hpp"
#include "src/run/probe_recorder.hpp"
#include "src/run/run_loop.hpp"
#include "src/run/statistics.hpp"

namespace cosim::app {

// An observer calling a function on the initial state and after every step.
class CallbackObserver : public RunObserver {
 public:
  explicit CallbackObserver(std::function<void(const SceneModel&)> callback) : callback_(std::move(callback)) {}
  void on_start(const SceneModel& model, StopToken&) override { callback_(model); }
  void on_step(const SceneModel& model, StopToken&) override { callback_(model); }

 private:
  std::function<void(const SceneModel&)> callback_;
};

class SceneRuntime {
 public:
  // Builds the model (throws SceneRuntimeError) and the statistics observer.
  explicit SceneRuntime(const SceneSpec& spec);
  ~SceneRuntime();
  SceneRuntime(const SceneRuntime&) = delete;
  SceneRuntime& operator=(const SceneRuntime&) = delete;

  // Records /probes/<name> and /energies into `sink` (before its first append) during
  // run(). The sink must outlive run().
  void attach_history(TimeHistorySink& sink);

  // Steps to simulation.end_time_s (or until `stop` is requested) with the statistics,
  // the history (when attached) and then `observers`, in that order, watching.
  // `resumed`: the model and the observers were restored from a checkpoint (run_loop).
  RunOutcome run(std::span<RunObserver* const> observers, StopToken& stop, bool resumed = false);
  // The statistics ("statistics") and, when attached, the history recorder ("history"):
  // the observers of every run whose state a checkpoint holds (src/run/checkpoint.hpp).
  std::vector<StatefulObserver> stateful_observers();
  // The same with `after_step` (may be empty) called on the initial state and after
  // every step.
  RunOutcome run(const std::function<void(const SceneRuntime&)>& after_step = {});

  SceneModel& model() { return model_; }
  const SceneModel& model() const { return model_; }
  const SceneSpec& spec() const { return model_.spec(); }
  coupling::CoSimulation& simulation() { return model_.simulation(); }
  const coupling::CoSimulation& simulation() const { return model_.simulation(); }
  rigid::World& world() { return model_.world(); }
  int num_fe_bodies() const { return model_.num_fe_bodies(); }
  const fe::Model& fe_model(int i) const { return model_.fe_model(i); }
  const std::string& fe_name(int i) const { return model_.fe_name(i); }
  double time() const { return model_.time(); }
  const RunStatistics& statistics() const { return statistics_.statistics(); }
  std::size_t samples() const { return static_cast<std::size_t>(statistics().samples); }
  ProbeValues probe_values(std::size_t probe) const { return model_.probe_values(probe); }

 private:
  SceneModel model_;
  RunStatisticsObserver statistics_;
  std::unique_ptr<ProbeRecorder> recorder_;
};

}  // namespace cosim::app
