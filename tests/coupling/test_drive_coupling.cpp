// A torque-limited drum drive (rigid/drive.hpp) loaded two-way by the co-simulation
// (coupling/cosimulation.hpp step 4b): the attached finger's inertia slows its
// spin-up, and a block struck by the finger throws the drum back, the drive's load
// being what the finger passes on of the contact force's moment; an elastic support
// tied to a dynamic body is a two-body spring.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "coupling/cosimulation.hpp"
#include "coupling/world_rigid_system.hpp"
#include "fe/mesh_generators.hpp"
#include "rigid/world.hpp"

using namespace cosim;
using namespace cosim::coupling;
using Vec3 = Eigen::Vector3d;

namespace {

constexpr double kRadius = 0.083, kLength = 0.1, kSide = 0.01;  // the drum and its rubber finger (m)

rigid::DriveSpec torque_limited(double inertia, double limit) {
  rigid::DriveSpec d;
  d.model = rigid::DriveModel::PiTorque;
  d.inertia = inertia;
  d.kp = 0.1;
  d.ki = 1.0;
  d.effort_limit = limit;
  return d;
}

// The drum about +Y through the origin; a radial finger (20 x 2 x 2 hexes) along +X
// with its root face on the drum.
struct Rig {
  rigid::World world{rigid::WorldOptions{Vec3::Zero()}};
  rigid::BodyId drum;
  fe::Model finger;
  std::vector<fe::Index> roots;

  Rig(const rigid::DriveSpec& drive, double command_rate, double alpha) : finger(make_finger(alpha)) {
    rigid::KinematicMotion spin;
    spin.rotation = rigid::MotionProfile::steps({{0.0, command_rate}});  // from rest
    spin.axis = Vec3::UnitY();
    spin.rotation_drive = rigid::Drive(drive);
    drum = world.add_kinematic_body(rigid::Cylinder{kRadius, 0.05}, rigid::Pose{}, spin);
    roots = finger.mesh().node_sets.at("xmin");
  }
  static fe::Model make_finger(double alpha) {
    fe::BoxMeshSpec spec;
    spec.origin = {kRadius, -kSide / 2, -kSide / 2};
    spec.lx = kLength;
    spec.ly = spec.lz = kSide;
    spec.nx = 20;
    spec.ny = spec.nz = 2;
    fe::ModelOptions options;
    options.rayleigh.alpha = alpha;
    return fe::Model(fe::make_box_mesh(spec), {fe::BlockSettings{fe::MaterialParameters{}, {}, {}}}, options);
  }
  const rigid::KinematicMotion& motion() const { return world.kinematic_motion(drum); }
  // The finger's nodal inertia about the axis, roots left out (they belong to the drum).
  double free_inertia() const {
    double j = 0.0;
    std::vector<char> root(static_cast<std::size_t>(finger.num_nodes()), 0);
    for (fe::Index i : roots) root[static_cast<std::size_t>(i)] = 1;
    for (fe::Index i = 0; i < finger.num_nodes(); ++i) {
      if (root[static_cast<std::size_t>(i)]) continue;
      const Vec3 x = finger.position(i);
      j += finger.nodal_mass()[static_cast<std::size_t>(i)] * (x.x() * x.x() + x.z() * x.z());
    }
    return j;
  }
};

}  // namespace

// Saturated spin-up: (I + J_finger) a = T_max, J_finger the finger's inertia about the
// axis (its free nodes; the roots' inertia is left out of the load by design). The
// finger rings at its first mode (12.6 Hz), so a is the mean over 0.02-0.5 s (6 periods):
// within 3% (measured 0.6% low). Without the two-way load a would be T_max / I, 18% more.
TEST(DriveCoupling, FingerInertiaSlowsATorqueLimitedSpinUp) {
  const double inertia = 1e-3, limit = 0.02;
  Rig rig(torque_limited(inertia, limit), 10.0, 0.0);
  WorldRigidSystem rigid_system(rig.world);
  CoSimulation sim;
  sim.set_rigid_system(rigid_system);
  const int body = sim.add_fe_body(rig.finger, {"finger"});
  sim.attach_nodes(body, rig.roots, rig.drum.index);
  sim.initialize();
  const double j_free = rig.free_inertia();
  double t1 = 0.0, w1 = 0.0;
  while (sim.time() < 0.5) {
    sim.step();
    if (t1 == 0.0 && sim.time() >= 0.02) {
      t1 = sim.time();
      w1 = rig.motion().angular_rate_at(t1);
    }
    ASSERT_EQ(rig.motion().rotation_drive.motor_effort(), limit) << "saturated throughout, t = " << sim.time();
  }
  const double mean_acceleration = (rig.motion().angular_rate_at(sim.time()) - w1) / (sim.time() - t1);
  const double expected = limit / (inertia + j_free);
  EXPECT_NEAR(mean_acceleration / expected, 1.0, 0.03) << "J_finger = " << j_free << " kg m^2";
  RecordProperty("spin_up_over_closed_form", std::to_string(mean_acceleration / expected));
}

