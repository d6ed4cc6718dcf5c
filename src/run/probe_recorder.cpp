#include "src/run/probe_recorder.hpp"

namespace cosim::app {

ProbeRecorder::ProbeRecorder(const SceneModel& model, TimeHistorySink& sink)
    : SampledObserver(model.spec().output.every_s), sink_(sink) {
  const auto& probes = model.probes();
  for (std::size_t p = 0; p < probes.size(); ++p)
    probe_series_.push_back(sink.add_series(model.spec().probes[p].name, probes[p].columns, "probes"));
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

void ProbeRecorder::sample(const SceneModel& model, StopToken& /*stop*/) {
  for (std::size_t p = 0; p < probe_series_.size(); ++p) sink_.set(probe_series_[p], model.probe_values(p).span());
  const coupling::CoSimEnergy& E = model.simulation().energies();
  const double row[] = {E.fe_kinetic,       E.fe_internal,      E.fe_hourglass,          E.fe_damping,
                        E.fe_external_work, E.rigid_mechanical, E.rigid_external_work,   E.drive_work,
                        E.contact.penalty,  E.contact.stick,    E.contact.friction_work, E.contact.damping_work,
                        E.balance_error()};
  sink_.set(energy_series_, row);
  sink_.append(model.time());
}

}  // namespace cosim::app
