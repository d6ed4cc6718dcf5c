// Model's central-difference step (fe/model.hpp) and the rig boundary conditions it
// applies: released supports and elastic supports (fe/supports.hpp), and the gravity
// scale of a gravity history.
//
// A release holds its nodes like fixed ones and records each node's reaction
// r = m a + f_int - f (the force the support exerts) while it holds; over the fade it
// applies s(t) r_0, r_0 the last held reaction, to the otherwise free node, the way
// Abaqus's *MODEL CHANGE, REMOVE ramps a removed constraint's forces down (Abaqus
// Analysis User's Guide, sec. 6.8.1). For a linear body the response is then the
// Duhamel integral of the load (1 - s(t)) r_0 on the freed body, and T = 0 is the
// fixed-then-free case exactly.
#include <algorithm>
#include <cmath>
#include <string>

#include "fe/error.hpp"
#include "fe/model.hpp"
#include "fe/nodal_rigid_body.hpp"

namespace cosim::fe {

int Model::release_nodes(const std::vector<Index>& nodes, double start_time, double duration, const std::string& name) {
  if (initialized_) throw InvalidParameter(name, "releases are set up before initialize()");
  if (nodes.empty()) throw InvalidParameter(name + ".node_set", "selects no node");
  if (!(start_time >= 0.0 && std::isfinite(start_time)))
    throw InvalidParameter(name + ".start_s", "must be finite and >= 0 s, got " + std::to_string(start_time));
  if (!(duration >= 0.0 && std::isfinite(duration)))
    throw InvalidParameter(name + ".duration_s", "must be finite and >= 0 s, got " + std::to_string(duration));
  if (release_index_.empty()) release_index_.assign(static_cast<std::size_t>(num_nodes()), -1);
  const int index = static_cast<int>(releases_.size());
  for (Index i : nodes) {
    if (i < 0 || i >= num_nodes()) throw InvalidParameter(name, "node " + std::to_string(i) + " out of range");
    if (release_index_[static_cast<std::size_t>(i)] >= 0 && release_index_[static_cast<std::size_t>(i)] != index)
      throw InvalidParameter(name, "node " + std::to_string(i) + " is already in release " +
                                       std::to_string(release_index_[static_cast<std::size_t>(i)]));
    release_index_[static_cast<std::size_t>(i)] = index;
  }
  releases_.push_back({start_time, duration, name, Vec3::Zero(), Vec3::Zero(), 1.0});
  return index;
}

int Model::add_elastic_support(ElasticSupport support) {
  if (initialized_) throw InvalidParameter("elastic", "supports are set up before initialize()");
  elastic_supports_.push_back(std::move(support));
  support_anchors_.emplace_back();
  return static_cast<int>(elastic_supports_.size()) - 1;
}

void Model::set_elastic_support_anchor(int s, std::function<SupportAnchor(double)> anchor) {
  if (initialized_) throw InvalidParameter("elastic", "supports are set up before initialize()");
  if (s < 0 || s >= static_cast<int>(elastic_supports_.size()))
    throw InvalidParameter("elastic", "no elastic support " + std::to_string(s));
  support_anchors_[static_cast<std::size_t>(s)] = std::move(anchor);
}

SupportResultant Model::elastic_support_resultant(int s) const {
  const std::size_t k = static_cast<std::size_t>(s);
  const SupportAnchor anchor = support_anchors_.at(k) ? support_anchors_[k](time_) : SupportAnchor{};
  return elastic_supports_[k].resultant(mesh_, x_, v_, anchor);
}

void Model::set_gravity_scale(double scale) {
  if (!std::isfinite(scale)) throw InvalidParameter("gravity_history", "the gravity factor must be finite");
  gravity_scale_ = scale;
}

Index Model::num_released_nodes() const {
  return static_cast<Index>(std::count_if(release_index_.begin(), release_index_.end(), [](int r) { return r >= 0; }));
}

void Model::check_supports() {
  // A released node must be free but for its release: a fixed or driven node cannot
  // be let go.
  for (std::size_t i = 0; i < release_index_.size(); ++i) {
    const int r = release_index_[i];
    if (r < 0) continue;
    const std::string& name = releases_[static_cast<std::size_t>(r)].name;
    // (A symmetry plane's single component may stay fixed: it is not released.)
    if (fixed_mask_[i] == 7u)
      throw InvalidParameter(name,
                             "node " + std::to_string(i) + " is also fixed (a node is held or released, not both)");
    if (prescribed_index_[i] >= 0)
      throw InvalidParameter(name, "node " + std::to_string(i) + " is also driven by a prescribed motion");
  }
  if (!releases_.empty())
    for (int c = 0; c < 3; ++c) release_node_reaction_[c].assign(static_cast<std::size_t>(num_nodes()), 0.0);
  support_frequency_ = 0.0;
  if (elastic_supports_.empty()) return;
  for (int c = 0; c < 3; ++c) {
    support_spring_force_[c].assign(static_cast<std::size_t>(num_nodes()), 0.0);
    support_damper_force_[c].assign(static_cast<std::size_t>(num_nodes()), 0.0);
  }
  // Disjoint or overlapping, the supports' stiffnesses add: lambda_max of the sum is
  // at most the sum of the lambda_max (Weyl), so the squares add.
  double squares = 0.0;
  for (const ElasticSupport& s : elastic_supports_) {
    const double w = s.effective_frequency(mass_);
    squares += w * w;
  }
  support_frequency_ = std::sqrt(squares);
}

double Model::evaluate_support_forces() {
  if (elastic_supports_.empty()) return 0.0;
  for (int c = 0; c < 3; ++c) {
    std::fill(support_spring_force_[c].begin(), support_spring_force_[c].end(), 0.0);
    std::fill(support_damper_force_[c].begin(), support_damper_force_[c].end(), 0.0);
  }
  double energy = 0.0;
  for (std::size_t k = 0; k < elastic_supports_.size(); ++k) {
    const ElasticSupport& s = elastic_supports_[k];
    if (support_anchors_[k])  // tied to a moving frame, at t_n
      energy += s.add_forces(mesh_, x_, v_, support_anchors_[k](time_), support_spring_force_, support_damper_force_);
    else
      energy += s.add_forces(mesh_, x_, v_, support_spring_force_, support_damper_force_);
  }
  return energy;
}

double Model::with_support_frequency(double dt_c) const {
  // Mesh and supports in parallel: w^2 <= w_mesh^2 + w_support^2, w_mesh = 2 / dt_c.
  if (!(support_frequency_ > 0.0)) return dt_c;
  const double w_mesh = 2.0 / dt_c;
  return 2.0 / std::sqrt(w_mesh * w_mesh + support_frequency_ * support_frequency_);
}

void Model::step(double dt) {
  if (!initialized_) throw InvalidParameter("model", "initialize() must be called before step()");
  if (!(dt > 0.0 && std::isfinite(dt)))
    throw InvalidParameter("dt", "time step must be > 0 s, got " + std::to_string(dt));
  const double dt_avg = 0.5 * (previous_dt_ + dt);
  const double alpha = options_.rayleigh.alpha;
  const double damp_minus = 1.0 - 0.5 * alpha * dt_avg;
  const double inv_damp_plus = 1.0 / (1.0 + 0.5 * alpha * dt_avg);  // divisions hoisted out of the node loop
  const Index n = num_nodes();
  const double t_next = clock_frozen_ ? time_ : time_ + dt;  // frozen: an equilibrium stage's pseudo-time
  // gravity * 1 is exact: without a gravity history the products are today's.
  const Vec3 gravity = options_.gravity * gravity_scale_;

  std::vector<RigidPose>& poses = pose_scratch_;
  poses.resize(prescribed_.size());
  for (std::size_t k = 0; k < prescribed_.size(); ++k) poses[k] = prescribed_[k].pose(t_next);

  // Elastic supports at x_n, v_{n-1/2} (like the element kernels' viscous terms);
  // releases' hold fractions s(t_n).
  const bool supports = !elastic_supports_.empty();
  const double support_energy = evaluate_support_forces();
  const bool releasing = !releases_.empty();
  for (Release& r : releases_) {
    r.hold = release_hold_fraction(r.start, r.duration, time_);
    r.reaction.setZero();
  }

  // Work of step n uses the mid-velocity (v_{n-1/2} + v_{n+1/2}) / 2 over dt_avg: with
  // it, 1/2 m (v_{n+1/2}^2 - v_{n-1/2}^2) = (f - alpha m v_mid) . v_mid dt_avg holds
  // exactly, so only the elastic energy's quadrature error shows in the balance.
  // Relative damping: the reference velocity at the node, mid-step.
  const bool relative = alpha > 0.0 && static_cast<bool>(damping_reference_);
  const RigidVelocity reference =
      relative ? damping_reference_(clock_frozen_ ? time_ : time_ + 0.5 * dt) : RigidVelocity{};
  double kinetic = 0.0, external = 0.0, alpha_work = 0.0, finite_probe = 0.0;
  // Rigid clusters first: their nodes' next positions from the cluster's motion.
  for (std::size_t k = 0; k < clusters_.size(); ++k) {
    const std::vector<Index>& nodes = clusters_[k].nodes();
    const auto force = [&](std::size_t j, int c) {
      const Index i = nodes[j];
      double f = f_applied_[c][i] + f_coupling_[c][i] + mass_[i] * gravity[c] - f_int_[c][i];
      if (supports) f += support_spring_force_[c][i] + support_damper_force_[c][i];
      return f;
    };
    const RigidCluster::StepEnergy e = clusters_[k].step(force, gravity, alpha, dt_avg, dt, cluster_targets_[k]);
    kinetic += e.point_kinetic;
    external += e.gravity_work;
    alpha_work += e.alpha_work;
  }
  for (Index i = 0; i < n; ++i) {
    const double m = mass_[i], inv_m = inverse_mass_[i];
    const int pi = prescribed_index_[i];
    const int ci = cluster_index_.empty() ? -1 : cluster_index_[i];
    Release* release =
        releasing && release_index_[i] >= 0 ? &releases_[static_cast<std::size_t>(release_index_[i])] : nullptr;
    const double hold = release ? release->hold : 0.0;
    Vec3 target;
    if (pi >= 0) target = poses[pi].rotation * Vec3(mesh_.x[i], mesh_.y[i], mesh_.z[i]) + poses[pi].translation;
    if (ci >= 0) target = Eigen::Map<const Vec3>(cluster_targets_[ci].data() + 3 * cluster_slot_[i]);
    Vec3 v_ref = Vec3::Zero();
    if (relative) v_ref = reference.at(Vec3(x_[0][i], x_[1][i], x_[2][i]));
    for (int c = 0; c < 3; ++c) {
      const double v_old = v_[c][i];
      const double f_ext = f_applied_[c][i] + f_coupling_[c][i] + m * gravity[c];
      // The elastic supports' springs and dashpots: their work is the springs' stored
      // energy (in internal) and the dashpots' dissipation (in damping), not external.
      const double f_spring = supports ? support_spring_force_[c][i] : 0.0;
      const double f_damper = supports ? support_damper_force_[c][i] : 0.0;
      double f_node = f_ext;
      if (supports) f_node += f_spring + f_damper;
      double v_new;
      if (ci >= 0) {
        // A rigid cluster's node: its motion from the cluster (alpha's and the supports'
        // work counted there, with the node's forces).
        v_new = (target[c] - x_[c][i]) / dt;
        external += f_ext * 0.5 * (v_old + v_new) * dt_avg;
        if (supports) alpha_work -= support_damper_force_[c][i] * 0.5 * (v_old + v_new) * dt_avg;
        x_[c][i] = target[c];
      } else if (pi < 0 && !(fixed_mask_[i] >> c & 1u) && hold == 0.0) {
        // m (v_new - v_old) / dt_avg = f - alpha m (v_mid - v_ref)
        v_new = (damp_minus * v_old + dt_avg * ((f_node - f_int_[c][i]) * inv_m + alpha * v_ref[c])) * inv_damp_plus;
        const double v_mid = 0.5 * (v_old + v_new);
        external += f_ext * v_mid * dt_avg;
        alpha_work += alpha * m * (v_mid - v_ref[c]) * v_mid * dt_avg;
        if (supports) alpha_work -= f_damper * v_mid * dt_avg;
        x_[c][i] += dt * v_new;
      } else if (pi < 0 && !(fixed_mask_[i] >> c & 1u) && hold < 1.0) {
        // A support being released: the node is free but for the support's reaction
        // at the release start, faded as s(t) r_0 (fe/supports.hpp).
        const double reaction = hold * release_node_reaction_[c][i];
        f_node += reaction;
        release->reaction[c] += reaction;
        v_new = (damp_minus * v_old + dt_avg * ((f_node - f_int_[c][i]) * inv_m + alpha * v_ref[c])) * inv_damp_plus;
        const double v_mid = 0.5 * (v_old + v_new);
        external += (f_ext + reaction) * v_mid * dt_avg;
        alpha_work += alpha * m * (v_mid - v_ref[c]) * v_mid * dt_avg;
        if (supports) alpha_work -= f_damper * v_mid * dt_avg;
        x_[c][i] += dt * v_new;
      } else {
        // Constraint (fixed, driven or held by a release): v_{n+1/2} from the
        // prescribed position (0 when fixed or held). Its reaction
        // r = m (v_new - v_old) / dt_avg - f + f_int is external work.
        v_new = pi >= 0 ? (target[c] - x_[c][i]) / dt : 0.0;
        const double v_mid = 0.5 * (v_old + v_new);
        if (supports) {
          external += (m * (v_new - v_old) / dt_avg + f_int_[c][i] - f_spring - f_damper) * v_mid * dt_avg;
          alpha_work -= f_damper * v_mid * dt_avg;
        } else {
          external += (m * (v_new - v_old) / dt_avg + f_int_[c][i]) * v_mid * dt_avg;
        }
        if (release && hold == 1.0) {
          const double reaction = m * (v_new - v_old) / dt_avg + f_int_[c][i] - f_node;
          release->reaction[c] += reaction;
          release_node_reaction_[c][i] = reaction;
        }
        if (pi >= 0) x_[c][i] = target[c];
      }
      v_[c][i] = v_new;
      kinetic += 0.5 * m * v_old * v_new;
      finite_probe += v_new;
    }
  }
  if (!std::isfinite(finite_probe)) check_finite();
  for (Release& r : releases_)
    if (r.hold == 1.0) r.reaction_at_start = r.reaction;

  // Report energies at t_n: stored energies at x_n (from the last force evaluation),
  // works accumulated through step n-1 plus half of step n.
  const double damping_n = alpha_work + viscous_power_ * dt_avg;
  const double hourglass_n = hourglass_power_ * dt_avg;
  const double half = step_count_ == 0 ? 0.0 : 0.5;  // KE_0 is exact: no work yet
  EnergyReport& E = energies_;
  E.time = time_;
  E.kinetic = step_count_ == 0 ? E.kinetic : kinetic;
  E.internal = elastic_energy_ + nodal_volumetric_energy_;
  if (supports) E.internal += support_energy;
  E.hourglass = hourglass_stored_ + work_hourglass_ + half * hourglass_n;
  E.damping = work_damping_ + half * damping_n;
  E.external_work = work_external_ + half * external;
  E.peak = std::max({E.peak, std::abs(E.kinetic), std::abs(E.internal), std::abs(E.hourglass), std::abs(E.damping),
                     std::abs(E.external_work)});
  work_external_ += external;
  work_damping_ += damping_n;
  work_hourglass_ += hourglass_n;

  previous_dt_ = dt;
  time_ = t_next;
  ++step_count_;
  for (int c = 0; c < 3; ++c) std::fill(f_coupling_[c].begin(), f_coupling_[c].end(), 0.0);
  // Re-estimate the global factor as the mesh deforms (ModelOptions), then the
  // forces at the actual state (the estimate's evaluations overwrote them).
  // The estimate's evaluations see the state advanced over this step without storing it.
  viscoelastic_dt_ = dt;
  if (options_.global_step_estimate && step_count_ % options_.global_step_interval == 0) update_global_estimate(true);
  compute_step_end_forces(dt);
  require_usable_step();
}

void Model::scale_velocities(double factor) {
  for (int c = 0; c < 3; ++c)
    for (double& v : v_[c]) v *= factor;
  // A cluster's nodes carry its rigid field v_c + w x r, which scales with it.
  for (RigidCluster& cluster : clusters_) cluster.scale_motion(factor);
}

void Model::restart_clock(const std::array<std::vector<double>, 3>& velocities) {
  if (!initialized_) throw InvalidParameter("model", "initialize() must be called before restart_clock()");
  const Index n = num_nodes();
  for (int c = 0; c < 3; ++c) {
    if (static_cast<Index>(velocities[c].size()) != n)
      throw InvalidParameter("restart_clock", "velocities must have one entry per node");
    for (Index i = 0; i < n; ++i)
      v_[c][i] = (fixed_mask_[i] >> c & 1u) || prescribed_index_[i] >= 0 ? 0.0 : velocities[c][i];
  }
  // A cluster's nodes move with its rigid motion: refit it to the new velocities from
  // the relaxed pose, and put its nodes on that field (as initialize() does).
  for (RigidCluster& cluster : clusters_) {
    cluster.restart_motion(x_, mass_, v_);
    put_nodes_on_rigid_motion(cluster);
  }
  time_ = 0.0;
  step_count_ = 0;
  previous_dt_ = 0.0;
  work_external_ = work_damping_ = work_hourglass_ = 0.0;
  clock_frozen_ = false;
  reset_energy_report();  // the report of initialize(), from the relaxed state
}

RigidVelocity mean_rigid_velocity(const Model& model) { return nodal_rigid_body(model).velocity; }

NodalRigidBody nodal_rigid_body(const Model& model) {
  const auto& x = model.positions();
  const auto& v = model.velocities();
  const std::vector<double>& m = model.nodal_mass();
  const Index n = model.num_nodes();
  double total = 0.0;
  Vec3 centre = Vec3::Zero(), momentum = Vec3::Zero();
  for (Index i = 0; i < n; ++i) {
    total += m[i];
    centre += m[i] * Vec3(x[0][i], x[1][i], x[2][i]);
    momentum += m[i] * Vec3(v[0][i], v[1][i], v[2][i]);
  }
  NodalRigidBody out;
  if (!(total > 0.0)) return out;
  out.mass = total;
  centre /= total;
  out.velocity.centre = centre;
  out.velocity.linear = momentum / total;
  // L_cm = sum m r x v, I_cm = sum m (|r|^2 1 - r r^T), r = x - x_cm.
  Vec3 angular_momentum = Vec3::Zero();
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
  for (Index i = 0; i < n; ++i) {
    const Vec3 r = Vec3(x[0][i], x[1][i], x[2][i]) - centre;
    angular_momentum += m[i] * r.cross(Vec3(v[0][i], v[1][i], v[2][i]));
    inertia += m[i] * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
  }
  out.inertia = inertia;
  const double scale = inertia.trace();
  if (!(scale > 0.0) || std::abs(inertia.determinant()) < 1e-12 * scale * scale * scale) return out;
  out.invertible = true;
  out.velocity.angular = inertia.inverse() * angular_momentum;
  return out;
}

}  // namespace cosim::fe
