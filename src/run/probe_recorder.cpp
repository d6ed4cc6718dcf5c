#include "src/run/probe_recorder.hpp"

#include <string>

namespace cosim::app {

ProbeRecorder::ProbeRecorder(const SceneModel& model, TimeHistorySink& sink)
    : SampledObserver(model.spec().output.every_s), sink_(sink) {
  const auto& probes = model.probes();
  const SceneSpec& spec = model.spec();
  const double first_step = model.simulation().next_time_step();
  for (std::size_t p = 0; p < probes.size(); ++p) {
    const ProbeSpec& ps = spec.probes[p];
    sensor_of_probe_.push_back(-1);
    if (!ps.sensor) {
      probe_series_.push_back(sink.add_series(ps.name, probes[p].columns, "probes"));
      continue;
    }
    sensor_of_probe_.back() = static_cast<int>(sensors_.size());
    MarkerGeometry marker(model, p);
    SensorSignal signal(sensor_settings(ps, probes[p].columns.size()), first_step, spec.simulation.end_time_s);
    const bool own_rate = signal.own_rate();
    probe_series_.push_back(own_rate ? -1 : sink.add_series(ps.name, marker.columns(), "probes"));
    sensors_.push_back({p, std::move(marker), std::move(signal)});
  }
  energy_series_ = sink.add_series("energies",
                                   {{"fe_kinetic", "J"},
                                    {"fe_internal", "J"},
                                    {"fe_hourglass", "J"},
                                    {"fe_damping", "J"},
                                    {"fe_external_work", "J"},
                                    {"rigid_mechanical", "J"},
                                    {"rigid_external_work", "J"},
                                    {"drive_work", "J"},
                                    {"contact_penalty", "J"},
                                    {"contact_stick", "J"},
                                    {"friction_work", "J"},
                                    {"contact_damping_work", "J"},
                                    {"balance_error", "J"}},
                                   "");
}

ProbeRecorder::~ProbeRecorder() = default;

void ProbeRecorder::feed_sensors(const SceneModel& model) {
  std::array<double, ProbeValues::kMaxColumns> x{};
  for (Sensor& s : sensors_) {
    const std::span<double> row(x.data(), s.marker.columns().size());
    s.marker.measure(model, row);
    s.signal.advance(model.time(), row);
  }
}

// The sensors see every step, before the sample of that step end.
void ProbeRecorder::on_start(const SceneModel& model, StopToken& stop) {
  feed_sensors(model);
  SampledObserver::on_start(model, stop);
}

void ProbeRecorder::on_step(const SceneModel& model, StopToken& stop) {
  feed_sensors(model);
  SampledObserver::on_step(model, stop);
}

void ProbeRecorder::on_finish(const SceneModel& model) {
  SampledObserver::on_finish(model);
  if (own_series_written_) return;
  own_series_written_ = true;
  for (const Sensor& s : sensors_) {
    if (!s.signal.own_rate()) continue;
    const std::string& name = model.spec().probes[s.probe].name;
    sink_.write_series_with_time(name, s.marker.columns(), "probes", "/probe_times/" + name, s.signal.record_time(),
                                 s.signal.record_values());
  }
}

void ProbeRecorder::sample(const SceneModel& model, StopToken& /*stop*/) {
  std::array<double, ProbeValues::kMaxColumns> row{};
  for (std::size_t p = 0; p < probe_series_.size(); ++p) {
    if (probe_series_[p] < 0) continue;
    const int s = sensor_of_probe_[p];
    if (s < 0) {
      sink_.set(probe_series_[p], model.probe_values(p).span());
      continue;
    }
    Sensor& sensor = sensors_[static_cast<std::size_t>(s)];
    const std::span<double> values(row.data(), sensor.marker.columns().size());
    sensor.signal.sample(model.time(), values);
    sink_.set(probe_series_[p], values);
  }
  const coupling::CoSimEnergy& E = model.simulation().energies();
  const double energies[] = {E.fe_kinetic,       E.fe_internal,      E.fe_hourglass,          E.fe_damping,
                             E.fe_external_work, E.rigid_mechanical, E.rigid_external_work,   E.drive_work,
                             E.contact.penalty,  E.contact.stick,    E.contact.friction_work, E.contact.damping_work,
                             E.balance_error()};
  sink_.set(energy_series_, energies);
  sink_.append(model.time());
}

void ProbeRecorder::visit_state(state::StateArchive& archive) {
  SampledObserver::visit_state(archive);
  if (sensors_.empty()) return;  // a checkpoint of a scene without sensors is as it was
  state::StateGroup all(archive, "sensors");
  for (Sensor& s : sensors_) {
    state::StateGroup group(archive, "probe_" + std::to_string(s.probe));
    s.signal.visit_state(archive);
  }
}

}  // namespace cosim::app
