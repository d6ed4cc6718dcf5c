#pragma once
// A validated SceneSpec (src/scene/spec.hpp) built into a runnable co-simulation:
// FE models (generated or read meshes, hex-to-tet split, placement, constraints,
// attachments, point masses, initial velocities), a rigid::World with its
// WorldRigidSystem adapter, a coupling::CoSimulation with every contact pair, and the
// probes. run() steps to simulation.end_time_s, samples the probes every
// output.every_s into a TimeHistoryWriter (when one is attached) and keeps the run
// statistics the `cosim run` summary reports.
//
// HDF5 series (attach_history()):
//   /probes/<name>   point, finger_tip: ux, uy, uz (m), mean displacement of the nodes
//                    body_center: x, y, z (m), rigid pose translation or FE centre of mass
//                    contact_force: normal (N), tangential (N), sticking, slipping (node
//                    counts), max_penetration (m)
//                    max_stress: von_mises (Pa)
//                    energies: kinetic, internal, hourglass, damping, external_work,
//                    balance_error (J), global (FE + rigid + contact): kinetic = FE kinetic
//                    + dynamic rigid mechanical energy, internal = FE internal + contact
//                    stored (penalty, stick springs), damping = FE damping + friction and
//                    contact damping dissipation, external_work = loads, gravity and drives
//   /energies        always: every term of coupling::CoSimEnergy (J)
//
// Conventions (SceneSpec's): node selectors and nearest_to_m are evaluated on the
// local (unplaced) mesh coordinates, symmetry planes on the placed (world) ones.
// Contact thickness is a property of an FE body's contact surface in the contact
// layer: a body takes the largest thickness_m of the pairs it is in (FE-FE pairs give
// each side half, since the gap subtracts both sides' thicknesses).
//
// Runtime problems the parser cannot see (a node set the mesh lacks, a selector that
// selects nothing, a probe naming a missing body, a mesh file that fails to read) are
// SceneRuntimeError naming the scene key in --set syntax ("fe_bodies.0.constraints.fixed.1").
#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "coupling/cosimulation.hpp"
#include "coupling/world_rigid_system.hpp"
#include "fe/model.hpp"
#include "rigid/world.hpp"
#include "src/io/hdf5_output.hpp"
#include "src/scene/spec.hpp"

namespace cosim::app {

class SceneRuntimeError : public std::runtime_error {
 public:
  SceneRuntimeError(std::string key, const std::string& message)
      : std::runtime_error(key + ": " + message), key_(std::move(key)) {}
  const std::string& key() const { return key_; }

 private:
  std::string key_;
};

// What a run measured, over every step.
struct RunStatistics {
  std::int64_t steps = 0;
  double initial_dt_s = 0.0;                 // the first step's global dt
  double min_dt_s = 0.0, max_dt_s = 0.0;     // over the run
  double max_abs_balance_error_J = 0.0;      // max |CoSimEnergy::balance_error()|
  double peak_energy_J = 0.0;                // CoSimEnergy::peak at the end
  double peak_internal_J = 0.0, peak_hourglass_J = 0.0;  // FE sums
  double max_penetration_m = 0.0;            // over all pairs and steps
  std::vector<double> contact_impulse_Ns;    // per contact (spec order): integral of the normal force
  std::vector<double> peak_normal_force_N;   // per contact
  std::vector<char> in_contact_at_end;       // per contact: carrying load after the last step
  std::vector<double> peak_von_mises_Pa;     // per FE body, over the samples
  std::vector<double> body_peak_internal_J, body_peak_hourglass_J;  // per FE body
  // analysis.lift (has_lift): rise of the body centre above its height at rest_time_s.
  bool has_lift = false;
  double lift_rest_m = 0.0;                    // the resting height (m)
  double lift_max_m = 0.0;                     // max rise after rest_time_s (m)
  double lift_duration_s = 0.0;                // longest continuous time above threshold
  double lift_start_s = -1.0, lift_end_s = -1.0;  // that interval (-1: none)
  // analysis.release_contacts: the last time any of them carried load (-1: never).
  double release_time_s = -1.0;
  double energy_error() const { return peak_energy_J > 0.0 ? max_abs_balance_error_J / peak_energy_J : 0.0; }
  double hourglass_ratio() const { return peak_internal_J > 0.0 ? peak_hourglass_J / peak_internal_J : 0.0; }
};

class SceneRuntime {
 public:
  // Builds everything and initializes the co-simulation. Throws SceneRuntimeError.
  explicit SceneRuntime(const SceneSpec& spec);
  ~SceneRuntime();
  SceneRuntime(const SceneRuntime&) = delete;
  SceneRuntime& operator=(const SceneRuntime&) = delete;

  // Registers /probes/<name> and /energies on `writer` (before its first append);
  // run() then samples into it. The writer must outlive run().
  void attach_history(TimeHistoryWriter& writer);

  // Steps to end_time; `after_step` (may be empty) is called after every step and
  // after the initial sample (with steps 0).
  void run(const std::function<void(const SceneRuntime&)>& after_step = {});

  const SceneSpec& spec() const { return spec_; }
  coupling::CoSimulation& simulation() { return *sim_; }
  const coupling::CoSimulation& simulation() const { return *sim_; }
  rigid::World& world() { return *world_; }
  int num_fe_bodies() const { return static_cast<int>(models_.size()); }
  const fe::Model& fe_model(int i) const { return *models_.at(static_cast<std::size_t>(i)); }
  const std::string& fe_name(int i) const { return spec_.fe_bodies.at(static_cast<std::size_t>(i)).name; }
  double time() const { return sim_->time(); }
  const RunStatistics& statistics() const { return stats_; }
  std::size_t samples() const { return samples_; }

  // Probe values now (the columns of its series); exposed for tests.
  std::vector<double> probe_values(std::size_t probe) const;

 private:
  struct Probe;
  // Centre of a body: rigid pose translation, or the FE body's current centre of mass.
  Eigen::Vector3d body_center(int fe_body, int rigid_body) const;
  void update_analysis();
  struct AppliedLoad {
    int body;                      // FE body index
    std::vector<fe::Index> nodes;  // the load is split equally over them
    LoadSpec spec;
  };
  void apply_loads(double time);
  void sample();
  void update_statistics();

  SceneSpec spec_;
  std::vector<std::unique_ptr<fe::Model>> models_;
  std::vector<std::array<std::vector<double>, 3>> local_;  // local (unplaced) coordinates per FE body
  std::unique_ptr<rigid::World> world_;
  std::unique_ptr<coupling::WorldRigidSystem> rigid_;
  std::unique_ptr<coupling::CoSimulation> sim_;
  std::vector<Probe> probes_;
  std::vector<AppliedLoad> loads_;
  int lift_fe_ = -1, lift_rigid_ = -1;  // analysis.lift body
  bool lift_rested_ = false;
  double lift_above_since_ = -1.0;
  std::vector<int> release_pairs_;      // contact indices of analysis.release_contacts
  TimeHistoryWriter* history_ = nullptr;
  std::vector<TimeHistoryWriter::SeriesId> probe_series_;
  TimeHistoryWriter::SeriesId energy_series_ = -1;
  RunStatistics stats_;
  std::size_t samples_ = 0;
};

}  // namespace cosim::app
