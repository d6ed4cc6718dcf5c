// Drives of commanded motions (rigid/drive.hpp) against closed forms: the lag's step
// response, the PI loop's torque-limited ramp, its second-order response without a
// limit, deceleration under a load above the limit; and a driven kinematic body of
// rigid::World (pose from the drive, load from the accumulated wrench, checkpoint).
#include <gtest/gtest.h>

#include <cmath>

#include "rigid/drive.hpp"
#include "rigid/error.hpp"
#include "rigid/world.hpp"
#include "tests/support/memory_state_archive.hpp"

namespace cosim::rigid {
namespace {

DriveSpec lag_spec(double tau) {
  DriveSpec s;
  s.model = DriveModel::Lag;
  s.time_constant = tau;
  return s;
}

DriveSpec pi_spec(double inertia, double kp, double ki, double limit) {
  DriveSpec s;
  s.model = DriveModel::PiTorque;
  s.inertia = inertia;
  s.kp = kp;
  s.ki = ki;
  s.effort_limit = limit;
  return s;
}

// tau w' = w_c - w, w_c = W from t = 0: w = W (1 - exp(-t/tau)),
// theta = W (t - tau (1 - exp(-t/tau))). The integrator is exact for a command
// constant over each step: 1e-9 relative (rounding over 3000 steps).
TEST(Drive, LagStepResponseIsTheFirstOrderClosedForm) {
  const double w = 2.0, tau = 0.05, dt = 1e-4;
  const MotionProfile command = MotionProfile::steps({{0.0, w}});
  Drive drive(lag_spec(tau));
  drive.start(command, 0.0);
  double t = 0.0;
  for (int n = 0; n < 3000; ++n) {
    drive.advance(command, t, dt, /*load=*/123.0);  // a velocity source: the load is ignored
    t = (n + 1) * dt;
    const double rate = w * (1.0 - std::exp(-t / tau));
    const double angle = w * (t - tau * (1.0 - std::exp(-t / tau)));
    ASSERT_NEAR(drive.rate_at(command, t), rate, 1e-9 * w) << "t = " << t;
    ASSERT_NEAR(drive.position_at(command, t), angle, 1e-9 * std::abs(angle) + 1e-15) << "t = " << t;
    // Mid-step, before the step is closed: the same closed form.
    const double tm = t - 0.5 * dt;
    ASSERT_NEAR(drive.position_at(command, tm), w * (tm - tau * (1.0 - std::exp(-tm / tau))), 1e-9 * w * tm);
  }
}

// Saturated from the start (kp e >> T_max): w = (T_max / I) t exactly (constant
// acceleration, semi-implicit Euler), theta = a t^2 / 2 + a t dt / 2; the integral is
// frozen (conditional integration) while saturated.
TEST(Drive, PiTorqueRampsAtTheTorqueLimitUntilThePiTakesOver) {
  const double inertia = 0.01, t_max = 0.5, kp = 10.0, w = 10.0, dt = 1e-4;
  const MotionProfile command = MotionProfile::steps({{0.0, w}});
  Drive drive(pi_spec(inertia, kp, 5.0, t_max));
  drive.start(command, 0.0);
  const double a = t_max / inertia;  // 50 rad/s^2
  double t = 0.0;
  // kp (w - a t) = T_max at t = (w - T_max / kp) / a = 0.199 s.
  for (int n = 0; n < 1900; ++n) {
    drive.advance(command, t, dt, 0.0);
    t = (n + 1) * dt;
    ASSERT_NEAR(drive.rate_at(command, t), a * t, 1e-12 * w);
    ASSERT_NEAR(drive.position_at(command, t), 0.5 * a * t * t + 0.5 * a * t * dt, 1e-12);
    ASSERT_EQ(drive.motor_effort(), t_max);
    ASSERT_EQ(drive.integral(), 0.0);
  }
  // Past the take-over the PI settles on the command.
  for (int n = 1900; n < 40000; ++n) {
    drive.advance(command, t, dt, 0.0);
    t = (n + 1) * dt;
  }
  EXPECT_NEAR(drive.rate_at(command, t), w, 1e-6 * w);
}

// No limit, no load: I e'' + kp e' + ki e = 0 for e = W - w, e(0) = W,
// e'(0) = -kp W / I: e = W exp(-z wn t) (cos wd t - z wn / wd sin wd t) with
// wn = sqrt(ki / I), z = kp / (2 sqrt(ki I)), wd = wn sqrt(1 - z^2). The integrator
// is first order: the error at dt = 1e-5 below 1e-3 W, and halving dt halves it.
TEST(Drive, PiTorqueWithoutLimitIsTheSecondOrderLoopResponse) {
  const double inertia = 0.01, kp = 0.2, ki = 10.0, w = 3.0;
  const double wn = std::sqrt(ki / inertia), zeta = kp / (2.0 * std::sqrt(ki * inertia));
  const double wd = wn * std::sqrt(1.0 - zeta * zeta);
  const MotionProfile command = MotionProfile::steps({{0.0, w}});
  auto max_error = [&](double dt) {
    Drive drive(pi_spec(inertia, kp, ki, std::numeric_limits<double>::infinity()));
    drive.start(command, 0.0);
    double t = 0.0, worst = 0.0;
    const int steps = static_cast<int>(std::lround(0.4 / dt));
    for (int n = 0; n < steps; ++n) {
      drive.advance(command, t, dt, 0.0);
      t = (n + 1) * dt;
      const double e = w * std::exp(-zeta * wn * t) * (std::cos(wd * t) - zeta * wn / wd * std::sin(wd * t));
      worst = std::max(worst, std::abs(drive.rate_at(command, t) - (w - e)));
    }
    return worst;
  };
  const double e1 = max_error(1e-5), e2 = max_error(0.5e-5);
  EXPECT_LT(e1, 1e-3 * w);
  EXPECT_NEAR(e1 / e2, 2.0, 0.1);  // first order
}

// A resisting torque above the limit: the drum decelerates at (T_max - T_load) / I.
TEST(Drive, PiTorqueDeceleratesUnderALoadAboveTheLimit) {
  const double inertia = 0.02, t_max = 0.5, load = -1.3, w0 = 4.0, dt = 1e-4;
  const MotionProfile command = MotionProfile::constant(w0);
  Drive drive(pi_spec(inertia, 2.0, 20.0, t_max));
  drive.start(command, 0.0);  // turning at w0, on the command
  double t = 0.0;
  for (int n = 0; n < 1000; ++n) {
    drive.advance(command, t, dt, load);
    t = (n + 1) * dt;
  }
  // After the first steps the motor saturates at +T_max; check the slope over a window.
  const double w1 = drive.rate_at(command, t);
  for (int n = 1000; n < 2000; ++n) {
    drive.advance(command, t, dt, load);
    t = (n + 1) * dt;
  }
  const double w2 = drive.rate_at(command, t);
  EXPECT_EQ(drive.motor_effort(), t_max);
  EXPECT_NEAR((w2 - w1) / (1000 * dt), (t_max + load) / inertia, 1e-9 * std::abs((t_max + load) / inertia));
}

TEST(Drive, RefusesBadParameters) {
  EXPECT_THROW(Drive(lag_spec(0.0)), InvalidParameter);
  EXPECT_THROW(Drive(lag_spec(-0.1)), InvalidParameter);
  EXPECT_THROW(Drive(pi_spec(0.0, 1.0, 0.0, 1.0)), InvalidParameter);
  EXPECT_THROW(Drive(pi_spec(1.0, -1.0, 0.0, 1.0)), InvalidParameter);
  EXPECT_THROW(Drive(pi_spec(1.0, 0.0, 0.0, 1.0)), InvalidParameter);
  EXPECT_THROW(Drive(pi_spec(1.0, 1.0, 0.0, 0.0)), InvalidParameter);
  try {
    Drive bad(pi_spec(0.0, 1.0, 0.0, 1.0));
  } catch (const InvalidParameter& e) {
    EXPECT_EQ(e.parameter(), "inertia");
  }
}

// A drum in rigid::World: a torque added about an axis through an off-origin pivot
// reaches the drive as its moment about the axis; the pose follows the drive; a
// checkpoint round trip continues bit for bit.
TEST(Drive, WorldDrivenBodyTakesItsLoadFromTheAccumulatedWrench) {
  auto make_world = [] {
    World world(WorldOptions{Eigen::Vector3d::Zero()});
    KinematicMotion m;
    m.rotation = MotionProfile::constant(0.0);  // commanded at rest
    m.axis = Eigen::Vector3d::UnitZ();
    m.pivot = Eigen::Vector3d(1.0, 0.0, 0.0);
    m.rotation_drive = Drive(pi_spec(0.5, 1e-9, 0.0, 1e-12));  // a motor that can do nothing
    world.add_kinematic_body(Cylinder{0.1, 0.05}, Pose::from_translation(Eigen::Vector3d(1.0, 0.5, 0.0)), m);
    return world;
  };
  World world = make_world();
  const BodyId drum{0};
  ASSERT_TRUE(world.driven(drum));
  const double dt = 1e-3, force = 2.0;  // -x force at (1, 0.5): moment +1 N m about z through the pivot
  for (int n = 0; n < 100; ++n) {
    world.add_force_at_point(drum, Eigen::Vector3d(-force, 0.0, 0.0), world.pose(drum).apply(Eigen::Vector3d::Zero()));
    world.advance_drives(dt);
    world.step(dt);
  }
  // Nearly a free inertia under a torque that turns with the body: the torque is
  // r x F with the lever |r| cos(theta); theta stays < 0.01 rad, so ~1 N m.
  const double t = world.time();
  const double rate = world.kinematic_motion(drum).angular_rate_at(t);
  EXPECT_NEAR(rate, 1.0 / 0.5 * t, 1e-3 * rate);
  const double theta = world.kinematic_motion(drum).angle_at(t);
  const Eigen::Vector3d expected =
      Pose::from_axis_angle(Eigen::Vector3d::UnitZ(), theta).rotation * Eigen::Vector3d(0.0, 0.5, 0.0) +
      Eigen::Vector3d(1.0, 0.0, 0.0);
  EXPECT_LT((world.pose(drum).translation - expected).norm(), 1e-14);
  EXPECT_NEAR(world.angular_velocity(drum).z(), rate, 1e-15);

  // Checkpoint at step 100, continue both for 50 steps: bit for bit.
  test::MemoryStateArchive archive;
  archive.start_writing();
  world.visit_state(archive);
  World restored = make_world();
  archive.start_reading();
  restored.visit_state(archive);
  for (World* w : {&world, &restored})
    for (int n = 0; n < 50; ++n) {
      w->add_force_at_point(drum, Eigen::Vector3d(-force, 0.0, 0.0), w->pose(drum).translation);
      w->advance_drives(dt);
      w->step(dt);
    }
  EXPECT_EQ(world.pose(drum).translation, restored.pose(drum).translation);
  EXPECT_EQ(world.kinematic_motion(drum).angular_rate_at(world.time()),
            restored.kinematic_motion(drum).angular_rate_at(restored.time()));
}

}  // namespace
}  // namespace cosim::rigid
