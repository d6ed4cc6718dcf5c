// The scene schema table: every key of a scene file, once (see src/scene/schema.hpp).
#include "src/scene/schema.hpp"

#include <stdexcept>
#include <utility>

#include "src/common/text.hpp"
#include "src/scene/schema_index.hpp"
#include "src/scene/spec.hpp"

namespace cosim::app {

const char* to_string(SchemaType type) {
  switch (type) {
    case SchemaType::Map: return "map";
    case SchemaType::MapList: return "list of maps";
    case SchemaType::Number: return "number";
    case SchemaType::Integer: return "integer";
    case SchemaType::Bool: return "bool";
    case SchemaType::String: return "string";
    case SchemaType::Name: return "name";
    case SchemaType::Enum: return "enum";
    case SchemaType::Vec3: return "[x, y, z]";
    case SchemaType::IntVec3: return "[i, j, k] integers";
    case SchemaType::NameList: return "list of names";
    case SchemaType::NamePair: return "[name, name]";
    case SchemaType::Levels: return "[[t_s, value], ...]";
    case SchemaType::Path: return "path";
    case SchemaType::NodeSelector: return "node selector";
    case SchemaType::SelectorList: return "list of node selectors";
  }
  return "?";
}

namespace scene_detail {
namespace {

// The half of a symmetric model: "+z" = the half z >= 0 (HalfSpace in the spec).
const std::vector<std::string> kHalfNames = {"none", "+x", "-x", "+y", "-y", "+z", "-z"};
constexpr const char* kWhenDoc =
    "include this entry only when the condition holds: true, false or A op B (op == != < <= > >=) after "
    "parameter substitution, e.g. \"${football.model} == rigid\"";

class SchemaBuilder {
 public:
  struct Ref {
    SchemaEntry& e;
    Ref& required() { return e.required = true, *this; }
    Ref& gt(double v) { return e.has_min = true, e.min_open = true, e.min = v, *this; }
    Ref& ge(double v) { return e.has_min = true, e.min_open = false, e.min = v, *this; }
    Ref& lt(double v) { return e.has_max = true, e.max_open = true, e.max = v, *this; }
    Ref& le(double v) { return e.has_max = true, e.max_open = false, e.max = v, *this; }
    Ref& values(std::vector<std::string> v) { return e.enum_values = std::move(v), *this; }
    Ref& extensions(std::vector<std::string> v) { return e.extensions = std::move(v), *this; }
    Ref& nonzero() { return e.nonzero = true, *this; }
    Ref& default_doc(std::string d) { return e.default_doc = std::move(d), *this; }
    Ref& one_of(std::vector<std::string> keys, bool required) {
      e.one_of = std::move(keys);
      e.one_of_required = required;
      return *this;
    }
  };
  Ref add(std::string path, SchemaType type, std::string unit, std::string default_value, std::string doc) {
    entries_.push_back({});
    SchemaEntry& e = entries_.back();
    e.path = std::move(path);
    e.type = type;
    e.unit = std::move(unit);
    e.default_value = std::move(default_value);
    e.doc = std::move(doc);
    return Ref{e};
  }
  // Placement / pose block under `p` (a Map entry added by the caller).
  void placement(const std::string& p, const std::string& what) {
    add(p + ".translation_m", SchemaType::Vec3, "m", "[0, 0, 0]", "translation of " + what);
    add(p + ".rotation", SchemaType::Map, "", "", "rotation about an axis through the local origin");
    add(p + ".rotation.axis", SchemaType::Vec3, "-", "", "rotation axis (normalised)").required().nonzero();
    add(p + ".rotation.angle_deg", SchemaType::Number, "deg", "", "rotation angle, right-handed").required();
    add(p + ".euler_deg", SchemaType::Vec3, "deg", "",
        "rotations about the fixed x, y, z axes applied in that order (R = Rz Ry Rx); "
        "alternative to rotation");
    add(p + ".rotations", SchemaType::MapList, "", "",
        "a sequence of rotations about fixed world axes through the local origin, the first applied first "
        "(R = R_n ... R_1); alternative to rotation and euler_deg");
    add(p + ".rotations[].axis", SchemaType::Vec3, "-", "", "rotation axis (normalised)").required().nonzero();
    add(p + ".rotations[].angle_deg", SchemaType::Number, "deg", "", "rotation angle, right-handed").required();
  }
  // Motion profile under `p`; rotation profiles take levels_rpm or levels_rad_s.
  void profile(const std::string& p, bool rotation) {
    const std::string rate = rotation ? "rad/s" : "m/s";
    add(p + ".kind", SchemaType::Enum, "", "step",
        "how the rate switches between levels: instantly, with a constant-acceleration ramp, or a "
        "jerk-limited ramp")
        .values(names_of(kProfileKindNames));
    if (rotation) {
      add(p + ".levels_rpm", SchemaType::Levels, "s, rpm", "",
          "[t_start, rate] levels: the rate in effect from t_start (0 before the first)");
      add(p + ".levels_rad_s", SchemaType::Levels, "s, rad/s", "", "as levels_rpm, rates in rad/s");
    } else {
      add(p + ".levels", SchemaType::Levels, "s, m/s", "",
          "[t_start, speed] levels: the speed in effect from t_start (0 before the first)")
          .required();
    }
    add(p + ".a_max", SchemaType::Number, rotation ? "rad/s^2" : "m/s^2", "0",
        "acceleration limit, > 0 for trapezoidal and s_curve")
        .ge(0);
    add(p + ".j_max", SchemaType::Number, rotation ? "rad/s^3" : "m/s^3", "0", "jerk limit, > 0 for s_curve").ge(0);
  }
  std::vector<SchemaEntry> take() { return std::move(entries_); }

