#include "src/scene/parser.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <set>
#include <sstream>
#include <unordered_map>
#include <utility>

#include "fe/error.hpp"
#include "rigid/error.hpp"
#include "rigid/motion_profile.hpp"
#include "src/scene/parameters.hpp"

namespace cosim::app {

// ---- SceneError ----------------------------------------------------------------------

namespace {
std::string scene_error_text(const std::string& file, int line, int column, const std::string& key,
                             const std::string& message, const std::string& override_arg) {
  std::string s = file;
  if (!override_arg.empty()) {
    s += ": --set " + override_arg;
  } else if (line > 0) {
    s += ":" + std::to_string(line) + ":" + std::to_string(column);
  }
  s += ": ";
  if (!key.empty()) s += key + ": ";
  return s + message;
}
}  // namespace

SceneError::SceneError(std::string file, int line, int column, std::string key_path, std::string message,
                       std::string override_arg)
    : std::runtime_error(scene_error_text(file, line, column, key_path, message, override_arg)),
      file_(std::move(file)),
      line_(line),
      column_(column),
      key_path_(std::move(key_path)),
      message_(std::move(message)),
      override_arg_(std::move(override_arg)) {}

// ---- enum names ------------------------------------------------------------------------

const char* to_string(ElementChoice choice) {
  switch (choice) {
    case ElementChoice::Auto: return "auto";
    case ElementChoice::Hex8: return "hex8";
    case ElementChoice::Tet4: return "tet4";
  }
  return "?";
}
Vec3d LoadSpec::force_at(double t) const {
  const double tau = t - start_s;
  double g = 0.0;
  if (tau >= 0.0) {
    const double T = duration_s;
    switch (shape) {
      case Shape::Constant: g = (T <= 0.0 || tau <= T) ? 1.0 : 0.0; break;
      case Shape::HalfSine: g = tau <= T ? std::sin(std::numbers::pi * tau / T) : 0.0; break;
      case Shape::Ramp: g = (T <= 0.0 || tau >= T) ? 1.0 : tau / T; break;
    }
  }
  double amplitude = 1.0;  // force per unit of `vector`
  if (impulse) amplitude = shape == Shape::HalfSine ? std::numbers::pi / (2.0 * duration_s) : 1.0 / duration_s;
  return {vector[0] * amplitude * g, vector[1] * amplitude * g, vector[2] * amplitude * g};
}

const char* to_string(RigidBodyType type) {
  switch (type) {
    case RigidBodyType::Static: return "static";
    case RigidBodyType::Kinematic: return "kinematic";
    case RigidBodyType::Dynamic: return "dynamic";
  }
  return "?";
}
const char* to_string(ProbeKind kind) {
  switch (kind) {
    case ProbeKind::Point: return "point";
    case ProbeKind::FingerTip: return "finger_tip";
    case ProbeKind::BodyCenter: return "body_center";
    case ProbeKind::ContactForce: return "contact_force";
    case ProbeKind::MaxStress: return "max_stress";
    case ProbeKind::Energies: return "energies";
  }
  return "?";
}
const char* to_string(FieldFormat format) { return format == FieldFormat::Xdmf ? "xdmf" : "vtu"; }
const char* to_string(MeshSourceSpec::Kind kind) {
  switch (kind) {
    case MeshSourceSpec::Kind::Box: return "box";
    case MeshSourceSpec::Kind::Finger: return "finger";
    case MeshSourceSpec::Kind::Ellipsoid: return "ellipsoid";
    case MeshSourceSpec::Kind::File: return "file";
  }
  return "?";
}
const char* to_string(RigidShapeSpec::Kind kind) {
  switch (kind) {
    case RigidShapeSpec::Kind::Box: return "box";
    case RigidShapeSpec::Kind::Cylinder: return "cylinder";
    case RigidShapeSpec::Kind::Plane: return "plane";
    case RigidShapeSpec::Kind::Ellipsoid: return "ellipsoid";
    case RigidShapeSpec::Kind::Mesh: return "mesh";
  }
  return "?";
}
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

// ---- node selectors --------------------------------------------------------------------

namespace {

bool is_name_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-'; }
bool is_name(const std::string& s) { return !s.empty() && std::all_of(s.begin(), s.end(), is_name_char); }

std::optional<double> parse_double_text(std::string s) {
  if (!s.empty() && s[0] == '+') s.erase(0, 1);
  if (s.empty()) return std::nullopt;
  double v = 0.0;
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || p != s.data() + s.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}


}  // namespace

NodeSelector parse_node_selector(const std::string& text_in) {
  NodeSelector sel;
  sel.text = text_in;
  const std::string text = trim(text_in);
  const std::size_t op_pos = text.find_first_of("<>=");
  if (op_pos == std::string::npos) {
    if (!is_name(text))
      throw std::invalid_argument("'" + text_in +
                                  "' is neither a node set name ([A-Za-z0-9_-]+) nor a predicate like \"x<=0\"");
    sel.kind = NodeSelector::Kind::Set;
    sel.set = text;
    return sel;
  }
  sel.kind = NodeSelector::Kind::Predicate;
  const std::string axis = trim(text.substr(0, op_pos));
  if (axis != "x" && axis != "y" && axis != "z")
    throw std::invalid_argument("predicate '" + text_in + "': the coordinate must be x, y or z");
  sel.axis = axis[0] - 'x';
  std::size_t value_pos = op_pos + 1;
  const char c0 = text[op_pos];
  const char c1 = op_pos + 1 < text.size() ? text[op_pos + 1] : '\0';
  if (c0 == '<' && c1 == '=') {
    sel.op = NodeSelector::Op::Le, value_pos = op_pos + 2;
  } else if (c0 == '>' && c1 == '=') {
    sel.op = NodeSelector::Op::Ge, value_pos = op_pos + 2;
  } else if (c0 == '=' && c1 == '=') {
    sel.op = NodeSelector::Op::Eq, value_pos = op_pos + 2;
  } else if (c0 == '<') {
    sel.op = NodeSelector::Op::Lt;
  } else if (c0 == '>') {
    sel.op = NodeSelector::Op::Gt;
  } else {
    throw std::invalid_argument("predicate '" + text_in + "': the operator must be <=, >=, <, > or ==");
  }
  const auto value = parse_double_text(trim(text.substr(value_pos)));
  if (!value) throw std::invalid_argument("predicate '" + text_in + "': expected a number (m) after the operator");
  sel.value = *value;
  return sel;
}

// ---- the schema table ------------------------------------------------------------------

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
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
        .values({"step", "trapezoidal", "s_curve"});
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
      .one_of({"box", "finger", "ellipsoid", "file"}, true);
  s.add(fb + ".mesh.box", T::Map, "", "", "box generator; node sets xmin, xmax, ymin, ymax, zmin, zmax");
  s.add(fb + ".mesh.box.lengths_m", T::Vec3, "m", "", "edge lengths").required().gt(0);
  s.add(fb + ".mesh.box.divisions", T::IntVec3, "-", "", "elements along x, y, z").required().ge(1).le(10000);
  s.add(fb + ".mesh.box.origin_m", T::Vec3, "m", "[0, 0, 0]", "lower corner");
  s.add(fb + ".mesh.finger", T::Map, "", "",
        "finger generator (paper Table 5), along +x from the root at x = 0; node sets root, tip, "
        "tip_center");
  s.add(fb + ".mesh.finger.model", T::Enum, "", "SM-A",
        "finger model: SM-A (hex ~4 mm), SM-B (hex ~2 mm), SM-C (tets of SM-A), DM (tapered root, ribs)")
      .values({"SM-A", "SM-B", "SM-C", "DM"});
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
      .values({"none", "+x", "-x", "+y", "-y", "+z", "-z"});
  s.add(fb + ".mesh.file", T::Path, "", "", "Gmsh 4.1 (.msh) or Abaqus (.inp) mesh, relative to the scene file")
      .extensions({".msh", ".inp"});
  s.add(fb + ".element", T::Enum, "", "auto",
        "element type: auto (the source's own; SM-C fingers are tets), hex8, tet4 (hexes split into 6 tets)")
      .values({"auto", "hex8", "tet4"});
  s.add(fb + ".tet_formulation", T::Enum, "", "auto",
        "tet kernel: auto (nodal-pressure for neo-hookean, else constant-strain), constant-strain, "
        "nodal-pressure (neo-hookean only)")
      .values({"auto", "constant-strain", "nodal-pressure"});
  s.add(fb + ".material", T::Map, "", "{}", "material (paper Table 8 rubber by default)");
  s.add(fb + ".material.model", T::Enum, "", "neo-hookean", "constitutive law")
      .values({"neo-hookean", "linear-elastic"});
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
      .values({"x", "y", "z"});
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
      .values({"auto", "constant", "half_sine", "ramp"});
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
      .one_of({"box", "cylinder", "plane", "ellipsoid", "mesh"}, true);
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
      .values({"static", "kinematic", "dynamic"});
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
      .values({"none", "+x", "-x", "+y", "-y", "+z", "-z"});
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
      .values({"point", "finger_tip", "body_center", "contact_force", "max_stress", "energies"});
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
  s.add("analysis.lift.axis", T::Enum, "", "y", "the up axis").values({"x", "y", "z"});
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
      .values({"xdmf", "vtu"});
  s.add("output.plots", T::Bool, "", "true", "run the plot scripts after the run");
  s.add("output.keep_partial", T::Bool, "", "false", "keep the temporary HDF5 file of a run that fails");
  return s.take();
}

