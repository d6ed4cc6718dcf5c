// Motion profiles against their closed forms: the paper's step commands (Table 7),
// trapezoidal ramps (area), jerk-limited S-curves (continuity, bounds), validation.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "rigid/error.hpp"
#include "rigid/motion_profile.hpp"

namespace cosim::rigid {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(MotionProfile, RpmConversion) {
  EXPECT_NEAR(rpm_to_rad_per_s(20.0), 2.0 * kPi / 3.0, 1e-15);  // 20 rpm = 2.0944 rad/s
  EXPECT_NEAR(rad_per_s_to_rpm(rpm_to_rad_per_s(20.0)), 20.0, 1e-13);
}

TEST(MotionProfile, ConstantAndDefault) {
  const MotionProfile zero;
  EXPECT_EQ(zero.value(3.0), 0.0);
  EXPECT_EQ(zero.integral(3.0), 0.0);
  const MotionProfile c = MotionProfile::constant(0.5);
  EXPECT_EQ(c.value(2.0), 0.5);
  EXPECT_DOUBLE_EQ(c.integral(2.0), 1.0);
  EXPECT_EQ(c.derivative(2.0), 0.0);
}

// Table 7: pallet 0.457 m/s for 0 <= t < 1.19 s, then 0.254 m/s.
TEST(MotionProfile, StepConveyorPositionAtTwoSeconds) {
  const MotionProfile p = MotionProfile::steps({{0.0, 0.457}, {1.19, 0.254}});
  EXPECT_EQ(p.kind(), ProfileKind::Step);
  EXPECT_NEAR(p.integral(2.0), 0.457 * 1.19 + 0.254 * 0.81, 1e-12);
  EXPECT_NEAR(p.integral(1.0), 0.457, 1e-12);
  EXPECT_NEAR(p.integral(1.19), 0.457 * 1.19, 1e-12);
  EXPECT_EQ(p.value(0.0), 0.457);
  EXPECT_EQ(p.value(1.189999), 0.457);
  EXPECT_EQ(p.value(1.19), 0.254);  // right-continuous
  EXPECT_EQ(p.value(2.5), 0.254);
  EXPECT_EQ(p.derivative(1.19), 0.0);  // regular part only
  EXPECT_EQ(p.ramp_duration(1), 0.0);
}

// Table 7: drums at rest, then 20 rpm from 0.75 s.
TEST(MotionProfile, StepDrumAngle) {
  const double w = rpm_to_rad_per_s(20.0);
  const MotionProfile p = MotionProfile::steps({{0.0, 0.0}, {0.75, w}});
  EXPECT_EQ(p.value(0.5), 0.0);
  EXPECT_EQ(p.integral(0.5), 0.0);
  EXPECT_EQ(p.value(0.75), w);
  for (double t : {0.75, 1.0, 2.0, 3.0}) {
    EXPECT_NEAR(p.integral(t), w * (t - 0.75), 1e-12) << t;
  }
  // initial_value before the first level.
  const MotionProfile q = MotionProfile::steps({{0.75, w}}, 0.1);
  EXPECT_NEAR(q.integral(0.5), 0.05, 1e-15);
  EXPECT_NEAR(q.integral(1.75), 0.075 + w, 1e-12);
}

TEST(MotionProfile, TrapezoidArea) {
  // 0 -> 2 from 0.1 s at 5 m/s^2 (0.4 s), then 2 -> -1 from 1.0 s (0.6 s).
  const MotionProfile p = MotionProfile::trapezoidal({{0.1, 2.0}, {1.0, -1.0}}, 5.0);
  EXPECT_NEAR(p.ramp_duration(0), 0.4, 1e-15);
  EXPECT_NEAR(p.ramp_duration(1), 0.6, 1e-15);
  EXPECT_EQ(p.integral(0.1), 0.0);
  EXPECT_NEAR(p.integral(0.5), 0.5 * 2.0 * 0.4, 1e-12);                // triangle
  EXPECT_NEAR(p.integral(1.0), 0.4 + 2.0 * 0.5, 1e-12);                // + held level
  EXPECT_NEAR(p.integral(1.6), 1.4 + 0.5 * (2.0 - 1.0) * 0.6, 1e-12);  // ramp area
  EXPECT_NEAR(p.integral(2.0), 1.7 - 1.0 * 0.4, 1e-12);
  EXPECT_NEAR(p.value(0.3), 1.0, 1e-12);
  EXPECT_EQ(p.derivative(0.3), 5.0);
  EXPECT_EQ(p.derivative(1.3), -5.0);
  EXPECT_EQ(p.derivative(1.7), 0.0);
  EXPECT_NEAR(p.value(1.3), 0.5, 1e-12);
  // Area inside the ramp: v0 tau + a tau^2 / 2.
  EXPECT_NEAR(p.integral(0.3) - p.integral(0.1), 0.5 * 5.0 * 0.04, 1e-12);
  // Continuity of value at the ramp ends.
  for (double tb : {0.1, 0.5, 1.0, 1.6}) {
    const double e = 1e-9;
    EXPECT_LE(std::abs(p.value(tb + e) - p.value(tb - e)), 2 * e * 5.0 + 1e-12) << tb;
    EXPECT_LE(std::abs(p.integral(tb + e) - p.integral(tb - e)), 2 * e * 2.0 + 1e-12) << tb;
  }
}

// Exact integral of a piecewise quadratic by Simpson's rule on each smooth piece.
double simpson(const MotionProfile& p, double a, double b) {
  return (b - a) / 6.0 * (p.value(a) + 4.0 * p.value(0.5 * (a + b)) + p.value(b));
}

TEST(MotionProfile, SCurveContinuityAndBounds) {
  const double a_max = 2.0, j_max = 10.0;
  // Full ramp (|dv| >= a^2/j = 0.4), full ramp down, triangular ramp (|dv| < 0.4).
  const MotionProfile p = MotionProfile::s_curve({{0.2, 1.5}, {2.0, 0.3}, {3.5, 0.31}}, a_max, j_max, 0.0);
  EXPECT_NEAR(p.ramp_duration(0), 1.5 / 2.0 + 2.0 / 10.0, 1e-15);
  EXPECT_NEAR(p.ramp_duration(1), 1.2 / 2.0 + 2.0 / 10.0, 1e-15);
  EXPECT_NEAR(p.ramp_duration(2), 2.0 * std::sqrt(0.01 / 10.0), 1e-15);

  // Phase boundaries of each ramp: t0, t0 + tj, t0 + T - tj, t0 + T.
  std::vector<double> bounds;
  const double starts[3] = {0.2, 2.0, 3.5};
  const double tjs[3] = {0.2, 0.2, std::sqrt(0.01 / 10.0)};
  for (int i = 0; i < 3; ++i) {
    const double T = p.ramp_duration(i);
    for (double tb : {starts[i], starts[i] + tjs[i], starts[i] + T - tjs[i], starts[i] + T}) {
      bounds.push_back(tb);
    }
  }
  const double e = 1e-9;
  for (double tb : bounds) {
    // Lipschitz bounds plus 1e-12: no jump in integral, value or acceleration.
    EXPECT_LE(std::abs(p.integral(tb + e) - p.integral(tb - e)), 2 * e * 1.5 + 1e-12) << tb;
    EXPECT_LE(std::abs(p.value(tb + e) - p.value(tb - e)), 2 * e * a_max + 1e-12) << tb;
    EXPECT_LE(std::abs(p.derivative(tb + e) - p.derivative(tb - e)), 2 * e * j_max + 1e-12) << tb;
  }
  // Bounds on a dense grid: |a| <= a_max, |jerk| <= j_max, and the finite-difference
  // jerk of the acceleration stays within j_max.
  const double h = 1e-4;
  double peak_a = 0.0, peak_j = 0.0, peak_fd_j = 0.0;
  for (double t = 0.0; t < 4.0; t += h) {
    peak_a = std::max(peak_a, std::abs(p.derivative(t)));
    peak_j = std::max(peak_j, std::abs(p.jerk(t)));
    peak_fd_j = std::max(peak_fd_j, std::abs(p.derivative(t + h) - p.derivative(t)) / h);
  }
  EXPECT_LE(peak_a, a_max * (1.0 + 1e-12));
  EXPECT_NEAR(peak_a, a_max, 1e-12);  // the full ramps reach a_max
  EXPECT_LE(peak_j, j_max);
  EXPECT_LE(peak_fd_j, j_max * (1.0 + 1e-9));
  // Triangular ramp peaks at sqrt(|dv| j).
  const double t_peak = 3.5 + tjs[2];
  EXPECT_NEAR(p.derivative(t_peak), std::sqrt(0.01 * 10.0), 1e-12);

  // Integral exact: Simpson (exact for quadratics) on every smooth piece.
  std::vector<double> knots = {0.0};
  knots.insert(knots.end(), bounds.begin(), bounds.end());
  knots.push_back(4.0);
  double sum = 0.0;
  for (std::size_t i = 0; i + 1 < knots.size(); ++i) {
    sum += simpson(p, knots[i], knots[i + 1]);
    EXPECT_NEAR(p.integral(knots[i + 1]), sum, 1e-12) << knots[i + 1];
  }
  // Each ramp covers (v0 + v1) T / 2 (point symmetry).
  EXPECT_NEAR(p.integral(0.2 + p.ramp_duration(0)) - p.integral(0.2), 0.75 * p.ramp_duration(0), 1e-12);
  EXPECT_NEAR(p.integral(2.0 + p.ramp_duration(1)) - p.integral(2.0), 0.9 * p.ramp_duration(1), 1e-12);
  // Derivative of the value and of the integral by central differences inside a phase.
  for (double t : {0.3, 0.8, 1.1, 2.1, 2.5, 3.52}) {
    const double d = 1e-6;
    EXPECT_NEAR((p.value(t + d) - p.value(t - d)) / (2 * d), p.derivative(t), 1e-8) << t;
    EXPECT_NEAR((p.integral(t + d) - p.integral(t - d)) / (2 * d), p.value(t), 1e-8) << t;
  }
  EXPECT_EQ(p.value(3.9), 0.31);
}

TEST(MotionProfile, SCurveFromInitialValueDown) {
  // Conveyor-like slow-down with a jerk limit: 0.457 -> 0.254 at 1.19 s.
  const MotionProfile p = MotionProfile::s_curve({{1.19, 0.254}}, 1.0, 20.0, 0.457);
  const double T = p.ramp_duration(0);
  EXPECT_NEAR(T, 0.203 / 1.0 + 1.0 / 20.0, 1e-15);
  EXPECT_NEAR(p.integral(2.0), 0.457 * 1.19 + 0.5 * (0.457 + 0.254) * T + 0.254 * (0.81 - T), 1e-12);
  EXPECT_NEAR(p.derivative(1.19 + 0.5 * T), -1.0, 1e-12);
}

TEST(MotionProfile, ValidationNamesTheField) {
  const auto field = [](auto&& make) {
    try {
      make();
    } catch (const InvalidParameter& e) {
      return e.parameter();
    }
    return std::string("<no throw>");
  };
  EXPECT_EQ(field([] { MotionProfile::steps({{0.0, 1.0}, {0.0, 2.0}}); }), "levels[1].t_start");
  EXPECT_EQ(field([] { MotionProfile::steps({{1.0, 1.0}, {0.5, 2.0}}); }), "levels[1].t_start");
  EXPECT_EQ(field([] { MotionProfile::steps({{-1.0, 1.0}}); }), "levels[0].t_start");
  EXPECT_EQ(field([] { MotionProfile::steps({{0.0, std::nan("")}}); }), "levels[0].value");
  EXPECT_EQ(field([] { MotionProfile::trapezoidal({{0.0, 1.0}}, 0.0); }), "a_max");
  EXPECT_EQ(field([] { MotionProfile::s_curve({{0.0, 1.0}}, 1.0, 0.0); }), "j_max");
  EXPECT_EQ(field([] { MotionProfile::s_curve({{0.0, 1.0}}, -1.0, 1.0); }), "a_max");
  // The ramp 0 -> 1 at 1 m/s^2 lasts 1 s: the next level at 0.5 s is too early.
  EXPECT_EQ(field([] { MotionProfile::trapezoidal({{0.0, 1.0}, {0.5, 0.0}}, 1.0); }), "levels[1].t_start");
  EXPECT_EQ(field([] { MotionProfile::constant(std::nan("")); }), "initial_value");
  EXPECT_NO_THROW(MotionProfile::trapezoidal({{0.0, 1.0}, {1.0, 0.0}}, 1.0));  // exactly fits
  EXPECT_NO_THROW(MotionProfile::steps({}, 0.3));
}

}  // namespace
}  // namespace cosim::rigid
