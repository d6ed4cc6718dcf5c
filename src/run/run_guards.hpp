#pragma once
// The run guards: a run observer that stops a run going wrong instead of letting it
// run on into nonsense or forever (simulation.guards, src/scene/spec.hpp RunGuardsSpec).
// After every step it checks, in this order:
//   non_finite       NaN or Inf in the energies or the step (then finds the node or
//                    rigid body whose state is not finite)
//   initial_overlap  after the first step: the contacts found on the initial state
//                    (its contact detection is at t = 0) deeper than
//                    initial_overlap_element_fraction of the element size, unless
//                    allow_initial_overlap; on the initial state (on_start) also FE-FE
//                    pairs whose nodes lie deep inside the other body, past what the
//                    contact searches
//   energy_error     |CoSimEnergy::balance_error()| > energy_error_limit * peak energy
//                    and > kEnergyFloor_J (1e-9 J)
//   step_collapse    dt < step_collapse_fraction * the first step's dt
//                    (these two for 50 and 100 steps in a row: the first steps' error
//                    against a still tiny peak energy, 40 % of 8e-12 J for a falling
//                    cube, and a step that dips for a few steps under a blow and
//                    recovers are transients, not failures)
//   penetration      an active contact deeper than penetration_element_fraction of the
//                    slave node's element size (a rigid sample: of the smaller rigid body)
//   travel           a node moved farther in the step than travel_element_fraction of its
//                    element size, or a dynamic rigid body farther than that fraction of
//                    its own size: it would pass through what it meets (tunnelling) before
//                    a contact could see it
// and before the run (check_added_mass, also on_start) the mass scaling's added mass
// against added_mass_limit. All but non_finite count from guards.start_time_s (the end
// of an initial equilibrium stage). A guard that fires stores a RunGuardError (the
// body, node or element, step, time, and the key to change) and requests a stop with
// StopReason::Guard; the run then ends after the current step.
//
// Element size (of a node): the largest over the elements around it of the element's
// size, 2 / sqrt(3) times the mean distance of its nodes from its centroid (the edge of
// a cube, 0.71 edges of a regular tet), on the reference mesh. Rigid body size: the
// smallest extent of its shape's local bounding box (a plane has none and is skipped).
// The per-step cost is one pass over the FE nodes (travel) and over the active
// contacts of a pair only when its deepest contact is past the pair's coarsest limit.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "src/common/error.hpp"
#include "src/run/observer.hpp"

namespace cosim::app {

class RunGuardError : public Error {
 public:
  // `guard`: non_finite, initial_overlap, energy_error, step_collapse, penetration,
  // travel, added_mass. `before_run`: the run had nothing worth keeping (the scene is
  // refused: initial_overlap, added_mass).
  RunGuardError(ErrorContext context, std::string guard, const std::string& message, bool before_run);
  const std::string& guard() const { return guard_; }
  bool before_run() const { return before_run_; }

 private:
  std::string guard_;
  bool before_run_;
};

// Throws RunGuardError (added_mass) when mass scaling added more than
// simulation.guards.added_mass_limit of any FE body's physical mass.
void check_added_mass(const SceneModel& model);

class RunGuardObserver : public RunObserver {
 public:
  // Steps in a row past the limit before the energy / step-collapse guard fires. The
  // energy guard's is shorter: a contact that creates energy also crushes the elements
  // it strikes, and the energy is the cause to report.
  static constexpr int kEnergyPersistentSteps = 50;
  static constexpr int kCollapsePersistentSteps = 100;
  // Below this the balance error is round-off of a scene at rest (two bodies without
  // gravity: 4e-16 J of 6e-16 J), not energy created (J).
  static constexpr double kEnergyFloor_J = 1e-9;

  explicit RunGuardObserver(const SceneModel& model);
  ~RunGuardObserver() override;

  void on_start(const SceneModel& model, StopToken& stop) override;
  void on_step(const SceneModel& model, StopToken& stop) override;

  // Checkpoint state: the first step and the streak counters.
  void visit_state(state::StateArchive& archive) override;

  // The guard that stopped the run (null: none fired).
  const RunGuardError* error() const { return error_ ? &*error_ : nullptr; }

 private:
  void fire(StopToken& stop, RunGuardError error);
  bool check_non_finite(const SceneModel& model, StopToken& stop);
  bool check_contacts(const SceneModel& model, StopToken& stop, double fraction, bool initial);
  bool check_travel(const SceneModel& model, StopToken& stop);
  bool check_fe_overlaps(const SceneModel& model, StopToken& stop, double fraction);

  std::vector<std::vector<double>> node_size_;  // per FE body, per node (m)
  std::vector<double> body_max_node_size_;      // per FE body (m)
  std::vector<double> rigid_size_;              // per rigid body (m; infinity: unbounded)
  std::vector<double> pair_max_size_;           // per contact pair: the coarsest size of its slaves (m)
  double first_dt_ = 0.0;
  int energy_steps_ = 0, collapse_steps_ = 0;  // steps in a row past the limit
  std::optional<RunGuardError> error_;
};

}  // namespace cosim::app