struct Schema {
  std::vector<SchemaEntry> entries;
  std::unordered_map<std::string, std::size_t> index;
  std::map<std::string, std::vector<std::string>> children;  // parent pattern -> child keys in order

  Schema() : entries(build_schema()) {
    for (std::size_t i = 0; i < entries.size(); ++i) {
      const std::string& p = entries[i].path;
      index.emplace(p, i);
      const std::size_t dot = p.rfind('.');
      const std::string parent = dot == std::string::npos ? "" : p.substr(0, dot);
      children[parent].push_back(dot == std::string::npos ? p : p.substr(dot + 1));
    }
  }
  const SchemaEntry* find(const std::string& pattern) const {
    const auto it = index.find(pattern);
    return it == index.end() ? nullptr : &entries[it->second];
  }
  const SchemaEntry& at(const std::string& pattern) const {
    const SchemaEntry* e = find(pattern);
    if (!e) throw std::logic_error("scene schema has no key " + pattern);
    return *e;
  }
  const std::vector<std::string>& keys(const std::string& pattern) const {
    static const std::vector<std::string> none;
    const auto it = children.find(pattern);
    return it == children.end() ? none : it->second;
  }
};

const Schema& schema() {
  static const Schema s;
  return s;
}

std::string join_pattern(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

// ---- number formatting for messages ------------------------------------------------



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


// ---- YAML scalars ------------------------------------------------------------------------

bool is_plain_scalar(const YAML::Node& n) { return n.IsScalar() && n.Tag() != "!"; }

std::optional<double> as_number(const YAML::Node& n) {
  if (!is_plain_scalar(n)) return std::nullopt;
  return parse_double_text(n.Scalar());
}

std::optional<long long> as_integer(const YAML::Node& n) {
  if (!is_plain_scalar(n)) return std::nullopt;
  std::string s = n.Scalar();
  if (!s.empty() && s[0] == '+') s.erase(0, 1);
  long long v = 0;
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || p != s.data() + s.size()) return std::nullopt;
  return v;
}

std::optional<bool> as_bool(const YAML::Node& n) {
  if (!is_plain_scalar(n)) return std::nullopt;
  const std::string& s = n.Scalar();
  if (s == "true" || s == "True" || s == "TRUE") return true;
  if (s == "false" || s == "False" || s == "FALSE") return false;
  return std::nullopt;
}

std::string describe(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "nothing (null)";
  if (n.IsSequence()) return "a list of " + std::to_string(n.size());
  if (n.IsMap()) return "a map";
  std::string s = n.Scalar();
  if (s.size() > 40) s = s.substr(0, 37) + "...";
  if (n.Tag() == "!") return "the quoted string \"" + s + "\"";
  if (as_number(n)) return s;
  return "'" + s + "'";
}

// ---- error context -----------------------------------------------------------------------

struct OverrideRecord {
  std::string path;  // concrete dotted path of the set key ("fe_bodies.0.damping.alpha")
  std::string arg;   // the --set argument as given
};

struct Location {
  int line = 0, column = 0;  // 1-based, 0 = unknown
};

Location location_of(const YAML::Mark& m) {
  if (m.is_null() || m.line < 0) return {};
  return {m.line + 1, m.column + 1};
}

class Context {
 public:
  Context(std::string file, std::vector<OverrideRecord> overrides)
      : file_(std::move(file)), overrides_(std::move(overrides)) {}

  const std::string& file() const { return file_; }

  void record(const std::string& path, Location where) { locations_[path] = where; }

  const OverrideRecord* origin(const std::string& path) const {
    for (auto it = overrides_.rbegin(); it != overrides_.rend(); ++it) {
      const std::string& q = it->path;
      if (path == q || (path.size() > q.size() && path.compare(0, q.size(), q) == 0 && path[q.size()] == '.'))
        return &*it;
    }
    return nullptr;
  }

