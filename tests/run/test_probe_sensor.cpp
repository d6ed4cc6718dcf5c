// The sensor chain of src/run/probe_sensor.hpp driven with synthetic signals: the
// low-pass of a step is 1 - exp(-t / tau) at the step ends, a latency shifts a known
// signal, an own rate samples at k / rate, the noise has the asked standard deviation
// and repeats with its seed, the defaults are the identity bit for bit, and the state
// round-trips through visit_state.
#include "src/run/probe_sensor.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <vector>

using namespace cosim::app;

namespace {

constexpr double kPi = std::numbers::pi;

SensorSettings settings(std::size_t components = 1) {
  SensorSettings s;
  s.components = components;
  return s;
}

// A state archive in memory: every entry by its full path.
class MemoryArchive : public cosim::state::StateArchive {
 public:
  bool reading() const override { return reading_; }
  void set_reading(bool r) { reading_ = r; }
  void begin_group(std::string_view name) override { path_.push_back(std::string(name)); }
  void end_group() override { path_.pop_back(); }
  std::size_t size(std::string_view name, std::size_t current) override {
    auto& v = ints_[key(name)];
    if (!reading_) v = {static_cast<std::int64_t>(current)};
    return static_cast<std::size_t>(v.at(0));
  }
  void doubles(std::string_view name, std::span<double> values) override {
    auto& v = doubles_[key(name)];
    if (!reading_)
      v.assign(values.begin(), values.end());
    else {
      ASSERT_EQ(v.size(), values.size()) << key(name);
      std::copy(v.begin(), v.end(), values.begin());
    }
  }
  void int64s(std::string_view name, std::span<std::int64_t> values) override {
    auto& v = ints_[key(name)];
    if (!reading_)
      v.assign(values.begin(), values.end());
    else
      std::copy(v.begin(), v.end(), values.begin());
  }
  void bytes(std::string_view name, std::span<unsigned char> values) override {
    auto& v = bytes_[key(name)];
    if (!reading_)
      v.assign(values.begin(), values.end());
    else
      std::copy(v.begin(), v.end(), values.begin());
  }

 private:
  std::string key(std::string_view name) const {
    std::string k;
    for (const auto& p : path_) k += p + "/";
    return k + std::string(name);
  }
  bool reading_ = false;
  std::vector<std::string> path_;
  std::map<std::string, std::vector<double>> doubles_;
  std::map<std::string, std::vector<std::int64_t>> ints_;
  std::map<std::string, std::vector<unsigned char>> bytes_;
};

double one(SensorSignal& s, double t) {
  double v = 0.0;
  s.sample(t, std::span(&v, 1));
  return v;
}

}  // namespace

// A unit step at t = 0+ (x = 0 at the initial state, 1 after): y(t_n) = 1 - exp(-t_n / tau)
// at every step end, for uneven steps too (the discretisation is exact for a held input).
TEST(ProbeSensor, LowPassOfAStepIsTheExponential) {
  SensorSettings s = settings();
  s.low_pass_hz = 20.0;
  const double tau = 1.0 / (2.0 * kPi * 20.0);
  SensorSignal sensor(s, 1e-4, 0.1);
  const double zero = 0.0, unit = 1.0;
  sensor.advance(0.0, std::span(&zero, 1));
  double t = 0.0;
  for (int n = 1; n <= 1000; ++n) {
    t += n % 3 == 0 ? 0.5e-4 : 1e-4;  // uneven steps
    sensor.advance(t, std::span(&unit, 1));
    const double expected = 1.0 - std::exp(-t / tau);
    ASSERT_NEAR(one(sensor, t), expected, 1e-9 * expected) << "t = " << t;
  }
}

// latency L: the recorded signal is x(t - L) (a ramp, linear between step ends, is
// interpolated exactly), and the initial value before t = L.
TEST(ProbeSensor, LatencyShiftsTheSignal) {
  SensorSettings s = settings();
  s.latency_s = 2.5e-3;
  const double dt = 1e-4;
  SensorSignal sensor(s, dt, 0.1);
  auto x = [](double t) { return 3.0 + 40.0 * t; };
  for (int n = 0; n <= 500; ++n) {
    const double t = n * dt, v = x(t);
    sensor.advance(t, std::span(&v, 1));
    const double expected = t < s.latency_s ? x(0.0) : x(t - s.latency_s);
    ASSERT_NEAR(one(sensor, t), expected, 1e-12) << "t = " << t;
    // Between step ends too.
    if (n > 0) {
      double mid = 0.0;
      sensor.delayed(t - 0.3 * dt, std::span(&mid, 1));
      const double tm = t - 0.3 * dt;
      ASSERT_NEAR(mid, tm < s.latency_s ? x(0.0) : x(tm - s.latency_s), 1e-12);
    }
  }
}

