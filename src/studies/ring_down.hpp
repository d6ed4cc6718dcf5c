#pragma once
// Ring-down analysis of a displacement record: the settled (static) displacement, the
// ring-down frequency and the damping ratio by logarithmic decrement. One function
// reads measured and simulated records alike, so that their numbers compare like with
// like (`cosim damping fit --validate-on`).
//
// Input: times t_k (s, 0 at the release; samples before it are ignored) and the
// displacement d_k (m, 3 components) from the position before the release.
//   settled    d_s = mean of d over the last `settle_fraction` of the record after t = 0
//   static_m   |d_s|
//   direction  e = d_s / |d_s| (or, when d_s is 0, the direction of the largest |d|)
//   y(t)       (d(t) - d_s) . e, the oscillation about the settled position
// Extremes: the largest |y| between consecutive zero crossings of y (parabolic
// interpolation through the three samples around it); crossings by linear
// interpolation. Extremes below `threshold_fraction` of the largest |y| end the
// usable part (noise).
//   frequency  f = (N - 1) / (2 (t_N - t_1)) over the N zero crossings that end usable
//              lobes after the skipped ones (N - 1 half periods between them)
//   decrement  delta = -2 s, s the least-squares slope of ln|y_k| over the half-cycle
//              index k of the usable extremes after the first (the first lobe is the
//              release itself, which in a real rig is not instantaneous)
//   zeta       delta / sqrt(4 pi^2 + delta^2)   (logarithmic decrement of a viscously
//              damped single-degree-of-freedom system, e.g. Rao, Mechanical
//              Vibrations, section "Logarithmic decrement"; exact for an SDOF)
#include <array>
#include <span>
#include <string>
#include <vector>

namespace cosim::app {

struct RingDownOptions {
  double settle_fraction = 0.2;      // (-), (0, 1): tail of the record averaged for d_s
  double threshold_fraction = 0.03;  // (-), [0, 1): extremes below this x max|y| are noise
  int skip_first_extremes = 1;       // half-cycles left out of the decrement (release lobe)
};

struct RingDown {
  std::array<double, 3> settled_m{0.0, 0.0, 0.0};  // d_s (m)
  double static_m = 0.0;                           // |d_s| (m)
  std::array<double, 3> direction{0.0, 0.0, 0.0};  // e (-)
  std::vector<double> extreme_times_s;             // usable extremes of y (s)
  std::vector<double> extreme_values_m;            // their y (m), alternating in sign
  double frequency_hz = 0.0;                       // 0 when not applicable
  double zeta = 0.0;                               // 0 when not applicable
  double log_decrement = 0.0;                      // delta (-)
  // Why frequency / zeta could not be read ("" when they could).
  std::string frequency_not_applicable;
  std::string zeta_not_applicable;
};

// Throws StudyError (src/studies/study_input.hpp) for mismatched sizes, fewer than 4 samples after t = 0,
// non-increasing times or options out of range.
RingDown analyse_ring_down(std::span<const double> time_s, std::span<const std::array<double, 3>> displacement_m,
                           const RingDownOptions& options = {});

}  // namespace cosim::app