  [[noreturn]] void fail_at(const std::string& path, Location where, const std::string& message) const {
    if (const OverrideRecord* o = origin(path)) throw SceneError(file_, 0, 0, path, message, o->arg);
    if (where.line == 0) {
      // A node without a place in the file was made by an override below it.
      for (auto it = overrides_.rbegin(); it != overrides_.rend(); ++it) {
        const std::string& q = it->path;
        if (path.empty() || (q.size() > path.size() && q.compare(0, path.size(), path) == 0 && q[path.size()] == '.'))
          throw SceneError(file_, 0, 0, path, message, it->arg);
      }
    }
    throw SceneError(file_, where.line, where.column, path, message);
  }
  // Location of `path`, or of its nearest recorded ancestor (a key left out).
  [[noreturn]] void fail(const std::string& path, const std::string& message) const {
    std::string p = path;
    while (true) {
      const auto it = locations_.find(p);
      if (it != locations_.end()) fail_at(path, it->second, message);
      const std::size_t dot = p.rfind('.');
      if (dot == std::string::npos) break;
      p = p.substr(0, dot);
    }
    fail_at(path, {1, 1}, message);
  }

 private:
  std::string file_;
  std::vector<OverrideRecord> overrides_;
  std::map<std::string, Location> locations_;
};

// ---- validation walk ---------------------------------------------------------------------

class Validator {
 public:
  explicit Validator(Context& ctx) : ctx_(ctx), schema_(schema()) {}

  void root(const YAML::Node& node) {
    if (node.IsDefined() && !node.IsNull() && !node.IsMap())
      ctx_.fail_at("", {1, 1}, "a scene is a map of keys (" + join(schema_.keys("")) + "), got " + describe(node));
    ctx_.record("", {1, 1});
    map(node, "", "", {1, 1}, nullptr);
  }

 private:
  static Location where_of(const YAML::Node& value, Location key_location) {
    if (!value.IsDefined() || value.IsNull()) return key_location;
    const Location l = location_of(value.Mark());
    return l.line > 0 ? l : key_location;
  }

  // `where`: location to report keys missing from this map at (its key, or itself).
  void map(const YAML::Node& node, const std::string& pattern, const std::string& path, Location where,
           const SchemaEntry* self) {
    const std::vector<std::string>& allowed = schema_.keys(pattern);
    std::set<std::string> seen;
    std::vector<std::string> chosen;  // present members of the one_of group
    if (node.IsDefined() && node.IsMap()) {
      for (auto it = node.begin(); it != node.end(); ++it) {
        const YAML::Node key = it->first;
        const YAML::Node item = it->second;
        const Location key_location = location_of(key.Mark());
        if (!key.IsScalar()) ctx_.fail_at(path, key_location, "keys must be plain names, got " + describe(key));
        const std::string k = key.Scalar();
        const std::string child_path = join_pattern(path, k);
        if (!seen.insert(k).second) ctx_.fail_at(child_path, key_location, "duplicate key '" + k + "'");
        const SchemaEntry* e = schema_.find(join_pattern(pattern, k));
        if (!e) {
          const std::string guess = did_you_mean(k, allowed);
          std::string msg = "unknown key '" + k + "'";
          if (!guess.empty()) msg += " (did you mean '" + guess + "'?)";
          msg += allowed.empty() ? "; this map takes no keys" : "; allowed here: " + join(allowed);
          ctx_.fail_at(child_path, key_location, msg);
        }
        if (self && std::find(self->one_of.begin(), self->one_of.end(), k) != self->one_of.end()) {
          if (!chosen.empty())
            ctx_.fail_at(
                child_path, key_location,
                "'" + chosen.front() + "' and '" + k + "' exclude each other: give only one of " + join(self->one_of));
          chosen.push_back(k);
        }
        value(item, *e, child_path, key_location);
      }
    }
    for (const std::string& k : allowed) {
      const SchemaEntry& e = schema_.at(join_pattern(pattern, k));
      if (e.required && !seen.count(k))
        ctx_.fail_at(join_pattern(path, k), where, "missing required key '" + k + "' (" + e.doc + ")");
    }
    if (self && self->one_of_required && chosen.empty()) ctx_.fail_at(path, where, "give one of " + join(self->one_of));
  }

  void number_checks(const YAML::Node& n, const SchemaEntry& e, const std::string& path, Location where, bool integer) {
    ctx_.record(path, where);
    if (integer) {
      const auto v = as_integer(n);
      if (!v) ctx_.fail_at(path, where, "expected an integer, got " + describe(n));
      if (!in_range(e, static_cast<double>(*v)))
        ctx_.fail_at(path, where,
                     "out of range: must be " + range_phrase(e) + ", got " + with_unit(n.Scalar(), e.unit));
      return;
    }
    const auto v = as_number(n);
    if (!v) {
      ctx_.fail_at(path, where,
                   "expected a number" + (e.unit.empty() || e.unit == "-" ? std::string() : " (" + e.unit + ")") +
                       ", got " + describe(n));
    }
    if (!in_range(e, *v)) {
      ctx_.fail_at(
          path, where,
          "out of range: must be " + with_unit(range_phrase(e), e.unit) + ", got " + with_unit(n.Scalar(), e.unit));
    }
  }

  void sequence_of(const YAML::Node& n, const std::string& path, Location where, std::size_t length,
                   const std::string& what) {
    if (!n.IsSequence())
      ctx_.fail_at(path, where,
                   "expected " + (length ? "a list of " + std::to_string(length) + " " : std::string("a list of ")) +
                       what + ", got " + describe(n));
    if (length && n.size() != length)
      ctx_.fail_at(
          path, where,
          "expected a list of " + std::to_string(length) + " " + what + ", got a list of " + std::to_string(n.size()));
  }

  void name_checks(const YAML::Node& n, const std::string& path, Location where) {
    ctx_.record(path, where);
    if (!n.IsScalar() || n.Scalar().empty() || !is_name(n.Scalar()))
      ctx_.fail_at(path, where, "expected a name (letters, digits, '_' and '-'), got " + describe(n));
  }

  void selector_checks(const YAML::Node& n, const std::string& path, Location where) {
    ctx_.record(path, where);
    if (!n.IsScalar()) ctx_.fail_at(path, where, "expected a node set name or a predicate, got " + describe(n));
    try {
      parse_node_selector(n.Scalar());
    } catch (const std::invalid_argument& ex) {
      ctx_.fail_at(path, where, ex.what());
    }
  }

