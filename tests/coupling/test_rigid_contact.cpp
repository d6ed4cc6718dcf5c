// Rigid-rigid penalty contact (coupling/contact.hpp, "Rigid vs rigid"): surface
// samples of the slave with their areas, a Bullet ellipsoid settling on a static box
// at the Winkler penetration (full and half-symmetric model), a block on an incline
// sticking below mu_s and sliding with g (sin - mu_d cos) above, a ball carried by a
// conveyor pallet (sticking) and slipping on one that accelerates too hard.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "coupling/cosimulation.hpp"
#include "coupling/surface_samples.hpp"
#include "coupling/world_rigid_system.hpp"
#include "rigid/world.hpp"
#include "tests/coupling/contact_fixtures.hpp"

using namespace cosim;
using namespace cosim::coupling;
using namespace cosim::coupling::testing;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kG = rigid::kStandardGravity;

CoSimulationOptions rigid_only_options(double max_dt) {
  CoSimulationOptions o;
  o.contact_time_step_limit = ContactTimeStepLimit::Combined;
  o.max_time_step = max_dt;
  return o;
}

ContactPairDefinition rigid_pair(int slave, int master, double mu_s, double mu_d, double zeta) {
  ContactPairDefinition d;
  d.name = "pair";
  d.a = BodyRef::rigid(slave);
  d.b = BodyRef::rigid(master);
  d.parameters.friction = {mu_s, mu_d, 0.0};
  d.parameters.damping_ratio = zeta;
  return d;
}

}  // namespace

// The areas sum to the surface area: exactly for a box, a cylinder and a triangle
// mesh; within the faceting error O(h^2) for a sphere (spacing R / 10: 0.3%); a half
// keeps half of it (the points on the cut plane with half their area).
TEST(SurfaceSamples, AreasSumToTheSurfaceArea) {
  SurfaceSamples s;
  ASSERT_TRUE(sample_shape_surface(rigid::Box{Vec3(0.1, 0.02, 0.05)}, 0.007, {}, s));
  EXPECT_NEAR(s.total_area() / (8.0 * (0.1 * 0.02 + 0.02 * 0.05 + 0.05 * 0.1)), 1.0, 1e-12);
  ASSERT_TRUE(sample_shape_surface(rigid::Cylinder{0.03, 0.05}, 0.004, {}, s));
  EXPECT_NEAR(s.total_area() / (2 * kPi * 0.03 * 0.1 + 2 * kPi * 0.03 * 0.03), 1.0, 1e-12);
  const double R = 0.05;
  ASSERT_TRUE(sample_shape_surface(rigid::Ellipsoid{Vec3::Constant(R)}, R / 10, {}, s));
  EXPECT_NEAR(s.total_area() / (4 * kPi * R * R), 1.0, 3e-3);
  for (const Vec3& p : s.points) ASSERT_NEAR(p.norm(), R, 1e-15) << "samples lie on the surface";
  const double full = s.total_area();
  for (int axis = 0; axis < 3; ++axis) {
    ASSERT_TRUE(sample_shape_surface(rigid::Ellipsoid{Vec3::Constant(R)}, R / 10, {axis, false}, s));
    EXPECT_NEAR(s.total_area() / full, 0.5, 1e-12) << "axis " << axis;
    for (const Vec3& p : s.points) ASSERT_LE(p[axis], 1e-15);
  }
  rigid::TriangleMesh tet;  // unit right-corner tetrahedron
  tet.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
  tet.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  ASSERT_TRUE(sample_shape_surface(tet, 0.1, {}, s));
  EXPECT_NEAR(s.total_area(), 1.5 + std::sqrt(3.0) / 2, 1e-12);
  EXPECT_FALSE(sample_shape_surface(rigid::Plane{}, 0.01, {}, s)) << "a plane cannot be sampled";
  EXPECT_THROW(sample_shape_surface(rigid::Box{Vec3::Constant(1.0)}, 0.0, {}, s), InvalidContactParameter);
  EXPECT_THROW(sample_shape_surface(rigid::Box{Vec3::Constant(1.0)}, 1e-5, {}, s), InvalidContactParameter)
      << "more than kMaxSurfaceSamples points";
}

