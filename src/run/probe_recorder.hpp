#pragma once
// Records a run's probes and global energies into a time-history sink at the sample
// times of output.every_s (src/run/sample_clock.hpp):
//   /probes/<name>   the probe's columns (src/model/probes.hpp)
//   /energies        every term of coupling::CoSimEnergy (J): fe_kinetic,
//                    fe_internal, fe_hourglass, fe_damping, fe_external_work,
//                    rigid_mechanical, rigid_external_work, drive_work,
//                    contact_penalty, contact_stick, friction_work,
//                    contact_damping_work, balance_error
// A probe with a sensor (src/run/probe_sensor.hpp) records what its sensor makes of
// the probe, fed at every step; a sensor with its own rate writes /probes/<name> on its
// own time axis /probe_times/<name> at the end of the run instead (its record goes
// through visit_state, so a restart carries it).
#include <memory>
#include <vector>

#include "src/run/probe_sensor.hpp"
#include "src/run/sampled_observer.hpp"
#include "src/run/time_history.hpp"

namespace cosim::app {

class ProbeRecorder : public SampledObserver {
 public:
  // Registers the series on `sink` (before its first append). The sink must outlive
  // the recorder's run.
  ProbeRecorder(const SceneModel& model, TimeHistorySink& sink);
  ~ProbeRecorder() override;

  void on_start(const SceneModel& model, StopToken& stop) override;
  void on_step(const SceneModel& model, StopToken& stop) override;
  void on_finish(const SceneModel& model) override;
  void visit_state(state::StateArchive& archive) override;

 protected:
  void sample(const SceneModel& model, StopToken& stop) override;

 private:
  struct Sensor {
    std::size_t probe = 0;
    MarkerGeometry marker;
    SensorSignal signal;
  };
  void feed_sensors(const SceneModel& model);

  TimeHistorySink& sink_;
  std::vector<TimeHistorySink::SeriesId> probe_series_;  // -1: a sensor on its own time axis
  std::vector<int> sensor_of_probe_;                     // index into sensors_, -1 = none
  std::vector<Sensor> sensors_;
  TimeHistorySink::SeriesId energy_series_ = -1;
  bool own_series_written_ = false;
};

}  // namespace cosim::app
