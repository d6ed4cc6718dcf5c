#pragma once
// An explicit finite-element body: mesh, per-block material and element settings,
// nodal state as structure of arrays, constraints, loads, and the central-difference
// step (Belytschko, Liu & Moran, Nonlinear Finite Elements, 2000, Box 6.1):
//   a_n       = M^-1 (f_ext(t_n) - f_int(x_n, v_{n-1/2}))
//   v_{n+1/2} = v_{n-1/2} + dt_avg a_n            (dt_avg = (dt_{n-1/2} + dt_{n+1/2}) / 2)
//   x_{n+1}   = x_n + dt_{n+1/2} v_{n+1/2}
// Mass-proportional Rayleigh damping alpha M is integrated with the velocity at the
// middle of the velocity update (LS-DYNA *DAMPING_GLOBAL form), which is
// unconditionally stable for the alpha term:
//   v_{n+1/2} = ((1 - alpha dt_avg / 2) v_{n-1/2} + dt_avg a_n) / (1 + alpha dt_avg / 2).
#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products
#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "fe/frequency_range_damping.hpp"
#include "fe/hex8_batch.hpp"
#include "fe/material.hpp"
#include "fe/mesh.hpp"
#include "fe/rigid_cluster.hpp"
#include "fe/solid_elements.hpp"
#include "fe/stable_time_step.hpp"
#include "fe/supports.hpp"

namespace cosim::state {
class StateArchive;
}

