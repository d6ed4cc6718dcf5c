#include "src/model/scene_runtime.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <limits>
#include <numbers>
#include <optional>

#include "fe/error.hpp"
#include "fe/mesh_generators.hpp"
#include "fe/mesh_io.hpp"
#include "src/model/finger_models.hpp"
#include "rigid/error.hpp"

namespace cosim::app {

namespace {

namespace fs = std::filesystem;
using Eigen::Matrix3d;
using Eigen::Vector3d;

std::string key(const std::string& list, std::size_t index, const std::string& rest = "") {
  return list + "." + std::to_string(index) + (rest.empty() ? "" : "." + rest);
}

// R of x_world = R x_local + t (SceneSpec: R = Rz Ry Rx for Euler angles).
Matrix3d rotation_of(const PlacementSpec& p) {
  constexpr double deg = std::numbers::pi / 180.0;
  switch (p.rotation) {
    case PlacementSpec::Rotation::None: return Matrix3d::Identity();
    case PlacementSpec::Rotation::AxisAngle:
      return Eigen::AngleAxisd(p.angle_deg * deg, Vector3d(p.axis[0], p.axis[1], p.axis[2]).normalized())
          .toRotationMatrix();
    case PlacementSpec::Rotation::Euler:
      return (Eigen::AngleAxisd(p.euler_deg[2] * deg, Vector3d::UnitZ()) *
              Eigen::AngleAxisd(p.euler_deg[1] * deg, Vector3d::UnitY()) *
              Eigen::AngleAxisd(p.euler_deg[0] * deg, Vector3d::UnitX()))
          .toRotationMatrix();
    case PlacementSpec::Rotation::Sequence: {
      Matrix3d R = Matrix3d::Identity();
      for (const auto& step : p.sequence)
        R = Eigen::AngleAxisd(step.angle_deg * deg, Vector3d(step.axis[0], step.axis[1], step.axis[2]).normalized())
                .toRotationMatrix() *
            R;
      return R;
    }
  }
  return Matrix3d::Identity();
}

Vector3d vec(const Vec3d& v) { return {v[0], v[1], v[2]}; }

fe::Mesh build_mesh(const FeBodySpec& b, const std::string& k) {
  fe::Mesh mesh;
  try {
    switch (b.mesh.kind) {
      case MeshSourceSpec::Kind::Box: {
        fe::BoxMeshSpec s;
        s.origin = b.mesh.box.origin_m;
        s.lx = b.mesh.box.lengths_m[0];
        s.ly = b.mesh.box.lengths_m[1];
        s.lz = b.mesh.box.lengths_m[2];
        s.nx = b.mesh.box.divisions[0];
        s.ny = b.mesh.box.divisions[1];
        s.nz = b.mesh.box.divisions[2];
        mesh = fe::make_box_mesh(s);
        break;
      }
      case MeshSourceSpec::Kind::Finger: {
        mesh = fe::make_finger_mesh(finger_mesh_spec(effective_finger(b.mesh.finger)));
        break;
      }
      case MeshSourceSpec::Kind::Ellipsoid:
        mesh = fe::make_ellipsoid_mesh(b.mesh.ellipsoid.semi_axes_m, b.mesh.ellipsoid.divisions);
        if (b.mesh.ellipsoid.half_axis >= 0)
          mesh = fe::keep_half_space(mesh, b.mesh.ellipsoid.half_axis, b.mesh.ellipsoid.half_positive);
        break;
      case MeshSourceSpec::Kind::File: mesh = fe::read_mesh(b.mesh.file); break;
    }
  } catch (const fe::Error& e) {
    throw SceneRuntimeError(k + ".mesh", e.what());
  }
  bool has_hex = false, has_tet = false;
  for (const auto& block : mesh.blocks) (block.type == fe::ElementType::Hex8 ? has_hex : has_tet) = true;
  const ElementChoice element = effective_element(b);
  if (element == ElementChoice::Tet4 && has_hex) {
    try {
      mesh = fe::split_hex_to_tets(mesh);
    } catch (const fe::Error& e) {
      throw SceneRuntimeError(k + ".element", e.what());
    }
  } else if (element == ElementChoice::Hex8 && has_tet) {
    throw SceneRuntimeError(k + ".element", "hex8 asked for, but the mesh has tet elements (a tet mesh cannot be "
                                            "turned into hexes; use auto or tet4)");
  }
  return mesh;
}

// Nodes of a selector on the local coordinates. Empty selections are errors.
std::vector<fe::Index> select_nodes(const fe::Mesh& mesh, const std::array<std::vector<double>, 3>& local,
                                    const NodeSelector& s, const std::string& k) {
  std::vector<fe::Index> nodes;
  if (s.kind == NodeSelector::Kind::Set) {
    const auto it = mesh.node_sets.find(s.set);
    if (it == mesh.node_sets.end()) {
      std::string known;
      for (const auto& [name, set] : mesh.node_sets) known += (known.empty() ? "" : ", ") + name;
      throw SceneRuntimeError(k, "the mesh has no node set \"" + s.set + "\"" +
                                     (known.empty() ? " (it has none)" : " (it has: " + known + ")"));
    }
    nodes = it->second;
  } else {
    // Slack for <=, >=, ==: a millionth of the mesh size, so "x<=0" catches x = -1e-18.
    const auto box = mesh.bounding_box();
    const double size = std::max({box[3] - box[0], box[4] - box[1], box[5] - box[2]});
    const double tolerance = 1e-6 * size;
    for (fe::Index i = 0; i < mesh.num_nodes(); ++i)
      if (s.matches({local[0][i], local[1][i], local[2][i]}, tolerance)) nodes.push_back(i);
  }
  if (nodes.empty()) throw SceneRuntimeError(k, "\"" + s.text + "\" selects no node of the mesh");
  return nodes;
}

// A closed triangle surface from Wavefront OBJ ("v x y z", "f i j k ..." with 1-based
// or negative indices, "i/t/n" forms, polygons fanned) or STL (binary: 84-byte header
// + 50 bytes per triangle; else ASCII "vertex x y z" triples). STL triangles keep
// their own vertices (the distance and winding-number queries do not need shared ones).
rigid::TriangleMesh read_surface(const std::string& path, const std::string& k) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SceneRuntimeError(k, "cannot open surface mesh " + path);
  std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  rigid::TriangleMesh mesh;
  std::string ext = fs::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".obj") {
    std::istringstream lines(data);
    std::string line;
    int number = 0;
    while (std::getline(lines, line)) {
      ++number;
      std::istringstream ls(line);
      std::string tag;
      ls >> tag;
      if (tag == "v") {
        double x = 0, y = 0, z = 0;
        if (!(ls >> x >> y >> z))
          throw SceneRuntimeError(k, path + ":" + std::to_string(number) + ": bad vertex");
        mesh.vertices.emplace_back(x, y, z);
      } else if (tag == "f") {
        std::vector<int> face;
        std::string item;
        while (ls >> item) {
          int i = 0;
          try {
            i = std::stoi(item.substr(0, item.find('/')));
          } catch (const std::exception&) {
            throw SceneRuntimeError(k, path + ":" + std::to_string(number) + ": bad face index \"" + item + "\"");
          }
          face.push_back(i < 0 ? static_cast<int>(mesh.vertices.size()) + i : i - 1);
        }
        if (face.size() < 3) throw SceneRuntimeError(k, path + ":" + std::to_string(number) + ": face with < 3 vertices");
        for (std::size_t j = 1; j + 1 < face.size(); ++j) mesh.triangles.push_back({face[0], face[j], face[j + 1]});
      }
    }
  } else {
    std::uint32_t n = 0;
    if (data.size() >= 84) std::memcpy(&n, data.data() + 80, 4);
    if (data.size() >= 84 && data.size() == 84 + 50 * static_cast<std::size_t>(n)) {
      for (std::uint32_t t = 0; t < n; ++t) {
        const char* p = data.data() + 84 + 50 * static_cast<std::size_t>(t) + 12;
        for (int v = 0; v < 3; ++v) {
          float c[3];
          std::memcpy(c, p + 12 * v, 12);
          mesh.vertices.emplace_back(c[0], c[1], c[2]);
        }
        const int b = static_cast<int>(3 * t);
        mesh.triangles.push_back({b, b + 1, b + 2});
      }
    } else {
      std::istringstream words(data);
      std::string w;
      while (words >> w) {
        if (w != "vertex") continue;
        double x = 0, y = 0, z = 0;
        if (!(words >> x >> y >> z)) throw SceneRuntimeError(k, path + ": bad ASCII STL vertex");
        mesh.vertices.emplace_back(x, y, z);
        if (mesh.vertices.size() % 3 == 0) {
          const int b = static_cast<int>(mesh.vertices.size()) - 3;
          mesh.triangles.push_back({b, b + 1, b + 2});
        }
      }
    }
  }
  if (mesh.triangles.empty()) throw SceneRuntimeError(k, path + ": no triangles");
  try {
    rigid::validate(rigid::Shape{mesh});
  } catch (const rigid::InvalidParameter& e) {
    throw SceneRuntimeError(k, path + ": " + e.what());
  }
  return mesh;
}

