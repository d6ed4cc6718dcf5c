#pragma once
// Where a simulation departs from a measured record: the gap of one compared pair
// (src/studies/record_comparison.hpp) split by time window, by feature and by
// frequency band, the noise level of the record, and the onset time where the
// residual r(t) = d_sim(t + t0) - d_meas(t) first leaves the noise band.
//
//   noise     sigma of the measurement from a quiet segment (the samples before the
//             release, else the settled tail), by the second-difference estimator
//             sigma^2 = mean((x_{k+1} - 2 x_k + x_{k-1})^2) / 6, which a slow drift or
//             a smooth signal leaves almost untouched (von Neumann et al. 1941's
//             mean-square successive difference, second order); per compared
//             component, the RMS over them.
//   windows   from the measured ring-down (src/studies/ring_down.hpp), T = 1 / f1:
//             before   [first sample, 0)                    (alignment)
//             release  [0, t_x1 + T / 4]                     (the first lobe)
//             ringdown (release end, t_xN + T / 4]           (the usable extremes)
//             settled  (ringdown end, last sample]
//             with t_x1 / t_xN the first / last usable extreme; without a readable
//             ring-down: release = the first 10% of the record, ringdown empty.
//             share = the window's sum of |r|^2 over the record's.
//   bands     |R(f)|^2 of the residual (linearly resampled on a uniform grid after the
//             release, zero-padded FFT), one-sided, split at f1 / 2 and 3 f1 / 2:
//             below mode 1, mode 1, above mode 1 (f1 the measured ring-down's
//             frequency, else the simulated one; one band "all" without either).
//             peak_frequency_hz: where |R(f)|^2 is largest (f > 0).
//   features  measured vs simulated: static offset (settled displacement along the
//             measured settled direction e), ring-down frequency, damping ratio
//             (log decrement), first peak (the largest d . e in the release window).
//   onset     the first time t >= 0 where |r| exceeds noise_factor sqrt(n_c) sigma
//             for onset_samples consecutive samples (n_c compared components).
//   within_noise  rms <= noise_factor sigma: no gap the record can show.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "src/studies/measured_record.hpp"
#include "src/studies/record_comparison.hpp"

namespace cosim::app::diagnosis {

struct GapOptions {
  double noise_factor = 3.0;  // (-), > 0
  int onset_samples = 3;      // >= 1
};

struct GapPart {
  std::string name;
  double start_s = 0.0, end_s = 0.0;  // window (s); band: frequencies (Hz)
  double rms_m = 0.0;                 // window: RMS of |r| over its samples; band: RMS content
  double share = 0.0;                 // of the record's sum of |r|^2 (-)
};

struct GapFeature {
  std::string name, unit;
  std::optional<double> measured, simulated;  // empty: not readable (why in `not_readable`)
  std::string not_readable;
  // simulated - measured, and relative to |measured| (empty when either is missing).
  std::optional<double> difference() const;
  std::optional<double> relative() const;
};

struct Gap {
  double rms_m = 0.0;        // over the samples from the release on
  double noise_m = 0.0;      // sigma (m)
  std::string noise_source;  // "before the release (N samples)" or "settled tail (N samples)"
  std::optional<double> onset_s;
  double f1_hz = 0.0;  // frequency the windows and bands use (0: none)
  double peak_frequency_hz = 0.0;
  std::vector<GapPart> windows, bands;
  std::vector<GapFeature> features;
  std::string largest_window, largest_band, largest_feature;  // by share; feature by |relative|
  bool within_noise = false;
};

// `record` is the measured channel the pair came from (its samples before the release
// give the noise). Throws StudyError for a pair with fewer than 8 samples after the release.
Gap analyse_gap(const ComparedRecord& pair, const MeasuredChannel& record, const GapOptions& options = {});

}  // namespace cosim::app::diagnosis