namespace cosim::fe {

using Vec3 = Eigen::Vector3d;

enum class TetFormulation {
  ConstantStrain,  // plain linear tet: locks in bending/incompressibility at nu -> 0.5
  NodalPressure,   // Bonet & Burton average nodal pressure (Neo-Hookean only)
};
const char* to_string(TetFormulation formulation);
TetFormulation parse_tet_formulation(const std::string& name);  // "constant-strain" | "nodal-pressure"

// Hourglass control of the one-point hexahedron (fe/solid_elements.hpp).
//  form = AssumedStrain (default): the stabilisation energy is the strain energy of
//    the hourglass modes' assumed strain field (Belytschko & Bindeman 1993, CMAME
//    105:225), with the block's E and nu; `stiffness` scales it, and 1 is the value
//    that is exact in pure bending of rectangular elements (one element through the
//    thickness bends like Euler-Bernoulli: no calibration needed).
//  form = FlanaganBelytschko: per mode and direction k = stiffness E V0 sum_a|b_a|^2 / 72
//    (the former 1 / (1 + nu^2) factor, which assumed the anticlastic mode is carried,
//    is retired: with stiffness = 1 the FB hourglass springs are 1 + nu^2 stiffer than
//    before, 1.24 times for rubber).
//  Both: damping d = viscous * rho c V0^(2/3) / 32 (c dilatational) per mode and
//  direction (viscous = 1 about LS-DYNA's QH = 1: rho c V^(2/3) / 4 with FB's
//  normalised vectors; ours have |Gamma|^2 = 8).
// The reported hourglass energy (EnergyReport::hourglass) is, for either form, the
// stored stabilisation energy plus the viscous form's work: the < 10% of internal
// energy criterion applies to it in both cases.
struct HourglassControl {
  double stiffness = 1.0;                             // stiffness form coefficient (-), >= 0
  double viscous = 0.0;                               // viscous form coefficient (-), >= 0
  HourglassForm form = HourglassForm::AssumedStrain;  // last: {stiffness, viscous} still initialises
};

// Settings of one element block (indexed like Mesh::blocks).
struct BlockSettings {
  MaterialParameters material;
  TetFormulation tet_formulation = TetFormulation::NodalPressure;
  HourglassControl hourglass;
};

// Rayleigh damping C = alpha M + beta K (paper eq. 5); SDOF damping ratio
// zeta = (alpha / w + beta w) / 2 (paper eq. 6b).
struct RayleighDamping {
  double alpha = 0.0;  // mass-proportional (1/s)
  double beta = 0.0;   // stiffness-proportional (s)
};

struct ModelOptions {
  double time_step_scale = 0.9;  // a in dt = a min dt_i (paper eq. 4)
  BulkViscosity bulk_viscosity;
  RayleighDamping rayleigh;
  // A nearly constant damping ratio over a band, added to every block's material as a
  // relaxation series (fe/frequency_range_damping.hpp); zeta = 0: off.
  FrequencyRangeDamping frequency_range;
  // Mass scaling: when > 0, elements whose scaled stable step a dt_e is below this
  // target get their density raised so that a dt_e = target (at the reference state).
  double mass_scaling_target_step = 0.0;  // (s)
  Vec3 gravity = Vec3::Zero();            // (m/s^2)
  // Table 1's element estimate Le / c is not a bound for the one-point hex near
  // incompressibility: at nu = 0.49 the assembled mesh's highest frequency exceeds
  // 2 / dt_Table1 by up to ~20% on thin sections (boundary-localised breathing
  // modes), so a = 0.9 alone is unstable there. With `global_step_estimate` on, the
  // highest frequency w_max of M^-1 K is found by power iteration (the global
  // estimator of Abaqus/Explicit) at t = 0, and again every
  // `global_step_interval` steps, warm-started from the last eigenvector for
  // `global_step_iterations` iterations (deterministic: fixed seed and counts), so
  // that the estimate follows the deforming mesh. Each estimate sets
  //   stability_factor = min(1, (2 / (1.02 w_max)) / min_e dt_c,e)
  // with dt_c,e the elements' undamped Table 1 steps at rest; every step then takes
  //   dt_c = stability_factor min_e dt_c,e              (current geometry, with Q)
  //   dt   = a dt_c (sqrt(1 + xi^2) - xi),  xi = beta / dt_c = beta w / 2
  // (Belytschko, Liu & Moran 2000, eq. 6.2.29, the stiffness-damped step), so that
  // the beta reduction is applied to the binding frequency whichever estimate binds.
  bool global_step_estimate = true;
  int global_step_interval = 1000;  // steps between re-estimates, >= 1
  int global_step_iterations = 20;  // warm-started power iterations per re-estimate, >= 1
  int threads = 1;                  // OpenMP threads for element loops
  // The global estimate evaluates the internal forces thousands of times (two per
  // power iteration, up to 1500 iterations at t = 0); on a body with fewer elements
  // than this it runs them on one thread: each evaluation is then too short to
  // amortise an OpenMP fork/join, and on a loaded machine every join waits for a
  // descheduled thread (a 725-hex finger with 2 threads stalled for over 20 s).
  // The serial and threaded loops sum in the same order, so results are bitwise
  // the same either way. 0 = always threaded.
  Index serial_estimate_below_elements = 16384;
  // Hex8 blocks the batched kernel covers (fe/hex8_batch.hpp: Neo-Hookean or linear
  // elastic, no Prony series) run four elements per SIMD vector; the results equal
  // the scalar reference kernel's to round-off. false: every block on the scalar
  // kernel (the reference path, for tests and comparisons).
  bool batched_hex_kernel = true;
  std::string name;  // the body's name in errors ("" = unnamed)
};

// Energy bookkeeping at time t_n, like an explicit code's global statistics.
// Balance: kinetic + internal + hourglass + damping - external_work = initial_total.
struct EnergyReport {
  double time = 0.0;
  double kinetic = 0.0;        // 1/2 sum m v_{n-1/2} . v_{n+1/2} (J)
  double internal = 0.0;       // stored elastic energy (J)
  double hourglass = 0.0;      // stored hourglass + hourglass viscous work (J)
  double damping = 0.0;        // Rayleigh alpha and beta, bulk viscosity work (J)
  double external_work = 0.0;  // loads, gravity, contact, prescribed motion (J)
  double initial_total = 0.0;  // kinetic + internal at t = 0 (J)
  double peak = 0.0;           // largest |energy| of any kind seen so far (J)

