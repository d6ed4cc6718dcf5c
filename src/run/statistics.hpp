#pragma once
// What a run measured, over every step, and the observer that measures it: step
// sizes, the energy balance, peak energies, contact impulses and forces, penetration,
// peak stresses (at the sample times), and the scene's analysis block (lift of a
// body, its rest on a support, release time of the named contacts).
#include <cstdint>
#include <vector>

#include "src/run/sampled_observer.hpp"

namespace cosim::app {

struct RunStatistics {
  std::int64_t steps = 0;
  std::int64_t samples = 0;                              // sample times of output.every_s seen
  double initial_dt_s = 0.0;                             // the first step's global dt
  double min_dt_s = 0.0, max_dt_s = 0.0;                 // over the run
  double max_abs_balance_error_J = 0.0;                  // max |CoSimEnergy::balance_error()|
  double peak_energy_J = 0.0;                            // CoSimEnergy::peak at the end
  double peak_internal_J = 0.0, peak_hourglass_J = 0.0;  // FE sums
  double max_penetration_m = 0.0;                        // over all pairs and steps
  std::vector<double> contact_impulse_Ns;                // per contact (spec order): integral of the normal force
  std::vector<double> peak_normal_force_N;               // per contact
  std::vector<char> in_contact_at_end;                   // per contact: carrying load after the last step
  std::vector<double> peak_von_mises_Pa;                 // per FE body, over the samples
  std::vector<double> body_peak_internal_J, body_peak_hourglass_J;  // per FE body
  // analysis.lift (has_lift): rise of the body centre above its height at rest_time_s.
  bool has_lift = false;
  double lift_rest_m = 0.0;                       // the resting height (m)
  double lift_max_m = 0.0;                        // max rise after rest_time_s (m)
  double lift_duration_s = 0.0;                   // longest continuous time above threshold
  double lift_start_s = -1.0, lift_end_s = -1.0;  // that interval (-1: none)
  // analysis.release_contacts: the last time any of them carried load (-1: never).
  double release_time_s = -1.0;
  // analysis.rest (has_rest): the support's normal force within tolerance of the
  // body's weight. steady_from_start: the end of the in-band steps from the first one
  // (0 if the first is out of band); rest_from: the start of the in-band steps that
  // last to the end of the run (-1 if the last step is out of band).
  bool has_rest = false;
  double rest_weight_N = 0.0;
  double rest_steady_from_start_s = 0.0;
  double rest_from_s = -1.0;
  double rest_force_min_N = 0.0, rest_force_max_N = 0.0;  // over the in-band steps from the start
  double energy_error() const { return peak_energy_J > 0.0 ? max_abs_balance_error_J / peak_energy_J : 0.0; }
  double hourglass_ratio() const { return peak_internal_J > 0.0 ? peak_hourglass_J / peak_internal_J : 0.0; }
};

class RunStatisticsObserver : public SampledObserver {
 public:
  // Resolves the analysis block's bodies and contacts; throws SceneRuntimeError
  // ("analysis.lift.body") for a body the model lacks.
  explicit RunStatisticsObserver(const SceneModel& model);

  void on_step(const SceneModel& model, StopToken& stop) override;
  const RunStatistics& statistics() const { return stats_; }
  // Checkpoint state: the clock and every field of RunStatistics and of the analysis.
  void visit_state(state::StateArchive& archive) override;

 protected:
  void sample(const SceneModel& model, StopToken& stop) override;

 private:
  void update_analysis(const SceneModel& model);
  void update_rest(double t, double dt, double force, double tolerance);

  RunStatistics stats_;
  int lift_fe_ = -1, lift_rigid_ = -1;  // analysis.lift body
  bool lift_rested_ = false;
  double lift_above_since_ = -1.0;
  std::vector<int> release_pairs_;  // contact indices of analysis.release_contacts
  int rest_pair_ = -1;              // contact index of analysis.rest.support
  bool rest_left_band_ = false;     // the support force has left the band since t = 0
};

}  // namespace cosim::app