// A static block 3 mm ahead of the finger's last 18 mm: the finger strikes it at about
// 1 rad/s and the drum, pushed back through the finger's root, dips and rebounds
// (the motor saturated at T_max throughout, its integral frozen by anti-windup). The
// drive's load, gathered from the roots' forces, is what the finger passes on: by the
// finger's angular momentum balance about the axis, T_load = M_contact - dL_f/dt, with
// M_contact the moment of the contact force on the finger (the opposite of the
// block's reaction, recorded by the world) and L_f the finger's angular momentum (its
// free nodes). Over 0.07-0.5 s (two strikes): the mean load within 0.1% of the mean
// contact moment less delta L_f / delta t (measured 2.5e-5, the discrete balance of the
// central difference holds to rounding but for the window's half-step ends); the mean
// contact moment is -1.18 T_max: without the two-way load the drum would not dip.
TEST(DriveCoupling, FingerStrikingABlockSlowsTheDrumByTheContactMoment) {
  const double inertia = 1e-3, limit = 0.02, command = 2.0;
  Rig rig(torque_limited(inertia, limit), command, 0.0);
  // Block faces: x in [0.165, 0.2], z top at -0.008 (the finger's side at -0.005).
  const Vec3 block_centre(0.1825, 0.0, -0.023);
  const rigid::BodyId block =
      rig.world.add_static_body(rigid::Box{Vec3(0.0175, 0.02, 0.015)}, rigid::Pose::from_translation(block_centre));
  WorldRigidSystem rigid_system(rig.world);
  CoSimulation sim;
  sim.set_rigid_system(rigid_system);
  const int body = sim.add_fe_body(rig.finger, {"finger"});
  sim.attach_nodes(body, rig.roots, rig.drum.index);
  ContactPairDefinition d;
  d.a = BodyRef::fe(body);
  d.b = BodyRef::rigid(block.index);
  d.parameters.friction = {0.4, 0.3, 0.0};
  sim.add_contact(d);
  sim.initialize();
  std::vector<char> root(static_cast<std::size_t>(rig.finger.num_nodes()), 0);
  for (fe::Index i : rig.roots) root[static_cast<std::size_t>(i)] = 1;
  auto finger_momentum = [&] {  // about +Y through the origin, free nodes
    double l = 0.0;
    for (fe::Index i = 0; i < rig.finger.num_nodes(); ++i)
      if (!root[static_cast<std::size_t>(i)])
        l += rig.finger.nodal_mass()[static_cast<std::size_t>(i)] *
             rig.finger.position(i).cross(rig.finger.velocity(i)).y();
    return l;
  };

  const double t_start = 0.07, t_end = 0.5;
  double peak_rate = 0.0, lowest_after = command, load_sum = 0.0, contact_sum = 0.0, window = 0.0, l_start = 0.0;
  while (sim.time() < t_end) {
    sim.step();
    const double t = sim.time(), rate = rig.motion().angular_rate_at(t);
    if (sim.pair_outputs()[0].active == 0 && lowest_after == command) peak_rate = std::max(peak_rate, rate);
    if (sim.pair_outputs()[0].active > 0 || lowest_after < command) lowest_after = std::min(lowest_after, rate);
    if (t < t_start) continue;
    if (window == 0.0) l_start = finger_momentum();
    // The block's reaction of the step just taken (force on it, torque about its
    // origin): the contact force on the finger is its opposite.
    const Vec3 f = rig.world.reaction_force(block), tau = rig.world.reaction_torque(block);
    const double block_moment = (tau + block_centre.cross(f)).y();  // about the axis through the origin
    const double dt = sim.last_time_step();
    load_sum += rig.motion().rotation_drive.load() * dt;
    contact_sum += -block_moment * dt;
    window += dt;
  }
  const double mean_load = load_sum / window, mean_contact = contact_sum / window;
  const double momentum_rate = (finger_momentum() - l_start) / window;
  EXPECT_GT(peak_rate, 0.5);              // it spun up before the strike
  EXPECT_LT(lowest_after, 0.0);           // the strike throws the drum back
  EXPECT_LT(mean_contact, -0.5 * limit);  // the block resists, more than the motor can push
  EXPECT_NEAR(mean_load, mean_contact - momentum_rate, 1e-3 * std::abs(mean_contact))
      << "load " << mean_load << " N m, contact moment " << mean_contact << " N m, dL/dt " << momentum_rate;
  RecordProperty("load_over_contact_moment_less_momentum_rate",
                 std::to_string(mean_load / (mean_contact - momentum_rate)));
  RecordProperty("contact_moment_over_limit", std::to_string(mean_contact / limit));
}