  void value(const YAML::Node& n, const SchemaEntry& e, const std::string& path, Location key_location) {
    const Location where = where_of(n, key_location);
    ctx_.record(path, where);
    const bool null = !n.IsDefined() || n.IsNull();
    switch (e.type) {
      case SchemaType::Map:
        if (!null && !n.IsMap()) ctx_.fail_at(path, where, "expected a map, got " + describe(n));
        map(n, e.path, path, key_location, &e);
        return;
      case SchemaType::MapList:
        if (null) return;
        sequence_of(n, path, where, 0, "maps");
        for (std::size_t i = 0; i < n.size(); ++i) {
          const YAML::Node item = n[i];
          const std::string item_path = path + "." + std::to_string(i);
          const Location item_where = where_of(item, where);
          ctx_.record(item_path, item_where);
          if (!item.IsMap()) ctx_.fail_at(item_path, item_where, "expected a map, got " + describe(item));
          // A list's one_of group applies to each of its entries.
          map(item, e.path + "[]", item_path, item_where, e.one_of.empty() ? nullptr : &e);
        }
        return;
      case SchemaType::Number:
      case SchemaType::Integer: number_checks(n, e, path, where, e.type == SchemaType::Integer); return;
      case SchemaType::Bool:
        if (!as_bool(n)) ctx_.fail_at(path, where, "expected true or false, got " + describe(n));
        return;
      case SchemaType::String:
        if (!n.IsScalar()) ctx_.fail_at(path, where, "expected a string, got " + describe(n));
        return;
      case SchemaType::Name: name_checks(n, path, where); return;
      case SchemaType::Enum: {
        if (!n.IsScalar()) ctx_.fail_at(path, where, "expected one of " + join(e.enum_values) + ", got " + describe(n));
        const std::string& v = n.Scalar();
        if (std::find(e.enum_values.begin(), e.enum_values.end(), v) == e.enum_values.end()) {
          const std::string guess = did_you_mean(v, e.enum_values);
          ctx_.fail_at(path, where,
                       "unknown value '" + v + "'" + (guess.empty() ? "" : " (did you mean '" + guess + "'?)") +
                           "; allowed: " + join(e.enum_values));
        }
        return;
      }
      case SchemaType::Vec3:
      case SchemaType::IntVec3: {
        const bool integer = e.type == SchemaType::IntVec3;
        sequence_of(n, path, where, 3, integer ? "integers" : "numbers");
        bool all_zero = true;
        for (std::size_t i = 0; i < 3; ++i) {
          const YAML::Node c = n[i];
          const std::string cp = path + "." + std::to_string(i);
          number_checks(c, e, cp, where_of(c, where), integer);
          if (as_number(c).value_or(0.0) != 0.0) all_zero = false;
        }
        if (e.nonzero && all_zero) ctx_.fail_at(path, where, "must not be the zero vector");
        return;
      }
      case SchemaType::NameList:
        if (null) return;
        sequence_of(n, path, where, 0, "names");
        for (std::size_t i = 0; i < n.size(); ++i)
          name_checks(n[i], path + "." + std::to_string(i), where_of(n[i], where));
        return;
      case SchemaType::NamePair:
        sequence_of(n, path, where, 2, "names");
        for (std::size_t i = 0; i < 2; ++i) name_checks(n[i], path + "." + std::to_string(i), where_of(n[i], where));
        return;
      case SchemaType::SelectorList:
        if (null) return;
        sequence_of(n, path, where, 0, "node selectors");
        for (std::size_t i = 0; i < n.size(); ++i)
          selector_checks(n[i], path + "." + std::to_string(i), where_of(n[i], where));
        return;
      case SchemaType::NodeSelector: selector_checks(n, path, where); return;
      case SchemaType::Levels: {
        sequence_of(n, path, where, 0, "[t_s, value] pairs");
        if (n.size() == 0) ctx_.fail_at(path, where, "expected at least one [t_s, value] level");
        double previous = -kInf;
        for (std::size_t i = 0; i < n.size(); ++i) {
          const YAML::Node level = n[i];
          const std::string lp = path + "." + std::to_string(i);
          const Location lw = where_of(level, where);
          ctx_.record(lp, lw);
          sequence_of(level, lp, lw, 2, "numbers [t_s, value]");
          SchemaEntry time_entry;
          time_entry.unit = "s";
          time_entry.has_min = true;
          time_entry.min = 0.0;
          number_checks(level[0], time_entry, lp + ".0", where_of(level[0], lw), false);
          SchemaEntry value_entry;
          number_checks(level[1], value_entry, lp + ".1", where_of(level[1], lw), false);
          const double t = *as_number(level[0]);
          if (!(t > previous))
            ctx_.fail_at(lp + ".0", where_of(level[0], lw),
                         "level times must increase strictly: " + format_number(t) + " s after " + format_number(previous) + " s");
          previous = t;
        }
        return;
      }
      case SchemaType::Path: {
        if (!n.IsScalar()) ctx_.fail_at(path, where, "expected a file path, got " + describe(n));
        const std::string& v = n.Scalar();
        if (v.empty()) {
          if (e.required) ctx_.fail_at(path, where, "expected a file path, got an empty string");
          return;
        }
        std::string ext = std::filesystem::path(v).extension().string();
        for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
        if (!e.extensions.empty() && std::find(e.extensions.begin(), e.extensions.end(), ext) == e.extensions.end())
          ctx_.fail_at(
              path, where,
              "unsupported file type '" + (ext.empty() ? v : ext) + "'; expected " + join(e.extensions, " or "));
        return;
      }
    }
  }

  Context& ctx_;
  const Schema& schema_;
};

// ---- overrides ---------------------------------------------------------------------------


bool is_list_leaf(SchemaType t) {
  return t == SchemaType::Vec3 || t == SchemaType::IntVec3 || t == SchemaType::NameList || t == SchemaType::NamePair ||
         t == SchemaType::SelectorList || t == SchemaType::Levels;
}

struct OverrideFailer {
  const std::string& file;
  const std::string& arg;
  [[noreturn]] void operator()(const std::string& key, const std::string& message) const {
    throw SceneError(file, 0, 0, key, message, arg);
  }
};