  double balance_error() const { return kinetic + internal + hourglass + damping - external_work - initial_total; }
  // |balance error| over the largest energy seen (-).
  double relative_balance_error() const { return peak > 0.0 ? std::abs(balance_error()) / peak : 0.0; }
};

// x(t) = R(t) X + T(t) for the reference position X of a node.
struct RigidPose {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Vec3 translation = Vec3::Zero();
};
using PoseFunction = std::function<RigidPose(double time)>;

// Velocity field of a rigid motion, v(x) = linear + angular x (x - centre) (world
// frame), e.g. of the drum that carries a finger.
struct RigidVelocity {
  Vec3 linear = Vec3::Zero();
  Vec3 angular = Vec3::Zero();
  Vec3 centre = Vec3::Zero();
  Vec3 at(const Vec3& x) const { return linear + angular.cross(x - centre); }
};
using RigidVelocityFunction = std::function<RigidVelocity(double time)>;

// Bytes a Model of `elements` elements of `type` on `nodes` nodes holds once built:
// the mesh, the per-element reference data and constants, the nodal state and
// scratch, and the global-estimate vectors (the members below, counted by their
// sizeof). For a budget check before a mesh is built; it leaves out what other
// modules (contact surfaces, outputs) add.
double estimated_model_bytes(ElementType type, double elements, double nodes);

class Model {
 public:
  // `blocks` holds one BlockSettings per mesh block, or a single entry used for all.
  // Validates the mesh, the material parameters and the options (InvalidParameter).
  Model(Mesh mesh, std::vector<BlockSettings> blocks, ModelOptions options = {});

  const Mesh& mesh() const { return mesh_; }
  const ModelOptions& options() const { return options_; }
  const std::vector<BlockSettings>& block_settings() const { return blocks_; }
  Index num_nodes() const { return mesh_.num_nodes(); }
  Index num_elements() const { return mesh_.num_elements(); }

  // --- set-up (before initialize) --------------------------------------------
  // Fixes the selected displacement components (bit 0 = x, 1 = y, 2 = z).
  void fix_nodes(const std::vector<Index>& nodes, unsigned component_mask = 7u);
  // Drives nodes rigidly: x(t) = R(t) X + T(t), for nodes attached to rigid parts.
  void prescribe_motion(const std::vector<Index>& nodes, PoseFunction pose);
  // Mass-proportional damping relative to a rigid motion instead of to the ground:
  // the alpha force becomes -alpha m (v - v_ref(x)), as LS-DYNA's *DAMPING_RELATIVE,
  // so a finger carried by a turning drum is damped in its bending, not dragged in
  // its rigid motion. Without it alpha acts on absolute velocities.
  void set_damping_reference(RigidVelocityFunction reference);
  // Adds a concentrated mass (kg), e.g. a tip magnet; gravity acts on it too.
  void add_point_mass(Index node, double mass);
  // Makes `nodes` and a concentrated mass with offset and rotary inertia one rigid body
  // (fe/rigid_cluster.hpp); gravity acts on the mass, mass-proportional damping on the
  // body's absolute motion. The nodes may be in no other cluster and neither fixed nor
  // prescribed (checked by initialize()).
  void add_rigid_cluster(const std::vector<Index>& nodes, const ClusterMass& mass);
  const std::vector<RigidCluster>& rigid_clusters() const { return clusters_; }
  void set_initial_velocity(Index node, const Vec3& velocity);
  // Holds `nodes` in place (velocity zero) until start_time (s), then releases them
  // over `duration` (s, 0 = at once): the held reaction fades out as the half-cosine of
  // fe/supports.hpp (see fe/model_step.cpp).
  // `name` prefixes errors (the scene key). A node may be in one release only and
  // neither fixed nor driven (checked by initialize()). Returns the release's index.
  int release_nodes(const std::vector<Index>& nodes, double start_time, double duration,
                    const std::string& name = "release");
  // Ties a node set to the ground through springs and dashpots (fe/supports.hpp);
  // their stiffness enters the stable step. Returns the support's index.
  int add_elastic_support(ElasticSupport support);
  // Ties support s to a moving frame instead of the ground (a rigid body's):
  // `anchor(t)` gives the frame at t, asked at each step's t_n (fe/supports.hpp).
  void set_elastic_support_anchor(int s, std::function<SupportAnchor(double time)> anchor);
  bool elastic_support_anchored(int s) const {
    return static_cast<bool>(support_anchors_.at(static_cast<std::size_t>(s)));
  }
  // The resultant of support s's forces on its set at the current state (x_n,
  // v_{n-1/2}, the frame at time()): the same forces the next step applies.
  SupportResultant elastic_support_resultant(int s) const;
  // Computes lumped masses, mass scaling, and the forces and stable step at t = 0.
  void initialize();

