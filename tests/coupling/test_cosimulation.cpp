// The co-simulation loop: two FE bars colliding head-on (momentum, energy, the 1D
// elastic-impact velocity exchange), a rigid ball on an FE block (FE-rigid momentum
// exchange with a dynamic rigid body), FE nodes riding a drum at 20 rpm, FE-FE
// friction, and determinism.
#include "coupling/cosimulation.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <numbers>

#include "coupling/world_rigid_system.hpp"
#include "rigid/world.hpp"
#include "tests/coupling/contact_fixtures.hpp"
#include "tests/coupling/simple_rigid.hpp"

using namespace cosim;
using namespace cosim::coupling;
using namespace cosim::coupling::testing;

namespace {

// Two identical bars (50 x 5 x 5 mm, 20 x 1 x 1 hexes, linear elastic, nu = 0: 1D
// waves at c = sqrt(E / rho)) approach at v_a = 2 and v_b = -0.5 m/s with a 0.2 mm
// gap, two-way node-to-segment contact, frictionless.
struct Bars {
  std::unique_ptr<fe::Model> a, b;
  std::unique_ptr<CoSimulation> sim;
  double va = 2.0, vb = -0.5, length = 0.05;

  void build(double mu_s = 0.0, double mu_d = 0.0) {
    const fe::MaterialParameters m = material(fe::MaterialModel::LinearElastic, 6.1e6, 0.0, 1000.0);
    a = std::make_unique<fe::Model>(block_mesh(length, 0.005, 0.005, 20, 1, 1, {0.0, 0.0, 0.0}),
                                    std::vector<fe::BlockSettings>{fe::BlockSettings{m, {}, {}}});
    b = std::make_unique<fe::Model>(block_mesh(length, 0.005, 0.005, 20, 1, 1, {length + 2e-4, 0.0, 0.0}),
                                    std::vector<fe::BlockSettings>{fe::BlockSettings{m, {}, {}}});
    for (fe::Index i = 0; i < a->num_nodes(); ++i) a->set_initial_velocity(i, Vec3(va, 0, 0));
    for (fe::Index i = 0; i < b->num_nodes(); ++i) b->set_initial_velocity(i, Vec3(vb, 0, 0));
    sim = std::make_unique<CoSimulation>();
    const int ia = sim->add_fe_body(*a, {"a"}), ib = sim->add_fe_body(*b, {"b"});
    ContactPairDefinition d;
    d.name = "a-b";
    d.a = BodyRef::fe(ia);
    d.b = BodyRef::fe(ib);
    d.parameters.friction = {mu_s, mu_d, 0.0};
    sim->add_contact(d);
    sim->initialize();
  }
};

}  // namespace

// Through the impact the total momentum is conserved to 1e-6 of sum m |v| (contact
// forces are equal and opposite by construction: measured ~1e-15); the energy is
// not created (final KE + IE <= initial, within 0.1%); after the impact the bars have
// exchanged their velocities, as two identical elastic bars do, within 5%.
TEST(CoSimulation, BarsCollidingHeadOnConserveMomentumAndExchangeVelocities) {
  Bars s;
  s.build();
  const double mass = s.a->total_mass();
  const Vec3 p0 = momentum(*s.a) + momentum(*s.b);
  const double scale = mass * (std::abs(s.va) + std::abs(s.vb));
  const double e0 = 0.5 * mass * (s.va * s.va + s.vb * s.vb);
  const double c = std::sqrt(6.1e6 / 1000.0);
  double worst = 0.0;
  bool touched = false;
  while (s.sim->time() < 2e-4 / 2.5 + 2 * s.length / c + 1e-3) {
    s.sim->step();
    worst = std::max(worst, (momentum(*s.a) + momentum(*s.b) - p0).norm() / scale);
    touched = touched || s.sim->pair_outputs()[0].active > 0;
  }
  ASSERT_TRUE(touched);
  EXPECT_EQ(s.sim->pair_outputs()[0].active, 0) << "the bars should have separated";
  EXPECT_LT(worst, 1e-6);
  const CoSimEnergy& E = s.sim->energies();
  const double final_energy = E.fe_kinetic + E.fe_internal + E.fe_hourglass;
  EXPECT_LE(final_energy, e0 * (1 + 1e-3)) << "final " << final_energy << " J, initial " << e0 << " J";
  EXPECT_LT(std::abs(E.balance_error()), 1e-3 * e0);
  EXPECT_NEAR(centroid_velocity(*s.a).x(), s.vb, 0.05 * (s.va - s.vb));
  EXPECT_NEAR(centroid_velocity(*s.b).x(), s.va, 0.05 * (s.va - s.vb));
  RecordProperty("momentum_error", sci(worst));
  RecordProperty("energy_ratio", std::to_string(final_energy / e0));
}

