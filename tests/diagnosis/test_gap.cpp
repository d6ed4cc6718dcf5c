// The gap of a compared pair (src/diagnosis/gap.hpp) on analytic records: an exact
// SDOF step release as the measurement, and simulations that differ from it by a
// known effect (a 22 Hz component from 0.3 s, another damping ratio, a larger static
// deflection, nothing). Each effect must land in the window, band and feature it
// belongs to, with the onset where it starts and the noise level the record has.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <functional>
#include <numbers>
#include <random>
#include <vector>

#include "src/diagnosis/gap.hpp"
#include "src/studies/study_input.hpp"

namespace cosim::app::diagnosis {
namespace {

using std::numbers::pi;

// Exact SDOF response to a suddenly applied load, static deflection s along -z:
// x(t) = s (1 - e^{-zeta w t} (cos wd t + zeta w / wd sin wd t)), wd = 2 pi f.
double step_release(double t, double s, double f_hz, double zeta) {
  if (t < 0.0) return 0.0;
  const double wd = 2 * pi * f_hz, w = wd / std::sqrt(1 - zeta * zeta);
  return s * (1 - std::exp(-zeta * w * t) * (std::cos(wd * t) + zeta * w / wd * std::sin(wd * t)));
}

constexpr double kRate = 200.0;  // samples per second
constexpr double kNoise = 2e-5;  // m, per component

struct Pair {
  MeasuredChannel record;
  ComparedRecord compared;
};

// Measured: 10 mm, 5 Hz, zeta 0.03 along -z with white noise on x and z (2 s before the
// release, 3 s after); simulated: `simulated(t)` (z), noise-free, x = 0.
Pair make_pair(const std::function<double(double)>& simulated, double noise = kNoise) {
  Pair p;
  p.record.file = "measured.csv";
  p.record.components = {true, false, true};
  std::mt19937_64 rng(2026);
  std::normal_distribution<double> n(0.0, noise);
  for (int k = -400; k <= 600; ++k) {
    const double t = k / kRate;
    p.record.time_s.push_back(t);
    p.record.displacement_m.push_back(
        {noise > 0 ? n(rng) : 0.0, 0.0, -step_release(t, 0.01, 5.0, 0.03) + (noise > 0 ? n(rng) : 0.0)});
  }
  // The pair from 0.1 s before the release, as the evaluation compares it.
  for (std::size_t k = 0; k < p.record.time_s.size(); ++k) {
    const double t = p.record.time_s[k];
    if (t < -0.1) continue;
    p.compared.time_s.push_back(t);
    p.compared.measured_m.push_back(p.record.displacement_m[k]);
    p.compared.simulated_m.push_back({0.0, 0.0, simulated(t)});
  }
  double sum = 0.0;
  for (std::size_t k = 0; k < p.compared.time_s.size(); ++k)
    for (int c = 0; c < 3; ++c) sum += std::pow(p.compared.simulated_m[k][c] - p.compared.measured_m[k][c], 2);
  p.compared.rms_m = std::sqrt(sum / static_cast<double>(p.compared.time_s.size()));
  p.compared.measured_ring_down = analyse_ring_down(p.compared.time_s, p.compared.measured_m);
  p.compared.simulated_ring_down = analyse_ring_down(p.compared.time_s, p.compared.simulated_m);
  return p;
}

const GapFeature& feature(const Gap& g, const std::string& name) {
  for (const GapFeature& f : g.features)
    if (f.name == name) return f;
  throw std::runtime_error("no feature " + name);
}

double window_share(const Gap& g, const std::string& name) {
  for (const GapPart& w : g.windows)
    if (w.name == name) return w.share;
  return 0.0;
}

TEST(Gap, AComponentAt22HzFromAGivenTimeIsFoundInBandTimeAndOnset) {
  // 0.5 mm at 22 Hz from 0.3 s: far above the noise (2e-5 m), above mode 1 (5 Hz).
  const Pair p = make_pair([](double t) {
    return -step_release(t, 0.01, 5.0, 0.03) + (t >= 0.3 ? 5e-4 * std::sin(2 * pi * 22.0 * (t - 0.3)) : 0.0);
  });
  const Gap g = analyse_gap(p.compared, p.record);
  EXPECT_NEAR(g.f1_hz, 5.0, 0.05);
  // The FFT grid of 600 samples zero-padded to 2048 at 200 Hz: 0.098 Hz bins.
  EXPECT_NEAR(g.peak_frequency_hz, 22.0, 0.1);
  EXPECT_EQ(g.largest_band, "above mode 1");
  ASSERT_EQ(g.bands.size(), 3u);
  EXPECT_GT(g.bands[2].share, 0.95);
  ASSERT_TRUE(g.onset_s.has_value());
  // |r| first exceeds 3 sqrt(2) sigma = 8.5e-5 m where 5e-4 |sin| does: within 1 ms of 0.3 s.
  EXPECT_NEAR(*g.onset_s, 0.3, 0.01);
  EXPECT_FALSE(g.within_noise);
  // The component runs to the end: most of it after the first lobe.
  EXPECT_LT(window_share(g, "release"), 0.05);
  // Noise from the 400 samples before the release (second differences): within 15%.
  EXPECT_NEAR(g.noise_m, kNoise, 0.15 * kNoise);
  EXPECT_NE(g.noise_source.find("before the release"), std::string::npos);
}

TEST(Gap, ADifferentDampingRatioShowsInDecayAndRingDown) {
  const Pair p = make_pair([](double t) { return -step_release(t, 0.01, 5.0, 0.06); });
  const Gap g = analyse_gap(p.compared, p.record);
  const GapFeature& decay = feature(g, "decay");
  ASSERT_TRUE(decay.relative().has_value());
  EXPECT_NEAR(*decay.measured, 0.03, 0.003);
  EXPECT_NEAR(*decay.simulated, 0.06, 0.003);
  EXPECT_EQ(g.largest_feature, "decay");
  EXPECT_EQ(g.largest_window, "ringdown");
  EXPECT_EQ(g.largest_band, "mode 1");
  EXPECT_NEAR(*feature(g, "frequency").relative(), 0.0, 0.01);
  EXPECT_NEAR(*feature(g, "static_offset").relative(), 0.0, 0.01);
}

TEST(Gap, ALargerStaticDeflectionShowsAsStaticOffsetBelowMode1) {
  // 12% more deflection and the same dynamics: r(t) = 0.12 x(t), a near-DC residual
  // (zeta = 0.03 rings for the whole record, so the window is the ring-down's).
  const Pair p = make_pair([](double t) { return -step_release(t, 0.0112, 5.0, 0.03); });
  const Gap g = analyse_gap(p.compared, p.record);
  EXPECT_NEAR(*feature(g, "static_offset").relative(), 0.12, 0.005);
  EXPECT_NEAR(*feature(g, "first_peak").relative(), 0.12, 0.01);
  EXPECT_NEAR(*feature(g, "frequency").relative(), 0.0, 0.01);
  EXPECT_EQ(g.largest_band, "below mode 1");
  // r(t) = 0.12 x(t): its RMS is 0.12 of the response's (about 10 mm), well above noise.
  EXPECT_NEAR(g.rms_m, 1.2e-3, 0.15e-3);
}

TEST(Gap, TheMeasurementWithoutItsNoiseIsWithinNoise) {
  const Pair p = make_pair([](double t) { return -step_release(t, 0.01, 5.0, 0.03); });
  const Gap g = analyse_gap(p.compared, p.record);
  EXPECT_TRUE(g.within_noise) << "rms " << g.rms_m << ", noise " << g.noise_m;
  EXPECT_FALSE(g.onset_s.has_value()) << *g.onset_s;
  // Noise of two components: rms ~ sqrt(2) sigma.
  EXPECT_NEAR(g.rms_m, std::sqrt(2.0) * kNoise, 0.1 * kNoise);
  // A 3% offset of 10 mm is 15 times the noise: a gap.
  const Pair q = make_pair([](double t) { return -step_release(t, 0.0103, 5.0, 0.03); });
  EXPECT_FALSE(analyse_gap(q.compared, q.record).within_noise);
}

TEST(Gap, RefusesTooShortPairsAndBadOptions) {
  Pair p = make_pair([](double t) { return -step_release(t, 0.01, 5.0, 0.03); });
  GapOptions bad;
  bad.noise_factor = 0.0;
  EXPECT_THROW(analyse_gap(p.compared, p.record, bad), InvalidStudyInput);
  bad = {};
  bad.onset_samples = 0;
  EXPECT_THROW(analyse_gap(p.compared, p.record, bad), InvalidStudyInput);
  ComparedRecord short_pair = p.compared;
  while (short_pair.time_s.size() > 25) {  // 20 before the release, 5 after
    short_pair.time_s.pop_back();
    short_pair.measured_m.pop_back();
    short_pair.simulated_m.pop_back();
  }
  EXPECT_THROW(analyse_gap(short_pair, p.record), StudyError);
}

}  // namespace
}  // namespace cosim::app::diagnosis