  // --- stepping ------------------------------------------------------------------
  // Stable step for the next step, a * min over elements, from the current geometry.
  double stable_time_step() const { return stable_step_; }
  // Advances by dt (must be > 0; callers normally pass stable_time_step() or the
  // global minimum over several bodies). Throws InvertedElementError or
  // NonFiniteStateError with element/node, step and time.
  void step(double dt);
  // Steps until `end_time` with the stable step (last step shortened to land on it).
  void run_until(double end_time);
  // Scales ModelOptions::gravity from the next step on (a gravity history sets it
  // before each step); 1 until set.
  void set_gravity_scale(double scale);
  double gravity_scale() const { return gravity_scale_; }

  // --- initial equilibrium stage (coupling::CoSimulation::run_equilibrium_stage) ---
  // With the clock frozen, step() does not advance time(): prescribed poses, releases
  // and the damping reference are evaluated at the frozen time, so that a pseudo-time
  // relaxation sees the scene as it stands at t = 0 (LS-DYNA
  // *CONTROL_DYNAMIC_RELAXATION: time does not advance during the relaxation phase).
  void set_clock_frozen(bool frozen) { clock_frozen_ = frozen; }
  bool clock_frozen() const { return clock_frozen_; }
  // Multiplies every node's velocity by `factor` (the relaxation's velocity scaling,
  // LS-DYNA's DRFCTR), and each rigid cluster's motion with them.
  void scale_velocities(double factor);
  // Ends a relaxation: velocities set to `velocities` (the constraints' components
  // kept at zero), the clock and step count back to 0, works cleared and the energy
  // report started again from the current state (kinetic + internal + hourglass as
  // initial_total), as initialize() does. Positions, the stress state (viscoelastic
  // variables) and the global estimate's factor are kept.
  void restart_clock(const std::array<std::vector<double>, 3>& velocities);

  // --- rig supports --------------------------------------------------------------
  int num_releases() const { return static_cast<int>(releases_.size()); }
  // Total reaction (N) of release r on the body in the last step, and in the last step
  // it still held fully (the reaction at its start; zero before the first step).
  Vec3 release_reaction(int r) const { return releases_.at(static_cast<std::size_t>(r)).reaction; }
  Vec3 release_reaction_at_start(int r) const { return releases_.at(static_cast<std::size_t>(r)).reaction_at_start; }
  Index num_released_nodes() const;
  const std::vector<ElasticSupport>& elastic_supports() const { return elastic_supports_; }
  // The supports' highest frequency folded into the stable step (rad/s), 0 without.
  double support_frequency() const { return support_frequency_; }

  double time() const { return time_; }
  std::int64_t step_count() const { return step_count_; }
  const EnergyReport& energies() const { return energies_; }