// Applies one --set argument to the tree; returns the record used to attribute errors.
OverrideRecord apply_override(YAML::Node& root, const std::string& arg, const std::string& file) {
  const Schema& sch = schema();
  const OverrideFailer fail{file, arg};
  const std::size_t eq = arg.find('=');
  if (eq == std::string::npos || eq == 0) {
    fail("", "expected KEY=VALUE, e.g. simulation.end_time_s=1.5");
  }
  const std::string key = trim(arg.substr(0, eq));
  const std::string value_text = arg.substr(eq + 1);
  YAML::Node value;
  try {
    value = YAML::Load(value_text);
  } catch (const YAML::Exception& ex) {
    fail(key, "the value is not valid YAML: " + ex.msg);
  }
  const std::vector<std::string> parts = split(key, '.');
  for (const std::string& p : parts)
    if (p.empty()) fail(key, "empty key segment in '" + key + "'");

  if (!root.IsDefined() || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap()) fail(key, "the scene is not a map");

  // Handles are never re-assigned (yaml-cpp's Node::operator= writes through to the
  // referenced node); each level gets a fresh handle.
  std::vector<YAML::Node> chain;
  chain.push_back(root);
  std::string pattern, path;
  const SchemaEntry* entry = nullptr;  // entry of chain.back() (nullptr = root, a map)
  std::string anchor;                  // path of the schema key being set (for error attribution)
  static const SchemaEntry element_map = [] {
    SchemaEntry e;
    e.type = SchemaType::Map;
    return e;
  }();
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const std::string& seg = parts[i];
    const bool last = i + 1 == parts.size();
    const SchemaType type = entry ? entry->type : SchemaType::Map;
    YAML::Node& node = chain.back();
    if (type == SchemaType::Map) {
      const std::string child_pattern = join_pattern(pattern, seg);
      const SchemaEntry* child = sch.find(child_pattern);
      const std::string child_path = join_pattern(path, seg);
      if (!child) {
        const std::vector<std::string>& allowed = sch.keys(pattern);
        const std::string guess = did_you_mean(seg, allowed);
        fail(child_path, "unknown key '" + seg + "'" + (guess.empty() ? "" : " (did you mean '" + guess + "'?)") +
                             (allowed.empty() ? "" : "; allowed here: " + join(allowed)));
      }
      anchor = child_path;
      if (last) {
        node[seg] = value;
        return {anchor, arg};
      }
      const YAML::Node existing = node[seg];
      if (!existing.IsDefined() || existing.IsNull()) {
        if (is_list_leaf(child->type) && !child->default_value.empty()) {
          node[seg] = YAML::Load(child->default_value);  // index into the default list
        } else if (child->type != SchemaType::Map) {
          fail(child_path, "the scene has no " + child_path + " to index into");
        } else {
          node[seg] = YAML::Node(YAML::NodeType::Map);
        }
      } else if (child->type == SchemaType::Map && !existing.IsMap()) {
        fail(child_path, child_path + " is not a map in the scene");
      }
      chain.push_back(node[seg]);
      pattern = child_pattern;
      path = child_path;
      entry = child;
    } else if (type == SchemaType::MapList || is_list_leaf(type)) {
      const std::string child_path = path + "." + seg;
      const bool digits =
          std::all_of(seg.begin(), seg.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); });
      if (!node.IsSequence()) fail(child_path, path + " is not a list in the scene");
      const std::size_t size = node.size();
      if (!digits || seg.size() > 9 || std::stoul(seg) >= size)
        fail(child_path, "expected a list index 0.." + std::to_string(size == 0 ? 0 : size - 1) + " of " + path + " (" +
                             std::to_string(size) + " entries), got '" + seg + "'");
      const std::size_t index = std::stoul(seg);
      if (type != SchemaType::MapList) {
        // An element of a number / name list: the list is validated as a whole.
        if (!last) fail(child_path, "cannot index into an element of " + path);
        node[index] = value;
        return {anchor, arg};
      }
      if (last) {
        node[index] = value;
        return {child_path, arg};
      }
      if (!node[index].IsMap()) fail(child_path, child_path + " is not a map in the scene");
      chain.push_back(node[index]);
      pattern = pattern + "[]";
      path = child_path;
      anchor = child_path;
      entry = &element_map;  // a list element is a map with the keys under "<list>[]"
    } else {
      fail(join_pattern(path, seg), path + " is a " + to_string(type) + " value, it has no keys");
    }
  }
  return {anchor, arg};
}

// ---- filling the spec --------------------------------------------------------------------

class Reader {
 public:
  // A map in the tree: its node (may be undefined), schema pattern and concrete path.
  struct Level {
    YAML::Node node;
    std::string pattern, path;
  };

  Reader(const Context& ctx, std::filesystem::path base_dir)
      : ctx_(ctx), schema_(schema()), base_dir_(std::move(base_dir)) {}

  const Context& ctx() const { return ctx_; }

  bool has(const Level& m, const std::string& key) const {
    if (!m.node.IsDefined() || !m.node.IsMap()) return false;
    const YAML::Node v = m.node[key];
    return v.IsDefined();
  }
  Level child(const Level& m, const std::string& key) const {
    // Constructed, never assigned: assigning an undefined yaml-cpp node throws.
    return {m.node.IsDefined() && m.node.IsMap() ? m.node[key] : YAML::Node(), join_pattern(m.pattern, key),
            join_pattern(m.path, key)};
  }
  std::vector<Level> items(const Level& m, const std::string& key) const {
    const Level list = child(m, key);
    std::vector<Level> out;
    if (list.node.IsDefined() && list.node.IsSequence())
      for (std::size_t i = 0; i < list.node.size(); ++i)
        out.push_back({list.node[i], list.pattern + "[]", list.path + "." + std::to_string(i)});
    return out;
  }
  // The entries of a list whose `when` condition holds (all when none has one).
  std::vector<Level> active_items(const Level& m, const std::string& key) const {
    std::vector<Level> out;
    for (const Level& item : items(m, key)) {
      if (!has(item, "when")) {
        out.push_back(item);
        continue;
      }
      bool active = false;
      try {
        active = evaluate_condition(string(item, "when"));
      } catch (const ExpressionError& e) {
        ctx_.fail(item.path + ".when", e.what());
      }
      if (active) out.push_back(item);
    }
    return out;
  }
  // The value of `key` or its schema default (a key with neither: logic_error).
  YAML::Node get(const Level& m, const std::string& key) const {
    const SchemaEntry& e = schema_.at(join_pattern(m.pattern, key));
    if (has(m, key)) return m.node[key];
    if (e.default_value.empty()) throw std::logic_error("scene key " + e.path + " has no value and no default");
    return YAML::Load(e.default_value);
  }
  double number(const Level& m, const std::string& key) const { return *as_number(get(m, key)); }
  int integer(const Level& m, const std::string& key) const { return static_cast<int>(*as_integer(get(m, key))); }
  bool boolean(const Level& m, const std::string& key) const { return *as_bool(get(m, key)); }
  std::string string(const Level& m, const std::string& key) const { return get(m, key).Scalar(); }
  std::optional<double> optional_number(const Level& m, const std::string& key) const {
    schema_.at(join_pattern(m.pattern, key));
    if (!has(m, key)) return std::nullopt;
    return number(m, key);
  }
  std::optional<int> optional_integer(const Level& m, const std::string& key) const {
    schema_.at(join_pattern(m.pattern, key));
    if (!has(m, key)) return std::nullopt;
    return integer(m, key);
  }
  Vec3d vec3(const Level& m, const std::string& key) const {
    const YAML::Node n = get(m, key);
    return {*as_number(n[0]), *as_number(n[1]), *as_number(n[2])};
  }
  Vec3d unit_vec3(const Level& m, const std::string& key) const {
    Vec3d v = vec3(m, key);
    const double norm = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    for (double& c : v) c /= norm;
    return v;
  }
  std::vector<std::string> strings(const Level& m, const std::string& key) const {
    const YAML::Node n = get(m, key);
    std::vector<std::string> out;
    if (n.IsSequence())
      for (std::size_t i = 0; i < n.size(); ++i) out.push_back(n[i].Scalar());
    return out;
  }
  std::array<std::string, 2> pair(const Level& m, const std::string& key) const {
    const YAML::Node n = get(m, key);
    return {n[0].Scalar(), n[1].Scalar()};
  }
  std::vector<rigid::ProfileLevel> levels(const Level& m, const std::string& key, double scale) const {
    const YAML::Node n = get(m, key);
    std::vector<rigid::ProfileLevel> out;
    for (std::size_t i = 0; i < n.size(); ++i) out.push_back({*as_number(n[i][0]), *as_number(n[i][1]) * scale});
    return out;
  }
  NodeSelector selector(const Level& m, const std::string& key) const { return parse_node_selector(string(m, key)); }