// rate_hz: samples at exactly k / rate on the sensor's own axis, values interpolated
// between the step ends around them (exact for a ramp).
TEST(ProbeSensor, OwnRateSamplesAtKOverRate) {
  SensorSettings s = settings();
  s.rate_hz = 240.0;
  SensorSignal sensor(s, 7e-5, 0.05);
  double t = 0.0;
  const double v0 = 0.0;
  sensor.advance(0.0, std::span(&v0, 1));
  while (t < 0.05) {
    t = std::min(0.05, t + 7e-5);
    const double v = 2.0 * t;
    sensor.advance(t, std::span(&v, 1));
  }
  const auto& time = sensor.record_time();
  ASSERT_EQ(time.size(), 13u);  // k = 0 .. 12: 12 / 240 = 0.05
  for (std::size_t k = 0; k < time.size(); ++k) {
    EXPECT_EQ(time[k], static_cast<double>(k) / 240.0);
    EXPECT_NEAR(sensor.record_values()[k], 2.0 * time[k], 1e-12);
  }
}

// noise_m: standard deviation within 5 % over 10^4 samples, mean near 0, the same seed
// gives the same record, another seed another.
TEST(ProbeSensor, NoiseIsSeededGaussian) {
  auto record = [](std::uint64_t seed) {
    SensorSettings s = settings(3);
    s.noise_std = 2e-4;
    s.seed = seed;
    SensorSignal sensor(s, 1e-3, 10.0);
    const double x[3] = {0.1, 0.2, 0.3};
    std::vector<double> out;
    for (int n = 0; n < 10000; ++n) {
      sensor.advance(n * 1e-3, x);
      double v[3];
      sensor.sample(n * 1e-3, v);
      out.push_back(v[0] - 0.1);
    }
    return out;
  };
  const std::vector<double> a = record(7), b = record(7), c = record(8);
  double sum = 0.0, sq = 0.0;
  for (double v : a) sum += v, sq += v * v;
  const double mean = sum / a.size(), std = std::sqrt(sq / a.size() - mean * mean);
  EXPECT_NEAR(std, 2e-4, 0.05 * 2e-4);
  EXPECT_LT(std::abs(mean), 4.0 * 2e-4 / std::sqrt(1e4));
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  EXPECT_NE(name_seed("tip"), name_seed("root"));
}

// Every setting at its default: the signal itself, bit for bit (negative zero included).
TEST(ProbeSensor, DefaultsAreTheIdentity) {
  SensorSignal sensor(settings(3), 1e-4, 1.0);
  for (int n = 0; n < 100; ++n) {
    const double x[3] = {-0.0, std::sin(n * 0.37) * 1e-3, 1.0 / (n + 3.0)};
    sensor.advance(n * 1.3e-4, x);
    double y[3];
    sensor.sample(n * 1.3e-4, y);
    for (int c = 0; c < 3; ++c) ASSERT_EQ(std::signbit(y[c]), std::signbit(x[c]));
    ASSERT_TRUE(std::equal(x, x + 3, y));
  }
}

// Saved halfway and restored into a fresh sensor: it goes on exactly as the original
// (filter, latency buffer, generator, own clock and record).
TEST(ProbeSensor, StateRoundTripsThroughVisitState) {
  SensorSettings s = settings(2);
  s.low_pass_hz = 50.0;
  s.latency_s = 1e-3;
  s.noise_std = 1e-3;
  s.rate_hz = 1000.0;
  s.seed = 42;
  auto feed = [](SensorSignal& sensor, int from, int to) {
    std::vector<double> out;
    for (int n = from; n < to; ++n) {
      const double t = n * 3e-5, x[2] = {std::sin(300.0 * t), std::cos(200.0 * t)};
      sensor.advance(t, x);
      double y[2];
      sensor.sample(t, y);
      out.insert(out.end(), y, y + 2);
    }
    return out;
  };
  SensorSignal original(s, 3e-5, 0.1);
  feed(original, 0, 1500);
  MemoryArchive archive;
  original.visit_state(archive);
  archive.set_reading(true);
  SensorSignal restored(s, 6e-5, 0.1);  // another first step: the ring is resized on restore
  restored.visit_state(archive);
  EXPECT_EQ(feed(original, 1500, 3000), feed(restored, 1500, 3000));
  EXPECT_EQ(original.record_time(), restored.record_time());
  EXPECT_EQ(original.record_values(), restored.record_values());
  EXPECT_EQ(original.record_time().size(), 90u);  // 0 .. 89 ms
}