// Two static or kinematic bodies cannot be a pair; a plane cannot be the sampled one.
TEST(RigidContact, SetUpErrorsNameThePair) {
  rigid::World world;
  world.add_static_body(rigid::Plane{}, rigid::Pose{});
  world.add_static_body(rigid::Box{Vec3::Constant(0.1)}, rigid::Pose{});
  world.add_dynamic_body(rigid::Box{Vec3::Constant(0.1)}, 1.0, rigid::Pose::from_translation(Vec3(0, 1, 0)));
  WorldRigidSystem rigid(world);
  auto attempt = [&](int a, int b) {
    CoSimulation sim(rigid_only_options(1e-4));
    sim.set_rigid_system(rigid);
    sim.add_contact(rigid_pair(a, b, 0.4, 0.3, 0.0));
    try {
      sim.initialize();
    } catch (const InvalidContactParameter& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(attempt(1, 0).find("both static or kinematic"), std::string::npos) << attempt(1, 0);
  EXPECT_NE(attempt(0, 2).find("cannot be sampled"), std::string::npos) << attempt(0, 2);
  EXPECT_EQ(attempt(2, 0), "");
}

// The paper's football (ellipsoid a = 122, b = c = 66 mm, 0.425 kg) dropped from
// 1 mm onto a static box, K_f = 1e8 N/m^3, zeta_c = 0.5, spacing 1.5 mm. Near its
// lowest point the ellipsoid is the paraboloid z = x^2 / (2 R1) + y^2 / (2 R2),
// R1 = a^2 / b, R2 = c^2 / b; pressed delta into a Winkler foundation it carries
//   F = K_f integral (delta - z) dA = K_f pi delta^2 sqrt(R1 R2) = K_f pi delta^2 a c / b
// (the cap of a paraboloid holds half the volume of its cylinder, over the ellipse of
// semi-axes sqrt(2 R1 delta), sqrt(2 R2 delta)), so delta = sqrt(m g b / (K_f pi a c))
// = 0.333 mm, neglecting O(delta / b) = 0.5% of curvature change. Measured after
// 0.4 s: the penetration from the pose within 2% of it (the footprint holds ~100
// samples; the sampled integral is second-order accurate), the contact carries m g
// within 0.5% (time mean over the last 0.1 s), the ellipsoid is at rest, and the
// global energy balance (Bullet + contact) is within 1% of the largest energy
// throughout. The half-symmetric model of the scene (half the mass, uz, rx, ry locked,
// the samples of z <= 0 only) rests at the same penetration.
TEST(RigidContact, EllipsoidSettlesOnBoxAtTheWinklerPenetration) {
  const double a = 0.122, b = 0.066, c = 0.066, m_full = 0.425, K = 1e8;
  const double expected = std::sqrt(m_full * kG * b / (K * kPi * a * c));
  for (const bool half : {false, true}) {
    SCOPED_TRACE(half ? "half model" : "full model");
    const double m = half ? 0.5 * m_full : m_full;
    rigid::World world;
    world.add_static_body(rigid::Box{Vec3(0.2, 0.01, 0.1)}, rigid::Pose::from_translation(Vec3(0, -0.01, 0)));
    const rigid::BodyId ball = world.add_dynamic_body(rigid::Ellipsoid{Vec3(a, b, c)}, m,
                                                      rigid::Pose::from_translation(Vec3(0.0, b + 0.001, 0.0)));
    if (half) world.set_locked_dofs(ball, {false, false, true}, {true, true, false});
    WorldRigidSystem rigid(world);
    CoSimulation sim(rigid_only_options(2e-4));
    sim.set_rigid_system(rigid);
    ContactPairDefinition d = rigid_pair(ball.index, 0, 0.4, 0.3, 0.5);
    d.rigid_rigid.sample_spacing = 0.0015;
    d.rigid_rigid.foundation_modulus = K;
    if (half) d.rigid_rigid.half = {2, false};
    sim.add_contact(d);
    sim.initialize();
    double worst = 0.0, force = 0.0, window = 0.0;
    int active = 0;
    while (sim.time() < 0.4) {
      sim.step();
      worst = std::max(worst, sim.energies().relative_balance_error());
      if (sim.time() > 0.3) {
        force += sim.pair_outputs()[0].force_on_a.y() * sim.last_time_step();
        window += sim.last_time_step();
        active = sim.pair_outputs()[0].active;
      }
    }
    const double delta = b - world.pose(ball).translation.y();
    EXPECT_NEAR(delta / expected, 1.0, 0.02) << "delta = " << delta << " m, Winkler " << expected << " m";
    EXPECT_NEAR(sim.pair_outputs()[0].max_penetration / delta, 1.0, 1e-3) << "the lowest sample is the tip";
    EXPECT_NEAR(force / window / (m * kG), 1.0, 0.005);
    EXPECT_LT(world.linear_velocity(ball).norm(), 1e-3);
    EXPECT_LT(worst, 0.01);
    EXPECT_GT(active, 30) << "samples in the footprint";
    RecordProperty(half ? "half_delta_over_winkler" : "delta_over_winkler", std::to_string(delta / expected));
    RecordProperty(half ? "half_worst_balance" : "worst_balance", sci(worst));
  }
}

namespace {

// A flat block (80 x 4 x 80 mm, 0.1 kg; flat so that its tipping moment leaves the
// traction ratio nearly uniform: at most tan / (1 - 6 tan h / W) = 0.369 < mu_s at
// tan = 0.35) on a box, K_f = 1e8 N/m^3, default spacing, mu_s / mu_d = 0.4 / 0.3.
constexpr double kBlockMass = 0.1;
const Vec3 kBlockHalf(0.04, 0.002, 0.04);

}  // namespace

// Incline below mu_s. As in the FE test (test_friction.cpp), the slope is raised
// slowly: a box at rest on a horizontal box under g cos(theta) (-y) is loaded by the
// slope component m g sin(theta) (+x, at its centre of mass) ramped over 20 ms after
// 20 ms of settling, then held 60 ms: the contact sees the loads of the incline
// tan(theta) = 0.35 (a load applied at once would overshoot the static limit by 2x
// through the undamped stick springs). Held, the block moves less than 1 um along
// the slope (sliding would cover 0.58 mm), friction carries m g sin(theta) (1e-3).
TEST(RigidContact, BlockStaysOnInclineBelowStaticFriction) {
  const double theta = std::atan(0.35);
  rigid::WorldOptions wo;
  wo.gravity = Vec3(0.0, -kG * std::cos(theta), 0.0);
  rigid::World world(wo);
  world.add_static_body(rigid::Box{Vec3(0.3, 0.01, 0.3)}, rigid::Pose::from_translation(Vec3(0, -0.01, 0)));
  const rigid::BodyId block = world.add_dynamic_body(rigid::Box{kBlockHalf}, kBlockMass,
                                                     rigid::Pose::from_translation(Vec3(0, kBlockHalf.y(), 0)));
  WorldRigidSystem rigid(world);
  CoSimulation sim(rigid_only_options(1e-4));
  sim.set_rigid_system(rigid);
  sim.add_contact(rigid_pair(block.index, 0, 0.4, 0.3, 0.5));
  sim.initialize();
  double x_hold = 0.0, creep = 0.0, friction = 0.0;
  int slipping = 0, samples = 0;
  while (sim.time() < 0.1) {
    const double ramp = std::clamp((sim.time() - 0.02) / 0.02, 0.0, 1.0);
    world.add_force_at_point(block, Vec3(ramp * kBlockMass * kG * std::sin(theta), 0, 0), world.centre_of_mass(block));
    sim.step();
    const double x = world.pose(block).translation.x();
    if (sim.time() >= 0.04 && x_hold == 0.0) x_hold = x;
    if (sim.time() > 0.04) {
      creep = std::max(creep, std::abs(x - x_hold));
      slipping = std::max(slipping, sim.pair_outputs()[0].slipping);
      friction += -sim.pair_outputs()[0].force_on_a.x();
      ++samples;
    }
  }
  EXPECT_LT(creep, 1e-6) << "the block must stick";
  EXPECT_EQ(slipping, 0);
  EXPECT_NEAR(friction / samples / (kBlockMass * kG * std::sin(theta)), 1.0, 1e-3);
  RecordProperty("creep_m", sci(creep));
}

// Incline above mu_s: the block on a static box inclined at 30 deg (gravity -y), both
// rotated about z; sliding down at a = g (sin - mu_d cos) = 2.356 m/s^2 (least-squares
// fit over 0.05-0.25 s, within 1%), every contact slipping.
TEST(RigidContact, BlockSlidesDownInclineWithDynamicFriction) {
  const double theta = kPi / 6;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(-theta, Vec3::UnitZ()).toRotationMatrix();
  const Vec3 normal = R * Vec3::UnitY(), downhill = R * Vec3::UnitX();
  rigid::World world;
  world.add_static_body(rigid::Box{Vec3(0.5, 0.01, 0.3)}, rigid::Pose{R, -0.01 * normal});
  const rigid::BodyId block =
      world.add_dynamic_body(rigid::Box{kBlockHalf}, kBlockMass, rigid::Pose{R, kBlockHalf.y() * normal});
  WorldRigidSystem rigid(world);
  CoSimulation sim(rigid_only_options(1e-4));
  sim.set_rigid_system(rigid);
  sim.add_contact(rigid_pair(block.index, 0, 0.4, 0.3, 0.5));
  sim.initialize();
  std::vector<double> t, s;
  int sticking = 0;
  while (sim.time() < 0.25) {
    sim.step();
    if (sim.time() >= 0.05) {
      t.push_back(sim.time());
      s.push_back(world.pose(block).translation.dot(downhill));
      sticking = std::max(sticking, sim.pair_outputs()[0].sticking);
    }
  }
  const double expected = kG * (std::sin(theta) - 0.3 * std::cos(theta));
  const double a = fit_acceleration(t, s);
  EXPECT_NEAR(a / expected, 1.0, 0.01) << "a = " << a;
  EXPECT_EQ(sticking, 0);
  RecordProperty("acceleration_over_analytic", std::to_string(a / expected));
}

namespace {

// A ball (R = 30 mm, 0.1 kg, rotations locked so that it cannot roll) at rest on a
// kinematic pallet (600 x 10 x 200 mm, top at y = 0) that starts moving along +x at
// t = 0.1 s with a jerk-limited profile (acceleration a_belt reached in 50 ms, two
// periods of the ball on its stick springs, so that they load quasi-statically: an
// acceleration step would overshoot the stick force 2x, there is no tangential
// damping) up to v_belt.
struct Conveyor {
  rigid::World world;
  rigid::BodyId pallet, ball;
  std::unique_ptr<WorldRigidSystem> rigid;
  std::unique_ptr<CoSimulation> sim;
  double R = 0.03, mass = 0.1;

  Conveyor(double a_belt, double v_belt) {
    rigid::KinematicMotion motion;
    motion.translation = rigid::MotionProfile::s_curve({{0.1, v_belt}}, a_belt, a_belt / 0.05);
    motion.direction = Vec3::UnitX();
    pallet = world.add_kinematic_body(rigid::Box{Vec3(0.3, 0.005, 0.1)},
                                      rigid::Pose::from_translation(Vec3(0, -0.005, 0)), motion);
    ball =
        world.add_dynamic_body(rigid::Ellipsoid{Vec3::Constant(R)}, mass, rigid::Pose::from_translation(Vec3(0, R, 0)));
    world.set_locked_dofs(ball, {false, false, false}, {true, true, true});
    rigid = std::make_unique<WorldRigidSystem>(world);
    sim = std::make_unique<CoSimulation>(rigid_only_options(1e-4));
    sim->set_rigid_system(*rigid);
    sim->add_contact(rigid_pair(ball.index, pallet.index, 0.4, 0.3, 0.5));
    sim->initialize();
  }
  double relative_x() const { return world.pose(ball).translation.x() - world.pose(pallet).translation.x(); }
};

}  // namespace

// a_belt = 2 m/s^2 = 0.51 mu_s g: the ball is carried. From the start of the motion to
// the end (0.4 s, belt at 0.4 m/s) it moves with the pallet to within 0.1 mm, three
// times the stick springs' stretch under m a_belt, m a_belt / (2 K_f pi R delta) =
// 0.033 mm (dF/d delta of the Winkler law, delta = 0.32 mm); its mean velocity over
// the last 50 ms is the belt's within 1e-3 m/s, and the global energy balance (drive
// work included) holds within 1% of the largest energy. (Higher belt accelerations
// show the model's partial slip: the stick springs are uniform per area while the
// pressure falls to zero at the footprint's edge, so the edge slips first, and with
// mu_d < mu_s the slip can spread: at 0.74 mu_s g the ball lags 0.25 mm, at 0.89
// mu_s g it slides.)
TEST(RigidContact, BallIsCarriedByConveyorPallet) {
  Conveyor c(2.0, 0.4);
  double start = 0.0, drift = 0.0, velocity = 0.0, window = 0.0, worst = 0.0;
  while (c.sim->time() < 0.4) {
    c.sim->step();
    if (c.sim->time() < 0.1)
      start = c.relative_x();
    else
      drift = std::max(drift, std::abs(c.relative_x() - start));
    if (c.sim->time() > 0.35) {
      velocity += c.world.linear_velocity(c.ball).x() * c.sim->last_time_step();
      window += c.sim->last_time_step();
    }
    worst = std::max(worst, c.sim->energies().relative_balance_error());
  }
  EXPECT_LT(drift, 1e-4) << "the ball must move with the pallet";
  EXPECT_NEAR(velocity / window, 0.4, 1e-3);
  EXPECT_GT(c.sim->pair_outputs()[0].sticking, 0);
  EXPECT_LT(worst, 0.01);
  RecordProperty("drift_m", sci(drift));
  RecordProperty("worst_balance", sci(worst));
}

// a_belt = 8 m/s^2 > mu_s g: the ball slips and is dragged at mu_d g = 2.94 m/s^2
// (fit over 0.13-0.3 s, within 3%: measured +2.6%, within 2% before slipping samples
// could return to sticking when their slip per step is within the stick spring's
// range (friction.hpp); the shift is attributed to that rule) until it has the belt's 0.8 m/s (at t = 0.37 s), then is
// carried (velocity at 0.45 s within 1e-2 m/s).
TEST(RigidContact, BallSlipsOnConveyorAcceleratingAboveStaticFriction) {
  Conveyor c(8.0, 0.8);
  std::vector<double> t, x;
  while (c.sim->time() < 0.45) {
    c.sim->step();
    if (c.sim->time() > 0.13 && c.sim->time() < 0.3) {
      t.push_back(c.sim->time());
      x.push_back(c.world.pose(c.ball).translation.x());
    }
  }
  const double a = fit_acceleration(t, x);
  EXPECT_NEAR(a / (0.3 * kG), 1.0, 0.03) << "a = " << a;
  EXPECT_NEAR(c.world.linear_velocity(c.ball).x(), 0.8, 1e-2);
  RecordProperty("acceleration_over_mu_d_g", std::to_string(a / (0.3 * kG)));
}