  // A file path relative to the scene's directory; must exist.
  std::string existing_file(const Level& m, const std::string& key) const {
    std::filesystem::path p(string(m, key));
    if (p.is_relative()) p = base_dir_ / p;
    p = p.lexically_normal();
    std::error_code ec;
    if (!std::filesystem::is_regular_file(p, ec)) ctx_.fail(join_pattern(m.path, key), "file not found: " + p.string());
    return p.string();
  }

 private:
  const Context& ctx_;
  const Schema& schema_;
  std::filesystem::path base_dir_;
};

using Level = Reader::Level;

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
  const std::string kind = r.string(m, "kind");
  p.kind = kind == "trapezoidal" ? rigid::ProfileKind::Trapezoidal
           : kind == "s_curve"   ? rigid::ProfileKind::SCurve
                                 : rigid::ProfileKind::Step;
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
    g.model = parse_finger_model(r.string(f, "model"));
    g.length_m = r.number(f, "length_m");
    g.semi_axis_y_m = r.number(f, "semi_axis_y_m");
    g.semi_axis_z_m = r.number(f, "semi_axis_z_m");
    FingerGeometry geometry;
    geometry.length = g.length_m;
    geometry.semi_axis_y = g.semi_axis_y_m;
    geometry.semi_axis_z = g.semi_axis_z_m;
    const fe::FingerMeshSpec recipe = finger_mesh_spec(g.model, geometry);
    g.divisions_section = r.optional_integer(f, "divisions_section").value_or(recipe.divisions_section);
    g.divisions_length = r.optional_integer(f, "divisions_length").value_or(recipe.divisions_length);
    g.root_taper_length_m = r.optional_number(f, "root_taper_length_m").value_or(recipe.root_taper_length);
    g.root_taper_scale = r.optional_number(f, "root_taper_scale").value_or(recipe.root_taper_scale);
    g.rib_count = r.optional_integer(f, "rib_count").value_or(recipe.rib_count);
    g.rib_height_m = r.optional_number(f, "rib_height_m").value_or(recipe.rib_height);
    // The recipe's rib width is 2.5 axial elements of the divisions actually used.
    const double recipe_width = g.model == FingerModel::Dm ? 2.5 * g.length_m / g.divisions_length : recipe.rib_width;
    g.rib_width_m = r.optional_number(f, "rib_width_m").value_or(recipe_width);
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

  const std::string element = r.string(m, "element");
  b.element = element == "hex8" ? ElementChoice::Hex8 : element == "tet4" ? ElementChoice::Tet4 : ElementChoice::Auto;
  const bool sm_c = b.mesh.kind == MeshSourceSpec::Kind::Finger && b.mesh.finger.model == FingerModel::SmC;
  if (sm_c && b.element == ElementChoice::Hex8)
    r.ctx().fail(m.path + ".element", "an SM-C finger is a tet model; use SM-A for hexes or element: tet4");
  if (b.element == ElementChoice::Auto && b.mesh.kind != MeshSourceSpec::Kind::File)
    b.element = sm_c ? ElementChoice::Tet4 : ElementChoice::Hex8;

  const Level mat = r.child(m, "material");
  b.material.model = fe::parse_material_model(r.string(mat, "model"));
  b.material.youngs_modulus = r.number(mat, "E");
  b.material.poisson_ratio = r.number(mat, "nu");
  b.material.density = r.number(mat, "rho");

  const std::string tet = r.string(m, "tet_formulation");
  const bool neo = b.material.model == fe::MaterialModel::NeoHookean;
  if (tet == "auto") {
    b.tet_formulation = neo ? fe::TetFormulation::NodalPressure : fe::TetFormulation::ConstantStrain;
  } else {
    b.tet_formulation = fe::parse_tet_formulation(tet);
    if (b.tet_formulation == fe::TetFormulation::NodalPressure && !neo)
      r.ctx().fail(m.path + ".tet_formulation", "nodal-pressure tets need material.model: neo-hookean");
  }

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
    plane.normal = r.string(sp, "normal")[0] - 'x';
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
    const std::string shape = r.string(lm, "shape");
    load.shape = shape == "half_sine" || (shape == "auto" && load.impulse) ? LoadSpec::Shape::HalfSine
                 : shape == "ramp"                                       ? LoadSpec::Shape::Ramp
                                                                         : LoadSpec::Shape::Constant;
    load.start_s = r.number(lm, "start_s");
    load.duration_s = r.number(lm, "duration_s");
    if (load.impulse && load.shape == LoadSpec::Shape::Ramp)
      r.ctx().fail(lm.path + ".shape", "an impulse needs a history that ends: constant or half_sine, not ramp");
    if ((load.impulse || load.shape == LoadSpec::Shape::HalfSine) && !(load.duration_s > 0.0))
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
  const std::string type = r.string(m, "type");
  b.type = type == "dynamic"     ? RigidBodyType::Dynamic
           : type == "kinematic" ? RigidBodyType::Kinematic
                                 : RigidBodyType::Static;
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
  const std::vector<std::string> dof_names = {"ux", "uy", "uz", "rx", "ry", "rz"};
  for (std::size_t i = 0; i < locked.size(); ++i) {
    const auto it = std::find(dof_names.begin(), dof_names.end(), locked[i]);
    if (it == dof_names.end())
      r.ctx().fail(m.path + ".locked_dofs." + std::to_string(i),
                   "unknown degree of freedom '" + locked[i] + "'" + suggestion(locked[i], dof_names));
    const std::size_t d = static_cast<std::size_t>(it - dof_names.begin());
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

SceneSpec read_scene(const Reader& r, const YAML::Node& root) {
  const Context& ctx = r.ctx();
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
    const std::string kind = r.string(m, "kind");
    const std::vector<std::string> kinds = {"point",         "finger_tip", "body_center",
                                            "contact_force", "max_stress", "energies"};
    p.kind = static_cast<ProbeKind>(std::find(kinds.begin(), kinds.end(), kind) - kinds.begin());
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
      if (!has_set && !has_point) {
        if (p.kind == ProbeKind::Point) ctx.fail(m.path, "a point probe needs node_set or nearest_to_m");
        p.node_set = parse_node_selector("tip_center");
      }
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
    l.axis = r.string(lift, "axis")[0] - 'x';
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
  spec.output.fields.format = r.string(fields, "format") == "vtu" ? FieldFormat::Vtu : FieldFormat::Xdmf;
  spec.output.plots = r.boolean(out, "plots");
  spec.output.keep_partial = r.boolean(out, "keep_partial");
  return spec;
}

// ---- parameters ------------------------------------------------------------------------------

// Takes the `parameters` map out of the tree (the validator never sees it) and declares
// its entries; `where` receives each parameter's location.
SceneParameters take_parameters(YAML::Node& root, const std::string& file, std::map<std::string, Location>& where) {
  SceneParameters params;
  if (!root.IsDefined() || !root.IsMap()) return params;
  const YAML::Node block = root["parameters"];
  if (!block.IsDefined()) return params;
  const Location block_at = location_of(block.Mark());
  if (!block.IsNull() && !block.IsMap())
    throw SceneError(file, block_at.line, block_at.column, "parameters",
                     "expected a map of NAME: VALUE, got " + describe(block));
  const std::vector<std::string>& top_keys = schema().keys("");
  if (block.IsMap()) {
    for (auto it = block.begin(); it != block.end(); ++it) {
      const Location at = location_of(it->first.Mark());
      const std::string name = it->first.IsScalar() ? it->first.Scalar() : "";
      const std::string path = "parameters." + name;
      if (!SceneParameters::valid_name(name))
        throw SceneError(file, at.line, at.column, path,
                         "invalid parameter name '" + name + "': use [A-Za-z_][A-Za-z0-9_.]* (not 'pi')");
      const std::string head = name.substr(0, name.find('.'));
      if (std::find(top_keys.begin(), top_keys.end(), head) != top_keys.end())
        throw SceneError(file, at.line, at.column, path,
                         "parameter '" + name + "' would shadow the scene key '" + head + "' in --set; rename it");
      if (params.has(name)) throw SceneError(file, at.line, at.column, path, "duplicate parameter '" + name + "'");
      const YAML::Node value = it->second;
      if (!value.IsScalar()) {
        const Location vat = location_of(value.Mark());
        throw SceneError(file, vat.line, vat.column, path,
                         "a parameter is a number or a text, got " + describe(value));
      }
      params.declare(name, value.Scalar());
      where[name] = location_of(value.Mark());
    }
  }
  root.remove("parameters");
  return params;
}

// Applies the --set arguments that name a parameter (NAME=VALUE or parameters.NAME=VALUE)
// and returns the others, which address the tree.
std::vector<std::string> set_parameters(SceneParameters& params, const std::vector<std::string>& overrides,
                                        const std::string& file) {
  std::vector<std::string> rest;
  for (const std::string& arg : overrides) {
    const std::size_t eq = arg.find('=');
    if (eq == std::string::npos || eq == 0) {
      rest.push_back(arg);  // apply_override reports the syntax
      continue;
    }
    std::string key = trim(arg.substr(0, eq));
    const bool prefixed = key.rfind("parameters.", 0) == 0;
    if (prefixed) key = key.substr(std::string("parameters.").size());
    if (!params.has(key)) {
      const std::vector<std::string>& top_keys = schema().keys("");
      const std::string head = key.substr(0, key.find('.'));
      if (!prefixed && std::find(top_keys.begin(), top_keys.end(), head) != top_keys.end()) {
        rest.push_back(arg);
        continue;
      }
      if (!prefixed) {
        std::string guess = did_you_mean(key, params.names());
        if (guess.empty()) {
          guess = did_you_mean(head, top_keys);
        }
        throw SceneError(file, 0, 0, key,
                         "unknown key or parameter '" + key + "'" +
                             (guess.empty() ? "" : " (did you mean '" + guess + "'?)") + "; scene keys: " +
                             join(top_keys) +
                             (params.all().empty() ? "; the scene declares no parameters"
                                                   : "; parameters: " + join(params.names())),
                         arg);
      }
      const std::string guess = did_you_mean(key, params.names());
      throw SceneError(file, 0, 0, "parameters." + key,
                       "unknown parameter '" + key + "'" + (guess.empty() ? "" : " (did you mean '" + guess + "'?)") +
                           (params.all().empty() ? "; the scene declares no parameters"
                                                 : "; the scene declares: " + join(params.names())),
                       arg);
    }
    YAML::Node value;
    try {
      value = YAML::Load(arg.substr(eq + 1));
    } catch (const YAML::Exception& ex) {
      throw SceneError(file, 0, 0, "parameters." + key, "the value is not valid YAML: " + ex.msg, arg);
    }
    if (!value.IsScalar())
      throw SceneError(file, 0, 0, "parameters." + key, "a parameter is a number or a text, got " + describe(value),
                       arg);
    params.set(key, value.Scalar());
  }
  return rest;
}

// Replaces every ${...} in the tree's scalars (keys are left alone).
void substitute_parameters(YAML::Node node, const SceneParameters& params, const std::string& file,
                           const std::string& path) {
  if (node.IsScalar()) {
    const std::string& text = node.Scalar();
    if (text.find("${") == std::string::npos) return;
    bool numeric = false;
    std::string value;
    try {
      value = params.substitute(text, &numeric);
    } catch (const ExpressionError& e) {
      const Location at = location_of(node.Mark());
      throw SceneError(file, at.line, at.column, path, e.what());
    }
    node = value;
    if (numeric) node.SetTag("?");  // a quoted "${x}" of a number is a number
    return;
  }
  if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i)
      substitute_parameters(node[i], params, file, join_pattern(path, std::to_string(i)));
    return;
  }
  if (node.IsMap())
    for (auto it = node.begin(); it != node.end(); ++it)
      substitute_parameters(it->second, params, file,
                            join_pattern(path, it->first.IsScalar() ? it->first.Scalar() : std::string("?")));
}

}  // namespace