rigid::Shape make_shape(const RigidShapeSpec& s, const std::string& k) {
  switch (s.kind) {
    case RigidShapeSpec::Kind::Box: return rigid::Box{vec(s.half_extents_m)};
    case RigidShapeSpec::Kind::Cylinder: return rigid::Cylinder{s.radius_m, s.half_height_m};
    case RigidShapeSpec::Kind::Plane: return rigid::Plane{};
    case RigidShapeSpec::Kind::Ellipsoid: return rigid::Ellipsoid{vec(s.semi_axes_m)};
    case RigidShapeSpec::Kind::Mesh: break;
  }
  return read_surface(s.mesh_file, k + ".shape.mesh.file");
}

}  // namespace

// ---- probes ------------------------------------------------------------------------

struct SceneRuntime::Probe {
  ProbeKind kind = ProbeKind::Point;
  int fe_body = -1;     // Point, FingerTip, MaxStress, BodyCenter of an FE body
  int rigid_body = -1;  // BodyCenter of a rigid body
  int pair = -1;        // ContactForce
  std::vector<fe::Index> nodes;
  std::vector<Column> columns;
};

SceneRuntime::SceneRuntime(const SceneSpec& spec) : spec_(spec) {
  const SimulationSpec& sim_spec = spec_.simulation;

  // ---- rigid world ----
  rigid::WorldOptions wo;
  wo.gravity = vec(sim_spec.gravity);
  world_ = std::make_unique<rigid::World>(wo);
  std::vector<std::optional<rigid::KinematicMotion>> motions;
  for (std::size_t r = 0; r < spec_.rigid_bodies.size(); ++r) {
    const RigidBodySpec& b = spec_.rigid_bodies[r];
    const std::string k = key("rigid_bodies", r);
    const rigid::Shape shape = make_shape(b.shape, k);
    const rigid::Pose pose{rotation_of(b.pose), vec(b.pose.translation_m)};
    try {
      switch (b.type) {
        case RigidBodyType::Static:
          world_->add_static_body(shape, pose);
          motions.emplace_back(std::nullopt);
          break;
        case RigidBodyType::Kinematic: {
          rigid::KinematicMotion m;
          if (b.motion) {
            if (b.motion->has_translation) {
              m.translation = rigid::MotionProfile(b.motion->translation);
              m.direction = vec(b.motion->direction);
            }
            if (b.motion->has_rotation) {
              m.rotation = rigid::MotionProfile(b.motion->rotation);
              m.axis = vec(b.motion->axis);
              m.pivot = vec(b.motion->pivot_m);
            }
          }
          world_->add_kinematic_body(shape, pose, m);
          motions.emplace_back(m);
          break;
        }
        case RigidBodyType::Dynamic: {
          rigid::BodyVelocity v{vec(b.initial_velocity_m_s), vec(b.initial_angular_velocity_rad_s)};
          const rigid::BodyId id = world_->add_dynamic_body(shape, b.mass_kg, pose, std::nullopt, v);
          if (std::count(b.locked_translation.begin(), b.locked_translation.end(), true) +
                  std::count(b.locked_rotation.begin(), b.locked_rotation.end(), true) >
              0)
            world_->set_locked_dofs(id, b.locked_translation, b.locked_rotation);
          motions.emplace_back(std::nullopt);
          break;
        }
      }
    } catch (const rigid::InvalidParameter& e) {
      throw SceneRuntimeError(k + (b.motion ? ".motion" : ".shape"), e.what());
    }
  }
  rigid_ = std::make_unique<coupling::WorldRigidSystem>(*world_);
  auto rigid_index = [&](const std::string& name) -> int {
    for (std::size_t r = 0; r < spec_.rigid_bodies.size(); ++r)
      if (spec_.rigid_bodies[r].name == name) return static_cast<int>(r);
    return -1;
  };
  auto fe_index = [&](const std::string& name) -> int {
    for (std::size_t f = 0; f < spec_.fe_bodies.size(); ++f)
      if (spec_.fe_bodies[f].name == name) return static_cast<int>(f);
    return -1;
  };

  // ---- contact thickness per FE body (see the header) ----
  std::vector<double> thickness(spec_.fe_bodies.size(), 0.0);
  for (std::size_t c = 0; c < spec_.contacts.size(); ++c) {
    const ContactSpec& cs = spec_.contacts[c];
    const int a = fe_index(cs.pair[0]), b = fe_index(cs.pair[1]);
    const bool fe_fe = a >= 0 && b >= 0;
    for (int f : {a, b})
      if (f >= 0)
        thickness[static_cast<std::size_t>(f)] =
            std::max(thickness[static_cast<std::size_t>(f)], fe_fe ? 0.5 * cs.thickness_m : cs.thickness_m);
  }

  // ---- FE bodies ----
  sim_ = std::make_unique<coupling::CoSimulation>(coupling::CoSimulationOptions{
      coupling::ContactTimeStepLimit::Combined, 0.9, 1.01, std::numeric_limits<double>::infinity()});
  sim_->set_rigid_system(*rigid_);
  for (std::size_t f = 0; f < spec_.fe_bodies.size(); ++f) {
    const FeBodySpec& b = spec_.fe_bodies[f];
    const std::string k = key("fe_bodies", f);
    fe::Mesh mesh = build_mesh(b, k);
    std::array<std::vector<double>, 3> local{mesh.x, mesh.y, mesh.z};
    // Placement: x_world = R x_local + t.
    const Matrix3d R = rotation_of(b.placement);
    const Vector3d t = vec(b.placement.translation_m);
    for (fe::Index i = 0; i < mesh.num_nodes(); ++i) {
      const Vector3d x = R * Vector3d(mesh.x[i], mesh.y[i], mesh.z[i]) + t;
      mesh.x[i] = x.x();
      mesh.y[i] = x.y();
      mesh.z[i] = x.z();
    }
    // Node selections on the local coordinates, before the mesh moves into the model.
    std::vector<std::vector<fe::Index>> fixed;
    for (std::size_t s = 0; s < b.constraints.fixed.size(); ++s)
      fixed.push_back(select_nodes(mesh, local, b.constraints.fixed[s], k + ".constraints.fixed." + std::to_string(s)));
    std::vector<std::pair<std::vector<fe::Index>, unsigned>> symmetric;
    for (std::size_t s = 0; s < b.constraints.symmetry_planes.size(); ++s) {
      const SymmetryPlaneSpec& p = b.constraints.symmetry_planes[s];
      const std::vector<double>& c = p.normal == 0 ? mesh.x : p.normal == 1 ? mesh.y : mesh.z;
      std::vector<fe::Index> nodes;
      for (fe::Index i = 0; i < mesh.num_nodes(); ++i)
        if (std::abs(c[i] - p.at_m) <= p.tolerance_m) nodes.push_back(i);
      if (nodes.empty())
        throw SceneRuntimeError(k + ".constraints.symmetry_planes." + std::to_string(s),
                                "no node lies within tolerance_m of the plane " + std::string(1, "xyz"[p.normal]) +
                                    " = " + std::to_string(p.at_m) + " m (world frame)");
      symmetric.emplace_back(std::move(nodes), 1u << p.normal);
    }
    std::vector<fe::Index> attached;
    int attach_body = -1;
    if (b.attach_to) {
      attach_body = rigid_index(b.attach_to->body);
      if (attach_body < 0)
        throw SceneRuntimeError(k + ".attach_to.body", "no rigid body \"" + b.attach_to->body + "\"");
      attached = select_nodes(mesh, local, b.attach_to->node_set, k + ".attach_to.node_set");
    }
    std::vector<std::pair<std::vector<fe::Index>, double>> masses;
    for (std::size_t s = 0; s < b.point_masses.size(); ++s)
      masses.emplace_back(select_nodes(mesh, local, b.point_masses[s].node_set,
                                       k + ".point_masses." + std::to_string(s) + ".node_set"),
                          b.point_masses[s].mass_kg);

    for (std::size_t s = 0; s < b.loads.size(); ++s)
      loads_.push_back({static_cast<int>(f),
                        select_nodes(mesh, local, b.loads[s].node_set, k + ".loads." + std::to_string(s) + ".node_set"),
                        b.loads[s]});

    fe::ModelOptions options;
    options.time_step_scale = sim_spec.dt_scale;
    options.bulk_viscosity = sim_spec.bulk_viscosity;
    options.rayleigh = b.damping;
    options.mass_scaling_target_step = sim_spec.mass_scaling_target_dt_s;
    options.gravity = vec(sim_spec.gravity);
    options.global_step_estimate = sim_spec.global_step_estimate;
    options.threads = sim_spec.threads;
    fe::BlockSettings block{b.material, effective_tet_formulation(b), b.hourglass};
    const fe::Index n = mesh.num_nodes();
    try {
      models_.push_back(std::make_unique<fe::Model>(std::move(mesh), std::vector<fe::BlockSettings>{block}, options));
    } catch (const fe::Error& e) {
      throw SceneRuntimeError(k, e.what());
    }
    local_.push_back(std::move(local));
    fe::Model& model = *models_.back();
    std::vector<unsigned char> mask(static_cast<std::size_t>(n), 0);
    for (const auto& nodes : fixed) {
      model.fix_nodes(nodes);
      for (fe::Index i : nodes) mask[i] = 7;
    }
    for (const auto& [nodes, m] : symmetric) {
      model.fix_nodes(nodes, m);
      for (fe::Index i : nodes) mask[i] |= static_cast<unsigned char>(m);
    }
    for (fe::Index i : attached) mask[i] = 7;
    for (const auto& [nodes, m] : masses)
      for (fe::Index i : nodes) model.add_point_mass(i, m / static_cast<double>(nodes.size()));
    // Initial velocity on the free components only (fixed and attached nodes start at rest).
    const Vector3d v0 = vec(b.initial_velocity_m_s);
    if (v0.squaredNorm() > 0.0)
      for (fe::Index i = 0; i < n; ++i) {
        Vector3d v = v0;
        for (int c = 0; c < 3; ++c)
          if (mask[i] & (1u << c)) v[c] = 0.0;
        model.set_initial_velocity(i, v);
      }
    const int id = sim_->add_fe_body(model, {b.name, thickness[f], 16});
    if (attach_body >= 0) {
      try {
        sim_->attach_nodes(id, attached, attach_body);
      } catch (const coupling::ContactError& e) {
        throw SceneRuntimeError(k + ".attach_to.body", e.what());
      }
      // Alpha damping relative to the carrying body's rigid velocity field (LS-DYNA
      // *DAMPING_RELATIVE): it damps the finger's bending, not its carried motion.
      if (b.damping.alpha > 0.0) {
        rigid::World* world = world_.get();
        const rigid::BodyId body{attach_body};
        const std::optional<rigid::KinematicMotion> motion = motions[static_cast<std::size_t>(attach_body)];
        model.set_damping_reference([world, body, motion](double time) {
          fe::RigidVelocity v;
          const rigid::Pose p = world->pose_at(body, time);
          v.centre = p.translation;
          if (motion) {
            v.linear = world->point_velocity_at(body, p.translation, time);
            v.angular = motion->angular_velocity_at(time);
          }
          return v;
        });
      }
    }
  }

  // ---- contacts ----
  for (std::size_t c = 0; c < spec_.contacts.size(); ++c) {
    const ContactSpec& cs = spec_.contacts[c];
    const std::string k = key("contacts", c, "pair");
    int a = fe_index(cs.pair[0]);
    std::string other = cs.pair[1];
    if (a < 0) {
      a = fe_index(cs.pair[1]);
      other = cs.pair[0];
    }
    coupling::ContactPairDefinition d;
    d.name = cs.pair[0] + "-" + cs.pair[1];
    d.a = coupling::BodyRef::fe(a);
    if (a < 0) {
      // Rigid-rigid: the dynamic body is the sampled slave (the first one if both are).
      const int r0 = rigid_index(cs.pair[0]), r1 = rigid_index(cs.pair[1]);
      if (r0 < 0 || r1 < 0) throw SceneRuntimeError(k, "no body \"" + cs.pair[r0 < 0 ? 0 : 1] + "\"");
      const bool first = spec_.rigid_bodies[static_cast<std::size_t>(r0)].type == RigidBodyType::Dynamic;
      const RigidBodySpec& slave = spec_.rigid_bodies[static_cast<std::size_t>(first ? r0 : r1)];
      d.a = coupling::BodyRef::rigid(first ? r0 : r1);
      d.b = coupling::BodyRef::rigid(first ? r1 : r0);
      d.rigid_rigid = {cs.sample_spacing_m, cs.rigid_stiffness_N_m3, cs.thickness_m,
                       {slave.sampled_half_axis, slave.sampled_half_positive}};
    } else if (const int fb = fe_index(other); fb >= 0) {
      d.b = coupling::BodyRef::fe(fb);
    } else if (const int rb = rigid_index(other); rb >= 0) {
      d.b = coupling::BodyRef::rigid(rb);
    } else {
      throw SceneRuntimeError(k, "no body \"" + other + "\"");
    }
    d.parameters.penalty_scale = cs.penalty_scale;
    d.parameters.damping_ratio = cs.damping_ratio;
    d.parameters.friction = {cs.mu_static, cs.mu_dynamic, cs.decay};
    try {
      sim_->add_contact(d);
    } catch (const coupling::ContactError& e) {
      throw SceneRuntimeError(key("contacts", c), e.what());
    }
  }

  // ---- probes ----
  for (std::size_t p = 0; p < spec_.probes.size(); ++p) {
    const ProbeSpec& ps = spec_.probes[p];
    const std::string k = key("probes", p);
    Probe probe;
    probe.kind = ps.kind;
    switch (ps.kind) {
      case ProbeKind::Point:
      case ProbeKind::FingerTip: {
        probe.fe_body = fe_index(ps.body);
        if (probe.fe_body < 0) throw SceneRuntimeError(k + ".body", "no FE body \"" + ps.body + "\"");
        const fe::Mesh& mesh = models_[static_cast<std::size_t>(probe.fe_body)]->mesh();
        const auto& local = local_[static_cast<std::size_t>(probe.fe_body)];
        if (ps.nearest_to_m) {
          const Vector3d q = vec(*ps.nearest_to_m);
          fe::Index best = 0;
          double best_d = std::numeric_limits<double>::infinity();
          for (fe::Index i = 0; i < mesh.num_nodes(); ++i) {
            const double d = (Vector3d(local[0][i], local[1][i], local[2][i]) - q).squaredNorm();
            if (d < best_d) {
              best_d = d;
              best = i;
            }
          }
          probe.nodes = {best};
        } else if (const auto node_set = ps.effective_node_set()) {
          probe.nodes = select_nodes(mesh, local, *node_set, k + ".node_set");
        } else {
          throw SceneRuntimeError(k, "needs node_set or nearest_to_m");
        }
        probe.columns = {{"ux", "m"}, {"uy", "m"}, {"uz", "m"}};
        break;
      }
      case ProbeKind::BodyCenter:
        probe.fe_body = fe_index(ps.body);
        if (probe.fe_body < 0) probe.rigid_body = rigid_index(ps.body);
        if (probe.fe_body < 0 && probe.rigid_body < 0)
          throw SceneRuntimeError(k + ".body", "no body \"" + ps.body + "\"");
        probe.columns = {{"x", "m"}, {"y", "m"}, {"z", "m"}};
        break;
      case ProbeKind::ContactForce:
        for (std::size_t c = 0; c < spec_.contacts.size(); ++c) {
          const auto& q = spec_.contacts[c].pair;
          if ((q[0] == ps.pair[0] && q[1] == ps.pair[1]) || (q[0] == ps.pair[1] && q[1] == ps.pair[0]))
            probe.pair = static_cast<int>(c);
        }
        if (probe.pair < 0)
          throw SceneRuntimeError(k + ".pair", "no contacts entry for [" + ps.pair[0] + ", " + ps.pair[1] + "]");
        probe.columns = {{"normal", "N"},  {"tangential", "N"}, {"sticking", "-"},
                         {"slipping", "-"}, {"max_penetration", "m"}};
        break;
      case ProbeKind::MaxStress:
        probe.fe_body = fe_index(ps.body);
        if (probe.fe_body < 0) throw SceneRuntimeError(k + ".body", "no FE body \"" + ps.body + "\"");
        probe.columns = {{"von_mises", "Pa"}};
        break;
      case ProbeKind::Energies:
        probe.columns = {{"kinetic", "J"}, {"internal", "J"},      {"hourglass", "J"},
                         {"damping", "J"}, {"external_work", "J"}, {"balance_error", "J"}};
        break;
    }
    probes_.push_back(std::move(probe));
  }

  try {
    sim_->initialize();
  } catch (const fe::Error& e) {
    throw SceneRuntimeError("fe_bodies", e.what());
  } catch (const coupling::ContactError& e) {
    throw SceneRuntimeError("contacts", e.what());
  }
  stats_.contact_impulse_Ns.assign(spec_.contacts.size(), 0.0);
  stats_.peak_normal_force_N.assign(spec_.contacts.size(), 0.0);
  stats_.in_contact_at_end.assign(spec_.contacts.size(), 0);
  stats_.peak_von_mises_Pa.assign(models_.size(), 0.0);
  stats_.body_peak_internal_J.assign(models_.size(), 0.0);
  stats_.body_peak_hourglass_J.assign(models_.size(), 0.0);
  if (spec_.analysis.lift) {
    const std::string& name = spec_.analysis.lift->body;
    lift_fe_ = fe_index(name);
    lift_rigid_ = lift_fe_ < 0 ? rigid_index(name) : -1;
    if (lift_fe_ < 0 && lift_rigid_ < 0) throw SceneRuntimeError("analysis.lift.body", "no body \"" + name + "\"");
    stats_.has_lift = true;
  }
  for (const std::string& name : spec_.analysis.release_contacts)
    for (std::size_t c = 0; c < spec_.contacts.size(); ++c)
      if (spec_.contacts[c].name == name) release_pairs_.push_back(static_cast<int>(c));
}

