#pragma once
// Damping identification on explicit FE runs of a scene (`cosim damping`):
//
//  * critical_alpha(): alpha_cr, the mass-proportional Rayleigh coefficient between
//    an oscillatory and a non-oscillatory free response (the paper's Table 6), by
//    bracketing and bisection.
//  * fit_damping(): alpha (and optionally beta, E and a time offset) such that the
//    scene's probe follows a measured channel (src/studies/measured_record.hpp) in the least-
//    squares sense over the whole record, with a confidence interval on alpha from the
//    profile of the misfit, and a prediction of another record (validation).
//
// Every evaluation is a full explicit run of the scene (SceneRuntime) with
// fe_bodies.B.damping.alpha / .beta and .material.E replaced.
#include <array>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "src/scene/spec.hpp"
#include "src/studies/measured_record.hpp"
#include "src/studies/record_comparison.hpp"
#include "src/studies/ring_down.hpp"

namespace cosim::app {

// The FE body and displacement probe a damping experiment looks at. Empty names pick
// the defaults: the only FE body (an error when there are several), and its first
// finger_tip probe (else its first point probe). Throws InvalidStudyInput naming the
// input ("body", "probe") or the map key (`probe_where`) that is wrong.
struct ProbeChoice {
  int body = 0;           // index into spec.fe_bodies
  std::size_t probe = 0;  // index into spec.probes
};
ProbeChoice choose_probe(const SceneSpec& spec, const std::string& body, const std::string& probe,
                         const std::string& probe_where = "probe");

// Runs `spec` (its end_time_s replaced by `end_time_s`) with the run guards of
// `cosim run` (src/run/run_guards.hpp): a guard that fires throws its RunGuardError. `keep_going(t, u)`, when
// given, is called at each sample and stops the run when it returns false. The one
// place where the studies sample a simulated run (every damping evaluation goes
// through it), with the run layer's ProbeSampler (src/run/probe_sampler.hpp).
ProbeHistory simulate_probe(SceneSpec spec, std::size_t probe, double end_time_s, double every_s,
                            const std::function<bool(double, const std::array<double, 3>&)>& keep_going = {});

// Lowest bending angular frequency (rad/s) of the body, from fe::compute_modes on the
// built model (its constraints and point masses included).
double first_bending_omega(const SceneSpec& spec, int body);

// ---- alpha_cr ------------------------------------------------------------------------
// Criterion: with u(t) the probe displacement and u_peak its value where |u| is
// largest (e = u_peak / |u_peak|, the bending direction of the response), the run is
// oscillatory (underdamped) when, after that peak, u(t) . e falls below
// -threshold |u_peak|: the tip crosses its rest position (u = 0: the scene must be a
// free vibration about its initial state, i.e. no gravity and no standing loads) and
// overshoots by more than the noise threshold. Each run lasts `periods` periods of
// mode 1 (2 pi / omega1) and stops as soon as the overshoot is seen.
// For a single-mode (SDOF) response the overshoot after the peak is
// exp(-pi zeta / sqrt(1 - zeta^2)) of the peak (zeta < 1) and 0 for zeta >= 1, and
// zeta = alpha / (2 omega) (Rayleigh, beta = 0), so alpha_cr = 2 omega1; the finite
// threshold and run length see overshoots only up to `sdof_detectable_zeta`, which
// bounds the bias of alpha_cr below 2 omega1 (SDOF).
struct CriticalOptions {
  std::string body, probe;           // "" = defaults (choose_probe)
  double threshold = 1e-8;           // (-), overshoot relative to the peak
  double periods = 4.0;              // run length in periods of mode 1
  double relative_tolerance = 0.01;  // final bracket width / alpha_cr
  double sample_every_s = 0.0;       // 0: 1/200 of the mode-1 period
  int max_runs = 30;
};
struct CriticalRun {
  double alpha = 0.0;
  bool oscillatory = false;
  double overshoot = 0.0;  // largest -u.e after the peak over |u_peak| (-)
  double peak_m = 0.0;
  double end_time_s = 0.0;
  std::int64_t steps = 0;
};
struct CriticalResult {
  double alpha_cr = 0.0;                         // (1/s), middle of the final bracket
  double omega1 = 0.0;                           // (rad/s)
  double bracket_low = 0.0, bracket_high = 0.0;  // oscillatory at low, not at high
  double run_length_s = 0.0;
  double sdof_detectable_zeta = 0.0;
  std::vector<CriticalRun> runs;
};
CriticalResult critical_alpha(const SceneSpec& spec, const CriticalOptions& options,
                              const std::function<void(const CriticalRun&)>& on_run = {});

// SDOF damping ratio below which an overshoot of `threshold` (relative to the peak) is
// reached within `periods` periods of the undamped mode: min(zeta_threshold,
// zeta_time), exp(-pi z / sqrt(1 - z^2)) = threshold and pi / (omega sqrt(1 - z^2)) =
// periods 2 pi / omega (the zero crossing of the free response comes in time).
double sdof_detectable_zeta(double threshold, double periods);

// ---- fitting to a measured record ----------------------------------------------------
enum class FitParameter { Alpha, Beta, E, TimeOffset };
const char* to_string(FitParameter p);
// "alpha,E,t0" -> parameters (InvalidStudyInput naming "parameters" otherwise).
std::vector<FitParameter> parse_fit_parameters(const std::string& list);

struct FitBounds {
  double alpha_min = 1e-2, alpha_max = 2e3;  // 1/s
  double beta_min = 1e-7, beta_max = 1e-2;   // s
  double E_factor = 3.0;                     // E in [E0 / f, E0 f]
  double t0_max_s = 0.1;                     // |t0| <= t0_max
};

struct FitOptions {
  std::vector<FitParameter> parameters{FitParameter::Alpha};
  FitBounds bounds;
  std::string body;               // "" = the probe's body
  double sample_every_s = 1e-3;   // simulated probe sampling (s)
  double before_release_s = 0.1;  // measured samples this long before the release are fitted too (s)
  int max_evaluations = 40;       // Nelder-Mead runs (each a full explicit run)
  double confidence = 0.95;       // of the profile interval on alpha
  bool confidence_interval = true;
  RingDownOptions ring_down;
};

struct FitResult {
  double alpha = 0.0, beta = 0.0, E = 0.0, t0_s = 0.0;
  std::vector<FitParameter> fitted;
  double rss_m2 = 0.0;
  std::size_t samples = 0;         // fitted samples (each 3 components)
  double effective_samples = 0.0;  // n (1 - r1) / (1 + r1), r1 lag-1 autocorrelation
  double lag1_autocorrelation = 0.0;
  double ci_low = 0.0, ci_high = 0.0;  // alpha interval (1/s), 0 when not computed
  double rss_threshold_m2 = 0.0;
  double omega1 = 0.0;  // fitted model's first bending mode (rad/s)
  double zeta1 = 0.0;   // (alpha / omega1 + beta omega1) / 2
  int evaluations = 0;  // explicit runs in all
  // Runs a guard stopped (src/run/run_guards.hpp) or whose FE state failed (an
  // inverted element): counted as an infinite misfit, and the last one's message.
  int failed_evaluations = 0;
  std::string last_failure;
  ComparedRecord fit;
  std::optional<ComparedRecord> validation;
};

struct FitProgress {
  int evaluation = 0;
  double alpha = 0.0, beta = 0.0, E = 0.0, t0_s = 0.0, rms_m = 0.0;
  const char* stage = "";  // "fit", "interval", "validation"
};

// `validation_spec` (may be null) is the scene with the validation overrides; the
// fitted alpha, beta and E are put into it and it is compared with `validation_record`.
FitResult fit_damping(const SceneSpec& spec, std::size_t probe, const MeasuredChannel& record,
                      const FitOptions& options, const SceneSpec* validation_spec = nullptr,
                      const MeasuredChannel* validation_record = nullptr,
                      const std::function<void(const FitProgress&)>& on_evaluation = {});

}  // namespace cosim::app
