// The Bullet-backed rigid world: lock-step stepping, kinematic profile bodies exact,
// free fall against the semi-implicit Euler sum, forces and torques, reactions on
// kinematic bodies, angular momentum, energy bookkeeping, no Bullet collisions.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <string>

#include "rigid/error.hpp"
#include "rigid/world.hpp"

namespace cosim::rigid {
namespace {

// Scientific notation for RecordProperty (std::to_string rounds to 1e-6).
std::string sci(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3e", v);
  return buf;
}

using Eigen::Matrix3d;
using Eigen::Vector3d;

constexpr double kPi = 3.14159265358979323846;
const Ellipsoid kFootball{Vector3d(0.122, 0.066, 0.066)};  // 244 x 132 x 132 mm
constexpr double kFootballMass = 0.425;                    // kg (Table 8)

WorldOptions gravity_free() {
  WorldOptions o;
  o.gravity = Vector3d::Zero();
  return o;
}

// Free fall along -z, 10^4 steps of 1e-4 s. Bullet's semi-implicit Euler
// (v += g dt; x += v dt) gives z_N = z0 - g dt^2 N (N+1)/2 exactly, i.e. the
// continuous z0 - g t^2/2 minus the first-order error g t dt/2.
TEST(World, DropFollowsSemiImplicitEulerExactly) {
  WorldOptions o;
  o.gravity = Vector3d(0.0, 0.0, -kStandardGravity);
  World w(o);
  const double z0 = 1.0, g = kStandardGravity, dt = 1e-4;
  const BodyId ball = w.add_dynamic_body(kFootball, kFootballMass, Pose::from_translation(Vector3d(0.3, 0.2, z0)));
  EXPECT_EQ(w.kind(ball), BodyKind::Dynamic);
  const int n = 10000;
  double max_rel_discrete = 0.0, max_cont_err = 0.0;
  for (int i = 1; i <= n; ++i) {
    w.step(dt);
    const double z = w.pose(ball).translation.z();
    const double discrete = z0 - g * dt * dt * 0.5 * i * (i + 1.0);
    const double t = i * dt;
    max_rel_discrete = std::max(max_rel_discrete, std::abs(z - discrete) / std::abs(z0 - discrete));
    max_cont_err = std::max(max_cont_err, std::abs(z - (z0 - 0.5 * g * t * t)) / (0.5 * g * t * dt));
  }
  const double t = w.time();
  EXPECT_NEAR(t, 1.0, 1e-15);
  EXPECT_EQ(w.step_count(), n);
  EXPECT_LE(max_rel_discrete, 1e-9);
  // |z - z_continuous| = g t dt / 2 (to rounding) at every step.
  EXPECT_NEAR(max_cont_err, 1.0, 1e-6);
  EXPECT_NEAR(w.linear_velocity(ball).z(), -g * t, 1e-12 * g);
  EXPECT_EQ(w.pose(ball).translation.x(), 0.3);
  EXPECT_EQ(w.pose(ball).translation.y(), 0.2);
  RecordProperty("drop_max_rel_error_vs_discrete_sum", sci(max_rel_discrete));

  // Energy: kinetic - gravity_work is constant to rounding; kinetic + potential drifts
  // by exactly m g^2 dt t / 2 (the scheme's first-order energy error).
  const double m = kFootballMass;
  const EnergyReport e = w.energy();
  EXPECT_NEAR(e.kinetic - e.gravity_work, 0.0, 1e-12 * e.kinetic);
  const double e0 = -m * (-g) * z0;
  EXPECT_NEAR(e.kinetic + e.potential - e0, -0.5 * m * g * g * dt * t, 1e-9 * e.kinetic);
  EXPECT_EQ(e.applied_work, 0.0);
}

TEST(World, DefaultGravityIsMinusY) {
  World w;
  EXPECT_EQ(w.options().gravity, Vector3d(0.0, -kStandardGravity, 0.0));
  const BodyId b = w.add_dynamic_body(Box{Vector3d::Constant(0.05)}, 1.0, Pose{});
  w.step(1e-3);
  EXPECT_NEAR(w.linear_velocity(b).y(), -kStandardGravity * 1e-3, 1e-15);
  EXPECT_EQ(w.linear_velocity(b).x(), 0.0);
}

// Table 7: drums at rest until 0.75 s, then 20 rpm about the vertical Y axis.
TEST(World, KinematicDrumAt20RpmIsExact) {
  World w;
  const double omega = rpm_to_rad_per_s(20.0);
  KinematicMotion m;
  m.rotation = MotionProfile::steps({{0.0, 0.0}, {0.75, omega}});
  m.axis = Vector3d(0.0, 2.0, 0.0);  // normalised on add
  m.pivot = Vector3d(0.5, 0.0, 0.2);
  const Pose p0{Eigen::AngleAxisd(0.3, Vector3d::UnitX()).toRotationMatrix(), Vector3d(0.583, 0.1, 0.2)};
  const BodyId drum = w.add_kinematic_body(Cylinder{0.083, 0.05}, p0, m);
  const double dt = 1e-4;
  double worst = 0.0;
  for (int i = 1; i <= 20000; ++i) {
    w.step(dt);
    if (i % 500 != 0) continue;
    const double t = w.time();
    EXPECT_NEAR(t, i * 1e-4, 1e-13);
    const double theta = t < 0.75 ? 0.0 : omega * (t - 0.75);
    const Matrix3d q = Eigen::AngleAxisd(theta, Vector3d::UnitY()).toRotationMatrix();
    const Pose& p = w.pose(drum);
    worst = std::max(worst, (p.rotation - q * p0.rotation).cwiseAbs().maxCoeff());
    worst = std::max(worst, (p.translation - (q * (p0.translation - m.pivot) + m.pivot)).cwiseAbs().maxCoeff());
    // Angle recovered from the pose (rotation about Y of the body's x axis).
    const Vector3d x_axis = p.rotation * p0.rotation.transpose() * Vector3d::UnitX();
    double ang = std::atan2(-x_axis.z(), x_axis.x());
    const double expected = std::remainder(theta, 2 * kPi);
    EXPECT_NEAR(std::remainder(ang - expected, 2 * kPi), 0.0, 1e-12) << t;
    // Velocities: omega about Y through the pivot.
    const double rate = t < 0.75 ? 0.0 : omega;
    EXPECT_LE((w.angular_velocity(drum) - rate * Vector3d::UnitY()).norm(), 1e-15);
    const Vector3d x(0.7, 0.3, -0.1);
    EXPECT_LE((w.point_velocity(drum, x) - (rate * Vector3d::UnitY()).cross(x - m.pivot)).norm(), 1e-14);
  }
  EXPECT_LE(worst, 1e-12);
  RecordProperty("drum_pose_max_error", sci(worst));
  // Half-step queries for the coupling.
  const double th = omega * (2.0 + 0.5 * dt - 0.75);
  const Pose mid = w.pose_at(drum, 2.0 + 0.5 * dt);
  EXPECT_LE(
      (mid.rotation - Eigen::AngleAxisd(th, Vector3d::UnitY()).toRotationMatrix() * p0.rotation).cwiseAbs().maxCoeff(),
      1e-12);
}

// Table 7: pallet 0.457 m/s, then 0.254 m/s from 1.19 s, along +X.
TEST(World, KinematicConveyorPallet) {
  World w;
  KinematicMotion m;
  m.translation = MotionProfile::steps({{0.0, 0.457}, {1.19, 0.254}});
  m.direction = Vector3d::UnitX();
  const BodyId pallet =
      w.add_kinematic_body(Box{Vector3d(0.1, 0.005, 0.025)}, Pose::from_translation(Vector3d(0.1, 0, 0)), m);
  for (int i = 0; i < 2000; ++i) w.step(1e-3);
  EXPECT_NEAR(w.time(), 2.0, 1e-14);
  EXPECT_NEAR(w.pose(pallet).translation.x(), 0.1 + 0.457 * 1.19 + 0.254 * 0.81, 1e-12);
  EXPECT_NEAR(w.linear_velocity(pallet).x(), 0.254, 1e-15);
  EXPECT_EQ(w.pose(pallet).rotation, Matrix3d::Identity());
}

// Translation and rotation together (S-curve profiles, smooth): the reported point
// velocity is the time derivative of the pose (central differences of pose_at).
TEST(World, KinematicCombinedMotionVelocityIsPoseDerivative) {
  World w;
  KinematicMotion m;
  m.translation = MotionProfile::s_curve({{0.1, 0.457}, {1.19, 0.254}}, 2.0, 40.0);
  m.direction = Vector3d(1.0, 0.0, 0.2);
  m.rotation = MotionProfile::s_curve({{0.75, rpm_to_rad_per_s(20.0)}}, 10.0, 200.0);
  m.axis = Vector3d(0.1, 1.0, 0.0);
  m.pivot = Vector3d(0.3, 0.0, -0.1);
  const Pose p0{Eigen::AngleAxisd(0.2, Vector3d::UnitZ()).toRotationMatrix(), Vector3d(0.4, 0.2, 0.0)};
  const BodyId b = w.add_kinematic_body(Box{Vector3d::Constant(0.05)}, p0, m);
  const Vector3d local(0.03, -0.02, 0.05);
  for (double t : {0.05, 0.5, 0.8, 1.0, 1.2, 2.0}) {
    const double h = 1e-6;
    const Vector3d fd = (w.pose_at(b, t + h).apply(local) - w.pose_at(b, t - h).apply(local)) / (2 * h);
    const Vector3d x = w.pose_at(b, t).apply(local);
    EXPECT_LE((w.point_velocity_at(b, x, t) - fd).norm(), 1e-8) << t;
  }
  for (int i = 0; i < 1000; ++i) w.step(1e-3);
  const Pose expect = w.pose_at(b, 1.0);
  EXPECT_LE((w.pose(b).rotation - expect.rotation).norm(), 1e-15);
  EXPECT_LE((w.pose(b).translation - expect.translation).norm(), 1e-15);
  EXPECT_LE((w.linear_velocity(b) - w.point_velocity_at(b, expect.translation, 1.0)).norm(), 1e-15);
}

TEST(World, ConstantForceGivesFOverM) {
  World w(gravity_free());
  const double mass = 2.5, dt = 1e-3;
  const BodyId b = w.add_dynamic_body(Box{Vector3d(0.1, 0.2, 0.3)}, mass, Pose{}, std::nullopt,
                                      {Vector3d(0.1, 0.0, 0.0), Vector3d::Zero()});
  const Vector3d f(1.0, -2.0, 0.5);
  const int n = 1000;
  for (int i = 0; i < n; ++i) {
    w.add_force_at_point(b, f, w.centre_of_mass(b));
    w.step(dt);
  }
  const double t = n * dt;
  const Vector3d a = f / mass;
  EXPECT_LE((w.linear_velocity(b) - (Vector3d(0.1, 0, 0) + a * t)).norm(), 1e-12);
  const Vector3d x_discrete = Vector3d(0.1, 0, 0) * t + a * dt * dt * 0.5 * n * (n + 1.0);
  EXPECT_LE((w.pose(b).translation - x_discrete).norm(), 1e-12);
  EXPECT_LE(w.angular_velocity(b).norm(), 1e-15);
  // Work = kinetic energy gained (semi-implicit Euler with F . v_mid dt).
  const double ke0 = 0.5 * mass * 0.01;
  EXPECT_NEAR(w.applied_work(b), w.kinetic_energy(b) - ke0, 1e-12 * w.kinetic_energy(b));
  EXPECT_EQ(w.reaction_force(b), f);
}

// A force off the centre: torque r x F, angular acceleration I_w^-1 tau, for a rotated
// body and for an inertia override with products of inertia (principal axes differ
// from the body axes).
TEST(World, OffCentreForceGivesTorqueAndAngularAcceleration) {
  const Matrix3d rot = Eigen::AngleAxisd(0.4, Vector3d(1, -1, 2).normalized()).toRotationMatrix();
  Matrix3d override_inertia;
  override_inertia << 0.30, 0.02, -0.01, 0.02, 0.25, 0.03, -0.01, 0.03, 0.20;
  for (int variant = 0; variant < 2; ++variant) {
    World w(gravity_free());
    const double mass = 3.0, dt = 1e-5;
    const Pose pose{rot, Vector3d(0.5, 1.0, -0.2)};
    const std::optional<Matrix3d> inertia = variant == 0 ? std::nullopt : std::optional<Matrix3d>(override_inertia);
    const BodyId b = w.add_dynamic_body(Box{Vector3d(0.3, 0.2, 0.1)}, mass, pose, inertia);
    const Matrix3d i_body = w.mass_properties(b).inertia;
    if (variant == 1) {
      EXPECT_LE((i_body - override_inertia).norm(), 1e-15);
    }
    const Matrix3d i_world = rot * i_body * rot.transpose();
    const Vector3d f(0.0, 0.0, 2.0), p = pose.apply(Vector3d(0.3, 0.1, 0.0));
    const Vector3d tau = (p - w.centre_of_mass(b)).cross(f);
    w.add_force_at_point(b, f, p);
    w.step(dt);
    const Vector3d alpha = w.angular_velocity(b) / dt;
    const Vector3d expected = i_world.ldlt().solve(tau);
    EXPECT_LE((alpha - expected).norm(), 1e-9 * expected.norm()) << variant;
    EXPECT_LE((w.centre_of_mass_velocity(b) / dt - f / mass).norm(), 1e-12) << variant;
    EXPECT_LE((w.angular_momentum(b) - tau * dt).norm(), 1e-15 * tau.norm()) << variant;
    // Reported wrench about the body origin.
    EXPECT_LE((w.reaction_torque(b) - (p - pose.translation).cross(f)).norm(), 1e-15);
  }
}

TEST(World, ReactionsOnKinematicAndStaticBodiesEqualTheAppliedWrench) {
  World w;
  KinematicMotion m;
  m.rotation = MotionProfile::constant(rpm_to_rad_per_s(20.0));
  m.pivot = Vector3d(0.2, 0.0, 0.0);
  const Pose p0 = Pose::from_translation(Vector3d(0.2, 0.1, 0.0));
  const BodyId drum = w.add_kinematic_body(Cylinder{0.083, 0.05}, p0, m);
  const BodyId ground = w.add_static_body(Plane{}, Pose{});
  w.step(1e-4);
  const Pose before = w.pose(drum);
  const Vector3d f1(1.0, 2.0, 3.0), x1(0.3, 0.1, 0.05);
  const Vector3d f2(-0.5, 0.0, 1.0), x2(0.25, 0.15, -0.07);
  w.add_force_at_point(drum, f1, x1);
  w.add_force_at_point(drum, f2, x2);
  w.add_torque(drum, Vector3d(0.0, 0.1, 0.0));
  w.add_force_at_point(ground, Vector3d(0, -5, 0), Vector3d(1, 0, 1));
  w.step(1e-4);
  const Vector3d o = before.translation;
  EXPECT_LE((w.reaction_force(drum) - (f1 + f2)).norm(), 1e-15);
  EXPECT_LE((w.reaction_torque(drum) - ((x1 - o).cross(f1) + (x2 - o).cross(f2) + Vector3d(0, 0.1, 0))).norm(), 1e-15);
  EXPECT_EQ(w.reaction_force(ground), Vector3d(0, -5, 0));
  EXPECT_LE((w.reaction_torque(ground) - Vector3d(1, 0, 1).cross(Vector3d(0, -5, 0))).norm(), 1e-15);
  // The wrench moved nothing: the drum is still on its profile.
  const Pose expected = w.pose_at(drum, w.time());
  EXPECT_LE((w.pose(drum).rotation - expected.rotation).norm(), 1e-15);
  EXPECT_LE((w.pose(drum).translation - expected.translation).norm(), 1e-15);
  EXPECT_EQ(w.pose(ground).translation, Vector3d::Zero());
  // Reactions are per step.
  w.step(1e-4);
  EXPECT_EQ(w.reaction_force(drum), Vector3d::Zero());
  EXPECT_EQ(w.reaction_torque(drum), Vector3d::Zero());
}

// Torque-free tumbling of an asymmetric body (no gravity), 1000 steps of 1 ms.
struct TumbleResult {
  Vector3d l0, l1;
  double e0, e1;
  Matrix3d r;
};

TumbleResult tumble(RotationIntegrator scheme, double dt, int steps) {
  WorldOptions o = gravity_free();
  o.rotation = scheme;
  World w(o);
  const BodyId b = w.add_dynamic_body(Box{Vector3d(0.2, 0.1, 0.05)}, 1.0, Pose{}, std::nullopt,
                                      {Vector3d::Zero(), Vector3d(3.0, 0.5, 4.0)});
  TumbleResult r;
  r.l0 = w.angular_momentum(b);
  r.e0 = w.kinetic_energy(b);
  for (int i = 0; i < steps; ++i) w.step(dt);
  r.l1 = w.angular_momentum(b);
  r.e1 = w.kinetic_energy(b);
  r.r = w.pose(b).rotation;
  return r;
}

// Reference: RK4 on (R, L_world fixed) with w = R I^-1 R^T L, tiny step, then
// re-orthonormalised.
Matrix3d tumble_reference(double t_end) {
  const Vector3d h(0.2, 0.1, 0.05);
  const double m = 1.0;
  const Vector3d inertia(m * (h.y() * h.y() + h.z() * h.z()) / 3.0, m * (h.x() * h.x() + h.z() * h.z()) / 3.0,
                         m * (h.x() * h.x() + h.y() * h.y()) / 3.0);
  const Vector3d l = inertia.cwiseProduct(Vector3d(3.0, 0.5, 4.0));
  const auto f = [&](const Matrix3d& r) {
    const Vector3d w = r * (r.transpose() * l).cwiseQuotient(inertia);
    Matrix3d wx;
    wx << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
    return Matrix3d(wx * r);
  };
  Matrix3d r = Matrix3d::Identity();
  const int n = 20000;
  const double h_step = t_end / n;
  for (int i = 0; i < n; ++i) {
    const Matrix3d k1 = f(r), k2 = f(r + 0.5 * h_step * k1), k3 = f(r + 0.5 * h_step * k2), k4 = f(r + h_step * k3);
    r += h_step / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  Eigen::JacobiSVD<Matrix3d> svd(r, Eigen::ComputeFullU | Eigen::ComputeFullV);
  return svd.matrixU() * svd.matrixV().transpose();
}

TEST(World, SpinningBodyConservesAngularMomentum) {
  const TumbleResult a = tumble(RotationIntegrator::MomentumMidpoint, 1e-3, 1000);
  const double dl = (a.l1 - a.l0).norm() / a.l0.norm();
  const double de = std::abs(a.e1 - a.e0) / a.e0;
  EXPECT_LE(dl, 1e-9);
  EXPECT_LE(de, 1e-4);
  // Second order: against a converged reference the orientation error drops ~4x when
  // dt halves.
  const Matrix3d ref = tumble_reference(1.0);
  const double err1 = (a.r - ref).norm();
  const double err2 = (tumble(RotationIntegrator::MomentumMidpoint, 5e-4, 2000).r - ref).norm();
  EXPECT_GT(err1 / err2, 3.5);
  EXPECT_LT(err1 / err2, 4.5);
  EXPECT_LT(err1, 1e-3);
  RecordProperty("midpoint_dL_rel", sci(dl));
  RecordProperty("midpoint_dE_rel", sci(de));
  RecordProperty("midpoint_R_err_dt1e-3", sci(err1));

  // What Bullet's own schemes do (documented, not the default): the implicit
  // gyroscopic term does not conserve L to 1e-9; without it L is not conserved at all.
  const TumbleResult b = tumble(RotationIntegrator::BulletImplicitGyroscopic, 1e-3, 1000);
  const TumbleResult c = tumble(RotationIntegrator::BulletNoGyroscopic, 1e-3, 1000);
  const double dl_b = (b.l1 - b.l0).norm() / b.l0.norm();
  const double dl_c = (c.l1 - c.l0).norm() / c.l0.norm();
  const double de_b = (b.e1 - b.e0) / b.e0;
  std::printf(
      "[ info ] |dL|/|L| after 1 s: midpoint %.2e, bullet implicit %.2e, bullet none %.2e;"
      " dE/E: midpoint %.2e, bullet implicit %.2e; R error midpoint %.2e (dt 1e-3), %.2e (5e-4),"
      " bullet implicit %.2e\n",
      dl, dl_b, dl_c, de, de_b, err1, err2, (b.r - ref).norm());
  EXPECT_GT(dl_b, 1e-9);
  EXPECT_GT(dl_c, 1e-3);

  // Spin about a principal axis is conserved by every scheme.
  for (auto scheme : {RotationIntegrator::MomentumMidpoint, RotationIntegrator::BulletImplicitGyroscopic,
                      RotationIntegrator::BulletNoGyroscopic}) {
    WorldOptions o = gravity_free();
    o.rotation = scheme;
    World w(o);
    const BodyId s = w.add_dynamic_body(kFootball, kFootballMass, Pose{}, std::nullopt,
                                        {Vector3d::Zero(), Vector3d(10.0, 0.0, 0.0)});
    const Vector3d l0 = w.angular_momentum(s);
    for (int i = 0; i < 1000; ++i) w.step(1e-3);
    EXPECT_LE((w.angular_momentum(s) - l0).norm(), 1e-12 * l0.norm());
  }
}

TEST(World, AppliedTorqueWorkMatchesKineticEnergy) {
  World w(gravity_free());
  const BodyId b = w.add_dynamic_body(Cylinder{0.1, 0.05}, 2.0, Pose{});
  for (int i = 0; i < 500; ++i) {
    w.add_torque(b, Vector3d(0.0, 0.3, 0.0));
    w.step(1e-3);
  }
  const double iyy = 0.5 * 2.0 * 0.01;
  EXPECT_NEAR(w.angular_velocity(b).y(), 0.3 * 0.5 / iyy, 1e-12);
  EXPECT_NEAR(w.applied_work(b), w.kinetic_energy(b), 1e-12 * w.kinetic_energy(b));
}

// Bullet does no contact: two overlapping bodies and a body falling through a static
// plane move exactly as if alone.
TEST(World, BulletCollisionsAreDisabled) {
  WorldOptions o;
  o.gravity = Vector3d(0.0, -kStandardGravity, 0.0);
  World w(o);
  w.add_static_body(Plane{}, Pose{});
  w.add_static_body(Box{Vector3d::Constant(0.5)}, Pose::from_translation(Vector3d(0, -0.4, 0)));
  const BodyId a = w.add_dynamic_body(Box{Vector3d::Constant(0.1)}, 1.0, Pose::from_translation(Vector3d(0, 0.05, 0)));
  const BodyId b =
      w.add_dynamic_body(Ellipsoid{Vector3d::Constant(0.1)}, 1.0, Pose::from_translation(Vector3d(0.05, 0.05, 0)));
  World alone(o);
  const BodyId c =
      alone.add_dynamic_body(Box{Vector3d::Constant(0.1)}, 1.0, Pose::from_translation(Vector3d(0, 0.05, 0)));
  for (int i = 0; i < 500; ++i) {
    w.step(1e-3);
    alone.step(1e-3);
  }
  EXPECT_EQ(w.pose(a).translation, alone.pose(c).translation);
  EXPECT_EQ(w.pose(b).translation.y(), alone.pose(c).translation.y());
  EXPECT_EQ(w.pose(b).translation.x(), 0.05);
  EXPECT_LT(w.pose(a).translation.y(), -1.0);  // fell through the plane and the box
  EXPECT_EQ(w.angular_velocity(a), Vector3d::Zero());
}

TEST(World, DeterministicAndMovable) {
  const auto run = [] {
    World w;
    const BodyId b =
        w.add_dynamic_body(kFootball, kFootballMass, Pose::from_translation(Vector3d(0.6855, 0.184, 0.0508)),
                           std::nullopt, {Vector3d(0.457, 0, 0), Vector3d(1, 2, 3)});
    for (int i = 0; i < 200; ++i) {
      w.add_force_at_point(b, Vector3d(0.1, 4.0, -0.2), w.pose(b).apply(Vector3d(0.1, 0.0, 0.02)));
      w.step(1e-4);
    }
    World moved(std::move(w));
    moved.step(1e-4);
    return std::make_pair(moved.pose(b).rotation, moved.pose(b).translation);
  };
  const auto r1 = run(), r2 = run();
  EXPECT_EQ(r1.first, r2.first);
  EXPECT_EQ(r1.second, r2.second);
}

TEST(World, PointVelocityOfDynamicBody) {
  World w(gravity_free());
  const Vector3d v(0.1, -0.2, 0.3), om(0.0, 2.0, 0.0);
  const BodyId b =
      w.add_dynamic_body(kFootball, kFootballMass, Pose::from_translation(Vector3d(1, 2, 3)), std::nullopt, {v, om});
  const Vector3d x(1.1, 2.0, 3.05);
  EXPECT_LE((w.point_velocity(b, x) - (v + om.cross(x - Vector3d(1, 2, 3)))).norm(), 1e-15);
  EXPECT_LE((w.linear_momentum(b) - kFootballMass * v).norm(), 1e-15);
}

TEST(World, InvalidInputsThrow) {
  World w;
  const auto field = [](auto&& f) {
    try {
      f();
    } catch (const InvalidParameter& e) {
      return e.parameter();
    }
    return std::string("<no throw>");
  };
  EXPECT_EQ(field([&] { w.add_dynamic_body(Box{}, 0.0, Pose{}); }), "mass");
  EXPECT_EQ(field([&] { w.add_dynamic_body(Plane{}, 1.0, Pose{}); }), "shape");
  EXPECT_EQ(field([&] { w.add_dynamic_body(Box{}, 1.0, Pose{}, Matrix3d(Vector3d(1, 1, 3).asDiagonal())); }),
            "inertia");
  EXPECT_EQ(field([&] {
              w.add_dynamic_body(Box{}, 1.0, Pose{Matrix3d::Constant(1.0), Vector3d::Zero()});
            }),
            "pose.rotation");
  EXPECT_EQ(field([&] { w.add_static_body(Box{Vector3d(0, 1, 1)}, Pose{}); }), "box.half_extents");
  KinematicMotion bad;
  bad.axis = Vector3d::Zero();
  EXPECT_EQ(field([&] { w.add_kinematic_body(Box{}, Pose{}, bad); }), "motion.axis");
  EXPECT_EQ(field([&] { w.step(0.0); }), "dt");
  EXPECT_EQ(field([&] { w.step(1e-300); }), "dt");  // below Bullet's fuzzy zero: no step
  EXPECT_EQ(field([&] { w.pose(BodyId{7}); }), "body");
  const BodyId d = w.add_dynamic_body(Box{}, 1.0, Pose{});
  EXPECT_EQ(field([&] { w.pose_at(d, 0.5); }), "body");
  const BodyId s = w.add_static_body(Box{}, Pose{});
  EXPECT_EQ(field([&] { w.set_velocity(s, {}); }), "body");
}

}  // namespace
}  // namespace cosim::rigid

namespace cosim::rigid {
namespace {

// A half model's football: uz, rx and ry locked. An off-centre force with components
// along every axis moves it as m a = F in x and y only, spins it as I_zz w' = tau_z
// about z only, and gravity still acts along the free -y.
TEST(World, LockedDofsKeepTheSymmetryPlaneMotion) {
  World world;
  const BodyId ball = world.add_dynamic_body(kFootball, kFootballMass, Pose::from_translation(Vector3d(0, 0, 0.184)),
                                             std::nullopt, {Vector3d(0.1, 0.0, 0.3), Vector3d(1.0, 2.0, 3.0)});
  world.set_locked_dofs(ball, {false, false, true}, {true, true, false});
  EXPECT_EQ(world.linear_velocity(ball).z(), 0.0);
  EXPECT_EQ(world.angular_velocity(ball).x(), 0.0);
  EXPECT_EQ(world.angular_velocity(ball).y(), 0.0);
  EXPECT_EQ(world.angular_velocity(ball).z(), 3.0);
  const Vector3d force(0.5, 0.2, 0.7);
  const double dt = 1e-4;
  const int steps = 1000;
  for (int n = 0; n < steps; ++n) {
    // Applied at an offset in x: torque (0, -0.05 F_z, 0.05 F_y) about the centre.
    world.add_force_at_point(ball, force,
                             world.pose(ball).translation + world.pose(ball).rotation * Vector3d(0.05, 0, 0));
    world.step(dt);
  }
  const double t = steps * dt, m = kFootballMass;
  const Vector3d v = world.linear_velocity(ball);
  // The centre's velocity integrates F / m + g exactly, wherever the force acts.
  EXPECT_NEAR(v.x(), 0.1 + force.x() / m * t, 1e-12);
  EXPECT_NEAR(v.y(), (force.y() / m - kStandardGravity) * t, 1e-12);
  EXPECT_EQ(v.z(), 0.0);
  EXPECT_EQ(world.pose(ball).translation.z(), 0.184);
  const Vector3d w = world.angular_velocity(ball);
  EXPECT_EQ(w.x(), 0.0);
  EXPECT_EQ(w.y(), 0.0);
  // The body's z axis stays the world z axis (no tilt out of the plane).
  EXPECT_NEAR((world.pose(ball).rotation * Vector3d::UnitZ() - Vector3d::UnitZ()).norm(), 0.0, 1e-12);
  World other;
  const BodyId fixed = other.add_static_body(kFootball, Pose{});
  EXPECT_THROW(other.set_locked_dofs(fixed, {true, true, true}, {true, true, true}), InvalidParameter);
}

}  // namespace
}  // namespace cosim::rigid
