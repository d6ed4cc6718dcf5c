#pragma once
// A validated SceneSpec (src/scene/spec.hpp) built into runtime objects: FE models
// (generated or read meshes, hex-to-tet split, placement, constraints, attachments,
// point masses, initial velocities), a rigid::World with its WorldRigidSystem adapter,
// a coupling::CoSimulation with every contact pair, the applied loads and the probes.
// It knows nothing of run loops, sampling or files: src/run/ steps it and observes it.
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
#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "coupling/cosimulation.hpp"
#include "coupling/world_rigid_system.hpp"
#include "fe/model.hpp"
#include "rigid/world.hpp"
#include "src/model/model_error.hpp"
#include "src/model/probes.hpp"
#include "src/scene/spec.hpp"

namespace cosim::app {

class SceneModel {
 public:
  // Builds everything and initializes the co-simulation. Throws SceneRuntimeError.
  explicit SceneModel(const SceneSpec& spec);
  ~SceneModel();
  SceneModel(const SceneModel&) = delete;
  SceneModel& operator=(const SceneModel&) = delete;

  // One explicit step: the applied loads at the current time t_n (central difference
  // uses f_n to advance v_{n-1/2} to v_{n+1/2}), then a step of the stable dt, cut
  // short so that no step passes end_time.
  void advance(double end_time);

  const SceneSpec& spec() const { return spec_; }
  coupling::CoSimulation& simulation() { return *sim_; }
  const coupling::CoSimulation& simulation() const { return *sim_; }
  rigid::World& world() { return *world_; }
  const rigid::World& world() const { return *world_; }
  double time() const { return sim_->time(); }

  int num_fe_bodies() const { return static_cast<int>(models_.size()); }
  const fe::Model& fe_model(int i) const { return *models_.at(static_cast<std::size_t>(i)); }
  const std::string& fe_name(int i) const { return spec_.fe_bodies.at(static_cast<std::size_t>(i)).name; }
  // Index of the FE / rigid body of that name, -1 if there is none.
  int fe_index(const std::string& name) const;
  int rigid_index(const std::string& name) const;

  // Centre of a body (one of the two indices >= 0): the rigid pose translation, or the
  // FE body's current centre of mass.
  Eigen::Vector3d body_center(int fe_body, int rigid_body) const;

  // The probes, in spec order, and their values now (the columns of each series).
  const std::vector<ProbeDefinition>& probes() const { return probes_; }
  ProbeValues probe_values(std::size_t probe) const;

  // Checkpoint state (state/state_archive.hpp): one group per part, "fe/<body name>"
  // (fe::Model), "rigid" (rigid::World), "coupling" (CoSimulation with its contact
  // solver) and "rng", reserved: no random number generator exists yet (one added
  // later visits its state there). Applied loads are functions of time and need
  // nothing. Restoring into a model built from a scene of the same structure makes it
  // step on exactly as the saved one.
  void visit_state(state::StateArchive& archive);

  // The initial equilibrium stage's report (simulation.equilibrium, run by the
  // constructor before t = 0); empty when the stage is off. A restart runs the stage
  // again (deterministic: the same state) before the checkpoint overwrites it.
  const std::optional<coupling::EquilibriumStageReport>& equilibrium() const { return equilibrium_; }

 private:
  struct RootSet {  // nodes of FE body fe_body attached to rigid body rigid_body
    std::size_t fe_body;
    int rigid_body;
    std::vector<fe::Index> nodes;
  };
  void check_drive_stability(const std::vector<RootSet>& roots) const;
  // simulation.equilibrium: coupling::CoSimulation::run_equilibrium_stage with the
  // loads at t = 0; EquilibriumStageError when it does not settle.
  void run_equilibrium_stage();
  // An engine's InvertedElementError / NonFiniteStateError as FeStateError naming the
  // body's setting, the body, the step and the time.
  template <class EngineError>
  FeStateError fe_state_error(const EngineError& e) const;
  // Runs `f`, turning the FE layer's state errors (inverted element, non-finite state,
  // collapsed step) into FeStateError naming the body: one list for set-up and steps.
  template <class F>
  void with_fe_state_errors(F&& f) const;
  struct AppliedLoad {
    int body;                      // FE body index
    std::vector<fe::Index> nodes;  // the load is split equally over them
    LoadSpec spec;
    fe::TimeHistory history;  // spec.history(), built once
    double amplitude = 1.0;   // spec.amplitude()
  };
  void apply_loads(double time);
  // The FE bodies' rig supports (constraints.release, constraints.elastic): node sets
  // checked against the fixed ones and each other, then handed to the model.
  void add_rig_supports(const FeBodySpec& b, const std::string& key, fe::Model& model,
                        const std::vector<std::vector<fe::Index>>& fixed,
                        const std::vector<std::vector<fe::Index>>& released,
                        const std::vector<std::vector<fe::Index>>& elastic);
  std::optional<fe::TimeHistory> gravity_history_;

  SceneSpec spec_;
  std::vector<std::unique_ptr<fe::Model>> models_;
  std::vector<std::array<std::vector<double>, 3>> local_;  // local (unplaced) coordinates per FE body
  std::unique_ptr<rigid::World> world_;
  std::unique_ptr<coupling::WorldRigidSystem> rigid_;
  std::unique_ptr<coupling::CoSimulation> sim_;
  std::vector<ProbeDefinition> probes_;
  std::vector<AppliedLoad> loads_;
  std::optional<coupling::EquilibriumStageReport> equilibrium_;
};

}  // namespace cosim::app
