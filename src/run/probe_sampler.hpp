#pragma once
// The record of one three-column probe (a point or finger_tip displacement) at the
// sample times of `every_s`, kept in memory for the studies that analyse a response
// (ring-downs, fits). Only the regular grid is sampled (no extra sample of the final
// state). A predicate may end the run once the record holds enough: it is asked after
// every sample, and a false answer requests a stop.
//
// A probe with a `sensor` (src/run/probe_sensor.hpp) is recorded as its sensor sees it
// (marker stand-off, capture frame, low-pass, latency, noise), fed at every step like
// the run's history records it; an own `rate_hz` is not applied: the studies sample
// the sensor's signal at their own `every_s`.
#include <array>
#include <cstddef>
#include <functional>
#include <optional>
#include <vector>

#include "src/run/probe_sensor.hpp"

#include "src/run/sampled_observer.hpp"

namespace cosim::app {

struct ProbeRecord {
  std::vector<double> time_s;
  std::vector<std::array<double, 3>> values;  // the probe's three columns (m)
};

class ProbeSampler : public SampledObserver {
 public:
  using KeepGoing = std::function<bool(double time_s, const std::array<double, 3>& values)>;
  // `end_time_s` sizes the record up front, so sampling allocates nothing.
  ProbeSampler(std::size_t probe, double every_s, double end_time_s, KeepGoing keep_going = {});
  const ProbeRecord& record() const { return record_; }
  ProbeRecord take_record() { return std::move(record_); }

 protected:
  void on_start(const SceneModel& model, StopToken& stop) override;
  void on_step(const SceneModel& model, StopToken& stop) override;
  void sample(const SceneModel& model, StopToken& stop) override;

 private:
  void feed_sensor(const SceneModel& model);
  std::size_t probe_;
  double end_time_s_;
  std::optional<MarkerGeometry> marker_;
  std::optional<SensorSignal> sensor_;
  KeepGoing keep_going_;
  ProbeRecord record_;
};

}  // namespace cosim::app
