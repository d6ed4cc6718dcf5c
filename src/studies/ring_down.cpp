#include "src/studies/ring_down.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "src/studies/study_input.hpp"

namespace cosim::app {

RingDown analyse_ring_down(std::span<const double> time_s, std::span<const std::array<double, 3>> displacement_m,
                           const RingDownOptions& options) {
  if (time_s.size() != displacement_m.size())
    throw StudyError("ring-down analysis: " + std::to_string(time_s.size()) + " times but " +
                     std::to_string(displacement_m.size()) + " displacements");
  if (!(options.settle_fraction > 0.0 && options.settle_fraction < 1.0))
    throw StudyError("ring-down analysis: settle_fraction must be in (0, 1)");
  if (!(options.threshold_fraction >= 0.0 && options.threshold_fraction < 1.0))
    throw StudyError("ring-down analysis: threshold_fraction must be in [0, 1)");
  std::size_t first = 0;
  while (first < time_s.size() && time_s[first] < 0.0) ++first;
  const std::size_t n = time_s.size() - first;
  if (n < 4) throw StudyError("ring-down analysis: fewer than 4 samples after the release");
  for (std::size_t k = 1; k < time_s.size(); ++k)
    if (!(time_s[k] > time_s[k - 1])) throw StudyError("ring-down analysis: times must increase");
  const auto t = time_s.subspan(first);
  const auto d = displacement_m.subspan(first);

  RingDown r;
  // Settled displacement: mean over the record's tail.
  const double t_settle = t.back() - options.settle_fraction * (t.back() - t.front());
  std::size_t tail = 0;
  for (std::size_t k = 0; k < n; ++k)
    if (t[k] >= t_settle) {
      for (int c = 0; c < 3; ++c) r.settled_m[c] += d[k][c];
      ++tail;
    }
  for (int c = 0; c < 3; ++c) r.settled_m[c] /= static_cast<double>(tail);
  r.static_m = std::hypot(r.settled_m[0], r.settled_m[1], r.settled_m[2]);
  if (r.static_m > 0.0) {
    for (int c = 0; c < 3; ++c) r.direction[c] = r.settled_m[c] / r.static_m;
  } else {
    double largest = 0.0;
    for (const auto& v : d)
      if (const double m = std::hypot(v[0], v[1], v[2]); m > largest) {
        largest = m;
        for (int c = 0; c < 3; ++c) r.direction[c] = v[c] / m;
      }
  }
  std::vector<double> y(n);
  double y_max = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    y[k] = 0.0;
    for (int c = 0; c < 3; ++c) y[k] += (d[k][c] - r.settled_m[c]) * r.direction[c];
    y_max = std::max(y_max, std::abs(y[k]));
  }
  const double threshold = options.threshold_fraction * y_max;

  // Lobes between zero crossings; the extreme of each, and the crossing times.
  std::vector<double> crossings;
  std::size_t lobe_start = 0;
  auto close_lobe = [&](std::size_t end) {  // samples [lobe_start, end)
    std::size_t best = lobe_start;
    for (std::size_t k = lobe_start; k < end; ++k)
      if (std::abs(y[k]) > std::abs(y[best])) best = k;
    double te = t[best], ye = y[best];
    if (best > 0 && best + 1 < n) {
      // Parabola through the three samples around the extreme, in Newton form
      // y = y0 + d01 (t - t0) + a (t - t0)(t - t1); its vertex is where
      // d01 + a (2t - t0 - t1) = 0.
      const double t0 = t[best - 1], t1 = t[best], t2 = t[best + 1];
      const double y0 = y[best - 1], y1 = y[best], y2 = y[best + 1];
      const double d01 = (y1 - y0) / (t1 - t0), d12 = (y2 - y1) / (t2 - t1);
      const double a = (d12 - d01) / (t2 - t0);
      if (a != 0.0) {
        const double tv = 0.5 * (t0 + t1) - d01 / (2.0 * a);
        if (tv > t0 && tv < t2) {
          te = tv;
          ye = y0 + d01 * (tv - t0) + a * (tv - t0) * (tv - t1);
        }
      }
    }
    r.extreme_times_s.push_back(te);
    r.extreme_values_m.push_back(ye);
  };
  for (std::size_t k = 1; k < n; ++k) {
    if ((y[k - 1] < 0.0 && y[k] >= 0.0) || (y[k - 1] > 0.0 && y[k] <= 0.0)) {
      crossings.push_back(t[k - 1] + (t[k] - t[k - 1]) * y[k - 1] / (y[k - 1] - y[k]));
      close_lobe(k);
      lobe_start = k;
    }
  }
  close_lobe(n);  // the last lobe (possibly unfinished)
  r.extreme_times_s.pop_back();
  r.extreme_values_m.pop_back();  // an unfinished lobe's extreme is not an extreme

  // Usable part: up to the first extreme below the threshold.
  std::size_t usable = 0;
  while (usable < r.extreme_values_m.size() && std::abs(r.extreme_values_m[usable]) >= threshold &&
         std::abs(r.extreme_values_m[usable]) > 0.0)
    ++usable;
  r.extreme_times_s.resize(usable);
  r.extreme_values_m.resize(usable);
  // Crossing j ends lobe j. The frequency uses the crossings that end usable lobes,
  // after the skipped ones (the end of the release lobe is as late as the release is slow).
  const std::size_t skip = static_cast<std::size_t>(std::max(0, options.skip_first_extremes));
  const std::size_t crossing_end = std::min(crossings.size(), usable);
  if (crossing_end >= skip + 2) {
    r.frequency_hz =
        static_cast<double>(crossing_end - 1 - skip) / (2.0 * (crossings[crossing_end - 1] - crossings[skip]));
  } else {
    r.frequency_hz = 0.0;
    r.frequency_not_applicable = crossings.empty()
                                     ? "the response never crosses its settled value (overdamped, or not released)"
                                     : "fewer than 2 zero crossings about the settled value above the noise threshold";
  }
  if (usable >= skip + 3) {
    // Least-squares slope of ln|y_k| against k.
    double sk = 0.0, sl = 0.0, skk = 0.0, skl = 0.0;
    const double m = static_cast<double>(usable - skip);
    for (std::size_t k = skip; k < usable; ++k) {
      const double kk = static_cast<double>(k), l = std::log(std::abs(r.extreme_values_m[k]));
      sk += kk;
      sl += l;
      skk += kk * kk;
      skl += kk * l;
    }
    const double slope = (m * skl - sk * sl) / (m * skk - sk * sk);
    r.log_decrement = -2.0 * slope;
    r.zeta = r.log_decrement / std::sqrt(4.0 * std::numbers::pi * std::numbers::pi + r.log_decrement * r.log_decrement);
  } else {
    r.zeta_not_applicable = "fewer than 3 extremes (after the release lobe) above the noise threshold: " +
                            std::string(crossings.empty() ? "no oscillation about the settled value (overdamped)"
                                                          : "too few oscillations to read a decrement");
  }
  return r;
}

}  // namespace cosim::app