  // --- state (structure of arrays) ----------------------------------------------
  const std::array<std::vector<double>, 3>& positions() const { return x_; }
  // Velocities at t_{n-1/2} relative to the current positions' t_n (after step()).
  const std::array<std::vector<double>, 3>& velocities() const { return v_; }
  const std::vector<double>& nodal_mass() const { return mass_; }
  const std::array<std::vector<double>, 3>& internal_forces() const { return f_int_; }
  Vec3 position(Index node) const { return {x_[0][node], x_[1][node], x_[2][node]}; }
  Vec3 displacement(Index node) const;
  Vec3 velocity(Index node) const { return {v_[0][node], v_[1][node], v_[2][node]}; }
  // Applied nodal loads (N), held until changed; gravity is added separately.
  std::array<std::vector<double>, 3>& applied_forces() { return f_applied_; }
  // Loads that a coupling layer sets before each step (contact); cleared by step().
  std::array<std::vector<double>, 3>& coupling_forces() { return f_coupling_; }

  // Per-element results of the last force evaluation (global element order).
  std::vector<double> element_von_mises() const;  // equivalent Cauchy stress (Pa)
  const std::vector<double>& element_stable_steps() const { return elem_stable_step_; }
  double max_von_mises() const;

  // Factor (<= 1) applied to the undamped Table 1 element minimum before the beta
  // reduction, see ModelOptions (from the latest global estimate).
  double stability_factor() const { return stability_factor_; }
  // Highest angular frequency of M^-1 K at the latest estimate (rad/s), 0 when not
  // estimated.
  double max_frequency_estimate() const { return max_frequency_; }

  // Mass scaling report: added mass over the physical mass (-), 0 when off.
  double added_mass_fraction() const { return added_mass_fraction_; }
  // Frequency-range damping: the instantaneous / material modulus (1 without it), and
  // the fitted series' largest departure from the requested zeta over the band.
  double frequency_range_modulus_scale() const { return frequency_range_modulus_scale_; }
  double frequency_range_zeta_error() const { return frequency_range_zeta_error_; }
  double physical_mass() const { return physical_mass_; }
  double total_mass() const;

  // Checkpoint state (state/state_archive.hpp): positions, velocities, held and
  // coupling loads, the clock and step count, the accumulated works and the energy
  // report, and the global estimate's factor, frequency and warm-start vector. What
  // follows from them (internal forces, stored energies, element results, the stable
  // step) is recomputed on restore from the restored positions and velocities, bit for
  // bit the values the saved model held, and with the current material constants when
  // a restart changed them. Call after initialize().
  void visit_state(state::StateArchive& archive);

  // Evaluates internal forces at the current state (also updates stable step and
  // per-element results). Public for tests and for assembling checks.
  void compute_internal_forces();
  // Moves one node to `position` (m) without stepping, e.g. to check the tangent
  // stiffness against finite differences of compute_internal_forces(). Velocities,
  // energies and constraints are left as they are.
  void set_position(Index node, const Vec3& position);

  // Element constants (per element, mass-scaled) and reference data, for the tangent
  // stiffness assembly.
  struct BlockData {
    ElementType type;
    MaterialModel model;
    TetFormulation tet_formulation;
    Index first_element;  // global id of the block's first element
    std::vector<Hex8Reference> hex;
    std::vector<Tet4Reference> tet;
    std::vector<SolidElementConstants> constants;
    // Prony series (fe/viscoelastic.hpp): the step constants and, per element,
    // viscoelastic_state_size(terms) doubles (empty without a series).
    ViscoelasticStep viscoelastic_step;
    std::vector<double> viscoelastic_state;
    // Batched hex8 kernel (fe/hex8_batch.hpp): the packed data of elements 4 k ..
    // 4 k + 3 per batch k and the kernel, set in initialize(); empty and nullptr for
    // blocks on the scalar kernel.
    std::vector<Hex8Batch> hex_batches;
    Hex8BatchKernel hex_batch_kernel = nullptr;
    ViscoelasticPoint viscoelastic_point(Index e) {
      if (viscoelastic_state.empty()) return {};
      return {&viscoelastic_step, viscoelastic_state.data() +
                                      static_cast<std::size_t>(e) *
                                          static_cast<std::size_t>(viscoelastic_state_size(viscoelastic_step.terms))};
    }
  };
  const std::vector<BlockData>& block_data() const { return block_data_; }
  // Whether block b runs the batched hex8 kernel (after initialize()).
  bool uses_batched_hex_kernel(std::size_t b) const { return block_data_.at(b).hex_batch_kernel != nullptr; }
  const std::vector<unsigned char>& fixed_mask() const { return fixed_mask_; }
  // True for nodes driven by prescribe_motion.
  bool is_prescribed(Index node) const { return prescribed_index_[node] >= 0; }

