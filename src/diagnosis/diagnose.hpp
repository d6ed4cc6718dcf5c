#pragma once
// The sim-to-real gap diagnosis (`cosim diagnose RECORDS.yaml`): where the simulation
// departs from the measurements, which effect of the rig's effect library
// (src/scene/effect_library.hpp) causes it, and how far the gap shrinks once it is
// added, on the diagnosed records and on held-out ones.
//
// Every candidate is one `cosim diagnose evaluate` (src/diagnosis/evaluate.hpp) of the
// records file with its overrides, run by the executor (src/run/executor.hpp) in
// worker processes; a run the guards stop is a failed candidate (infinite misfit),
// never data. Its records' compared series (<role>_<index>.csv) and gaps are read
// back. The misfit of a candidate on a set of records is RSS = sum over their
// compared samples of |d_sim - d_meas|^2 (each record aligned in time on its own).
//
//  1. Calibrate the library's `calibrate` parameters on the calibration records:
//     bounded Levenberg-Marquardt on the unit box (log or linear per parameter,
//     src/studies/least_squares.hpp: each iteration's runs go to the workers as one
//     batch), at most `max_calibration_runs` candidates.
//  2. Where: the calibrated baseline on the diagnosed and held-out records: each
//     record's gap (windows, bands, features, noise, onset: src/diagnosis/gap.hpp).
//  3. Which: the signature of each effect parameter and each calibrated parameter, a
//     one-sided finite difference s = (d(p + h) - d(p)) / h on the calibration and the
//     diagnosed records together (a direction re-calibration could take is absorbable
//     only if the calibration records allow it too),
//     h = `screen_step` of the parameter's range (or of its log range); with S_c the
//     calibrated parameters' signatures and P = I - S_c S_c^+ the projection that
//     removes what re-calibration could absorb, the screening score of an effect is the
//     share of the residual r = d_meas - d_sim its projected signature can remove to
//     first order, (P s . P r)^2 / (|P s|^2 |r|^2) (the best over its parameters). Two
//     effects whose projected signatures have |cos| > `collinear_cosine` are reported
//     as indistinguishable on these records.
//  4. Fit the `fit_top` best-screened effects one at a time with the full simulator:
//     their first parameter and the calibrated parameters together (Levenberg-
//     Marquardt, at most `fit_runs` candidates, started from the Gauss-Newton step of
//     the screening's signatures, which are also its first Jacobian) on the
//     calibration and diagnosed records; the interval is the range of values whose
//     RSS, the others re-fitted, stays below RSS_min (1 + chi2_1(0.95) / (n_eff - 1))
//     on the fit's quadratic model (and every evaluated value below it), n_eff the
//     residual's AR(1) effective sample count.
//     Then the two best-fitting effects together (both first parameters and the
//     calibrated ones, at most `fit_pair_runs` candidates from the single fits): `pair`.
//  5. How much: RMS gap before and after, per record and role; shrinkage
//     1 - rms_after / rms_before on the diagnosed and (run for each fitted effect) on
//     the held-out records.
//  6. Decide: `no_gap` when every diagnosed record's baseline gap is within its noise
//     or within `model_form_factor` times the calibration's own RMS residual, capped
//     at `model_form_noise_cap` times the calibration records' noise (the
//     model-form error the calibrated baseline already has); `explained` when the best
//     fitted effect shrinks the held-out gap (the diagnosed one without held-out
//     records) by at least `explained_shrinkage`; else `unexplained`, with what the
//     residual looks like.
#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "src/common/json.hpp"

namespace cosim::app::diagnosis {

struct DiagnoseOptions {
  std::string records;                 // records file
  std::string effects;                 // effect library ("" = the records file's `effects`)
  std::string out;                     // output directory (made by the caller; runs/ inside it)
  std::vector<std::string> overrides;  // --set on every candidate
  int jobs = 1;
  int max_calibration_runs = 30;
  double screen_step = 0.1;
  double collinear_cosine = 0.95;
  int fit_top = 3;
  int fit_runs = 20;       // candidates per fitted effect
  int fit_pair_runs = 20;  // candidates of the pair fit of the two best (0: no pair fit)
  double model_form_factor = 1.5;
  // The calibration's RMS residual counts as model-form error up to this many times
  // the calibration records' noise (a cause in every record must not hide under it).
  double model_form_noise_cap = 3.0;
  double explained_shrinkage = 0.5;
  std::string binary;  // the cosim binary ("" = this executable)
  const std::atomic<int>* stop = nullptr;
  std::function<void(const std::string&)> log;  // progress lines
};

// The report (README: `cosim diagnose`): verdict, best, where, ranking, calibrated_set,
// corrected_set, gap_before, gap_after, collinear, pair, runs, failed_runs, wall_s.
Json diagnose(const DiagnoseOptions& options);

// Reads and checks every input diagnose() would (records file, effect library, map,
// CSVs, every record's scene, every effect's overrides at both ends of its range)
// without running anything: call it before making the output directory.
// The model-form error the decision allows: the calibrated baseline's RMS residual on
// its calibration records, at most `noise_cap` times their noise (NaN noise: no cap).
double model_form_error(double calibration_rms, double calibration_noise, double noise_cap);

void check_diagnose_inputs(const DiagnoseOptions& options);

}  // namespace cosim::app::diagnosis
