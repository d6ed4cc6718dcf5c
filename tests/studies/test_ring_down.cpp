// Ring-down analysis (src/studies/ring_down.hpp) on analytic damped sinusoids.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "src/studies/ring_down.hpp"
#include "src/studies/study_input.hpp"

namespace cosim::app {
namespace {

using std::numbers::pi;

struct Record {
  std::vector<double> t;
  std::vector<std::array<double, 3>> d;
};

// A step release along `e`: d(t) = e (s - s e^{-zeta w t} (cos wd t + zeta w / wd sin wd t)),
// the exact SDOF response to a suddenly applied load (0 before t = 0), sampled at `rate`.
Record step_release(double s, double f_hz, double zeta, double rate, double t_end, double noise = 0.0) {
  const double w = 2 * pi * f_hz / std::sqrt(1 - zeta * zeta);  // undamped w, so that wd = 2 pi f
  const double wd = 2 * pi * f_hz;
  const std::array<double, 3> e{0.6, 0.0, -0.8};
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, noise);
  Record r;
  for (double t = -0.2; t <= t_end; t += 1.0 / rate) {
    const double x =
        t < 0 ? 0.0 : s * (1 - std::exp(-zeta * w * t) * (std::cos(wd * t) + zeta * w / wd * std::sin(wd * t)));
    r.t.push_back(t);
    r.d.push_back(
        {e[0] * x + (noise > 0 ? n(rng) : 0.0), noise > 0 ? n(rng) : 0.0, e[2] * x + (noise > 0 ? n(rng) : 0.0)});
  }
  return r;
}

TEST(RingDown, ReadsFrequencyZetaAndStaticOfAnExactStepRelease) {
  // 100 Hz sampling of a 7.75 Hz ring-down, as the motion capture of data/realbeam.
  const Record r = step_release(0.0066, 7.75, 0.057, 100.0, 4.0);
  const RingDown a = analyse_ring_down(r.t, r.d);
  ASSERT_TRUE(a.frequency_not_applicable.empty()) << a.frequency_not_applicable;
  ASSERT_TRUE(a.zeta_not_applicable.empty()) << a.zeta_not_applicable;
  EXPECT_NEAR(a.frequency_hz, 7.75, 0.005 * 7.75);
  EXPECT_NEAR(a.zeta, 0.057, 0.03 * 0.057);
  EXPECT_NEAR(a.static_m, 0.0066, 0.002 * 0.0066);
  EXPECT_NEAR(a.direction[0], 0.6, 1e-6);
  EXPECT_NEAR(a.direction[2], -0.8, 1e-6);
  EXPECT_GE(a.extreme_values_m.size(), 10u);
}

TEST(RingDown, ToleratesMeasurementNoise) {
  // 0.05 mm noise per component, as a motion-capture system's.
  const Record r = step_release(0.0066, 7.75, 0.057, 100.0, 4.0, 5e-5);
  const RingDown a = analyse_ring_down(r.t, r.d);
  EXPECT_NEAR(a.frequency_hz, 7.75, 0.01 * 7.75);
  EXPECT_NEAR(a.zeta, 0.057, 0.1 * 0.057);
  EXPECT_NEAR(a.static_m, 0.0066, 0.01 * 0.0066);
}

TEST(RingDown, SaysWhyAnOverdampedResponseHasNoDecrement) {
  const Record r = step_release(0.01, 5.0, 0.999, 200.0, 2.0);  // zeta ~ 1: creeps to the static value
  Record over = r;
  for (std::size_t k = 0; k < r.t.size(); ++k) {
    const double t = r.t[k];
    const double x = t < 0 ? 0.0 : 0.01 * (1 - std::exp(-20 * t) * (1 + 20 * t));  // critically damped
    over.d[k] = {0.0, x, 0.0};
  }
  const RingDown a = analyse_ring_down(over.t, over.d);
  EXPECT_NEAR(a.static_m, 0.01, 1e-6);
  EXPECT_EQ(a.zeta, 0.0);
  EXPECT_FALSE(a.zeta_not_applicable.empty());
  EXPECT_FALSE(a.frequency_not_applicable.empty());
}

TEST(RingDown, RejectsBadInput) {
  std::vector<double> t{0.0, 0.1, 0.1, 0.3, 0.4};
  std::vector<std::array<double, 3>> d(5, {0.0, 0.0, 0.0});
  EXPECT_THROW(analyse_ring_down(t, d), StudyError);  // times do not increase
  t = {0.0, 0.1, 0.2};
  d.resize(3);
  EXPECT_THROW(analyse_ring_down(t, d), StudyError);  // too short
  d.resize(2);
  EXPECT_THROW(analyse_ring_down(t, d), StudyError);  // sizes differ
}

}  // namespace
}  // namespace cosim::app