// Bitwise repeatable: two identical runs give identical states.
TEST(CoSimulation, RunsAreDeterministic) {
  auto run = [] {
    Bars s;
    s.build(0.4, 0.3);
    for (int k = 0; k < 400; ++k) s.sim->step();
    return std::make_pair(s.a->positions(), s.b->velocities());
  };
  const auto first = run(), second = run();
  for (int c = 0; c < 3; ++c) {
    EXPECT_EQ(first.first[c], second.first[c]);
    EXPECT_EQ(first.second[c], second.second[c]);
  }
}

// A dynamic rigid ball (R = 5 mm, 2 g, v = -1 m/s) hits a free rubber block (no
// gravity): FE and rigid momentum together are conserved to 1e-9 of m |v| (the
// rigid body receives exactly the opposite of the FE nodal forces), the ball
// rebounds, and the global energy balance (FE + rigid + contact) closes within 1%.
TEST(CoSimulation, RigidBallOnFeBlockExchangesMomentum) {
  fe::Model block(block_mesh(0.02, 0.02, 0.01, 4, 4, 2, {-0.01, -0.01, -0.01}), {fe::BlockSettings{rubber(), {}, {}}});
  SimpleRigidSystem rigid;
  const double R = 0.005, m = 0.002, v0 = 1.0;
  Pose pose;
  pose.translation = Vec3(0.001, 0.0005, R + 1e-4);
  DynamicProperties props;
  props.mass = m;
  props.inertia_diagonal = Vec3::Constant(0.4 * m * R * R);
  props.velocity = Vec3(0, 0, -v0);
  const std::size_t ball = rigid.add_dynamic("ball", SphereShape{R}, pose, props);
  CoSimulation sim;
  sim.set_rigid_system(rigid);
  const int body = sim.add_fe_body(block, {"block"});
  ContactPairDefinition d;
  d.a = BodyRef::fe(body);
  d.b = BodyRef::rigid(static_cast<int>(ball));
  d.parameters.friction = {0.4, 0.3, 0.0};
  sim.add_contact(d);
  sim.initialize();
  const Vec3 p0 = momentum(block) + m * rigid.linear_velocity(ball);
  double worst = 0.0;
  int max_active = 0;
  while (sim.time() < 3e-3) {
    sim.step();
    worst = std::max(worst, (momentum(block) + m * rigid.linear_velocity(ball) - p0).norm() / (m * v0));
    max_active = std::max(max_active, sim.pair_outputs()[0].active);
  }
  EXPECT_GT(max_active, 0);
  EXPECT_LT(worst, 1e-9);
  EXPECT_GT(rigid.linear_velocity(ball).z(), 0.0) << "the ball should bounce back";
  EXPECT_LT(sim.energies().relative_balance_error(), 0.01);
  RecordProperty("momentum_error", sci(worst));
  RecordProperty("ball_rebound_velocity", std::to_string(rigid.linear_velocity(ball).z()));
}

