// Reading FE and rigid bodies (placement, mesh source, material, constraints, loads,
// shape, motion) from a validated tree, with the rules that join their fields.
#include <algorithm>

#include "rigid/error.hpp"
#include "rigid/motion_profile.hpp"
#include "src/common/text.hpp"
#include "src/scene/reader.hpp"

namespace cosim::app::scene_detail {

PlacementSpec read_placement(const Reader& r, const Level& m) {
  PlacementSpec p;
  p.translation_m = r.vec3(m, "translation_m");
  if (r.has(m, "rotation")) {
    const Level rot = r.child(m, "rotation");
    p.rotation = PlacementSpec::Rotation::AxisAngle;
    p.axis = r.unit_vec3(rot, "axis");
    p.angle_deg = r.number(rot, "angle_deg");
  } else if (r.has(m, "euler_deg")) {
    p.rotation = PlacementSpec::Rotation::Euler;
    p.euler_deg = r.vec3(m, "euler_deg");
  } else if (r.has(m, "rotations")) {
    p.rotation = PlacementSpec::Rotation::Sequence;
    for (const Level& step : r.items(m, "rotations"))
      p.sequence.push_back({r.unit_vec3(step, "axis"), r.number(step, "angle_deg")});
  }
  return p;
}

rigid::MotionProfileSpec read_profile(const Reader& r, const Level& m, bool rotation) {
  rigid::MotionProfileSpec p;
  p.kind = r.enumeration(m, "kind", kProfileKindNames);
  std::string levels_key = "levels";
  if (rotation) {
    levels_key = r.has(m, "levels_rpm") ? "levels_rpm" : "levels_rad_s";
    p.levels = r.levels(m, levels_key, levels_key == "levels_rpm" ? rigid::rpm_to_rad_per_s(1.0) : 1.0);
  } else {
    p.levels = r.levels(m, levels_key, 1.0);
  }
  p.a_max = r.number(m, "a_max");
  p.j_max = r.number(m, "j_max");
  try {
    rigid::MotionProfile check(p);
  } catch (const rigid::InvalidParameter& ex) {
    // "levels[2].t_start" -> levels_key.2.0; "a_max" -> a_max.
    std::string param = ex.parameter(), key = param;
    const std::size_t bracket = param.find('[');
    if (bracket != std::string::npos) {
      const std::size_t close = param.find(']');
      key = levels_key + "." + param.substr(bracket + 1, close - bracket - 1) +
            (param.find("t_start") != std::string::npos ? ".0" : ".1");
    }
    const std::string reason = std::string(ex.what()).substr(param.size() + 2);
    r.ctx().fail(join_pattern(m.path, key), reason);
  }
  return p;
}

std::string suggestion(const std::string& name, const std::vector<std::string>& names) {
  const std::string guess = did_you_mean(name, names);
  if (!guess.empty()) return " (did you mean '" + guess + "'?)";
  return names.empty() ? std::string(" (there are none)") : "; known: " + join(names);
}

FeBodySpec read_fe_body(const Reader& r, const Level& m) {
  FeBodySpec b;
  b.name = r.string(m, "name");
  const Level mesh = r.child(m, "mesh");
  if (r.has(mesh, "box")) {
    b.mesh.kind = MeshSourceSpec::Kind::Box;
    const Level box = r.child(mesh, "box");
    b.mesh.box.lengths_m = r.vec3(box, "lengths_m");
    const YAML::Node d = r.get(box, "divisions");
    for (int i = 0; i < 3; ++i) b.mesh.box.divisions[i] = static_cast<int>(*as_integer(d[i]));
    b.mesh.box.origin_m = r.vec3(box, "origin_m");
  } else if (r.has(mesh, "finger")) {
    b.mesh.kind = MeshSourceSpec::Kind::Finger;
    const Level f = r.child(mesh, "finger");
    FingerGeneratorSpec& g = b.mesh.finger;
    g.model = r.enumeration(f, "model", kFingerModelNames);
    g.length_m = r.number(f, "length_m");
    g.semi_axis_y_m = r.number(f, "semi_axis_y_m");
    g.semi_axis_z_m = r.number(f, "semi_axis_z_m");
    // Left out: the model's recipe (effective_finger()).
    g.divisions_section = r.optional_integer(f, "divisions_section");
    g.divisions_length = r.optional_integer(f, "divisions_length");
    g.root_taper_length_m = r.optional_number(f, "root_taper_length_m");
    g.root_taper_scale = r.optional_number(f, "root_taper_scale");
    g.rib_count = r.optional_integer(f, "rib_count");
    g.rib_height_m = r.optional_number(f, "rib_height_m");
    g.rib_width_m = r.optional_number(f, "rib_width_m");
  } else if (r.has(mesh, "ellipsoid")) {
    b.mesh.kind = MeshSourceSpec::Kind::Ellipsoid;
    const Level e = r.child(mesh, "ellipsoid");
    b.mesh.ellipsoid.semi_axes_m = r.vec3(e, "semi_axes_m");
    b.mesh.ellipsoid.divisions = r.integer(e, "divisions");
    const std::string half = r.string(e, "half");
    if (half != "none") {
      b.mesh.ellipsoid.half_axis = half[1] - 'x';
      b.mesh.ellipsoid.half_positive = half[0] == '+';
      if (b.mesh.ellipsoid.divisions % 2 != 0)
        r.ctx().fail(e.path + ".divisions", "a half ellipsoid needs an even number of divisions (the cut is a grid plane), got " +
                                                std::to_string(b.mesh.ellipsoid.divisions));
    }
  } else {
    b.mesh.kind = MeshSourceSpec::Kind::File;
    b.mesh.file = r.existing_file(mesh, "file");
  }

  b.element = r.enumeration(m, "element", kElementChoiceNames);
  const bool sm_c = b.mesh.kind == MeshSourceSpec::Kind::Finger && b.mesh.finger.model == FingerModel::SmC;
  if (sm_c && b.element == ElementChoice::Hex8)
    r.ctx().fail(m.path + ".element", "an SM-C finger is a tet model; use SM-A for hexes or element: tet4");

  const Level mat = r.child(m, "material");
  b.material.model = r.enumeration(mat, "model", kMaterialModelNames);
  b.material.youngs_modulus = r.number(mat, "E");
  b.material.poisson_ratio = r.number(mat, "nu");
  b.material.density = r.number(mat, "rho");

  b.tet_formulation = r.enumeration(m, "tet_formulation", kTetFormulationChoiceNames);
  if (b.tet_formulation == TetFormulationChoice::NodalPressure && b.material.model != fe::MaterialModel::NeoHookean)
    r.ctx().fail(m.path + ".tet_formulation", "nodal-pressure tets need material.model: neo-hookean");

  const Level hg = r.child(m, "hourglass");
  b.hourglass.stiffness = r.number(hg, "stiffness");
  b.hourglass.viscous = r.number(hg, "viscous");
  const Level damping = r.child(m, "damping");
  b.damping.alpha = r.number(damping, "alpha");
  b.damping.beta = r.number(damping, "beta");
  b.placement = read_placement(r, r.child(m, "placement"));

  const Level cons = r.child(m, "constraints");
  const std::vector<std::string> fixed = r.strings(cons, "fixed");
  for (const auto& s : fixed) b.constraints.fixed.push_back(parse_node_selector(s));
  for (const Level& sp : r.items(cons, "symmetry_planes")) {
    SymmetryPlaneSpec plane;
    plane.normal = r.enumeration(sp, "normal", kAxisNames);
    plane.at_m = r.number(sp, "at_m");
    plane.tolerance_m = r.number(sp, "tolerance_m");
    b.constraints.symmetry_planes.push_back(plane);
  }
  if (r.has(m, "attach_to")) {
    const Level a = r.child(m, "attach_to");
    b.attach_to = AttachSpec{r.string(a, "body"), r.selector(a, "node_set")};
  }
  for (const Level& pm : r.items(m, "point_masses"))
    b.point_masses.push_back({r.selector(pm, "node_set"), r.number(pm, "mass_kg")});
  for (const Level& lm : r.items(m, "loads")) {
    LoadSpec load;
    load.node_set = r.selector(lm, "node_set");
    load.impulse = r.has(lm, "impulse_N_s");
    load.vector = r.vec3(lm, load.impulse ? "impulse_N_s" : "force_N");
    load.shape = r.enumeration(lm, "shape", LoadSpec::kShapeNames);
    load.start_s = r.number(lm, "start_s");
    load.duration_s = r.number(lm, "duration_s");
    const LoadSpec::Shape history = load.effective_shape();
    if (load.impulse && history == LoadSpec::Shape::Ramp)
      r.ctx().fail(lm.path + ".shape", "an impulse needs a history that ends: constant or half_sine, not ramp");
    if ((load.impulse || history == LoadSpec::Shape::HalfSine) && !(load.duration_s > 0.0))
      r.ctx().fail(lm.path + ".duration_s",
                   std::string(load.impulse ? "an impulse" : "a half_sine force") + " needs duration_s > 0");
    b.loads.push_back(load);
  }
  b.initial_velocity_m_s = r.vec3(m, "initial_velocity_m_s");
  return b;
}

RigidBodySpec read_rigid_body(const Reader& r, const Level& m) {
  RigidBodySpec b;
  b.name = r.string(m, "name");
  const Level shape = r.child(m, "shape");
  if (r.has(shape, "box")) {
    b.shape.kind = RigidShapeSpec::Kind::Box;
    b.shape.half_extents_m = r.vec3(r.child(shape, "box"), "half_extents_m");
  } else if (r.has(shape, "cylinder")) {
    b.shape.kind = RigidShapeSpec::Kind::Cylinder;
    const Level c = r.child(shape, "cylinder");
    b.shape.radius_m = r.number(c, "radius_m");
    b.shape.half_height_m = r.number(c, "half_height_m");
  } else if (r.has(shape, "plane")) {
    b.shape.kind = RigidShapeSpec::Kind::Plane;
  } else if (r.has(shape, "ellipsoid")) {
    b.shape.kind = RigidShapeSpec::Kind::Ellipsoid;
    b.shape.semi_axes_m = r.vec3(r.child(shape, "ellipsoid"), "semi_axes_m");
  } else {
    b.shape.kind = RigidShapeSpec::Kind::Mesh;
    b.shape.mesh_file = r.existing_file(r.child(shape, "mesh"), "file");
  }
  b.type = r.enumeration(m, "type", kRigidBodyTypeNames);
  const std::string type = to_string(b.type);
  const bool dynamic = b.type == RigidBodyType::Dynamic;
  if (dynamic && !r.has(m, "mass_kg")) r.ctx().fail(m.path + ".mass_kg", "a dynamic body needs mass_kg (kg)");
  if (!dynamic) {
    for (const char* key : {"mass_kg", "initial_velocity_m_s", "initial_angular_velocity_rad_s", "locked_dofs"})
      if (r.has(m, key))
        r.ctx().fail(m.path + "." + key, std::string("applies to dynamic bodies only (this one is ") + type + ")");
  }
  if (dynamic) b.mass_kg = r.number(m, "mass_kg");
  if (b.shape.kind == RigidShapeSpec::Kind::Plane && dynamic)
    r.ctx().fail(m.path + ".shape", "a plane has no mass: it can only be static or kinematic");
  b.pose = read_placement(r, r.child(m, "pose"));
  b.initial_velocity_m_s = r.vec3(m, "initial_velocity_m_s");
  b.initial_angular_velocity_rad_s = r.vec3(m, "initial_angular_velocity_rad_s");
  const std::vector<std::string> locked = r.strings(m, "locked_dofs");
  for (std::size_t i = 0; i < locked.size(); ++i) {
    const std::optional<int> dof = find_enum(kDofNames, locked[i]);
    if (!dof)
      r.ctx().fail(m.path + ".locked_dofs." + std::to_string(i),
                   "unknown degree of freedom '" + locked[i] + "'" + suggestion(locked[i], names_of(kDofNames)));
    const std::size_t d = static_cast<std::size_t>(*dof);
    (d < 3 ? b.locked_translation[d] : b.locked_rotation[d - 3]) = true;
  }
  if (const std::string half = r.string(m, "sampled_half"); half != "none") {
    b.sampled_half_axis = half[1] - 'x';
    b.sampled_half_positive = half[0] == '+';
  }
  if (r.has(m, "motion")) {
    if (b.type != RigidBodyType::Kinematic)
      r.ctx().fail(m.path + ".motion", std::string("only kinematic bodies have a motion (this one is ") + type + ")");
    const Level mo = r.child(m, "motion");
    MotionSpec motion;
    if (r.has(mo, "translation")) {
      const Level t = r.child(mo, "translation");
      motion.has_translation = true;
      motion.direction = r.unit_vec3(t, "direction");
      motion.translation = read_profile(r, r.child(t, "profile"), false);
    }
    if (r.has(mo, "rotation")) {
      const Level t = r.child(mo, "rotation");
      motion.has_rotation = true;
      motion.axis = r.unit_vec3(t, "axis");
      motion.pivot_m = r.vec3(t, "pivot_m");
      motion.rotation = read_profile(r, r.child(t, "profile"), true);
    }
    b.motion = motion;
  }
  return b;
}

}  // namespace cosim::app::scene_detail
