#pragma once
// Checkpoints of a run: what they hold, when they are written, and the check that a
// checkpoint fits the model it is restored into. The files themselves are the io
// layer's (src/io/checkpoint.hpp, HDF5); this layer sees them through CheckpointSink.
//
// What a checkpoint holds is one visit (visit_run_state): the model's state
// (SceneModel::visit_state: FE bodies, rigid world, co-simulation with its contacts and
// friction history) under "model", and every observer that carries state under
// "observers/<name>" (sample clocks, the run statistics, the guards' streaks). Restoring
// is the same visit with a reading archive.
//
// The structure fingerprint lists what must be the same for a restore to make sense:
// the FE bodies with their node and element counts and constraint node sets (fixed,
// prescribed or attached), the rigid bodies with their kind, the contact pairs with
// their slave side (boundary nodes, or rigid-rigid surface samples), the probes with
// their columns, node ids and sensors (own rate, capture frame), the analysis bodies and the observers. A --set that changes any of them is refused by
// name; values (materials, damping, end time, output keys) may change.
#include <span>
#include <string>
#include <vector>

#include "src/model/scene_model.hpp"
#include "src/run/observer.hpp"
#include "src/run/sample_clock.hpp"
#include "state/state_archive.hpp"

namespace cosim::app {

// An observer whose state a checkpoint holds, under its name.
struct StatefulObserver {
  std::string name;  // "statistics", "history", "guards"
  RunObserver* observer = nullptr;
};

// Saves (writing archive) or restores (reading archive) everything a checkpoint holds:
// the model (skipped when null) and the observers given (a restore may take them in
// several calls: the history recorder exists only once its file does).
void visit_run_state(state::StateArchive& archive, SceneModel* model, std::span<const StatefulObserver> observers);

// One line of the structure fingerprint: what ("fe body finger_A") and its value
// ("1080 nodes, 880 elements").
struct StructureEntry {
  std::string what, value;
  friend bool operator==(const StructureEntry&, const StructureEntry&) = default;
};
std::vector<StructureEntry> structure_fingerprint(const SceneModel& model, std::span<const StatefulObserver> observers);
// "" when `saved` and `now` agree, else the first difference:
// "fe body finger_A: 1080 nodes, 880 elements in the checkpoint, 2040 nodes, 1700 elements now".
std::string fingerprint_difference(const std::vector<StructureEntry>& saved, const std::vector<StructureEntry>& now);

// Where checkpoints go (src/io/checkpoint.hpp writes files).
class CheckpointSink {
 public:
  virtual ~CheckpointSink() = default;
  // Writes one checkpoint of the model and the observers at the model's current time.
  virtual void write(SceneModel& model, std::span<const StatefulObserver> observers) = 0;
};

// Writes a checkpoint every `every_s` of simulated time (at the first step end at or
// after each k * every_s, the clock of src/run/sample_clock.hpp) and at the step after
// which a signal or an observer asked for a stop (not a guard: its state is the one
// that went wrong). Always after the other observers' on_step, so that their state
// includes the step: it must be the last observer. Never at the step that reaches the
// end (even when it is due): that step was cut short to land on end_time_s, so its
// state is on no longer run's path, while a periodic checkpoint is a state of every run
// of the scene that goes past it.
class CheckpointObserver : public RunObserver {
 public:
  // `end_time`: the run's end (no checkpoint at the step that reaches it).
  CheckpointObserver(SceneModel& model, double every_s, double end_time, CheckpointSink& sink,
                     std::vector<StatefulObserver> observers);
  void on_start(const SceneModel& model, StopToken& stop) override;
  void on_resume(const SceneModel& model, StopToken& stop) override;
  void on_step(const SceneModel& model, StopToken& stop) override;
  int written() const { return written_; }

 private:
  SceneModel& model_;  // the writer only reads it (visit_state is one function for both ways)
  SampleClock clock_;
  double end_time_;
  CheckpointSink& sink_;
  std::vector<StatefulObserver> observers_;
  int written_ = 0;
};

}  // namespace cosim::app