// A finger (40 x 6 x 6 mm rubber) whose root nodes are attached to a drum (radius
// 80 mm) turning about z at 20 rpm (paper Table 7) from t = 0: after 0.1 s every root
// node is exactly at R(t) X + T(t) of the drum's pose, to round-off (1e-15 m), while
// the free finger lags and bends.
TEST(CoSimulation, AttachedNodesFollowDrumAt20RpmExactly) {
  fe::Model finger(block_mesh(0.04, 0.006, 0.006, 8, 1, 1, {0.0, -0.003, -0.003}),
                   {fe::BlockSettings{rubber(), {}, {}}});
  SimpleRigidSystem rigid;
  const double omega = 20.0 * 2.0 * std::numbers::pi / 60.0;
  Pose drum0;
  drum0.translation = Vec3(-0.08, 0.0, 0.0);
  const std::size_t drum =
      rigid.add_kinematic("drum", SphereShape{0.079}, rotating_motion(drum0, Vec3::UnitZ(), drum0.translation, omega));
  std::vector<fe::Index> root;
  for (fe::Index i = 0; i < finger.num_nodes(); ++i)
    if (finger.mesh().x[i] == 0.0) root.push_back(i);
  CoSimulation sim;
  sim.set_rigid_system(rigid);
  const int body = sim.add_fe_body(finger, {"finger"});
  sim.attach_nodes(body, root, static_cast<int>(drum));
  sim.initialize();
  sim.run_until(0.1);
  const Pose p = rigid.pose_at(drum, sim.time());
  double worst = 0.0;
  for (fe::Index i : root) {
    const Vec3 X(finger.mesh().x[i], finger.mesh().y[i], finger.mesh().z[i]);
    const Vec3 expected = p.rotation * (X - drum0.translation) + p.translation;
    worst = std::max(worst, (finger.position(i) - expected).norm());
  }
  EXPECT_LT(worst, 1e-15);
  EXPECT_NEAR(std::atan2(p.rotation(1, 0), p.rotation(0, 0)), omega * 0.1, 1e-12);
  // The tip has moved with the drum (it is carried round) but lags the rigid motion.
  const fe::Index tip = static_cast<fe::Index>(finger.num_nodes() - 1);
  const Vec3 X(finger.mesh().x[tip], finger.mesh().y[tip], finger.mesh().z[tip]);
  const Vec3 rigid_tip = p.rotation * (X - drum0.translation) + p.translation;
  EXPECT_GT(finger.position(tip).y(), 0.5 * rigid_tip.y());
  EXPECT_GT((finger.position(tip) - rigid_tip).norm(), 1e-7);
  RecordProperty("root_error_m", sci(worst));
}

// FE against FE with friction: a rubber block on a fixed rubber slab, gravity tilted
// by 30 deg: the block slides at g (sin 30 - mu_d cos 30) within 3%, through the
// two-way node-to-segment path and barycentric force distribution.
TEST(CoSimulation, FeBlockSlidesOnFeSlabAtDynamicFrictionAcceleration) {
  const double theta = 30.0 * std::numbers::pi / 180.0, g = 9.81;
  fe::Model slab(block_mesh(0.08, 0.04, 0.004, 16, 8, 1, {-0.02, -0.02, -0.004}),
                 {fe::BlockSettings{rubber(), {}, {}}});
  fe::Model block(block_mesh(0.02, 0.02, 0.004, 4, 4, 2, {-0.01, -0.01, 0.0}), {fe::BlockSettings{rubber(), {}, {}}});
  std::vector<fe::Index> bottom;
  for (fe::Index i = 0; i < slab.num_nodes(); ++i)
    if (slab.mesh().z[i] == -0.004) bottom.push_back(i);
  slab.fix_nodes(bottom);
  CoSimulation sim;
  const int is = sim.add_fe_body(slab, {"slab"}), ib = sim.add_fe_body(block, {"block"});
  ContactPairDefinition d;
  d.a = BodyRef::fe(ib);
  d.b = BodyRef::fe(is);
  d.parameters.damping_ratio = 0.5;
  d.parameters.friction = {0.4, 0.3, 0.0};
  sim.add_contact(d);
  sim.initialize();
  auto& f = block.applied_forces();
  for (fe::Index i = 0; i < block.num_nodes(); ++i) {
    f[0][i] = block.nodal_mass()[i] * g * std::sin(theta);
    f[2][i] = -block.nodal_mass()[i] * g * std::cos(theta);
  }
  std::vector<double> t, x;
  double normal = 0.0, friction_ratio = 0.0;
  while (sim.time() < 0.04) {
    sim.step();
    if (sim.time() >= 0.01) {
      t.push_back(sim.time());
      x.push_back(centroid(block).x());
      const ContactPairOutput& out = sim.pair_outputs()[0];
      normal += out.force_on_a.z();
      friction_ratio += -out.force_on_a.x() / out.force_on_a.z();
    }
  }
  const double expected = g * (std::sin(theta) - 0.3 * std::cos(theta));
  const double a = fit_acceleration(t, x);
  EXPECT_NEAR(a / expected, 1.0, 0.03) << "a = " << a;
  EXPECT_GT(sim.pair_outputs()[0].active, 0);
  // One contact per (slave body, slave node, master) pair, in key order.
  const auto& contacts = sim.contact().contacts();
  for (std::size_t k = 1; k < contacts.size(); ++k) EXPECT_TRUE(key_less(contacts[k - 1], contacts[k]));
  // Time averages over the sliding window: the contact carries m g cos(theta) and
  // the friction resultant is mu_d times it.
  EXPECT_NEAR(normal / t.size() / (block.total_mass() * g * std::cos(theta)), 1.0, 0.01);
  EXPECT_NEAR(friction_ratio / t.size(), 0.3, 0.01);
  RecordProperty("acceleration_over_analytic", std::to_string(a / expected));
}

