#include "src/run/checkpoint.hpp"

#include <cstdint>
#include <cstdio>
#include <map>

#include "src/common/text.hpp"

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
  // The constraint node sets: a restored velocity or displacement on a node that is
  // now free (or the reverse) would step on from a state no run of this scene reaches.
  for (int b = 0; b < model.num_fe_bodies(); ++b) {
    const fe::Model& m = model.fe_model(b);
    std::size_t fixed = 0, prescribed = 0;
    for (fe::Index i = 0; i < m.num_nodes(); ++i) {
      fixed += m.fixed_mask()[static_cast<std::size_t>(i)] != 0;
      prescribed += m.is_prescribed(i);
    }
    // Releases and elastic supports (constraints.release / .elastic) only when there are
    // any, so that the entry of a body without them reads as it always did.
    std::string rig;
    if (m.num_releases() > 0)
      rig +=
          ", " + std::to_string(m.num_released_nodes()) + " nodes in " + std::to_string(m.num_releases()) + " releases";
    for (const fe::ElasticSupport& e : m.elastic_supports())
      rig += ", elastic support on " + std::to_string(e.nodes().size()) + " nodes";
    out.push_back({"constraints of fe body " + model.fe_name(b), std::to_string(fixed) + " fixed nodes, " +
                                                                     std::to_string(prescribed) +
                                                                     " prescribed or attached nodes" + rig});
  }
  for (const RigidBodySpec& r : spec.rigid_bodies) out.push_back({"rigid body " + r.name, to_string(r.type)});
  // The slave side of each pair: its boundary nodes (FE) or surface samples (rigid-rigid,
  // set by sample_spacing_m), whose friction history the checkpoint holds by index.
  const coupling::ContactSolver& solver = model.simulation().contact();
  for (std::size_t c = 0; c < spec.contacts.size(); ++c) {
    const ContactSpec& cs = spec.contacts[c];
    std::string slaves;
    if (c < solver.pairs().size()) {
      const coupling::ContactPairDefinition& d = solver.pairs()[c];
      const auto boundary_nodes = [&](const coupling::BodyRef& body) {
        return std::to_string(solver.surface(body.index).boundary().nodes.size());
      };
      if (d.rigid_rigid_pair())
        slaves = ", " + std::to_string(solver.rigid_rigid_samples(static_cast<int>(c))) + " slave samples";
      else if (d.a.kind == coupling::BodyRef::Kind::Fe)
        slaves = ", " + boundary_nodes(d.a) + " slave nodes" +
                 (d.two_way && d.b.kind == coupling::BodyRef::Kind::Fe ? " + " + boundary_nodes(d.b) : "");
    }
    out.push_back({"contact " + std::to_string(c),
                   (cs.name.empty() ? "" : cs.name + " ") + cs.pair[0] + "-" + cs.pair[1] + slaves});
  }
  for (std::size_t p = 0; p < spec.probes.size(); ++p) {
    const ProbeDefinition& d = model.probes()[p];
    // The node ids as a 64-bit FNV-1a hash: which nodes a probe reads, not only how many.
    std::uint64_t hash = 14695981039346656037ull;
    for (const fe::Index node : d.nodes) {
      hash ^= static_cast<std::uint64_t>(node);
      hash *= 1099511628211ull;
    }
    char ids[32];
    std::snprintf(ids, sizeof ids, "%016llx", static_cast<unsigned long long>(hash));
    // A sensor's state is in the checkpoint; its own rate and capture frame shape the
    // output (a time axis of its own, position columns).
    std::string sensor;
    if (const auto& s = spec.probes[p].sensor)
      sensor = std::string(", sensor") + (s->rate_hz > 0.0 ? " at " + format_number(s->rate_hz) + " Hz" : "") +
               (s->frame ? " in a capture frame" : "");
    out.push_back({"probe " + spec.probes[p].name,
                   std::string(to_string(d.kind)) + ", " + std::to_string(d.columns.size()) + " columns, " +
                       std::to_string(d.nodes.size()) + " nodes (ids hash " + ids + ")" + sensor});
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
