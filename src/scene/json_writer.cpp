// The scene as JSON, with the scene file's keys: what runs (defaults filled, `auto`
// choices and finger recipes as their effective values, rpm levels as levels_rad_s).
#include <algorithm>

#include "src/scene/parser.hpp"

namespace cosim::app {

namespace {

Json vec(const Vec3d& v) { return Json::Array{Json(v[0]), Json(v[1]), Json(v[2])}; }

Json placement_json(const PlacementSpec& p) {
  Json j = Json::object();
  j.set("translation_m", vec(p.translation_m));
  if (p.rotation == PlacementSpec::Rotation::AxisAngle) {
    Json r = Json::object();
    r.set("axis", vec(p.axis)).set("angle_deg", p.angle_deg);
    j.set("rotation", r);
  } else if (p.rotation == PlacementSpec::Rotation::Euler) {
    j.set("euler_deg", vec(p.euler_deg));
  } else if (p.rotation == PlacementSpec::Rotation::Sequence) {
    Json::Array steps;
    for (const auto& step : p.sequence) {
      Json r = Json::object();
      r.set("axis", vec(step.axis)).set("angle_deg", step.angle_deg);
      steps.push_back(r);
    }
    j.set("rotations", steps);
  }
  return j;
}

Json profile_json(const rigid::MotionProfileSpec& p, const char* levels_key) {
  Json::Array levels;
  for (const auto& l : p.levels) levels.push_back(Json::Array{Json(l.t_start), Json(l.value)});
  Json j = Json::object();
  j.set("kind", name_of(kProfileKindNames, p.kind)).set(levels_key, levels).set("a_max", p.a_max).set("j_max", p.j_max);
  return j;
}

Json pair_json(const std::array<std::string, 2>& p) { return Json::Array{Json(p[0]), Json(p[1])}; }

const char* axis_name(int axis) { return name_of(kAxisNames, axis); }

}  // namespace

Json scene_to_json(const SceneSpec& s) {
  Json root = Json::object();
  root.set("description", s.description);
  const SimulationSpec& sim = s.simulation;
  Json bulk = Json::object();
  bulk.set("linear", sim.bulk_viscosity.linear).set("quadratic", sim.bulk_viscosity.quadratic);
  Json js = Json::object();
  js.set("end_time_s", sim.end_time_s)
      .set("dt_scale", sim.dt_scale)
      .set("mass_scaling_target_dt_s", sim.mass_scaling_target_dt_s)
      .set("threads", sim.threads)
      .set("global_step_estimate", sim.global_step_estimate)
      .set("gravity", vec(sim.gravity))
      .set("bulk_viscosity", bulk);
  root.set("simulation", js);

  Json::Array fe;
  for (const FeBodySpec& b : s.fe_bodies) {
    Json j = Json::object();
    j.set("name", b.name);
    Json mesh = Json::object();
    switch (b.mesh.kind) {
      case MeshSourceSpec::Kind::Box: {
        Json box = Json::object();
        const auto& d = b.mesh.box.divisions;
        box.set("lengths_m", vec(b.mesh.box.lengths_m))
            .set("divisions", Json::Array{Json(d[0]), Json(d[1]), Json(d[2])})
            .set("origin_m", vec(b.mesh.box.origin_m));
        mesh.set("box", box);
        break;
      }
      case MeshSourceSpec::Kind::Finger: {
        // The values that run (the recipe's where the scene leaves them out).
        const FingerRecipe g = effective_finger(b.mesh.finger);
        Json f = Json::object();
        f.set("model", to_string(b.mesh.finger.model))
            .set("length_m", g.length_m)
            .set("semi_axis_y_m", g.semi_axis_y_m)
            .set("semi_axis_z_m", g.semi_axis_z_m)
            .set("divisions_section", g.divisions_section)
            .set("divisions_length", g.divisions_length)
            .set("root_taper_length_m", g.root_taper_length_m)
            .set("root_taper_scale", g.root_taper_scale)
            .set("rib_count", g.rib_count)
            .set("rib_height_m", g.rib_height_m)
            .set("rib_width_m", g.rib_width_m);
        mesh.set("finger", f);
        break;
      }
      case MeshSourceSpec::Kind::Ellipsoid: {
        Json e = Json::object();
        e.set("semi_axes_m", vec(b.mesh.ellipsoid.semi_axes_m)).set("divisions", b.mesh.ellipsoid.divisions);
        const int h = b.mesh.ellipsoid.half_axis;
        e.set("half", h < 0 ? std::string("none")
                            : std::string(b.mesh.ellipsoid.half_positive ? "+" : "-") + static_cast<char>('x' + h));
        mesh.set("ellipsoid", e);
        break;
      }
      case MeshSourceSpec::Kind::File: mesh.set("file", b.mesh.file); break;
    }
    j.set("mesh", mesh);
    j.set("element", to_string(effective_element(b)));
    j.set("tet_formulation", fe::to_string(effective_tet_formulation(b)));
    Json mat = Json::object();
    mat.set("model", name_of(kMaterialModelNames, b.material.model))
        .set("E", b.material.youngs_modulus)
        .set("nu", b.material.poisson_ratio)
        .set("rho", b.material.density);
    j.set("material", mat);
    Json hg = Json::object();
    hg.set("stiffness", b.hourglass.stiffness).set("viscous", b.hourglass.viscous);
    j.set("hourglass", hg);
    Json damping = Json::object();
    damping.set("alpha", b.damping.alpha).set("beta", b.damping.beta);
    j.set("damping", damping);
    j.set("placement", placement_json(b.placement));
    Json::Array fixed, planes;
    for (const auto& f : b.constraints.fixed) fixed.emplace_back(f.text);
    for (const auto& p : b.constraints.symmetry_planes) {
      Json pj = Json::object();
      pj.set("normal", axis_name(p.normal)).set("at_m", p.at_m).set("tolerance_m", p.tolerance_m);
      planes.push_back(pj);
    }
    Json cons = Json::object();
    cons.set("fixed", fixed).set("symmetry_planes", planes);
    j.set("constraints", cons);
    if (b.attach_to) {
      Json a = Json::object();
      a.set("body", b.attach_to->body).set("node_set", b.attach_to->node_set.text);
      j.set("attach_to", a);
    }
    Json::Array masses;
    for (const auto& pm : b.point_masses) {
      Json mj = Json::object();
      mj.set("node_set", pm.node_set.text).set("mass_kg", pm.mass_kg);
      masses.push_back(mj);
    }
    j.set("point_masses", masses);
    Json::Array loads;
    for (const auto& load : b.loads) {
      Json lj = Json::object();
      lj.set("node_set", load.node_set.text);
      lj.set(load.impulse ? "impulse_N_s" : "force_N", vec(load.vector));
      lj.set("shape", to_string(load.effective_shape()));
      lj.set("start_s", load.start_s).set("duration_s", load.duration_s);
      loads.push_back(lj);
    }
    j.set("loads", loads);
    j.set("initial_velocity_m_s", vec(b.initial_velocity_m_s));
    fe.push_back(j);
  }
  root.set("fe_bodies", fe);
  if (!s.parameters.empty()) {
    Json params = Json::object();
    for (const auto& [name, value] : s.parameters) params.set(name, value);
    root.set("parameters", params);
  }

  Json::Array rigid_array;
  for (const RigidBodySpec& b : s.rigid_bodies) {
    Json j = Json::object();
    j.set("name", b.name);
    Json shape = Json::object();
    switch (b.shape.kind) {
      case RigidShapeSpec::Kind::Box: {
        Json x = Json::object();
        x.set("half_extents_m", vec(b.shape.half_extents_m));
        shape.set("box", x);
        break;
      }
      case RigidShapeSpec::Kind::Cylinder: {
        Json x = Json::object();
        x.set("radius_m", b.shape.radius_m).set("half_height_m", b.shape.half_height_m);
        shape.set("cylinder", x);
        break;
      }
      case RigidShapeSpec::Kind::Plane: shape.set("plane", Json::object()); break;
      case RigidShapeSpec::Kind::Ellipsoid: {
        Json x = Json::object();
        x.set("semi_axes_m", vec(b.shape.semi_axes_m));
        shape.set("ellipsoid", x);
        break;
      }
      case RigidShapeSpec::Kind::Mesh: {
        Json x = Json::object();
        x.set("file", b.shape.mesh_file);
        shape.set("mesh", x);
        break;
      }
    }
    j.set("shape", shape);
    j.set("type", to_string(b.type));
    if (b.type == RigidBodyType::Dynamic) {
      j.set("mass_kg", b.mass_kg);
      j.set("initial_velocity_m_s", vec(b.initial_velocity_m_s));
      j.set("initial_angular_velocity_rad_s", vec(b.initial_angular_velocity_rad_s));
      Json::Array locked;
      for (int d = 0; d < 6; ++d)
        if (d < 3 ? b.locked_translation[d] : b.locked_rotation[d - 3])
          locked.push_back(Json(std::string(d < 3 ? "u" : "r") + static_cast<char>('x' + d % 3)));
      j.set("locked_dofs", locked);
    }
    if (b.sampled_half_axis >= 0)
      j.set("sampled_half",
            std::string(b.sampled_half_positive ? "+" : "-") + static_cast<char>('x' + b.sampled_half_axis));
    j.set("pose", placement_json(b.pose));
    if (b.motion) {
      Json mo = Json::object();
      if (b.motion->has_translation) {
        Json t = Json::object();
        t.set("direction", vec(b.motion->direction)).set("profile", profile_json(b.motion->translation, "levels"));
        mo.set("translation", t);
      }
      if (b.motion->has_rotation) {
        Json t = Json::object();
        t.set("axis", vec(b.motion->axis))
            .set("pivot_m", vec(b.motion->pivot_m))
            .set("profile", profile_json(b.motion->rotation, "levels_rad_s"));
        mo.set("rotation", t);
      }
      j.set("motion", mo);
    }
    rigid_array.push_back(j);
  }
  root.set("rigid_bodies", rigid_array);

  Json::Array contacts;
  for (const ContactSpec& c : s.contacts) {
    Json j = Json::object();
    if (!c.name.empty()) j.set("name", c.name);
    j.set("pair", pair_json(c.pair))
        .set("mu_static", c.mu_static)
        .set("mu_dynamic", c.mu_dynamic)
        .set("decay", c.decay)
        .set("penalty_scale", c.penalty_scale)
        .set("damping_ratio", c.damping_ratio)
        .set("thickness_m", c.thickness_m);
    const auto rigid = [&](const std::string& n) {
      return std::none_of(s.fe_bodies.begin(), s.fe_bodies.end(), [&](const FeBodySpec& f) { return f.name == n; });
    };
    if (rigid(c.pair[0]) && rigid(c.pair[1]))
      j.set("sample_spacing_m", c.sample_spacing_m).set("rigid_stiffness_N_m3", c.rigid_stiffness_N_m3);
    contacts.push_back(j);
  }
  root.set("contacts", contacts);

  Json::Array probes;
  for (const ProbeSpec& p : s.probes) {
    Json j = Json::object();
    j.set("name", p.name).set("kind", to_string(p.kind));
    if (!p.body.empty()) j.set("body", p.body);
    if (const auto nodes = p.effective_node_set()) j.set("node_set", nodes->text);
    if (p.nearest_to_m) j.set("nearest_to_m", vec(*p.nearest_to_m));
    if (p.kind == ProbeKind::ContactForce) j.set("pair", pair_json(p.pair));
    probes.push_back(j);
  }
  root.set("probes", probes);
  Json analysis = Json::object();
  if (s.analysis.lift) {
    Json lift = Json::object();
    lift.set("body", s.analysis.lift->body)
        .set("axis", axis_name(s.analysis.lift->axis))
        .set("threshold_m", s.analysis.lift->threshold_m)
        .set("rest_time_s", s.analysis.lift->rest_time_s);
    analysis.set("lift", lift);
  }
  analysis.set("release_contacts", Json::array_of(s.analysis.release_contacts));
  root.set("analysis", analysis);

  Json fields = Json::object();
  fields.set("every_s", s.output.fields.every_s)
      .set("bodies", Json::array_of(s.output.fields.bodies))
      .set("format", to_string(s.output.fields.format));
  Json out = Json::object();
  out.set("file", s.output.file)
      .set("every_s", s.output.every_s)
      .set("fields", fields)
      .set("plots", s.output.plots)
      .set("keep_partial", s.output.keep_partial);
  root.set("output", out);
  return root;
}

}  // namespace cosim::app
