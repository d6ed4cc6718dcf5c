#pragma once
// Records a run's probes and global energies into a time-history sink at the sample
// times of output.every_s (src/run/sample_clock.hpp):
//   /probes/<name>   the probe's columns (src/model/probes.hpp)
//   /energies        every term of coupling::CoSimEnergy (J): fe_kinetic,
//                    fe_internal, fe_hourglass, fe_damping, fe_external_work,
//                    rigid_mechanical, rigid_external_work, drive_work,
//                    contact_penalty, contact_stick, friction_work,
//                    contact_damping_work, balance_error
#include <vector>

#include "src/run/sampled_observer.hpp"
#include "src/run/time_history.hpp"

namespace cosim::app {

class ProbeRecorder : public SampledObserver {
 public:
  // Registers the series on `sink` (before its first append). The sink must outlive
  // the recorder's run.
  ProbeRecorder(const SceneModel& model, TimeHistorySink& sink);

 protected:
  void sample(const SceneModel& model, StopToken& stop) override;

 private:
  TimeHistorySink& sink_;
  std::vector<TimeHistorySink::SeriesId> probe_series_;
  TimeHistorySink::SeriesId energy_series_ = -1;
};

}  // namespace cosim::app
