#include "fe/model.hpp"

#include <omp.h>
#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

#include "fe/error.hpp"
#include "fe/frequency_range_damping.hpp"
#include "fe/geometry.hpp"
#include "fe/mesh_quality.hpp"
#include "state/state_archive.hpp"

namespace cosim::fe {

const char* to_string(TetFormulation formulation) {
  return formulation == TetFormulation::ConstantStrain ? "constant-strain" : "nodal-pressure";
}

TetFormulation parse_tet_formulation(const std::string& name) {
  if (name == "constant-strain") return TetFormulation::ConstantStrain;
  if (name == "nodal-pressure") return TetFormulation::NodalPressure;
  throw InvalidParameter("tet_formulation",
                         "unknown formulation '" + name + "' (expected constant-strain or nodal-pressure)");
}

namespace {

// Messages are built only on failure: the reason is a callable or a literal, so hot
// paths (step, force evaluation) never allocate for a check that passes.
template <typename Reason>
void require(bool ok, const char* parameter, const Reason& reason) {
  if (ok) return;
  if constexpr (std::is_invocable_v<Reason>)
    throw InvalidParameter(parameter, reason());
  else
    throw InvalidParameter(parameter, std::string(reason));
}
void require(bool ok, const std::string& parameter, const std::string& reason) {
  if (!ok) throw InvalidParameter(parameter, reason);
}

}  // namespace

Model::Model(Mesh mesh, std::vector<BlockSettings> blocks, ModelOptions options)
    : mesh_(std::move(mesh)), blocks_(std::move(blocks)), options_(options) {
  mesh_.validate();
  require(!mesh_.blocks.empty() && mesh_.num_elements() > 0, "mesh", "has no elements");
  if (blocks_.size() == 1 && mesh_.blocks.size() > 1) blocks_.resize(mesh_.blocks.size(), blocks_[0]);
  require(blocks_.size() == mesh_.blocks.size(), "blocks",
          "got " + std::to_string(blocks_.size()) + " block settings for " + std::to_string(mesh_.blocks.size()) +
              " mesh blocks");
  require(options_.time_step_scale > 0.0 && options_.time_step_scale <= 1.0, "time_step_scale",
          "must be in (0, 1], got " + std::to_string(options_.time_step_scale));
  require(options_.global_step_interval >= 1 && options_.global_step_iterations >= 1, "global_step_interval",
          "the re-estimate interval and iteration count must be >= 1");
  require(options_.bulk_viscosity.linear >= 0.0 && options_.bulk_viscosity.quadratic >= 0.0, "bulk_viscosity",
          "coefficients must be >= 0");
  require(options_.rayleigh.alpha >= 0.0 && std::isfinite(options_.rayleigh.alpha), "damping.alpha",
          "must be >= 0 1/s, got " + std::to_string(options_.rayleigh.alpha));
  require(options_.rayleigh.beta >= 0.0 && std::isfinite(options_.rayleigh.beta), "damping.beta",
          "must be >= 0 s, got " + std::to_string(options_.rayleigh.beta));
  require(options_.mass_scaling_target_step >= 0.0, "mass_scaling.target_dt", "must be >= 0 s");
  require(options_.threads >= 1, "threads", "must be >= 1, got " + std::to_string(options_.threads));
  require(options_.gravity.allFinite(), "gravity", "must be finite");

  const Index n = mesh_.num_nodes();
  for (int c = 0; c < 3; ++c) {
    x_[c].assign(n, 0.0);
    v_[c].assign(n, 0.0);
    f_int_[c].assign(n, 0.0);
    f_applied_[c].assign(n, 0.0);
    f_coupling_[c].assign(n, 0.0);
  }
  x_[0] = mesh_.x;
  x_[1] = mesh_.y;
  x_[2] = mesh_.z;
  mass_.assign(n, 0.0);
  point_mass_.assign(n, 0.0);
  fixed_mask_.assign(n, 0);
  prescribed_index_.assign(n, -1);

  Index first = 0;
  for (std::size_t b = 0; b < mesh_.blocks.size(); ++b) {
    const ElementBlock& mb = mesh_.blocks[b];
    BlockSettings& settings = blocks_[b];
    const std::string prefix = "blocks." + (mb.name.empty() ? std::to_string(b) : mb.name);
    settings.material.validate(prefix + ".material");
    if (options_.frequency_range.enabled()) add_frequency_range_series(settings.material);
    require(settings.hourglass.stiffness >= 0.0 && settings.hourglass.viscous >= 0.0, prefix + ".hourglass",
            "coefficients must be >= 0");
    if (mb.type == ElementType::Tet4 && settings.tet_formulation == TetFormulation::NodalPressure)
      require(settings.material.model != MaterialModel::LinearElastic, prefix + ".tet_formulation",
              "nodal-pressure tets need a hyperelastic material (use constant-strain for linear-elastic)");

    BlockData data;
    data.type = mb.type;
    data.model = settings.material.model;
    data.tet_formulation = settings.tet_formulation;
    data.first_element = first;
    const Index ne = mb.num_elements();
    const int npe = nodes_per_element(mb.type);
    data.constants.resize(ne);
    if (mb.type == ElementType::Hex8)
      data.hex.resize(ne);
    else
      data.tet.resize(ne);
    const MaterialParameters& m = settings.material;
    for (Index e = 0; e < ne; ++e) {
      double X[8][3];
      const Index* nodes = mb.element_nodes(e);
      for (int a = 0; a < npe; ++a) {
        X[a][0] = mesh_.x[nodes[a]];
        X[a][1] = mesh_.y[nodes[a]];
        X[a][2] = mesh_.z[nodes[a]];
      }
      double volume, sum_grad_sq = 0.0;
      if (mb.type == ElementType::Hex8) {
        data.hex[e] = make_hex8_reference(X);
        volume = data.hex[e].volume;
        sum_grad_sq = data.hex[e].sum_grad_sq;
      } else {
        data.tet[e] = make_tet4_reference(X);
        volume = data.tet[e].volume;
      }
      require(volume > 0.0, "mesh", "element " + std::to_string(first + e) + " has non-positive volume");
      SolidElementConstants& k = data.constants[e];
      k.shear_modulus = m.shear_modulus();
      k.lame_lambda = m.lame_lambda();
      k.bulk_modulus = m.bulk_modulus();
      k.mooney_c10 = m.mooney_c10;
      k.mooney_c01 = m.mooney_c01;
      k.density = m.density;
      const double E = m.small_strain_youngs_modulus(), nu = m.small_strain_poisson_ratio();
      k.wave_speed = dilatational_wave_speed(E, m.density, nu);
      k.beta = options_.rayleigh.beta;
      k.bulk = options_.bulk_viscosity;
      const HourglassControl& hg = settings.hourglass;
      k.hourglass_form = hg.form;
      const bool fb = hg.form == HourglassForm::FlanaganBelytschko;
      k.hourglass_stiffness = fb ? hg.stiffness * E * volume * sum_grad_sq / 72.0 : 0.0;
      k.hourglass_youngs = fb ? 0.0 : hg.stiffness * E;
      k.hourglass_plane = fb ? 0.0 : hg.stiffness * E / (1.0 - nu * nu);
      k.hourglass_poisson = nu;
      k.hourglass_two_mu = fb ? 0.0 : hg.stiffness * 2.0 * m.shear_modulus();
      k.hourglass_damping = 0.0;  // set in initialize() once the density is final
    }
    if (!m.prony.empty()) {
      data.viscoelastic_step.set(m.prony, m.shear_modulus(), m.bulk_modulus(), 0.0, false);
      data.viscoelastic_state.assign(static_cast<std::size_t>(ne) * static_cast<std::size_t>(viscoelastic_state_size(
                                                                        data.viscoelastic_step.terms)),
                                     0.0);
    }
    first += ne;
    block_data_.push_back(std::move(data));
  }
  elem_von_mises_.assign(mesh_.num_elements(), 0.0);
  elem_stable_step_.assign(mesh_.num_elements(), 0.0);
}

void Model::add_frequency_range_series(MaterialParameters& m) {
  require(m.model != MaterialModel::LinearElastic, "damping.frequency_range",
          "needs a hyperelastic material (neo-hookean or mooney-rivlin)");
  const FrequencyRangeSeries series =
      frequency_range_series(options_.frequency_range, kMaxPronyTerms - static_cast<int>(m.prony.size()));
  // The band's centre keeps the material's modulus (fe/frequency_range_damping.hpp):
  // every modulus of the law scales, so nu (or C01 / C10) is unchanged.
  const double s = series.modulus_scale;
  m.youngs_modulus *= s;
  m.mooney_c10 *= s;
  m.mooney_c01 *= s;
  m.mooney_kappa *= s;
  m.prony.insert(m.prony.end(), series.terms.begin(), series.terms.end());
  frequency_range_modulus_scale_ = s;
  frequency_range_zeta_error_ = series.largest_zeta_error;
}

void Model::fix_nodes(const std::vector<Index>& nodes, unsigned component_mask) {
  for (Index i : nodes) {
    require(i >= 0 && i < num_nodes(), "fix_nodes", "node " + std::to_string(i) + " out of range");
    fixed_mask_[i] |= static_cast<unsigned char>(component_mask & 7u);
  }
}

void Model::prescribe_motion(const std::vector<Index>& nodes, PoseFunction pose) {
  require(static_cast<bool>(pose), "prescribe_motion", "empty pose function");
  const int index = static_cast<int>(prescribed_.size());
  for (Index i : nodes) {
    require(i >= 0 && i < num_nodes(), "prescribe_motion", "node " + std::to_string(i) + " out of range");
    require(prescribed_index_[i] < 0, "prescribe_motion",
            "node " + std::to_string(i) + " is already driven by another motion");
    prescribed_index_[i] = index;
  }
  prescribed_.push_back({nodes, std::move(pose)});
}

void Model::set_damping_reference(RigidVelocityFunction reference) {
  require(static_cast<bool>(reference), "damping_reference", "empty velocity function");
  damping_reference_ = std::move(reference);
}

void Model::add_point_mass(Index node, double mass) {
  require(node >= 0 && node < num_nodes(), "point_mass", "node " + std::to_string(node) + " out of range");
  require(mass >= 0.0 && std::isfinite(mass), "point_mass", "mass must be >= 0 kg");
  point_mass_[node] += mass;
}

void Model::add_rigid_cluster(const std::vector<Index>& nodes, const ClusterMass& mass) {
  require(!nodes.empty(), "rigid_cluster", "needs at least one node");
  require(mass.mass >= 0.0 && std::isfinite(mass.mass), "rigid_cluster", "mass must be >= 0 kg");
  require(mass.offset.allFinite() && mass.inertia.allFinite(), "rigid_cluster", "offset and inertia must be finite");
  cluster_index_.resize(static_cast<std::size_t>(num_nodes()), -1);
  cluster_slot_.resize(static_cast<std::size_t>(num_nodes()), -1);
  for (std::size_t k = 0; k < nodes.size(); ++k) {
    const Index i = nodes[k];
    require(i >= 0 && i < num_nodes(), "rigid_cluster", "node " + std::to_string(i) + " out of range");
    require(cluster_index_[i] < 0, "rigid_cluster", "node " + std::to_string(i) + " is in two rigid clusters");
    cluster_index_[i] = static_cast<int>(clusters_.size());
    cluster_slot_[i] = static_cast<int>(k);
  }
  clusters_.emplace_back(nodes, mass);
  cluster_targets_.emplace_back(3 * nodes.size(), 0.0);
}

void Model::set_initial_velocity(Index node, const Vec3& velocity) {
  require(node >= 0 && node < num_nodes(), "initial_velocity", "node out of range");
  for (int c = 0; c < 3; ++c) v_[c][node] = velocity[c];
}

void Model::set_position(Index node, const Vec3& position) {
  require(node >= 0 && node < num_nodes(), "set_position", "node " + std::to_string(node) + " out of range");
  require(position.allFinite(), "set_position", "position must be finite");
  for (int c = 0; c < 3; ++c) x_[c][node] = position[c];
}

Vec3 Model::displacement(Index node) const {
  return {x_[0][node] - mesh_.x[node], x_[1][node] - mesh_.y[node], x_[2][node] - mesh_.z[node]};
}

double Model::total_mass() const {
  double m = 0.0;
  for (double mi : mass_) m += mi;
  for (const RigidCluster& c : clusters_) m += c.point_mass().mass;
  return m;
}

double Model::max_von_mises() const {
  double m = 0.0;
  for (double s : elem_von_mises_) m = std::max(m, s);
  return std::sqrt(m);
}

std::vector<double> Model::element_von_mises() const {
  std::vector<double> out(elem_von_mises_.size());
  for (std::size_t e = 0; e < out.size(); ++e) out[e] = std::sqrt(elem_von_mises_[e]);
  return out;
}

void Model::initialize() {
  const double a = options_.time_step_scale;
  const double target = options_.mass_scaling_target_step;
  std::fill(mass_.begin(), mass_.end(), 0.0);
  physical_mass_ = 0.0;
  double added = 0.0;
  for (std::size_t b = 0; b < block_data_.size(); ++b) {
    BlockData& block = block_data_[b];
    const ElementBlock& mb = mesh_.blocks[b];
    const MaterialParameters& m = blocks_[b].material;
    const int npe = nodes_per_element(block.type);
    const Index ne = mb.num_elements();
    for (Index e = 0; e < ne; ++e) {
      SolidElementConstants& k = block.constants[e];
      const Index* nodes = mb.element_nodes(e);
      double X[8][3];
      for (int i = 0; i < npe; ++i) {
        X[i][0] = mesh_.x[nodes[i]];
        X[i][1] = mesh_.y[nodes[i]];
        X[i][2] = mesh_.z[nodes[i]];
      }
      const double volume = block.type == ElementType::Hex8 ? block.hex[e].volume : block.tet[e].volume;
      const double Le =
          block.type == ElementType::Hex8 ? volume / hex8_max_face_area(X) : 3.0 * volume / tet4_max_face_area(X);
      k.density = m.density;
      const double E = m.small_strain_youngs_modulus(), nu = m.small_strain_poisson_ratio();
      k.wave_speed = dilatational_wave_speed(E, m.density, nu);
      physical_mass_ += m.density * volume;
      if (target > 0.0) {
        const double dt_now = detail::damped_solid_step(Le, 0.0, k);
        if (a * dt_now < target) {
          // Needed undamped critical step dt_c such that dt_c (sqrt(1 + xi^2) - xi) =
          // target / a with xi = beta / dt_c: dt_c = sqrt(t^2 + 2 t beta).
          const double t = target / a;
          const double dt_c_needed = std::sqrt(t * t + 2.0 * t * k.beta);
          const double dt_c_now = Le / k.wave_speed;
          const double scale = (dt_c_needed / dt_c_now) * (dt_c_needed / dt_c_now);
          added += (scale - 1.0) * m.density * volume;
          k.density = m.density * scale;
          k.wave_speed = dilatational_wave_speed(E, k.density, nu);
        }
      }
      k.hourglass_damping = blocks_[b].hourglass.viscous * k.density * k.wave_speed * std::cbrt(volume * volume) / 32.0;
      const double nodal = k.density * volume / npe;  // row-sum lumped mass
      for (int i = 0; i < npe; ++i) mass_[nodes[i]] += nodal;
    }
    // The batched kernel, with the constants final (mass scaling, hourglass damping).
    block.hex_batches.clear();
    block.hex_batch_kernel = nullptr;
    if (options_.batched_hex_kernel && block.type == ElementType::Hex8 &&
        hex8_batch_covers(block.model, !block.viscoelastic_state.empty())) {
      block.hex_batch_kernel = hex8_batch_kernel(block.model, blocks_[b].hourglass.form);
      block.hex_batches.resize(static_cast<std::size_t>((ne + kHex8BatchLanes - 1) / kHex8BatchLanes));
      for (std::size_t k = 0; k < block.hex_batches.size(); ++k) {
        const Index first_lane = static_cast<Index>(k) * kHex8BatchLanes;
        const int count = static_cast<int>(std::min<Index>(kHex8BatchLanes, ne - first_lane));
        const Hex8Reference* refs[kHex8BatchLanes];
        const SolidElementConstants* constants[kHex8BatchLanes];
        const Index* nodes[kHex8BatchLanes];
        for (int l = 0; l < count; ++l) {
          refs[l] = &block.hex[first_lane + l];
          constants[l] = &block.constants[first_lane + l];
          nodes[l] = mb.element_nodes(first_lane + l);
        }
        pack_hex8_batch(refs, constants, nodes, count, block.hex_batches[k]);
      }
    }
    if (block.type == ElementType::Tet4 && block.tet_formulation == TetFormulation::NodalPressure) {
      nodal_volume0_.assign(num_nodes(), 0.0);
      nodal_volume_.assign(num_nodes(), 0.0);
      nodal_pressure_.assign(num_nodes(), 0.0);
    }
  }
  added_mass_fraction_ = physical_mass_ > 0.0 ? added / physical_mass_ : 0.0;
  inverse_mass_.resize(mass_.size());
  for (Index i = 0; i < num_nodes(); ++i) {
    mass_[i] += point_mass_[i];
    require(mass_[i] > 0.0, "mesh", "node " + std::to_string(i) + " belongs to no element and has no mass");
    inverse_mass_[i] = 1.0 / mass_[i];
  }
  check_supports();

  // Multi-threaded loops write per-corner forces and gather them per node in
  // element order, so the sum order, and hence the result, equals the serial one.
  if (options_.threads > 1) {
    Index corners = 0;
    for (const auto& mb : mesh_.blocks) corners += static_cast<Index>(mb.connectivity.size());
    corner_force_.assign(static_cast<std::size_t>(corners) * 3, 0.0);
    node_corner_offsets_.assign(num_nodes() + 1, 0);
    for (const auto& mb : mesh_.blocks)
      for (Index node : mb.connectivity) ++node_corner_offsets_[node + 1];
    for (Index i = 0; i < num_nodes(); ++i) node_corner_offsets_[i + 1] += node_corner_offsets_[i];
    node_corners_.assign(corners, 0);
    std::vector<Index> fill(node_corner_offsets_.begin(), node_corner_offsets_.end() - 1);
    Index corner = 0;
    for (const auto& mb : mesh_.blocks)
      for (Index node : mb.connectivity) node_corners_[fill[node]++] = corner++;
  }

  apply_prescribed(0.0);
  time_ = 0.0;
  step_count_ = 0;
  previous_dt_ = 0.0;
  work_external_ = work_damping_ = work_hourglass_ = 0.0;
  initialized_ = true;
  stability_factor_ = 1.0;
  max_frequency_ = 0.0;
  if (options_.global_step_estimate) {
    const std::size_t dofs = static_cast<std::size_t>(num_nodes()) * 3;
    power_u_.assign(dofs, 0.0);
    power_w_.assign(dofs, 0.0);
    power_f_.assign(dofs, 0.0);
    saved_x_ = x_;
    saved_v_ = v_;
    shortest_edge_ = shortest_element_edge(mesh_);
    update_global_estimate(false);
  }
  // A body that starts deformed takes the instantaneous response (Q_i = g_i S0).
  for (BlockData& block : block_data_) std::fill(block.viscoelastic_state.begin(), block.viscoelastic_state.end(), 0.0);
  compute_step_end_forces(0.0);

  // Rigid clusters: their motion fitted to the nodes' initial velocities, which then
  // follow it (a cluster moves rigidly from the start).
  for (RigidCluster& cluster : clusters_) {
    for (const Index i : cluster.nodes())
      require(fixed_mask_[i] == 0 && prescribed_index_[i] < 0, "rigid_cluster",
              "node " + std::to_string(i) + " of a rigid cluster is fixed or prescribed");
    cluster.initialize(x_, mass_, v_);
    put_nodes_on_rigid_motion(cluster);
  }
  reset_energy_report();
  require_usable_step();
}

void Model::put_nodes_on_rigid_motion(const RigidCluster& cluster) {
  for (const Index i : cluster.nodes()) {
    const Vec3 r = Vec3(x_[0][i], x_[1][i], x_[2][i]) - cluster.centre();
    const Vec3 v = cluster.velocity() + cluster.angular_velocity().cross(r);
    for (int c = 0; c < 3; ++c) v_[c][i] = v[c];
  }
}

void Model::reset_energy_report() {
  double kinetic = 0.0;
  for (Index i = 0; i < num_nodes(); ++i)
    for (int c = 0; c < 3; ++c) kinetic += 0.5 * mass_[i] * v_[c][i] * v_[c][i];
  for (const RigidCluster& cluster : clusters_) kinetic += cluster.point_kinetic_energy();
  energies_ = EnergyReport{};
  energies_.kinetic = kinetic;
  energies_.internal = elastic_energy_ + nodal_volumetric_energy_;
  if (!elastic_supports_.empty()) energies_.internal += evaluate_support_forces();
  energies_.hourglass = hourglass_stored_;
  energies_.initial_total = kinetic + energies_.internal + energies_.hourglass;
  energies_.peak = std::max({std::abs(kinetic), std::abs(energies_.internal), std::abs(energies_.hourglass)});
}

void Model::apply_prescribed(double time) {
  for (const Prescribed& p : prescribed_) {
    const RigidPose pose = p.pose(time);
    for (Index i : p.nodes) {
      const Vec3 X(mesh_.x[i], mesh_.y[i], mesh_.z[i]);
      const Vec3 target = pose.rotation * X + pose.translation;
      for (int c = 0; c < 3; ++c) x_[c][i] = target[c];
    }
  }
}

template <int NPE, typename Kernel>
void Model::element_loop(BlockData& block, const Kernel& kernel) {
  const std::size_t b = static_cast<std::size_t>(&block - block_data_.data());
  const ElementBlock& mb = mesh_.blocks[b];
  constexpr int npe = NPE;
  const Index ne = mb.num_elements();
  Index failed = std::numeric_limits<Index>::max();
  double failed_jacobian = 0.0;
  double min_step = std::numeric_limits<double>::infinity();

  auto evaluate = [&](Index e, SolidElementResult& r) {
    const Index* nodes = mb.element_nodes(e);
    alignas(32) double x[3][NPE], v[3][NPE];  // component-major gather from SoA
    for (int c = 0; c < 3; ++c)
      for (int a = 0; a < npe; ++a) {
        x[c][a] = x_[c][nodes[a]];
        v[c][a] = v_[c][nodes[a]];
      }
    return kernel(e, x, v, r);
  };

  if (options_.threads == 1 || serial_loops_) {
    for (Index e = 0; e < ne; ++e) {
      SolidElementResult r;
      if (!evaluate(e, r)) {
        failed = std::min(failed, e);
        failed_jacobian = r.jacobian;
        break;
      }
      const Index* nodes = mb.element_nodes(e);
      for (int a = 0; a < npe; ++a)
        for (int c = 0; c < 3; ++c) f_int_[c][nodes[a]] += r.force[c][a];
      elastic_energy_ += r.elastic_energy;
      hourglass_stored_ += r.hourglass_energy;
      viscous_power_ += r.viscous_power;
      hourglass_power_ += r.hourglass_power;
      elem_von_mises_[block.first_element + e] = r.von_mises_squared;
      elem_stable_step_[block.first_element + e] = r.stable_step;
      min_step = std::min(min_step, r.stable_step);
    }
  } else {
    // Corner offset of this block's first element.
    const std::size_t corner0 = first_corner_of_block(b);
    std::vector<double>& scalars = element_scalars_;
    scalars.resize(static_cast<std::size_t>(ne) * 4);
#pragma omp parallel for schedule(static) num_threads(options_.threads) reduction(min : min_step, failed)
    for (Index e = 0; e < ne; ++e) {
      SolidElementResult r;
      if (!evaluate(e, r)) {
        failed = std::min(failed, e);
        continue;
      }
      double* out = corner_force_.data() + (corner0 + static_cast<std::size_t>(e) * npe) * 3;
      for (int a = 0; a < npe; ++a)
        for (int c = 0; c < 3; ++c) out[a * 3 + c] = r.force[c][a];
      double* s = scalars.data() + static_cast<std::size_t>(e) * 4;
      s[0] = r.elastic_energy;
      s[1] = r.hourglass_energy;
      s[2] = r.viscous_power;
      s[3] = r.hourglass_power;
      elem_von_mises_[block.first_element + e] = r.von_mises_squared;
      elem_stable_step_[block.first_element + e] = r.stable_step;
      min_step = std::min(min_step, r.stable_step);
    }
    if (failed == std::numeric_limits<Index>::max()) {
      add_element_scalars(ne);
    } else {
      SolidElementResult r;
      evaluate(failed, r);
      failed_jacobian = r.jacobian;
    }
  }
  if (failed != std::numeric_limits<Index>::max())
    throw InvertedElementError(block.first_element + failed, step_count_, time_, failed_jacobian, options_.name);
  element_min_step_ = std::min(element_min_step_, min_step);
}

void Model::add_element_scalars(Index ne) {
  for (Index e = 0; e < ne; ++e) {  // serial, element order: same sums as threads == 1
    const double* s = element_scalars_.data() + static_cast<std::size_t>(e) * 4;
    elastic_energy_ += s[0];
    hourglass_stored_ += s[1];
    viscous_power_ += s[2];
    hourglass_power_ += s[3];
  }
}

std::size_t Model::first_corner_of_block(std::size_t b) const {
  std::size_t corner = 0;
  for (std::size_t i = 0; i < b; ++i) corner += mesh_.blocks[i].connectivity.size();
  return corner;
}

void Model::compute_internal_forces() {
  require(initialized_, "model", "initialize() must be called before computing forces");
  for (int c = 0; c < 3; ++c) std::fill(f_int_[c].begin(), f_int_[c].end(), 0.0);
  elastic_energy_ = hourglass_stored_ = viscous_power_ = hourglass_power_ = 0.0;
  nodal_volumetric_energy_ = 0.0;
  element_min_step_ = std::numeric_limits<double>::infinity();

  for (std::size_t b = 0; b < block_data_.size(); ++b) {
    BlockData& block = block_data_[b];
    const ElementBlock& mb = mesh_.blocks[b];
    const MaterialParameters& material = blocks_[b].material;
    if (!material.prony.empty())
      block.viscoelastic_step.set(material.prony, material.shear_modulus(), material.bulk_modulus(), viscoelastic_dt_,
                                  viscoelastic_commit_);
    if (block.hex_batch_kernel != nullptr) {
      batched_hex_loop(block);
    } else if (block.type == ElementType::Hex8) {
      if (block.model == MaterialModel::NeoHookean)
        element_loop<8>(block, [&](Index e, const double(*x)[8], const double(*v)[8], SolidElementResult& r) {
          const ViscoelasticPoint p = block.viscoelastic_point(e);
          return hex8_internal_force<MaterialModel::NeoHookean>(block.hex[e], x, v, block.constants[e], r,
                                                                p.step ? &p : nullptr);
        });
      else if (block.model == MaterialModel::MooneyRivlin)
        element_loop<8>(block, [&](Index e, const double(*x)[8], const double(*v)[8], SolidElementResult& r) {
          const ViscoelasticPoint p = block.viscoelastic_point(e);
          return hex8_internal_force<MaterialModel::MooneyRivlin>(block.hex[e], x, v, block.constants[e], r,
                                                                  p.step ? &p : nullptr);
        });
      else
        element_loop<8>(block, [&](Index e, const double(*x)[8], const double(*v)[8], SolidElementResult& r) {
          return hex8_internal_force<MaterialModel::LinearElastic>(block.hex[e], x, v, block.constants[e], r);
        });
    } else if (block.tet_formulation == TetFormulation::NodalPressure) {
      // Pass 1: nodal volumes V_n = sum_e V_e / 4 over this block's elements (serial,
      // element order), J_n = V_n / V0_n, p_n = kappa (J_n - 1), U = sum V0_n U(J_n).
      const Index ne = mb.num_elements();
      std::fill(nodal_volume_.begin(), nodal_volume_.end(), 0.0);
      std::fill(nodal_volume0_.begin(), nodal_volume0_.end(), 0.0);
      for (Index e = 0; e < ne; ++e) {
        const Index* nodes = mb.element_nodes(e);
        double x[3][4];
        for (int a = 0; a < 4; ++a)
          for (int c = 0; c < 3; ++c) x[c][a] = x_[c][nodes[a]];
        const double J = tet4_jacobian(block.tet[e], x);
        if (!(J > 0.0)) throw InvertedElementError(block.first_element + e, step_count_, time_, J, options_.name);
        for (int a = 0; a < 4; ++a) {
          nodal_volume_[nodes[a]] += 0.25 * J * block.tet[e].volume;
          nodal_volume0_[nodes[a]] += 0.25 * block.tet[e].volume;
        }
      }
      const double kappa = block.constants[0].bulk_modulus;  // one material per block
      for (Index i = 0; i < num_nodes(); ++i) {
        if (nodal_volume0_[i] <= 0.0) continue;
        const double J = nodal_volume_[i] / nodal_volume0_[i];
        nodal_pressure_[i] = neo_hookean_pressure(J, kappa);
        nodal_volumetric_energy_ += nodal_volume0_[i] * neo_hookean_volumetric_energy(J, kappa);
      }
      auto nodal_pressure_loop = [&]<MaterialModel Model>() {
        element_loop<4>(block, [&](Index e, const double(*x)[4], const double(*v)[4], SolidElementResult& r) {
          const Index* nodes = mb.element_nodes(e);
          const double p = 0.25 * (nodal_pressure_[nodes[0]] + nodal_pressure_[nodes[1]] + nodal_pressure_[nodes[2]] +
                                   nodal_pressure_[nodes[3]]);
          const ViscoelasticPoint point = block.viscoelastic_point(e);
          return tet4_nodal_pressure_force<Model>(block.tet[e], x, v, p, block.constants[e], r,
                                                  point.step ? &point : nullptr);
        });
      };
      if (block.model == MaterialModel::MooneyRivlin)
        nodal_pressure_loop.template operator()<MaterialModel::MooneyRivlin>();
      else
        nodal_pressure_loop.template operator()<MaterialModel::NeoHookean>();
    } else {
      if (block.model == MaterialModel::NeoHookean)
        element_loop<4>(block, [&](Index e, const double(*x)[4], const double(*v)[4], SolidElementResult& r) {
          const ViscoelasticPoint p = block.viscoelastic_point(e);
          return tet4_internal_force<MaterialModel::NeoHookean>(block.tet[e], x, v, block.constants[e], r,
                                                                p.step ? &p : nullptr);
        });
      else if (block.model == MaterialModel::MooneyRivlin)
        element_loop<4>(block, [&](Index e, const double(*x)[4], const double(*v)[4], SolidElementResult& r) {
          const ViscoelasticPoint p = block.viscoelastic_point(e);
          return tet4_internal_force<MaterialModel::MooneyRivlin>(block.tet[e], x, v, block.constants[e], r,
                                                                  p.step ? &p : nullptr);
        });
      else
        element_loop<4>(block, [&](Index e, const double(*x)[4], const double(*v)[4], SolidElementResult& r) {
          return tet4_internal_force<MaterialModel::LinearElastic>(block.tet[e], x, v, block.constants[e], r);
        });
    }
  }
  if (options_.threads > 1 && !serial_loops_) {
    const Index n = num_nodes();
#pragma omp parallel for schedule(static) num_threads(options_.threads)
    for (Index i = 0; i < n; ++i) {
      double f[3] = {0, 0, 0};
      for (Index k = node_corner_offsets_[i]; k < node_corner_offsets_[i + 1]; ++k)
        for (int c = 0; c < 3; ++c) f[c] += corner_force_[static_cast<std::size_t>(node_corners_[k]) * 3 + c];
      for (int c = 0; c < 3; ++c) f_int_[c][i] = f[c];
    }
  }
  // The kernels' steps carry each element's own beta reduction, dt_e = dt_c,e
  // (sqrt(1 + xi_e^2) - xi_e), xi_e = beta / dt_c,e; undo it for the minimum
  // (dt_c = sqrt(dt_e^2 + 2 beta dt_e)), scale by the global estimate's factor and
  // apply the reduction to the result (Belytschko, Liu & Moran 2000, eq. 6.2.29):
  // the binding frequency is then the damped one whichever estimate binds.
  const double beta = options_.rayleigh.beta;
  const double d = element_min_step_;
  double dt_c = beta > 0.0 ? std::sqrt(d * d + 2.0 * beta * d) : d;
  dt_c *= stability_factor_;
  double dt = dt_c;
  if (beta > 0.0) {
    const double xi = beta / dt_c;
    dt = dt_c * (std::sqrt(1.0 + xi * xi) - xi);
  }
  stable_step_ = options_.time_step_scale * with_support_frequency(dt);
}

void Model::update_global_estimate(bool warm) {
  // Element minimum at rest (Q = 0), undamped, at the current positions.
  for (int c = 0; c < 3; ++c) {
    std::copy(v_[c].begin(), v_[c].end(), saved_v_[c].begin());
    std::fill(v_[c].begin(), v_[c].end(), 0.0);
  }
  const double factor_before = stability_factor_;
  stability_factor_ = 1.0;
  compute_internal_forces();
  const double beta = options_.rayleigh.beta;
  const double d = element_min_step_;
  const double element_minimum = beta > 0.0 ? std::sqrt(d * d + 2.0 * beta * d) : d;
  for (int c = 0; c < 3; ++c) std::copy(saved_v_[c].begin(), saved_v_[c].end(), v_[c].begin());
  const double w = estimate_max_frequency(warm);
  if (w > 0.0) {
    max_frequency_ = w;
    stability_factor_ = std::min(1.0, 2.0 / (1.02 * w) / element_minimum);
  } else {
    stability_factor_ = factor_before;
  }
}

double Model::estimate_max_frequency(bool warm) {
  // Power iteration on M^-1 K, K applied matrix-free as the central difference of
  // the internal force about the current state (with zero velocity, so the viscous
  // terms drop out). Constrained components are excluded. The Rayleigh quotient
  // converges from below, slowly when the top of the spectrum is clustered; from a
  // cold start iterate at least 150 times and until it changes by < 1e-5 over 50
  // iterations (at most 1500); warm-started from the last eigenvector (the mesh has
  // deformed a little since) a fixed global_step_iterations. The caller keeps a 2%
  // margin on the result. Scratch is preallocated: no allocation here.
  const Index n = num_nodes();
  std::array<std::vector<double>, 3>& x0 = saved_x_;
  std::array<std::vector<double>, 3>& v0 = saved_v_;
  for (int c = 0; c < 3; ++c) {
    std::copy(x_[c].begin(), x_[c].end(), x0[c].begin());
    std::copy(v_[c].begin(), v_[c].end(), v0[c].begin());
    std::fill(v_[c].begin(), v_[c].end(), 0.0);
  }
  // The probe displacement is h u / max|u|: its largest nodal component is h, a
  // millionth of the shortest reference edge, whatever the mass normalisation makes of
  // |u| (u^T M u = 1 gives |u| ~ 1/sqrt(M): a 1 um box or rho = 1e-6 has |u| ~ 1e12,
  // and a fixed step of 1e-7 of the body's size inverted its elements).
  const double h = 1e-6 * shortest_edge_;
  auto free_component = [&](Index i, int c) { return prescribed_index_[i] < 0 && !(fixed_mask_[i] >> c & 1u); };

  std::vector<double>& u = power_u_;
  std::vector<double>& w = power_w_;
  std::vector<double>& f_plus = power_f_;
  if (!warm) {
    std::uint64_t state = 0x9E3779B97F4A7C15ull;  // fixed seed: deterministic estimate
    for (Index i = 0; i < n; ++i)
      for (int c = 0; c < 3; ++c) {
        state = state * 6364136223846793005ull + 1442695040888963407ull;
        u[3 * i + c] = free_component(i, c) ? static_cast<double>(state >> 11) / 9007199254740992.0 - 0.5 : 0.0;
      }
  }
  const int max_iterations = warm ? options_.global_step_iterations : 1500;
  // Small bodies: the force evaluations on one thread (ModelOptions::
  // serial_estimate_below_elements); restored on every way out.
  struct SerialScope {
    bool& flag;
    bool before;
    ~SerialScope() { flag = before; }
  } serial_scope{serial_loops_, serial_loops_};
  if (num_elements() < options_.serial_estimate_below_elements) serial_loops_ = true;
  double quotient = 0.0, quotient_before = 0.0;
  for (int it = 0; it < max_iterations; ++it) {
    double norm = 0.0;  // mass-weighted norm: the iteration is on the symmetric M^-1/2 K M^-1/2
    for (Index i = 0; i < n; ++i)
      for (int c = 0; c < 3; ++c) norm += mass_[i] * u[3 * i + c] * u[3 * i + c];
    norm = std::sqrt(norm);
    if (!(norm > 0.0)) break;
    double largest = 0.0;
    for (double& ui : u) {
      ui /= norm;
      largest = std::max(largest, std::abs(ui));
    }
    const double eps = h / largest;  // u scaled by eps moves no node more than h
    for (int sign : {1, -1}) {
      for (Index i = 0; i < n; ++i)
        for (int c = 0; c < 3; ++c) x_[c][i] = x0[c][i] + sign * eps * u[3 * i + c];
      compute_internal_forces();
      for (Index i = 0; i < n; ++i)
        for (int c = 0; c < 3; ++c) {
          if (sign > 0)
            f_plus[3 * i + c] = f_int_[c][i];
          else
            w[3 * i + c] = (f_plus[3 * i + c] - f_int_[c][i]) / (2 * eps);
        }
    }
    quotient = 0.0;  // u^T K u with u^T M u = 1
    for (Index i = 0; i < n; ++i)
      for (int c = 0; c < 3; ++c) {
        if (!free_component(i, c)) w[3 * i + c] = 0.0;
        quotient += u[3 * i + c] * w[3 * i + c];
        w[3 * i + c] /= mass_[i];
      }
    u.swap(w);
    if (!warm && it % 50 == 49) {
      if (it >= 149 && std::abs(quotient - quotient_before) < 1e-5 * std::abs(quotient)) break;
      quotient_before = quotient;
    }
  }
  for (int c = 0; c < 3; ++c) {
    std::copy(x0[c].begin(), x0[c].end(), x_[c].begin());
    std::copy(v0[c].begin(), v0[c].end(), v_[c].begin());
  }
  return quotient > 0.0 ? std::sqrt(quotient) : 0.0;
}

void Model::compute_step_end_forces(double dt) {
  viscoelastic_dt_ = dt;
  viscoelastic_commit_ = true;
  compute_internal_forces();
  // Every other evaluation (the estimate, checks) only reads the state, and until the
  // next step it reads it at the time it was stored (no further relaxation).
  viscoelastic_commit_ = false;
  viscoelastic_dt_ = 0.0;
}

void Model::visit_state(state::StateArchive& a) {
  require(initialized_, "model", "initialize() must be called before its state is saved or restored");
  a.components("x", x_);
  a.components("v", v_);
  a.components("f_applied", f_applied_);
  a.components("f_coupling", f_coupling_);
  a.value("time", time_);
  a.value("step_count", step_count_);
  a.value("previous_dt", previous_dt_);
  a.value("work_external", work_external_);
  a.value("work_damping", work_damping_);
  a.value("work_hourglass", work_hourglass_);
  a.value("energy_time", energies_.time);
  a.value("energy_kinetic", energies_.kinetic);
  a.value("energy_internal", energies_.internal);
  a.value("energy_hourglass", energies_.hourglass);
  a.value("energy_damping", energies_.damping);
  a.value("energy_external_work", energies_.external_work);
  a.value("energy_initial_total", energies_.initial_total);
  a.value("energy_peak", energies_.peak);
  a.value("stability_factor", stability_factor_);
  a.value("max_frequency", max_frequency_);
  a.vector("power_iteration_vector", power_u_);  // the warm start of the next re-estimate
  for (std::size_t k = 0; k < clusters_.size(); ++k) {
    state::StateGroup group(a, "rigid_cluster_" + std::to_string(k));
    clusters_[k].visit_state(a);
  }
  // The Prony series' internal variables (fe/viscoelastic.hpp), per block; their
  // length is fixed by the series, which the checkpoint's structure pins.
  for (std::size_t b = 0; b < block_data_.size(); ++b)
    if (!block_data_[b].viscoelastic_state.empty())
      a.vector("viscoelastic_state_" + std::to_string(b), block_data_[b].viscoelastic_state);
  // The dissipation power of the last step's end: with a Prony series it depends on the
  // step just taken (its trapezoidal form), which the evaluation below cannot see.
  // A release's held reactions drive its fade (fe/model_step.cpp).
  if (!releases_.empty()) {
    a.components("release_node_reaction", release_node_reaction_);
    for (std::size_t r = 0; r < releases_.size(); ++r) {
      a.dense("release_reaction_" + std::to_string(r), releases_[r].reaction);
      a.dense("release_reaction_at_start_" + std::to_string(r), releases_[r].reaction_at_start);
    }
  }
  double viscous_power = viscous_power_;
  a.value("viscous_power", viscous_power);
  if (a.reading()) {
    compute_internal_forces();
    viscous_power_ = viscous_power;
    require_usable_step();
  }
}

void Model::require_usable_step() const {
  if (!(stable_step_ > 0.0 && std::isfinite(stable_step_)))
    throw StableStepError(stable_step_, step_count_, time_, options_.name);
}

void Model::check_finite() const {
  for (Index i = 0; i < num_nodes(); ++i)
    for (int c = 0; c < 3; ++c)
      if (!std::isfinite(v_[c][i]) || !std::isfinite(x_[c][i]))
        throw NonFiniteStateError(i, step_count_, time_ + previous_dt_, "velocity or position", options_.name);
  throw NonFiniteStateError(-1, step_count_, time_, "state", options_.name);
}

void Model::run_until(double end_time) {
  while (time_ < end_time * (1.0 - 1e-12)) {
    const double dt = std::min(stable_step_, end_time - time_);
    step(dt);
  }
}

double estimated_model_bytes(ElementType type, double elements, double nodes) {
  const double npe = nodes_per_element(type);
  // Hex8 blocks may also hold the batched kernel's packed copy (a quarter batch each).
  const double reference = type == ElementType::Hex8
                               ? sizeof(Hex8Reference) + static_cast<double>(sizeof(Hex8Batch)) / kHex8BatchLanes
                               : sizeof(Tet4Reference);
  // Per element: connectivity, reference data, constants, von Mises and stable step,
  // the per-corner force scratch (3 doubles a corner), four scalars, the corner index.
  const double per_element = npe * sizeof(Index) + reference + sizeof(SolidElementConstants) + 2 * sizeof(double) +
                             npe * 3 * sizeof(double) + 4 * sizeof(double) + npe * sizeof(Index);
  // Per node: reference coordinates (3), x, v, f_int, f_applied, f_coupling (15), mass,
  // inverse and point mass (3), nodal-pressure volumes (3), the power iteration's
  // vectors and saved state (9 + 6) as doubles; masks, indices and corner offsets.
  const double per_node =
      (3 + 15 + 3 + 3 + 9 + 6) * sizeof(double) + sizeof(unsigned char) + sizeof(int) + sizeof(Index);
  return elements * per_element + nodes * per_node;
}

}  // namespace cosim::fe
