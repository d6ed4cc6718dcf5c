#include "src/run/probe_sampler.hpp"

#include <string>

#include "src/common/error.hpp"

namespace cosim::app {

ProbeSampler::ProbeSampler(std::size_t probe, double every_s, double end_time_s, KeepGoing keep_going)
    : SampledObserver(every_s, /*sample_final_state=*/false),
      probe_(probe),
      end_time_s_(end_time_s),
      keep_going_(std::move(keep_going)) {
  const std::size_t expected = static_cast<std::size_t>(end_time_s / every_s) + 2;
  record_.time_s.reserve(expected);
  record_.values.reserve(expected);
}

void ProbeSampler::feed_sensor(const SceneModel& model) {
  if (!sensor_) return;
  std::array<double, ProbeValues::kMaxColumns> x{};
  const std::span<double> row(x.data(), marker_->columns().size());
  marker_->measure(model, row);
  sensor_->advance(model.time(), row);
}

void ProbeSampler::on_start(const SceneModel& model, StopToken& stop) {
  const ProbeSpec& ps = model.spec().probes.at(probe_);
  if (ps.sensor) {
    // A capture frame turns the record into positions; the studies compare displacements.
    if (ps.sensor->frame)
      throw Error({}, "probe " + ps.name +
                          ": a sensor with a capture frame records positions, and this study compares "
                          "displacements; leave sensor.frame out (the channel map's frame fit does that part)");
    marker_.emplace(model, probe_);
    sensor_.emplace(sensor_settings(ps, marker_->columns().size()), model.simulation().next_time_step(), end_time_s_);
  }
  feed_sensor(model);
  SampledObserver::on_start(model, stop);
}

void ProbeSampler::on_step(const SceneModel& model, StopToken& stop) {
  feed_sensor(model);
  SampledObserver::on_step(model, stop);
}

void ProbeSampler::sample(const SceneModel& model, StopToken& stop) {
  const ProbeValues v = model.probe_values(probe_);
  if (v.size() != 3)
    throw Error({}, "probe " + model.spec().probes.at(probe_).name + " has " + std::to_string(v.size()) +
                        " columns; the sampler records three-column (point, finger_tip, body_center) probes");
  std::array<double, 3> u{v[0], v[1], v[2]};
  if (sensor_) sensor_->sample(model.time(), u);
  record_.time_s.push_back(model.time());
  record_.values.push_back(u);
  if (keep_going_ && !keep_going_(model.time(), u)) stop.request();
}

}  // namespace cosim::app