 private:
  // v of a cluster's nodes from its rigid motion (centre velocity + w x r).
  void put_nodes_on_rigid_motion(const RigidCluster& cluster);
  // The energy report started from the current state: kinetic (the point masses'
  // included), internal and hourglass as initial_total, the works at zero.
  void reset_energy_report();
  template <int NodesPerElement, typename Kernel>
  void element_loop(BlockData& block, const Kernel& kernel);
  // Index of block b's first element corner in the threaded loops' per-corner forces.
  std::size_t first_corner_of_block(std::size_t b) const;
  // Adds the threaded loops' per-element energies and powers (element_scalars_, four
  // per element) of a block's first `ne` elements, in element order.
  void add_element_scalars(Index ne);
  // element_loop for a block on the batched hex8 kernel: the same outputs, sums in
  // the same (element) order.
  void batched_hex_loop(BlockData& block);
  void apply_prescribed(double time);  // sets prescribed nodes to their pose
  void check_finite() const;
  // Throws StableStepError unless stable_step_ is finite and > 0.
  void require_usable_step() const;
  // Power iteration for the highest frequency of M^-1 K at the current positions;
  // `warm` starts from the last eigenvector for global_step_iterations iterations.
  // Leaves positions and velocities as they were; the caller re-evaluates forces.
  double estimate_max_frequency(bool warm);
  // Runs the estimate and sets stability_factor_ (see ModelOptions).
  void update_global_estimate(bool warm);
  // compute_internal_forces() as the evaluation that ends a step of `dt` (0 at t = 0):
  // the only one that advances the viscoelastic state.
  void compute_step_end_forces(double dt);
  // Checks the releases against the constraints and sizes the supports' scratch and
  // frequency (initialize(), after the masses); fe/model_step.cpp.
  void check_supports();
  // The elastic supports' forces at the current state into the scratch; their stored
  // energy (J).
  double evaluate_support_forces();
  // The undamped-and-damped critical step dt_c with the supports' frequency added.
  double with_support_frequency(double dt_c) const;
  // Appends the frequency-range series to a block's material and scales its moduli.
  void add_frequency_range_series(MaterialParameters& material);

  Mesh mesh_;
  std::vector<BlockSettings> blocks_;
  ModelOptions options_;
  std::vector<BlockData> block_data_;

