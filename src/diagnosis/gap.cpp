#include "src/diagnosis/gap.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>

#include "src/studies/study_input.hpp"

namespace cosim::app::diagnosis {

namespace {

using Vec = std::array<double, 3>;

double dot(const Vec& a, const Vec& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

// Iterative radix-2 Cooley-Tukey FFT in place (Cooley & Tukey 1965); size a power of 2.
void fft(std::vector<std::complex<double>>& a) {
  const std::size_t n = a.size();
  for (std::size_t i = 1, j = 0; i < n; ++i) {
    std::size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) std::swap(a[i], a[j]);
  }
  for (std::size_t len = 2; len <= n; len <<= 1) {
    const double angle = -2.0 * std::numbers::pi / static_cast<double>(len);
    const std::complex<double> w_len(std::cos(angle), std::sin(angle));
    for (std::size_t i = 0; i < n; i += len) {
      std::complex<double> w(1.0, 0.0);
      for (std::size_t j = 0; j < len / 2; ++j) {
        const std::complex<double> u = a[i + j], v = a[i + j + len / 2] * w;
        a[i + j] = u + v;
        a[i + j + len / 2] = u - v;
        w *= w_len;
      }
    }
  }
}

// Second-difference noise estimate of samples [begin, end) of each compared
// component: sigma^2 = mean((x_{k+1} - 2 x_k + x_{k-1})^2) / 6 (white noise of
// variance s^2 gives a second difference of variance 6 s^2).
std::optional<double> second_difference_sigma(const std::vector<Vec>& d, std::size_t begin, std::size_t end,
                                              const std::array<bool, 3>& components) {
  if (end < begin + 5) return std::nullopt;
  double sum = 0.0;
  int count = 0;
  for (int c = 0; c < 3; ++c) {
    if (!components[c]) continue;
    double s = 0.0;
    for (std::size_t k = begin + 1; k + 1 < end; ++k) {
      const double dd = d[k + 1][c] - 2.0 * d[k][c] + d[k - 1][c];
      s += dd * dd;
    }
    sum += s / (6.0 * static_cast<double>(end - begin - 2));
    ++count;
  }
  return count ? std::optional<double>(std::sqrt(sum / count)) : std::nullopt;
}

}  // namespace

std::optional<double> GapFeature::difference() const {
  if (!measured || !simulated) return std::nullopt;
  return *simulated - *measured;
}

std::optional<double> GapFeature::relative() const {
  const auto d = difference();
  if (!d || *measured == 0.0) return std::nullopt;
  return *d / std::abs(*measured);
}

Gap analyse_gap(const ComparedRecord& pair, const MeasuredChannel& record, const GapOptions& o) {
  if (!(o.noise_factor > 0.0 && std::isfinite(o.noise_factor)))
    throw InvalidStudyInput("noise_factor", "must be finite and > 0");
  if (o.onset_samples < 1) throw InvalidStudyInput("onset_samples", "must be >= 1");
  const std::vector<double>& t = pair.time_s;
  const std::size_t n = t.size();
  std::size_t first = 0;  // first sample at or after the release
  while (first < n && t[first] < 0.0) ++first;
  if (n - first < 8) {
    ErrorContext where;
    where.file = record.file;
    throw StudyError(where, "fewer than 8 compared samples after the release");
  }
  const int compared = static_cast<int>(std::count(record.components.begin(), record.components.end(), true));
  std::vector<double> r2(n);  // |r_k|^2
  std::vector<Vec> r(n);
  for (std::size_t k = 0; k < n; ++k) {
    for (int c = 0; c < 3; ++c) r[k][c] = pair.simulated_m[k][c] - pair.measured_m[k][c];
    r2[k] = dot(r[k], r[k]);
  }
  Gap g;
  double total = 0.0;
  for (std::size_t k = first; k < n; ++k) total += r2[k];
  g.rms_m = std::sqrt(total / static_cast<double>(n - first));

  // Noise: the record's own samples before the release, else the settled tail.
  {
    std::size_t release = 0;
    while (release < record.time_s.size() && record.time_s[release] < 0.0) ++release;
    if (const auto s = second_difference_sigma(record.displacement_m, 0, release, record.components)) {
      g.noise_m = *s;
      g.noise_source = "before the release (" + std::to_string(release) + " samples)";
    } else {
      const std::size_t tail = record.time_s.size() - std::max<std::size_t>(5, record.time_s.size() / 5);
      g.noise_m =
          second_difference_sigma(record.displacement_m, tail, record.time_s.size(), record.components).value_or(0.0);
      g.noise_source = "settled tail (" + std::to_string(record.time_s.size() - tail) + " samples)";
    }
  }

  // Windows from the measured ring-down.
  const RingDown& m = pair.measured_ring_down;
  const RingDown& s = pair.simulated_ring_down;
  g.f1_hz = m.frequency_hz > 0.0 ? m.frequency_hz : (s.frequency_hz > 0.0 ? s.frequency_hz : 0.0);
  const double t_end = t.back();
  double release_end = 0.1 * t_end, ringdown_end = release_end;
  if (m.frequency_hz > 0.0 && !m.extreme_times_s.empty()) {
    const double quarter = 0.25 / m.frequency_hz;
    release_end = std::min(t_end, m.extreme_times_s.front() + quarter);
    ringdown_end = std::min(t_end, std::max(release_end, m.extreme_times_s.back() + quarter));
  }
  struct Range {
    const char* name;
    double a, b;
    bool closed_left;
  };
  const Range ranges[] = {{"before", t.front(), 0.0, true},
                          {"release", 0.0, release_end, true},
                          {"ringdown", release_end, ringdown_end, false},
                          {"settled", ringdown_end, t_end, false}};
  for (const Range& w : ranges) {
    GapPart part{w.name, w.a, w.b, 0.0, 0.0};
    double sum = 0.0;
    std::size_t count = 0;
    for (std::size_t k = 0; k < n; ++k) {
      const bool in = std::string(w.name) == "before"
                          ? t[k] < 0.0
                          : ((w.closed_left ? t[k] >= w.a : t[k] > w.a) && t[k] <= w.b && t[k] >= 0.0);
      if (!in) continue;
      sum += r2[k];
      ++count;
    }
    if (count == 0) continue;
    part.rms_m = std::sqrt(sum / static_cast<double>(count));
    part.share = std::string(w.name) == "before" || total == 0.0 ? 0.0 : sum / total;
    g.windows.push_back(part);
  }

  // Bands: the residual after the release on a uniform grid at the median spacing.
  {
    std::vector<double> spacing;
    for (std::size_t k = first + 1; k < n; ++k) spacing.push_back(t[k] - t[k - 1]);
    std::nth_element(spacing.begin(), spacing.begin() + static_cast<long>(spacing.size() / 2), spacing.end());
    const double dt = spacing[spacing.size() / 2];
    const std::size_t samples = static_cast<std::size_t>(std::floor((t_end - t[first]) / dt)) + 1;
    std::size_t size = 1;
    while (size < 2 * samples) size <<= 1;
    std::vector<double> power(size / 2 + 1, 0.0);
    for (int c = 0; c < 3; ++c) {
      if (!record.components[c]) continue;
      std::vector<std::complex<double>> x(size, 0.0);
      std::size_t k = first;
      for (std::size_t i = 0; i < samples; ++i) {
        const double ti = t[first] + static_cast<double>(i) * dt;
        while (k + 1 < n && t[k + 1] < ti) ++k;
        const double w = k + 1 < n ? std::clamp((ti - t[k]) / (t[k + 1] - t[k]), 0.0, 1.0) : 0.0;
        x[i] = k + 1 < n ? (1.0 - w) * r[k][c] + w * r[k + 1][c] : r[k][c];
      }
      fft(x);
      for (std::size_t j = 0; j <= size / 2; ++j) power[j] += std::norm(x[j]) * ((j == 0 || j == size / 2) ? 1.0 : 2.0);
    }
    const double df = 1.0 / (static_cast<double>(size) * dt), nyquist = 0.5 / dt;
    double all = 0.0, peak = -1.0;
    for (std::size_t j = 0; j < power.size(); ++j) {
      all += power[j];
      if (j > 0 && power[j] > peak) {
        peak = power[j];
        g.peak_frequency_hz = static_cast<double>(j) * df;
      }
    }
    std::vector<std::pair<const char*, std::array<double, 2>>> bands;
    if (g.f1_hz > 0.0)
      bands = {{"below mode 1", {0.0, 0.5 * g.f1_hz}},
               {"mode 1", {0.5 * g.f1_hz, 1.5 * g.f1_hz}},
               {"above mode 1", {1.5 * g.f1_hz, nyquist}}};
    else
      bands = {{"all", {0.0, nyquist}}};
    for (std::size_t b = 0; b < bands.size(); ++b) {
      const auto [lo, hi] = bands[b].second;
      double sum = 0.0;
      for (std::size_t j = 0; j < power.size(); ++j) {
        const double f = static_cast<double>(j) * df;
        if (f >= lo && (f < hi || b + 1 == bands.size())) sum += power[j];
      }
      // Parseval: the band's share of the residual's energy; its RMS content on the grid.
      const double share = all > 0.0 ? sum / all : 0.0;
      g.bands.push_back({bands[b].first, lo, hi, g.rms_m * std::sqrt(share), share});
    }
  }

  // Features.
  const Vec e = m.direction;
  auto first_peak = [&](const std::vector<Vec>& d) {
    double best = 0.0;
    for (std::size_t k = first; k < n && t[k] <= release_end; ++k) best = std::max(best, dot(d[k], e));
    return best;
  };
  auto optional_of = [](double v, const std::string& why) {
    return why.empty() ? std::optional<double>(v) : std::nullopt;
  };
  g.features.push_back({"static_offset", "m", dot(m.settled_m, e), dot(s.settled_m, e), ""});
  g.features.push_back({"frequency", "Hz", optional_of(m.frequency_hz, m.frequency_not_applicable),
                        optional_of(s.frequency_hz, s.frequency_not_applicable),
                        m.frequency_not_applicable.empty() ? s.frequency_not_applicable : m.frequency_not_applicable});
  g.features.push_back({"decay", "zeta", optional_of(m.zeta, m.zeta_not_applicable),
                        optional_of(s.zeta, s.zeta_not_applicable),
                        m.zeta_not_applicable.empty() ? s.zeta_not_applicable : m.zeta_not_applicable});
  g.features.push_back({"first_peak", "m", first_peak(pair.measured_m), first_peak(pair.simulated_m), ""});

  // Where the most is.
  double best = -1.0;
  for (const GapPart& w : g.windows)
    if (w.name != "before" && w.share > best) {
      best = w.share;
      g.largest_window = w.name;
    }
  best = -1.0;
  for (const GapPart& b : g.bands)
    if (b.share > best) {
      best = b.share;
      g.largest_band = b.name;
    }
  best = -1.0;
  for (const GapFeature& f : g.features)
    if (const auto rel = f.relative(); rel && std::abs(*rel) > best) {
      best = std::abs(*rel);
      g.largest_feature = f.name;
    }

  // Onset: |r| beyond the noise band for onset_samples consecutive samples.
  const double band = o.noise_factor * std::sqrt(static_cast<double>(std::max(compared, 1))) * g.noise_m;
  int run = 0;
  for (std::size_t k = first; k < n; ++k) {
    run = std::sqrt(r2[k]) > band ? run + 1 : 0;
    if (run == o.onset_samples) {
      g.onset_s = t[k + 1 - static_cast<std::size_t>(o.onset_samples)];
      break;
    }
  }
  g.within_noise = g.rms_m <= o.noise_factor * g.noise_m;
  return g;
}

}  // namespace cosim::app::diagnosis