// An elastic support tied to a dynamic rigid body (CoSimulation::tie_elastic_support):
// a rubber cube (its every node in the set) on a spring k to a free box of the same
// mass centred where the cube is (the spring's line of action through the box's
// centre: no torque on it; no contact pair, so they do not touch), no gravity, the
// cube launched at v0. The two oscillate against each other at
// w = sqrt(k (1 / m_fe + 1 / m_body)) (the cube's own modes are 100 times higher):
// the relative displacement's first zero crossing is at pi / w within 0.1% (measured
// 6e-6), and the total momentum stays m_fe v0 (the body takes exactly the opposite
// forces) to 1e-5 relative (measured 2e-6: the step varies slightly with the
// deformation, and the cube gets dt_avg f where the box gets dt f).
TEST(DriveCoupling, ElasticSupportTiedToADynamicBodyIsATwoBodySpring) {
  const double side = 0.02, k = 20.0, v0 = 0.05;
  fe::BoxMeshSpec spec;
  spec.origin = {-side / 2, -side / 2, -side / 2};
  spec.lx = spec.ly = spec.lz = side;
  spec.nx = spec.ny = spec.nz = 2;
  fe::Model cube(fe::make_box_mesh(spec), {fe::BlockSettings{fe::MaterialParameters{}, {}, {}}});
  std::vector<fe::Index> all(static_cast<std::size_t>(cube.num_nodes()));
  for (fe::Index i = 0; i < cube.num_nodes(); ++i) all[static_cast<std::size_t>(i)] = i;
  cube.add_elastic_support(
      fe::ElasticSupport(cube.mesh(), all, std::vector<double>(all.size(), 1.0), {k, 0.0, 0.0, 0.0}, "spring"));
  for (fe::Index i : all) cube.set_initial_velocity(i, Vec3(v0, 0.0, 0.0));
  const double m_fe = 1000.0 * side * side * side;

  rigid::World world(rigid::WorldOptions{Vec3::Zero()});
  const rigid::BodyId box = world.add_dynamic_body(rigid::Box{Vec3::Constant(0.01)}, m_fe, rigid::Pose{});
  WorldRigidSystem rigid_system(world);
  CoSimulation sim;
  sim.set_rigid_system(rigid_system);
  const int body = sim.add_fe_body(cube, {"cube"});
  sim.tie_elastic_support(body, 0, box.index);
  sim.initialize();

  auto cube_mean_x = [&] {
    double x = 0.0;
    for (fe::Index i : all) x += cube.position(i).x();
    return x / static_cast<double>(all.size());
  };
  auto cube_momentum = [&] {
    double p = 0.0;
    for (fe::Index i : all) p += cube.nodal_mass()[static_cast<std::size_t>(i)] * cube.velocity(i).x();
    return p;
  };
  const double x0 = cube_mean_x(), b0 = world.pose(box).translation.x();
  const double w = std::sqrt(k * (1.0 / m_fe + 1.0 / m_fe));
  double previous = 0.0, previous_t = 0.0, crossing = 0.0, worst_momentum = 0.0;
  while (sim.time() < 1.5 * std::numbers::pi / w) {
    sim.step();
    const double r = (cube_mean_x() - x0) - (world.pose(box).translation.x() - b0);
    if (crossing == 0.0 && previous > 0.0 && r <= 0.0)
      crossing = previous_t + (sim.time() - previous_t) * previous / (previous - r);
    previous = r;
    previous_t = sim.time();
    // Each step the cube gets dt_avg f_n and the box dt (-f_n): equal and opposite
    // while the step stays constant (it varies only with the cube's tiny deformation).
    worst_momentum =
        std::max(worst_momentum, std::abs(cube_momentum() + m_fe * world.linear_velocity(box).x() - m_fe * v0));
  }
  ASSERT_GT(crossing, 0.0);
  EXPECT_NEAR(crossing * w / std::numbers::pi, 1.0, 0.001) << "half period " << crossing << " s";
  EXPECT_LT(worst_momentum, 1e-5 * m_fe * v0);
  RecordProperty("momentum_drift_relative", std::to_string(worst_momentum / (m_fe * v0)));
  RecordProperty("half_period_over_closed_form", std::to_string(crossing * w / std::numbers::pi));
}