  std::array<std::vector<double>, 3> x_, v_, f_int_, f_applied_, f_coupling_;
  std::vector<double> mass_, inverse_mass_, point_mass_;
  std::vector<unsigned char> fixed_mask_;
  struct Prescribed {
    std::vector<Index> nodes;
    PoseFunction pose;
  };
  std::vector<Prescribed> prescribed_;
  RigidVelocityFunction damping_reference_;
  struct Release {
    double start = 0.0, duration = 0.0;
    std::string name;
    Vec3 reaction = Vec3::Zero(), reaction_at_start = Vec3::Zero();
    double hold = 1.0;  // s(t_n) of the current step
  };
  std::vector<Release> releases_;
  std::vector<int> release_index_;  // per node: -1 or index into releases_ (empty without releases)
  // Per node: the release's reaction (N) in the last step it held (with releases only).
  std::array<std::vector<double>, 3> release_node_reaction_;
  std::vector<ElasticSupport> elastic_supports_;
  std::vector<std::function<SupportAnchor(double)>> support_anchors_;               // per support; empty = the ground
  std::array<std::vector<double>, 3> support_spring_force_, support_damper_force_;  // scratch (with supports)
  double support_frequency_ = 0.0;
  double gravity_scale_ = 1.0;
  std::vector<int> prescribed_index_;  // -1 or index into prescribed_
  std::vector<RigidCluster> clusters_;
  std::vector<int> cluster_index_, cluster_slot_;     // per node: -1 or its cluster, and its place there
  std::vector<std::vector<double>> cluster_targets_;  // per cluster: the nodes' next positions

  // Nodal-pressure tets: nodal reference volume and current volume scratch.
  std::vector<double> nodal_volume0_, nodal_volume_, nodal_pressure_;
  double nodal_volumetric_energy_ = 0.0;

  std::vector<double> elem_von_mises_;  // squared (Pa^2); see element_von_mises()
  std::vector<double> elem_stable_step_;
  // Scratch for multi-threaded element loops: per-corner forces and element scalars.
  std::vector<double> corner_force_, element_scalars_;
  std::vector<RigidPose> pose_scratch_;
  std::vector<Index> node_corner_offsets_, node_corners_;
  // Power iteration: eigenvector estimate and scratch (allocated in initialize()).
  std::vector<double> power_u_, power_w_, power_f_;
  std::array<std::vector<double>, 3> saved_x_, saved_v_;
  double shortest_edge_ = 0.0;     // shortest reference element edge (m): sizes the power-iteration probe
  double element_min_step_ = 0.0;  // min over elements of the kernels' (damped) steps

  double stable_step_ = 0.0;
  double stability_factor_ = 1.0, max_frequency_ = 0.0;
  double elastic_energy_ = 0.0, hourglass_stored_ = 0.0;
  double viscous_power_ = 0.0, hourglass_power_ = 0.0;
  double previous_dt_ = 0.0;
  // The viscoelastic update of the next force evaluation: over viscoelastic_dt_ (the
  // last step), stored only when viscoelastic_commit_ (compute_step_end_forces).
  double viscoelastic_dt_ = 0.0;
  bool viscoelastic_commit_ = false;
  double time_ = 0.0;
  std::int64_t step_count_ = 0;
  bool initialized_ = false;
  bool serial_loops_ = false;
  bool clock_frozen_ = false;  // set_clock_frozen()  // the element loops on one thread (set during small estimates)

  // Accumulated works through the previous step (the current step's half is added
  // in the report, see EnergyReport).
  double work_external_ = 0.0, work_damping_ = 0.0, work_hourglass_ = 0.0;
  EnergyReport energies_;
  double added_mass_fraction_ = 0.0, physical_mass_ = 0.0;
  double frequency_range_modulus_scale_ = 1.0, frequency_range_zeta_error_ = 0.0;
};

// The mean rigid velocity field of a body from its nodal momenta: v_cm = P / M and
// w = I_cm^-1 L_cm, with P, L_cm the linear and angular momentum about the centre of
// mass x_cm and I_cm the nodal masses' inertia tensor about it (rigid-body kinematics,
// e.g. Goldstein, Classical Mechanics, 3rd ed., eqs. 5.1-5.7), centre = x_cm. A body
// whose inertia is singular (all nodes on a line) gets w = 0. No allocation: it runs
// every step as the damping reference of a body damped relative to its own rigid
// motion (src/model/scene_model.cpp, damping.alpha_relative_to: self).
RigidVelocity mean_rigid_velocity(const Model& model);

}  // namespace cosim::fe