 private:
  std::vector<SchemaEntry> entries_;
};

std::vector<SchemaEntry> build_schema() {
  using T = SchemaType;
  SchemaBuilder s;
  s.add("description", T::String, "", "\"\"", "free text describing the scene");
  s.add("parameters", T::Map, "", "{}",
        "named values used anywhere as ${NAME} or ${EXPRESSION} and set with --set NAME=VALUE (see "
        "src/scene/parameters.hpp); names [A-Za-z_][A-Za-z0-9_.]*, values numbers or text");

  // simulation
  s.add("simulation", T::Map, "", "", "time integration settings").required();
  s.add("simulation.end_time_s", T::Number, "s", "", "simulated time").required().gt(0);
  s.add("simulation.dt_scale", T::Number, "-", "0.9", "a in dt = a min_e dt_e (paper eq. 4)").gt(0).le(1);
  s.add("simulation.mass_scaling_target_dt_s", T::Number, "s", "0",
        "mass-scale elements whose scaled stable step is below this; 0 = off")
      .ge(0);
  s.add("simulation.threads", T::Integer, "-", "1", "threads for the element loops").ge(1).le(1024);
  s.add("simulation.global_step_estimate", T::Bool, "", "true",
        "check the Table 1 step against the mesh's highest frequency at t = 0 (power iteration)");
  s.add("simulation.gravity", T::Vec3, "m/s^2", "[0, -9.81, 0]", "gravitational acceleration (y is up)");
  s.add("simulation.bulk_viscosity", T::Map, "", "{}", "bulk viscosity of the solid elements (Table 1 Q)");
  s.add("simulation.bulk_viscosity.linear", T::Number, "-", "0.06", "linear coefficient C1").ge(0);
  s.add("simulation.bulk_viscosity.quadratic", T::Number, "-", "1.5", "quadratic coefficient C0").ge(0);

  // fe_bodies
  const std::string fb = "fe_bodies[]";
  s.add("fe_bodies", T::MapList, "", "[]", "deformable bodies (explicit FE)");
  s.add(fb + ".name", T::Name, "", "", "unique body name").required();
  s.add(fb + ".mesh", T::Map, "", "", "the mesh, built in the body's local frame: one generator or a file")
      .required()
      .one_of(names_of(MeshSourceSpec::kKindNames), true);
  s.add(fb + ".mesh.box", T::Map, "", "", "box generator; node sets xmin, xmax, ymin, ymax, zmin, zmax");
  s.add(fb + ".mesh.box.lengths_m", T::Vec3, "m", "", "edge lengths").required().gt(0);
  s.add(fb + ".mesh.box.divisions", T::IntVec3, "-", "", "elements along x, y, z").required().ge(1).le(10000);
  s.add(fb + ".mesh.box.origin_m", T::Vec3, "m", "[0, 0, 0]", "lower corner");
  s.add(fb + ".mesh.finger", T::Map, "", "",
        "finger generator (paper Table 5), along +x from the root at x = 0; node sets root, tip, "
        "tip_center");
  s.add(fb + ".mesh.finger.model", T::Enum, "", "SM-A",
        "finger model: SM-A (hex ~4 mm), SM-B (hex ~2 mm), SM-C (tets of SM-A), DM (tapered root, ribs)")
      .values(names_of(kFingerModelNames));
  s.add(fb + ".mesh.finger.length_m", T::Number, "m", "0.1143", "finger length (4.5 in)").gt(0);
  s.add(fb + ".mesh.finger.semi_axis_y_m", T::Number, "m", "0.0076", "section semi-axis in y (bending)").gt(0);
  s.add(fb + ".mesh.finger.semi_axis_z_m", T::Number, "m", "0.012", "section semi-axis in z").gt(0);
  const std::string recipe = "model's recipe";
  s.add(fb + ".mesh.finger.divisions_section", T::Integer, "-", "", "elements across each section direction")
      .default_doc(recipe)
      .ge(1)
      .le(1000);
  s.add(fb + ".mesh.finger.divisions_length", T::Integer, "-", "", "elements along the finger")
      .default_doc(recipe)
      .ge(1)
      .le(100000);
  s.add(fb + ".mesh.finger.root_taper_length_m", T::Number, "m", "", "length of the root taper; 0 = none")
      .default_doc(recipe)
      .ge(0);
  s.add(fb + ".mesh.finger.root_taper_scale", T::Number, "-", "", "section scale at the root (> 1: thicker)")
      .default_doc(recipe)
      .gt(0);
  s.add(fb + ".mesh.finger.rib_count", T::Integer, "-", "", "transverse ribs on the +y side")
      .default_doc(recipe)
      .ge(0)
      .le(1000);
  s.add(fb + ".mesh.finger.rib_height_m", T::Number, "m", "", "rib height").default_doc(recipe).ge(0);
  s.add(fb + ".mesh.finger.rib_width_m", T::Number, "m", "", "rib axial width (>= 2 axial elements)")
      .default_doc(recipe)
      .ge(0);
  s.add(fb + ".mesh.ellipsoid", T::Map, "", "", "solid ellipsoid generator centred on the origin; node set surface");
  s.add(fb + ".mesh.ellipsoid.semi_axes_m", T::Vec3, "m", "", "semi-axes along x, y, z").required().gt(0);
  s.add(fb + ".mesh.ellipsoid.divisions", T::Integer, "-", "8", "divisions of the cube grid").ge(1).le(1000);
  s.add(fb + ".mesh.ellipsoid.half", T::Enum, "", "none",
        "keep one half for a half-symmetric model (+z: the half z >= 0; divisions must be even); node set cut "
        "holds the nodes on the cut plane")
      .values(kHalfNames);
  s.add(fb + ".mesh.file", T::Path, "", "", "Gmsh 4.1 (.msh) or Abaqus (.inp) mesh, relative to the scene file")
      .extensions({".msh", ".inp"});
  s.add(fb + ".element", T::Enum, "", "auto",
        "element type: auto (the source's own; SM-C fingers are tets), hex8, tet4 (hexes split into 6 tets)")
      .values(names_of(kElementChoiceNames));
  s.add(fb + ".tet_formulation", T::Enum, "", "auto",
        "tet kernel: auto (nodal-pressure for neo-hookean, else constant-strain), constant-strain, "
        "nodal-pressure (neo-hookean only)")
      .values(names_of(kTetFormulationChoiceNames));
  s.add(fb + ".material", T::Map, "", "{}", "material (paper Table 8 rubber by default)");
  s.add(fb + ".material.model", T::Enum, "", "neo-hookean", "constitutive law")
      .values(names_of(kMaterialModelNames));
  s.add(fb + ".material.E", T::Number, "Pa", "6.1e6", "Young's modulus").gt(0);
  s.add(fb + ".material.nu", T::Number, "-", "0.49", "Poisson's ratio").gt(-1).lt(0.5);
  s.add(fb + ".material.rho", T::Number, "kg/m^3", "1000", "density").gt(0);
  s.add(fb + ".hourglass", T::Map, "", "{}", "hourglass control of the one-point hex");
  s.add(fb + ".hourglass.stiffness", T::Number, "-", "1", "stiffness-form coefficient").ge(0);
  s.add(fb + ".hourglass.viscous", T::Number, "-", "0", "viscous-form coefficient").ge(0);
  s.add(fb + ".damping", T::Map, "", "{}", "Rayleigh damping C = alpha M + beta K (paper eq. 5)");
  s.add(fb + ".damping.alpha", T::Number, "1/s", "0", "mass-proportional coefficient").ge(0);
  s.add(fb + ".damping.beta", T::Number, "s", "0", "stiffness-proportional coefficient").ge(0);
  s.add(fb + ".placement", T::Map, "", "{}", "placement of the local frame in the world: x = R x_local + t")
      .one_of({"rotation", "euler_deg", "rotations"}, false);
  s.placement(fb + ".placement", "the body");
  s.add(fb + ".constraints", T::Map, "", "{}", "displacement constraints");
  s.add(fb + ".constraints.fixed", T::SelectorList, "", "[]",
        "nodes with all components fixed: node set names or local-frame predicates like \"x<=0\"");
  s.add(fb + ".constraints.symmetry_planes", T::MapList, "", "[]",
        "world planes whose nodes keep the normal displacement component zero");
  s.add(fb + ".constraints.symmetry_planes[].normal", T::Enum, "", "", "plane normal (world axis)")
      .required()
      .values(names_of(kAxisNames));
  s.add(fb + ".constraints.symmetry_planes[].at_m", T::Number, "m", "0", "plane position along the normal");
  s.add(fb + ".constraints.symmetry_planes[].tolerance_m", T::Number, "m", "1e-6",
        "nodes within this distance of the plane are constrained")
      .ge(0);
  s.add(fb + ".attach_to", T::Map, "", "", "nodes that follow a rigid body exactly (finger root on a drum)");
  s.add(fb + ".attach_to.body", T::Name, "", "", "rigid body name").required();
  s.add(fb + ".attach_to.node_set", T::NodeSelector, "", "", "attached nodes: set name or predicate").required();
  s.add(fb + ".point_masses", T::MapList, "", "[]", "concentrated masses (a tip magnet)");
  s.add(fb + ".point_masses[].node_set", T::NodeSelector, "", "", "nodes carrying the mass (split equally)").required();
  s.add(fb + ".point_masses[].mass_kg", T::Number, "kg", "", "total mass (0 = none, for sweeps)").required().ge(0);
  s.add(fb + ".loads", T::MapList, "", "[]",
        "applied nodal loads: each a force history or an impulse (one of force_N, impulse_N_s), split "
        "equally over the selected nodes")
      .one_of({"force_N", "impulse_N_s"}, true);
  s.add(fb + ".loads[].node_set", T::NodeSelector, "", "", "loaded nodes: set name or predicate").required();
  s.add(fb + ".loads[].force_N", T::Vec3, "N", "", "total force (world frame), scaled by the shape's history");
  s.add(fb + ".loads[].impulse_N_s", T::Vec3, "N s", "",
        "total impulse (world frame) delivered over duration_s with the shape's history");
  s.add(fb + ".loads[].shape", T::Enum, "", "auto",
        "time history over [start_s, start_s + duration_s]: constant, half_sine (sin(pi tau / T)), ramp "
        "(linear rise, then held); auto = constant for a force, half_sine for an impulse")
      .values(names_of(LoadSpec::kShapeNames));
  s.add(fb + ".loads[].start_s", T::Number, "s", "0", "time the load starts").ge(0);
  s.add(fb + ".loads[].duration_s", T::Number, "s", "0",
        "length of the history; 0 = a force held to the end (an impulse or half_sine needs > 0)")
      .ge(0);
  s.add(fb + ".initial_velocity_m_s", T::Vec3, "m/s", "[0, 0, 0]", "initial velocity of all nodes");
  s.add(fb + ".when", T::String, "", "true", kWhenDoc);

  // rigid_bodies
  const std::string rb = "rigid_bodies[]";
  s.add("rigid_bodies", T::MapList, "", "[]", "rigid bodies (Bullet): drums, conveyor pallet, ground");
  s.add(rb + ".name", T::Name, "", "", "unique body name").required();
  s.add(rb + ".shape", T::Map, "", "", "exact contact geometry in the body frame: one of the shapes")
      .required()
      .one_of(names_of(RigidShapeSpec::kKindNames), true);
  s.add(rb + ".shape.box", T::Map, "", "", "box centred on the origin");
  s.add(rb + ".shape.box.half_extents_m", T::Vec3, "m", "", "half edge lengths").required().gt(0);
  s.add(rb + ".shape.cylinder", T::Map, "", "", "cylinder along local y, centred on the origin");
  s.add(rb + ".shape.cylinder.radius_m", T::Number, "m", "", "radius").required().gt(0);
  s.add(rb + ".shape.cylinder.half_height_m", T::Number, "m", "", "half height").required().gt(0);
  s.add(rb + ".shape.plane", T::Map, "", "", "the plane y = 0, solid below (write `plane: {}`)");
  s.add(rb + ".shape.ellipsoid", T::Map, "", "", "ellipsoid centred on the origin");
  s.add(rb + ".shape.ellipsoid.semi_axes_m", T::Vec3, "m", "", "semi-axes along x, y, z").required().gt(0);
  s.add(rb + ".shape.mesh", T::Map, "", "", "closed triangle surface");
  s.add(rb + ".shape.mesh.file", T::Path, "", "", "surface file (.stl, .obj), relative to the scene file")
      .required()
      .extensions({".stl", ".obj"});
  s.add(rb + ".type", T::Enum, "", "static",
        "static (fixed), kinematic (moved by `motion`), dynamic (moved by forces and gravity)")
      .values(names_of(kRigidBodyTypeNames));
  s.add(rb + ".mass_kg", T::Number, "kg", "", "mass, dynamic bodies only (required there)").gt(0);
  s.add(rb + ".pose", T::Map, "", "{}", "pose at t = 0: x = R x_body + t")
      .one_of({"rotation", "euler_deg", "rotations"}, false);
  s.placement(rb + ".pose", "the body frame");
  s.add(rb + ".initial_velocity_m_s", T::Vec3, "m/s", "[0, 0, 0]", "dynamic bodies: velocity of the body origin");
  s.add(rb + ".initial_angular_velocity_rad_s", T::Vec3, "rad/s", "[0, 0, 0]", "dynamic bodies: angular velocity");
  s.add(rb + ".locked_dofs", T::NameList, "", "[]",
        "dynamic bodies: world-axis translations (ux uy uz) and rotations (rx ry rz) held at zero velocity; a body "
        "cut by the symmetry plane z = const of a half model: [uz, rx, ry]");
  s.add(rb + ".sampled_half", T::Enum, "", "none",
        "half-symmetric model: only this half of the surface (body frame; -z: z <= 0) is sampled when the body "
        "is the sampled side of a rigid-rigid contact")
      .values(kHalfNames);
  s.add(rb + ".motion", T::Map, "", "",
        "kinematic bodies: commanded motion x(t) = Rot(axis, theta(t)) (x0 - pivot) + pivot + direction s(t)");
  s.add(rb + ".motion.translation", T::Map, "", "", "translation s(t) along direction");
  s.add(rb + ".motion.translation.direction", T::Vec3, "-", "[1, 0, 0]", "direction (normalised)").nonzero();
  s.add(rb + ".motion.translation.profile", T::Map, "", "", "speed profile").required();
  s.profile(rb + ".motion.translation.profile", false);
  s.add(rb + ".motion.rotation", T::Map, "", "", "rotation theta(t) about axis through pivot_m");
  s.add(rb + ".motion.rotation.axis", T::Vec3, "-", "[0, 1, 0]", "rotation axis (normalised)").nonzero();
  s.add(rb + ".motion.rotation.pivot_m", T::Vec3, "m", "[0, 0, 0]", "a world point of the axis at t = 0");
  s.add(rb + ".motion.rotation.profile", T::Map, "", "", "angular rate profile: levels_rpm or levels_rad_s")
      .required()
      .one_of({"levels_rpm", "levels_rad_s"}, true);
  s.profile(rb + ".motion.rotation.profile", true);
  s.add(rb + ".when", T::String, "", "true", kWhenDoc);

  // contacts
  const std::string ct = "contacts[]";
  s.add("contacts", T::MapList, "", "[]", "penalty contact pairs with Coulomb friction");
  s.add(ct + ".name", T::Name, "", "", "optional unique name; the summary's contact_impulse_Ns is keyed by it");
  s.add(ct + ".pair", T::NamePair, "", "",
        "the two bodies (FE or rigid; two rigid bodies: at least one dynamic, the dynamic one is sampled)")
      .required();
  s.add(ct + ".mu_static", T::Number, "-", "0.4", "static friction coefficient").ge(0);
  s.add(ct + ".mu_dynamic", T::Number, "-", "0.3", "dynamic friction coefficient, <= mu_static").ge(0);
  s.add(ct + ".decay", T::Number, "s/m", "0", "friction decay: mu = mu_d + (mu_s - mu_d) exp(-decay |v_slip|)").ge(0);
  s.add(ct + ".penalty_scale", T::Number, "-", "0.1", "penalty stiffness scale factor").gt(0);
  s.add(ct + ".damping_ratio", T::Number, "-", "0", "contact damping ratio").ge(0);
  s.add(ct + ".thickness_m", T::Number, "m", "0", "contact thickness (gap at which contact starts)").ge(0);
  s.add(ct + ".sample_spacing_m", T::Number, "m", "0.004",
        "rigid-rigid pairs: spacing of the points sampled on the slave body's surface")
      .gt(0);
  s.add(ct + ".rigid_stiffness_N_m3", T::Number, "N/m^3", "1e8",
        "rigid-rigid pairs: Winkler foundation modulus K_f (pressure per penetration; E / h of a surface layer)")
      .gt(0);
  s.add(ct + ".when", T::String, "", "true", kWhenDoc);

  // probes
  const std::string pr = "probes[]";
  s.add("probes", T::MapList, "", "[]", "time-history probes, sampled every output.every_s");
  s.add(pr + ".name", T::Name, "", "", "unique probe name (the HDF5 dataset /probes/NAME)").required();
  s.add(pr + ".kind", T::Enum, "", "",
        "point / finger_tip: displacement of FE nodes; body_center: position of a body; contact_force: "
        "normal, tangential force, stick, slip of a pair; max_stress: max von Mises of an FE body; "
        "energies: global energies")
      .required()
      .values(names_of(kProbeKindNames));
  s.add(pr + ".body", T::Name, "", "", "the body (point, finger_tip, body_center, max_stress)");
  s.add(pr + ".node_set", T::NodeSelector, "", "",
        "point / finger_tip: the nodes whose mean displacement is recorded (finger_tip: tip_center)");
  s.add(pr + ".nearest_to_m", T::Vec3, "m", "", "point / finger_tip: the node nearest this local-frame point");
  s.add(pr + ".pair", T::NamePair, "", "", "contact_force: the pair of a contacts entry (either order)");
  s.add(pr + ".when", T::String, "", "true", kWhenDoc);

  // analysis
  s.add("analysis", T::Map, "", "{}", "derived measures in the run summary");
  s.add("analysis.lift", T::Map, "", "",
        "lift of a body: its centre's rise above the resting height (lift_max_mm, lift_duration_s)");
  s.add("analysis.lift.body", T::Name, "", "", "the lifted body (FE or rigid)").required();
  s.add("analysis.lift.axis", T::Enum, "", "y", "the up axis").values(names_of(kAxisNames));
  s.add("analysis.lift.threshold_m", T::Number, "m", "0.005", "lift_duration_s: longest time continuously above").gt(0);
  s.add("analysis.lift.rest_time_s", T::Number, "s", "0",
        "time of the resting height (after settling, before anything lifts)")
      .ge(0);
  s.add("analysis.release_contacts", T::NameList, "", "[]",
        "contact names; release_time_s = the last time any of them carried load");

  // output
  s.add("output", T::Map, "", "{}", "output files");
  s.add("output.file", T::Path, "", "\"\"",
        "time-history HDF5 file; empty = OUT/SCENE.h5 (OUT: the --out directory, SCENE: the scene file name), relative "
        "= to OUT")
      .extensions({".h5"});
  s.add("output.every_s", T::Number, "s", "1e-4", "time-history (probe) sampling interval").gt(0);
  s.add("output.fields", T::Map, "", "{}", "field snapshots for ParaView");
  s.add("output.fields.every_s", T::Number, "s", "0", "snapshot interval; 0 = none").ge(0);
  s.add("output.fields.bodies", T::NameList, "", "[]", "FE bodies to write; empty = all");
  s.add("output.fields.format", T::Enum, "", "xdmf", "xdmf (one HDF5 + XDMF 3 file) or vtu (VTU files + PVD)")
      .values(names_of(kFieldFormatNames));
  s.add("output.plots", T::Bool, "", "true", "run the plot scripts after the run");
  s.add("output.keep_partial", T::Bool, "", "false", "keep the temporary HDF5 file of a run that fails");
  return s.take();
}

}  // namespace

Schema::Schema() : entries(build_schema()) {
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const std::string& p = entries[i].path;
    index.emplace(p, i);
    const std::size_t dot = p.rfind('.');
    const std::string parent = dot == std::string::npos ? "" : p.substr(0, dot);
    children[parent].push_back(dot == std::string::npos ? p : p.substr(dot + 1));
  }
}


const Schema& schema() {
  static const Schema s;
  return s;
}

}  // namespace scene_detail

const std::vector<SchemaEntry>& scene_schema() { return scene_detail::schema().entries; }

namespace scene_detail {

std::string join_pattern(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

std::string range_text(const SchemaEntry& e) {
  if (e.has_min && e.has_max)
    return std::string(e.min_open ? "(" : "[") + format_number(e.min) + ", " + format_number(e.max) + (e.max_open ? ")" : "]");
  if (e.has_min) return std::string(e.min_open ? "> " : ">= ") + format_number(e.min);
  if (e.has_max) return std::string(e.max_open ? "< " : "<= ") + format_number(e.max);
  return "";
}

// "in (0, 1]", "> 0", "<= 1": how a message says what is allowed.
std::string range_phrase(const SchemaEntry& e) { return (e.has_min && e.has_max ? "in " : "") + range_text(e); }

bool in_range(const SchemaEntry& e, double v) {
  if (e.has_min && (e.min_open ? !(v > e.min) : !(v >= e.min))) return false;
  if (e.has_max && (e.max_open ? !(v < e.max) : !(v <= e.max))) return false;
  return true;
}

}  // namespace scene_detail
}  // namespace cosim::app