// rigid::World (Bullet) through WorldRigidSystem: a dynamic ball (ellipsoid with equal
// semi-axes, R = 8 mm, 1 g) dropped from 1 mm onto a rubber block (20 x 10 x 20 mm,
// 4 g) resting on a static Bullet plane, gravity -Y (the paper's vertical). The ball
// bounces and settles (contact damping zeta_c = 1 on the ball, mass damping 300 1/s
// in the block); over the last 100 ms the mean contact force on the ball is m_ball g
// and the ground carries (m_block + m_ball) g, within 2% (impulse balance: the
// ball's and block's momenta change by less than that); the contact interface's
// energy balance stays within 1% of the largest energy throughout and the global one
// (FE + Bullet + contact) ends within 0.5%. Over the first 50 ms the ball's momentum
// change equals the contact impulse it received minus gravity's (2%), it never sinks
// more than 0.1 R into the block (no tunnelling), and it ends resting on top.
TEST(CoSimulation, BulletBallDroppedOnFeBlockComesToRestCarryingItsWeight) {
  const double g = rigid::kStandardGravity, R = 0.008, ball_mass = 0.001, h = 0.01;
  rigid::World world;  // gravity (0, -g, 0)
  world.add_static_body(rigid::Plane{}, rigid::Pose{});
  const rigid::BodyId ball = world.add_dynamic_body(rigid::Ellipsoid{Vec3::Constant(R)}, ball_mass,
                                                    rigid::Pose::from_translation(Vec3(0.0, h + R + 0.001, 0.0)));
  WorldRigidSystem rigid(world);
  fe::ModelOptions options;
  options.gravity = Vec3(0, -g, 0);
  options.rayleigh.alpha = 300.0;
  fe::Model block(block_mesh(0.02, h, 0.02, 4, 2, 4, {-0.01, 0.0, -0.01}), {fe::BlockSettings{rubber(), {}, {}}},
                  options);
  CoSimulation sim;
  sim.set_rigid_system(rigid);
  const int b = sim.add_fe_body(block, {"block"});
  ContactPairDefinition ground;
  ground.name = "block-ground";
  ground.a = BodyRef::fe(b);
  ground.b = BodyRef::rigid(0);
  ground.parameters.damping_ratio = 0.5;
  sim.add_contact(ground);
  ContactPairDefinition top = ground;
  top.name = "block-ball";
  top.b = BodyRef::rigid(ball.index);
  top.parameters.damping_ratio = 1.0;
  sim.add_contact(top);
  sim.initialize();
  double worst_balance = 0.0, bounce_velocity = 0.0, ball_force = 0.0, ground_force = 0.0, window = 0.0;
  double deepest = 0.0, contact_impulse = 0.0;
  bool momentum_checked = false;
  const double v_start = world.linear_velocity(ball).y();
  while (sim.time() < 0.3) {
    sim.step();
    deepest = std::max(deepest, sim.pair_outputs()[1].max_penetration);
    if (!momentum_checked) contact_impulse += -sim.pair_outputs()[1].force_on_a.y() * sim.last_time_step();
    if (!momentum_checked && sim.time() >= 0.05) {
      momentum_checked = true;
      // Momentum exchange over the first bounce: the ball's momentum change equals
      // the contact impulse it received (equal and opposite to the FE side's) minus
      // gravity's, within the step-size variation of the time integral (2%).
      const double dp = ball_mass * (world.linear_velocity(ball).y() - v_start) + ball_mass * g * world.time();
      EXPECT_NEAR(dp / contact_impulse, 1.0, 0.02) << "ball momentum change vs contact impulse";
    }
    // The contact interface's own balance (fe::Model's report has a one-step
    // transient of ~1.5% at the impact step itself: its internal energy is at t_n, the
    // impulsive load's work is split half and half over the step).
    worst_balance = std::max(worst_balance, std::abs(sim.energies().contact.balance_error()) / sim.energies().peak);
    bounce_velocity = std::max(bounce_velocity, world.linear_velocity(ball).y());
    if (sim.time() > 0.2) {
      const double dt = sim.last_time_step();
      ball_force += -sim.pair_outputs()[1].force_on_a.y() * dt;
      ground_force += sim.pair_outputs()[0].force_on_a.y() * dt;
      window += dt;
    }
  }
  EXPECT_GT(bounce_velocity, 0.01) << "the ball should bounce";
  EXPECT_TRUE(momentum_checked);
  // It fell 1 mm: at least its impact momentum m sqrt(2 g 1 mm) went through the contact.
  EXPECT_GT(contact_impulse, ball_mass * std::sqrt(2 * g * 0.001)) << "the ball must have hit the block";
  EXPECT_LT(deepest, 0.1 * R) << "no tunnelling: the ball never sinks far into the block";
  EXPECT_GT(world.pose(ball).translation.y(), h + R - 0.1 * R) << "the ball rests on top of the block";
  EXPECT_LT(world.linear_velocity(ball).norm(), 0.01) << "the ball should have settled";
  EXPECT_NEAR(ball_force / window / (ball_mass * g), 1.0, 0.02);
  EXPECT_NEAR(ground_force / window / ((block.total_mass() + ball_mass) * g), 1.0, 0.02);
  EXPECT_LT(worst_balance, 0.01);
  EXPECT_LT(sim.energies().relative_balance_error(), 0.005);  // global, at the end
  RecordProperty("final_relative_balance", std::to_string(sim.energies().relative_balance_error()));
  RecordProperty("bounce_velocity", std::to_string(bounce_velocity));
  RecordProperty("mean_ball_force_over_weight", std::to_string(ball_force / window / (ball_mass * g)));
  RecordProperty("worst_relative_balance", std::to_string(worst_balance));
}

