// Reading a whole scene from a validated tree: the sections in order, the rules that
// join fields (a probe kind's keys, mu_dynamic <= mu_static, rigid-rigid pairs only...)
// and the cross-references (names of bodies, contacts and probes: unique, and known
// where they are used).
#include <algorithm>
#include <map>
#include <set>
#include <utility>

#include "src/common/text.hpp"
#include "src/scene/reader.hpp"

namespace cosim::app::scene_detail {

SceneSpec read_scene(const Context& ctx, const std::filesystem::path& base_dir, const YAML::Node& root) {
  const Reader r(ctx, base_dir);
  const Level top{root, "", ""};
  SceneSpec spec;
  spec.description = r.string(top, "description");

  const Level sim = r.child(top, "simulation");
  spec.simulation.end_time_s = r.number(sim, "end_time_s");
  spec.simulation.dt_scale = r.number(sim, "dt_scale");
  spec.simulation.mass_scaling_target_dt_s = r.number(sim, "mass_scaling_target_dt_s");
  spec.simulation.threads = r.integer(sim, "threads");
  spec.simulation.global_step_estimate = r.boolean(sim, "global_step_estimate");
  spec.simulation.gravity = r.vec3(sim, "gravity");
  const Level bv = r.child(sim, "bulk_viscosity");
  spec.simulation.bulk_viscosity.linear = r.number(bv, "linear");
  spec.simulation.bulk_viscosity.quadratic = r.number(bv, "quadratic");

  const std::vector<Level> fe_levels = r.active_items(top, "fe_bodies");
  for (const Level& m : fe_levels) spec.fe_bodies.push_back(read_fe_body(r, m));
  const std::vector<Level> rigid_levels = r.active_items(top, "rigid_bodies");
  for (const Level& m : rigid_levels) spec.rigid_bodies.push_back(read_rigid_body(r, m));

  // Body names: unique over FE and rigid bodies.
  std::vector<std::string> fe_names, rigid_names, all_names;
  std::map<std::string, std::string> name_path;
  auto add_name = [&](const std::string& name, const std::string& path) {
    const auto [it, fresh] = name_path.emplace(name, path);
    if (!fresh) ctx.fail(path, "duplicate body name '" + name + "' (also " + it->second + ")");
    all_names.push_back(name);
  };
  for (std::size_t i = 0; i < spec.fe_bodies.size(); ++i) {
    add_name(spec.fe_bodies[i].name, fe_levels[i].path + ".name");
    fe_names.push_back(spec.fe_bodies[i].name);
  }
  for (std::size_t i = 0; i < spec.rigid_bodies.size(); ++i) {
    add_name(spec.rigid_bodies[i].name, rigid_levels[i].path + ".name");
    rigid_names.push_back(spec.rigid_bodies[i].name);
  }
  auto is_in = [](const std::string& n, const std::vector<std::string>& v) {
    return std::find(v.begin(), v.end(), n) != v.end();
  };
  for (std::size_t i = 0; i < spec.fe_bodies.size(); ++i) {
    const auto& a = spec.fe_bodies[i].attach_to;
    if (a && !is_in(a->body, rigid_names))
      ctx.fail(fe_levels[i].path + ".attach_to.body",
               "no rigid body named '" + a->body + "'" + suggestion(a->body, rigid_names));
  }

  // Contacts.
  std::set<std::pair<std::string, std::string>> pairs;
  std::map<std::string, std::string> contact_names;
  for (const Level& m : r.active_items(top, "contacts")) {
    ContactSpec c;
    if (r.has(m, "name")) {
      c.name = r.string(m, "name");
      const auto [it, fresh] = contact_names.emplace(c.name, m.path + ".name");
      if (!fresh) ctx.fail(m.path + ".name", "duplicate contact name '" + c.name + "' (also " + it->second + ")");
    }
    c.pair = r.pair(m, "pair");
    for (int k = 0; k < 2; ++k)
      if (!is_in(c.pair[k], all_names))
        ctx.fail(m.path + ".pair." + std::to_string(k),
                 "no body named '" + c.pair[k] + "'" + suggestion(c.pair[k], all_names));
    if (c.pair[0] == c.pair[1])
      ctx.fail(m.path + ".pair", "a body cannot be in contact with itself (self-contact is not supported)");
    const bool rigid_rigid = !is_in(c.pair[0], fe_names) && !is_in(c.pair[1], fe_names);
    if (rigid_rigid) {
      auto dynamic = [&](const std::string& n) {
        for (const RigidBodySpec& b : spec.rigid_bodies)
          if (b.name == n) return b.type == RigidBodyType::Dynamic;
        return false;
      };
      if (!dynamic(c.pair[0]) && !dynamic(c.pair[1]))
        ctx.fail(m.path + ".pair", "rigid-rigid contact needs a dynamic body: '" + c.pair[0] + "' and '" + c.pair[1] +
                                       "' are both static or kinematic");
    } else {
      for (const char* key : {"sample_spacing_m", "rigid_stiffness_N_m3"})
        if (r.has(m, key)) ctx.fail(m.path + "." + key, "applies to rigid-rigid pairs only");
    }
    const auto key = std::minmax(c.pair[0], c.pair[1]);
    if (!pairs.insert({key.first, key.second}).second)
      ctx.fail(m.path + ".pair", "duplicate contact pair [" + c.pair[0] + ", " + c.pair[1] + "]");
    c.mu_static = r.number(m, "mu_static");
    c.mu_dynamic = r.number(m, "mu_dynamic");
    if (c.mu_dynamic > c.mu_static)
      ctx.fail(m.path + ".mu_dynamic", "must be <= mu_static (" + format_number(c.mu_static) + "), got " + format_number(c.mu_dynamic));
    c.decay = r.number(m, "decay");
    c.penalty_scale = r.number(m, "penalty_scale");
    c.damping_ratio = r.number(m, "damping_ratio");
    c.thickness_m = r.number(m, "thickness_m");
    c.sample_spacing_m = r.number(m, "sample_spacing_m");
    c.rigid_stiffness_N_m3 = r.number(m, "rigid_stiffness_N_m3");
    spec.contacts.push_back(c);
  }

  // Probes.
  std::map<std::string, std::string> probe_names;
  for (const Level& m : r.active_items(top, "probes")) {
    ProbeSpec p;
    p.name = r.string(m, "name");
    const auto [it, fresh] = probe_names.emplace(p.name, m.path + ".name");
    if (!fresh) ctx.fail(m.path + ".name", "duplicate probe name '" + p.name + "' (also " + it->second + ")");
    p.kind = r.enumeration(m, "kind", kProbeKindNames);
    const std::string kind = to_string(p.kind);
    // Which keys each kind takes.
    std::vector<std::string> takes;
    switch (p.kind) {
      case ProbeKind::Point:
      case ProbeKind::FingerTip: takes = {"body", "node_set", "nearest_to_m"}; break;
      case ProbeKind::BodyCenter:
      case ProbeKind::MaxStress: takes = {"body"}; break;
      case ProbeKind::ContactForce: takes = {"pair"}; break;
      case ProbeKind::Energies: break;
    }
    for (const char* key : {"body", "node_set", "nearest_to_m", "pair"})
      if (r.has(m, key) && !is_in(key, takes))
        ctx.fail(m.path + "." + key,
                 "does not apply to a " + kind + " probe" +
                     (takes.empty() ? std::string(" (it takes no keys)") : " (it takes " + join(takes) + ")"));
    if (is_in("body", takes)) {
      if (!r.has(m, "body")) ctx.fail(m.path + ".body", "missing required key 'body' for a " + kind + " probe");
      p.body = r.string(m, "body");
      const bool fe_only = p.kind != ProbeKind::BodyCenter;
      const std::vector<std::string>& names = fe_only ? fe_names : all_names;
      if (!is_in(p.body, names))
        ctx.fail(m.path + ".body", std::string("no ") + (fe_only ? "FE " : "") + "body named '" + p.body + "'" +
                                       suggestion(p.body, names));
    }
    if (p.kind == ProbeKind::Point || p.kind == ProbeKind::FingerTip) {
      const bool has_set = r.has(m, "node_set"), has_point = r.has(m, "nearest_to_m");
      if (has_set && has_point) ctx.fail(m.path + ".nearest_to_m", "give node_set or nearest_to_m, not both");
      if (has_set) p.node_set = r.selector(m, "node_set");
      if (has_point) p.nearest_to_m = r.vec3(m, "nearest_to_m");
      // A finger_tip probe with neither: effective_node_set().
      if (!has_set && !has_point && p.kind == ProbeKind::Point)
        ctx.fail(m.path, "a point probe needs node_set or nearest_to_m");
    }
    if (p.kind == ProbeKind::ContactForce) {
      if (!r.has(m, "pair")) ctx.fail(m.path + ".pair", "missing required key 'pair' for a contact_force probe");
      p.pair = r.pair(m, "pair");
      const auto key = std::minmax(p.pair[0], p.pair[1]);
      if (!pairs.count({key.first, key.second})) {
        std::vector<std::string> known;
        for (const auto& c : spec.contacts) known.push_back("[" + c.pair[0] + ", " + c.pair[1] + "]");
        ctx.fail(m.path + ".pair",
                 "no contacts entry for [" + p.pair[0] + ", " + p.pair[1] + "]" +
                     (known.empty() ? std::string(" (there are none)") : "; contacts: " + join(known)));
      }
    }
    spec.probes.push_back(p);
  }

  // Analysis.
  const Level analysis = r.child(top, "analysis");
  if (r.has(analysis, "lift")) {
    const Level lift = r.child(analysis, "lift");
    LiftAnalysisSpec l;
    l.body = r.string(lift, "body");
    if (!is_in(l.body, all_names))
      ctx.fail(lift.path + ".body", "no body named '" + l.body + "'" + suggestion(l.body, all_names));
    l.axis = r.enumeration(lift, "axis", kAxisNames);
    l.threshold_m = r.number(lift, "threshold_m");
    l.rest_time_s = r.number(lift, "rest_time_s");
    spec.analysis.lift = l;
  }
  spec.analysis.release_contacts = r.strings(analysis, "release_contacts");
  {
    std::vector<std::string> named;
    for (const auto& c : spec.contacts)
      if (!c.name.empty()) named.push_back(c.name);
    for (std::size_t i = 0; i < spec.analysis.release_contacts.size(); ++i) {
      const std::string& n = spec.analysis.release_contacts[i];
      if (!is_in(n, named))
        ctx.fail(analysis.path + ".release_contacts." + std::to_string(i),
                 "no contact named '" + n + "'" + suggestion(n, named));
    }
  }

  // Output.
  const Level out = r.child(top, "output");
  spec.output.file = r.string(out, "file");
  spec.output.every_s = r.number(out, "every_s");
  const Level fields = r.child(out, "fields");
  spec.output.fields.every_s = r.number(fields, "every_s");
  spec.output.fields.bodies = r.strings(fields, "bodies");
  for (std::size_t i = 0; i < spec.output.fields.bodies.size(); ++i) {
    const std::string& n = spec.output.fields.bodies[i];
    if (!is_in(n, fe_names))
      ctx.fail(fields.path + ".bodies." + std::to_string(i), "no FE body named '" + n + "'" + suggestion(n, fe_names));
  }
  spec.output.fields.format = r.enumeration(fields, "format", kFieldFormatNames);
  spec.output.plots = r.boolean(out, "plots");
  spec.output.keep_partial = r.boolean(out, "keep_partial");
  return spec;
}

}  // namespace cosim::app::scene_detail
