#include "src/run/checkpoint.hpp"

#include <map>

namespace cosim::app {

void visit_run_state(state::StateArchive& a, SceneModel* model, std::span<const StatefulObserver> observers) {
  if (model) {
    state::StateGroup group(a, "model");
    model->visit_state(a);
  }
  state::StateGroup all(a, "observers");
  for (const StatefulObserver& o : observers) {
    state::StateGroup group(a, o.name);
    o.observer->visit_state(a);
  }
}

std::vector<StructureEntry> structure_fingerprint(const SceneModel& model,
                                                  std::span<const StatefulObserver> observers) {
  std::vector<StructureEntry> out;
  const SceneSpec& spec = model.spec();
  for (int b = 0; b < model.num_fe_bodies(); ++b) {
    const fe::Model& m = model.fe_model(b);
    out.push_back({"fe body " + model.fe_name(b),
                   std::to_string(m.num_nodes()) + " nodes, " + std::to_string(m.num_elements()) + " elements"});
  }
  for (const RigidBodySpec& r : spec.rigid_bodies) out.push_back({"rigid body " + r.name, to_string(r.type)});
  for (std::size_t c = 0; c < spec.contacts.size(); ++c) {
    const ContactSpec& cs = spec.contacts[c];
    out.push_back(
        {"contact " + std::to_string(c), (cs.name.empty() ? "" : cs.name + " ") + cs.pair[0] + "-" + cs.pair[1]});
  }
  for (std::size_t p = 0; p < spec.probes.size(); ++p) {
    const ProbeDefinition& d = model.probes()[p];
    out.push_back({"probe " + spec.probes[p].name, std::string(to_string(d.kind)) + ", " +
                                                       std::to_string(d.columns.size()) + " columns, " +
                                                       std::to_string(d.nodes.size()) + " nodes"});
  }
  out.push_back({"analysis.lift", spec.analysis.lift ? spec.analysis.lift->body : "none"});
  out.push_back({"analysis.release_contacts", std::to_string(spec.analysis.release_contacts.size()) + " contacts"});
  std::string names;
  for (const StatefulObserver& o : observers) names += (names.empty() ? "" : ", ") + o.name;
  out.push_back({"observers", names});
  return out;
}

std::string fingerprint_difference(const std::vector<StructureEntry>& saved, const std::vector<StructureEntry>& now) {
  std::map<std::string, std::string> saved_by_what, now_by_what;
  for (const StructureEntry& e : saved) saved_by_what[e.what] = e.value;
  for (const StructureEntry& e : now) now_by_what[e.what] = e.value;
  for (const StructureEntry& e : saved) {
    const auto it = now_by_what.find(e.what);
    if (it == now_by_what.end()) return e.what + ": in the checkpoint, not in the model now";
    if (it->second != e.value) return e.what + ": " + e.value + " in the checkpoint, " + it->second + " now";
  }
  for (const StructureEntry& e : now)
    if (!saved_by_what.count(e.what)) return e.what + ": in the model now, not in the checkpoint";
  if (saved != now) return "the order of bodies, contacts or probes differs";
  return "";
}

CheckpointObserver::CheckpointObserver(SceneModel& model, double every_s, double end_time, CheckpointSink& sink,
                                       std::vector<StatefulObserver> observers)
    : model_(model), clock_(every_s), end_time_(end_time), sink_(sink), observers_(std::move(observers)) {}

void CheckpointObserver::on_start(const SceneModel& model, StopToken&) { clock_.taken(model.time()); }

void CheckpointObserver::on_resume(const SceneModel& model, StopToken&) { clock_.taken(model.time()); }

void CheckpointObserver::on_step(const SceneModel& model, StopToken& stop) {
  if (stop.reason() == StopReason::Guard) return;  // the state that went wrong, even when due
  const double t = model.time();
  const bool stopping = stop.stop_requested();
  // The step that reaches end_time was cut short to land on it: not a state of a longer
  // run, so the checkpoint before it stays the latest.
  const bool at_end = t >= end_time_ * (1.0 - 1e-12);  // run_loop's end test
  if (at_end || !(clock_.due(t) || stopping)) return;
  sink_.write(model_, observers_);
  clock_.taken(t);
  ++written_;
}

}  // namespace cosim::app