// The paper's drum (Table 4/7: 20 rpm about the vertical Y axis) as a kinematic
// rigid::World cylinder; a finger's root nodes, 83 mm from the axis, are attached to
// it: after 0.2 s they sit on the drum's exact profile pose to round-off.
TEST(CoSimulation, FingerRootAttachedToBulletDrumAt20RpmFollowsIt) {
  rigid::WorldOptions wo;
  wo.gravity = Vec3::Zero();
  rigid::World world(wo);
  rigid::KinematicMotion spin;
  spin.rotation = rigid::MotionProfile::constant(rigid::rpm_to_rad_per_s(20.0));
  spin.axis = Vec3::UnitY();
  spin.pivot = Vec3::Zero();
  const rigid::BodyId drum = world.add_kinematic_body(rigid::Cylinder{0.083, 0.05}, rigid::Pose{}, spin);
  WorldRigidSystem rigid(world);
  fe::Model finger(block_mesh(0.04, 0.006, 0.006, 8, 1, 1, {0.083, -0.003, -0.003}),
                   {fe::BlockSettings{rubber(), {}, {}}});
  std::vector<fe::Index> root;
  for (fe::Index i = 0; i < finger.num_nodes(); ++i)
    if (finger.mesh().x[i] == 0.083) root.push_back(i);
  CoSimulation sim;
  sim.set_rigid_system(rigid);
  const int body = sim.add_fe_body(finger, {"finger"});
  sim.attach_nodes(body, root, drum.index);
  sim.initialize();
  sim.run_until(0.2);
  EXPECT_NEAR(world.time(), sim.time(), 1e-12);
  const rigid::Pose p = world.pose(drum);
  double worst = 0.0;
  for (fe::Index i : root) {
    const Vec3 X(finger.mesh().x[i], finger.mesh().y[i], finger.mesh().z[i]);
    worst = std::max(worst, (finger.position(i) - p.apply(X)).norm());
  }
  EXPECT_LT(worst, 1e-15);
  const double angle = rigid::rpm_to_rad_per_s(20.0) * 0.2;
  EXPECT_NEAR(std::atan2(-p.rotation(2, 0), p.rotation(0, 0)), angle, 1e-12);
  RecordProperty("root_error_m", sci(worst));
}

TEST(CoSimulation, SetUpErrorsAreTyped) {
  fe::Model block(block_mesh(0.01, 0.01, 0.01, 1, 1, 1), {fe::BlockSettings{rubber(), {}, {}}});
  SimpleRigidSystem rigid;
  DynamicProperties props;
  rigid.add_dynamic("ball", SphereShape{0.01}, Pose{}, props);
  CoSimulation sim;
  sim.set_rigid_system(rigid);
  const int body = sim.add_fe_body(block);
  EXPECT_THROW(sim.attach_nodes(body, {0}, 0), InvalidContactParameter);  // dynamic body
  ContactPairDefinition d;
  d.a = BodyRef::fe(body);
  d.b = BodyRef::fe(body);
  sim.add_contact(d);
  EXPECT_THROW(sim.initialize(), InvalidContactParameter);  // self contact
  EXPECT_THROW(sim.step(), ContactError);                   // not initialized
}