// ---- public entry points -------------------------------------------------------------------

const std::vector<SchemaEntry>& scene_schema() { return schema().entries; }

SceneSpec parse_scene(const std::string& text, const std::string& name, const std::vector<std::string>& overrides) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& ex) {
    const Location l = location_of(ex.mark);
    throw SceneError(name, l.line, l.column, "", "YAML syntax error: " + ex.msg);
  } catch (const YAML::Exception& ex) {
    const Location l = location_of(ex.mark);
    throw SceneError(name, l.line, l.column, "", "YAML error: " + ex.msg);
  }
  std::map<std::string, Location> parameter_at;
  SceneParameters params = take_parameters(root, name, parameter_at);
  const std::vector<std::string> tree_overrides = set_parameters(params, overrides, name);
  try {
    params.resolve();
  } catch (const ExpressionError& e) {
    // Attribute the error to the parameter's line (or its --set argument).
    for (const SceneParameter& p : params.all()) {
      if (std::string(e.what()).rfind("parameter '" + p.name + "':", 0) != 0) continue;
      if (p.overridden)
        for (auto it = overrides.rbegin(); it != overrides.rend(); ++it) {
          const std::string k = trim(it->substr(0, it->find('=')));
          if (k == p.name || k == "parameters." + p.name) throw SceneError(name, 0, 0, "parameters." + p.name, e.what(), *it);
        }
      const Location at = parameter_at[p.name];
      throw SceneError(name, at.line, at.column, "parameters." + p.name, e.what());
    }
    throw SceneError(name, 0, 0, "parameters", e.what());
  }
  std::vector<OverrideRecord> records;
  for (const std::string& arg : tree_overrides) records.push_back(apply_override(root, arg, name));
  substitute_parameters(root, params, name, "");

  Context ctx(name, records);
  Validator(ctx).root(root);
  std::filesystem::path base = std::filesystem::path(name).parent_path();
  if (base.empty()) base = ".";
  Reader reader(ctx, base);
  SceneSpec spec;
  try {
    spec = read_scene(reader, root);
  } catch (const fe::InvalidParameter& ex) {
    // Checks of the fe/ helpers the reader calls (finger recipe sizes...).
    throw SceneError(name, 0, 0, "", ex.what());
  }
  spec.source_name = name;
  spec.source_dir = base.string();
  spec.source_text = text;
  spec.overrides = overrides;
  for (const SceneParameter& p : params.all()) spec.parameters.emplace_back(p.name, p.value);
  return spec;
}