SceneRuntime::~SceneRuntime() = default;

void SceneRuntime::attach_history(TimeHistoryWriter& writer) {
  history_ = &writer;
  probe_series_.clear();
  for (std::size_t p = 0; p < probes_.size(); ++p)
    probe_series_.push_back(writer.add_series(spec_.probes[p].name, probes_[p].columns, "probes"));
  energy_series_ = writer.add_series("energies",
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

Vector3d SceneRuntime::body_center(int fe_body, int rigid_body) const {
  if (rigid_body >= 0) return world_->pose(rigid::BodyId{rigid_body}).translation;
  const fe::Model& m = *models_[static_cast<std::size_t>(fe_body)];
  const auto& x = m.positions();
  const auto& mass = m.nodal_mass();
  double c[3] = {0, 0, 0}, total = 0.0;
  for (fe::Index i = 0; i < m.num_nodes(); ++i) {
    total += mass[i];
    for (int k = 0; k < 3; ++k) c[k] += mass[i] * x[k][i];
  }
  return {c[0] / total, c[1] / total, c[2] / total};
}

// analysis: the lift of the lifted body and the release time, every step.
void SceneRuntime::update_analysis() {
  const double t = sim_->time();
  const auto& outputs = sim_->pair_outputs();
  for (int c : release_pairs_)
    if (outputs[static_cast<std::size_t>(c)].normal_force > 0.0) stats_.release_time_s = t;
  if (!stats_.has_lift) return;
  const LiftAnalysisSpec& spec = *spec_.analysis.lift;
  const double height = body_center(lift_fe_, lift_rigid_)[spec.axis];
  if (!lift_rested_) {
    if (t < spec.rest_time_s * (1.0 - 1e-12)) return;
    lift_rested_ = true;
    stats_.lift_rest_m = height;
  }
  const double rise = height - stats_.lift_rest_m;
  stats_.lift_max_m = std::max(stats_.lift_max_m, rise);
  if (rise > spec.threshold_m) {
    if (lift_above_since_ < 0.0) lift_above_since_ = t;
    if (t - lift_above_since_ > stats_.lift_duration_s) {
      stats_.lift_duration_s = t - lift_above_since_;
      stats_.lift_start_s = lift_above_since_;
      stats_.lift_end_s = t;
    }
  } else {
    lift_above_since_ = -1.0;
  }
}

std::vector<double> SceneRuntime::probe_values(std::size_t index) const {
  const Probe& p = probes_.at(index);
  const coupling::CoSimEnergy& E = sim_->energies();
  switch (p.kind) {
    case ProbeKind::Point:
    case ProbeKind::FingerTip: {
      const fe::Model& m = *models_[static_cast<std::size_t>(p.fe_body)];
      Vector3d u = Vector3d::Zero();
      for (fe::Index i : p.nodes) u += m.displacement(i);
      u /= static_cast<double>(p.nodes.size());
      return {u.x(), u.y(), u.z()};
    }
    case ProbeKind::BodyCenter: {
      const Vector3d c = body_center(p.fe_body, p.rigid_body);
      return {c.x(), c.y(), c.z()};
    }
    case ProbeKind::ContactForce: {
      const coupling::ContactPairOutput& o = sim_->pair_outputs().at(static_cast<std::size_t>(p.pair));
      return {o.normal_force, o.tangential_force, static_cast<double>(o.sticking), static_cast<double>(o.slipping),
              o.max_penetration};
    }
    case ProbeKind::MaxStress: return {models_[static_cast<std::size_t>(p.fe_body)]->max_von_mises()};
    case ProbeKind::Energies:
      return {E.fe_kinetic + E.rigid_mechanical,
              E.fe_internal + E.contact.stored(),
              E.fe_hourglass,
              E.fe_damping + E.contact.friction_work + E.contact.damping_work,
              E.external_work(),
              E.balance_error()};
  }
  return {};
}

void SceneRuntime::sample() {
  ++samples_;
  for (std::size_t b = 0; b < models_.size(); ++b)
    stats_.peak_von_mises_Pa[b] = std::max(stats_.peak_von_mises_Pa[b], models_[b]->max_von_mises());
  if (!history_) return;
  for (std::size_t p = 0; p < probes_.size(); ++p) history_->set(probe_series_[p], probe_values(p));
  const coupling::CoSimEnergy& E = sim_->energies();
  const double row[] = {E.fe_kinetic,
                        E.fe_internal,
                        E.fe_hourglass,
                        E.fe_damping,
                        E.fe_external_work,
                        E.rigid_mechanical,
                        E.rigid_external_work,
                        E.drive_work,
                        E.contact.penalty,
                        E.contact.stick,
                        E.contact.friction_work,
                        E.contact.damping_work,
                        E.balance_error()};
  history_->set(energy_series_, row);
  history_->append(sim_->time());
}

void SceneRuntime::update_statistics() {
  const coupling::CoSimulation& s = *sim_;
  const coupling::CoSimEnergy& E = s.energies();
  const double dt = s.last_time_step();
  if (stats_.steps == 0) {
    stats_.initial_dt_s = stats_.min_dt_s = stats_.max_dt_s = dt;
  } else {
    stats_.min_dt_s = std::min(stats_.min_dt_s, dt);
    stats_.max_dt_s = std::max(stats_.max_dt_s, dt);
  }
  stats_.steps = s.step_count();
  stats_.max_abs_balance_error_J = std::max(stats_.max_abs_balance_error_J, std::abs(E.balance_error()));
  stats_.peak_energy_J = E.peak;
  stats_.peak_internal_J = std::max(stats_.peak_internal_J, E.fe_internal);
  stats_.peak_hourglass_J = std::max(stats_.peak_hourglass_J, E.fe_hourglass);
  for (std::size_t b = 0; b < models_.size(); ++b) {
    const fe::EnergyReport& e = models_[b]->energies();
    stats_.body_peak_internal_J[b] = std::max(stats_.body_peak_internal_J[b], e.internal);
    stats_.body_peak_hourglass_J[b] = std::max(stats_.body_peak_hourglass_J[b], e.hourglass);
  }
  const auto& outputs = s.pair_outputs();
  for (std::size_t c = 0; c < outputs.size() && c < stats_.contact_impulse_Ns.size(); ++c) {
    // The forces of step n act over that step's dt (they were applied before it).
    stats_.contact_impulse_Ns[c] += outputs[c].normal_force * dt;
    stats_.peak_normal_force_N[c] = std::max(stats_.peak_normal_force_N[c], outputs[c].normal_force);
    stats_.max_penetration_m = std::max(stats_.max_penetration_m, outputs[c].max_penetration);
    stats_.in_contact_at_end[c] = outputs[c].normal_force > 0.0;
  }
  update_analysis();
}

// Applied loads at t_n, the time of the force evaluation of the coming step (central
// difference uses f_n to advance v_{n-1/2} to v_{n+1/2}).
void SceneRuntime::apply_loads(double time) {
  if (loads_.empty()) return;
  for (const AppliedLoad& load : loads_) {
    auto& f = models_[static_cast<std::size_t>(load.body)]->applied_forces();
    for (fe::Index i : load.nodes)
      for (int c = 0; c < 3; ++c) f[c][i] = 0.0;
  }
  for (const AppliedLoad& load : loads_) {
    auto& f = models_[static_cast<std::size_t>(load.body)]->applied_forces();
    const Vec3d total = load.spec.force_at(time);
    const double share = 1.0 / static_cast<double>(load.nodes.size());
    for (fe::Index i : load.nodes)
      for (int c = 0; c < 3; ++c) f[c][i] += total[static_cast<std::size_t>(c)] * share;
  }
}

void SceneRuntime::run(const std::function<void(const SceneRuntime&)>& after_step) {
  const double end = spec_.simulation.end_time_s;
  const double every = spec_.output.every_s;
  // Samples at k * every (k = 0, 1, ...), taken at the first step end at or after it.
  double next_sample = 0.0;
  double last_sample = -1.0;
  auto maybe_sample = [&](bool force) {
    const double t = sim_->time();
    if (force || t >= next_sample * (1.0 - 1e-9) - 1e-15) {
      sample();
      last_sample = t;
      while (next_sample <= t * (1.0 + 1e-9) + 1e-15) next_sample += every;
    }
  };
  maybe_sample(true);
  if (after_step) after_step(*this);
  while (sim_->time() < end * (1.0 - 1e-12)) {
    apply_loads(sim_->time());
    sim_->step(std::min(sim_->next_time_step(), end - sim_->time()));
    update_statistics();
    maybe_sample(false);
    if (after_step) after_step(*this);
  }
  if (last_sample < sim_->time()) maybe_sample(true);
}

}  // namespace cosim::app