SceneSpec load_scene(const std::string& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SceneError(path, 0, 0, "", "cannot read the scene file");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw SceneError(path, 0, 0, "", "cannot read the scene file");
  return parse_scene(text.str(), path, overrides);
}

// ---- documentation ---------------------------------------------------------------------------

std::string scene_schema_markdown() {
  auto cell = [](std::string s) {
    std::string out;
    for (char c : s) {
      if (c == '|')
        out += "\\|";
      else if (c == '\n')
        out += ' ';
      else
        out += c;
    }
    return out;
  };
  std::string md =
      "| key | type | unit | default | range / values | required | description |\n"
      "|---|---|---|---|---|---|---|\n";
  for (const SchemaEntry& e : scene_schema()) {
    std::string type = to_string(e.type);
    std::string range = range_text(e);
    if (e.type == SchemaType::Enum) {
      std::vector<std::string> quoted;
      for (const auto& v : e.enum_values) quoted.push_back("`" + v + "`");
      range = join(quoted, " | ");
    }
    if (!e.extensions.empty()) range = join(e.extensions, ", ");
    if (e.nonzero) range = range.empty() ? "nonzero" : range + ", nonzero";
    if (e.type == SchemaType::Levels) range = "t_s >= 0, increasing";
    std::string doc = e.doc;
    if (!e.one_of.empty())
      doc += std::string(e.one_of_required ? "; exactly one of " : "; at most one of ") + join(e.one_of);
    std::string def = e.default_doc.empty() ? e.default_value : e.default_doc;
    if (def == "{}" || def == "[]")
      def = "`" + def + "`";
    else if (!def.empty() && e.default_doc.empty())
      def = "`" + def + "`";
    md += "| `" + cell(e.path) + "` | " + cell(type) + " | " + cell(e.unit) + " | " + cell(def) + " | " + cell(range) +
          " | " + (e.required ? "yes" : "") + " | " + cell(doc) + " |\n";
  }
  return md;
}

// ---- the resolved scene as JSON --------------------------------------------------------------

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
  j.set("kind", rigid::to_string(p.kind)).set(levels_key, levels).set("a_max", p.a_max).set("j_max", p.j_max);
  return j;
}

Json pair_json(const std::array<std::string, 2>& p) { return Json::Array{Json(p[0]), Json(p[1])}; }

const char* axis_name(int axis) { return axis == 0 ? "x" : axis == 1 ? "y" : "z"; }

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
        const FingerGeneratorSpec& g = b.mesh.finger;
        Json f = Json::object();
        f.set("model", to_string(g.model))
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
    j.set("element", to_string(b.element));
    j.set("tet_formulation", fe::to_string(b.tet_formulation));
    Json mat = Json::object();
    mat.set("model", fe::to_string(b.material.model))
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
      lj.set("shape", load.shape == LoadSpec::Shape::HalfSine ? "half_sine"
                      : load.shape == LoadSpec::Shape::Ramp   ? "ramp"
                                                              : "constant");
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
    if (p.node_set) j.set("node_set", p.node_set->text);
    if (p.nearest_to_m) j.set("nearest_to_m", vec(*p.nearest_to_m));
    if (p.kind == ProbeKind::ContactForce) j.set("pair", pair_json(p.pair));
    probes.push_back(j);
  }
  root.set("probes", probes);
  Json analysis = Json::object();
  if (s.analysis.lift) {
    Json lift = Json::object();
    lift.set("body", s.analysis.lift->body)
        .set("axis", std::string(1, static_cast<char>('x' + s.analysis.lift->axis)))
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
