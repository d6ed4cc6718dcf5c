// A finger on a drum that spins up: its root rides the drum exactly and the free
// length lags by the quasi-static inertial bending of a cantilever under the
// tangential load of the drum's angular acceleration.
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

// Drum (radius R = 83 mm, the paper's A/B drum) about the vertical Y axis, ramped to
// 20 rpm at a constant angular acceleration a_d (trapezoidal profile); a radial rubber
// finger (100 x 10 x 10 mm, 20 x 2 x 2 hexes) clamped to it at r = R. During the ramp
// the finger carries the tangential inertial load q(x) = rho A a_d (R + x), x from the
// root, so its tip lags by the Euler-Bernoulli cantilever deflection
//   d = (q0 L^4 / 8 + 11 q1 L^5 / 120) / (E I),  q0 = rho A a_d R,  q1 = rho A a_d
// (uniform plus linearly increasing load). The sudden onset of a_d makes the tip ring
// about that deflection with the first-mode period, so the lag is averaged over four
// periods: within 5% of d (measured 0.981). Centrifugal stiffening (w^2 / w1^2 < 1e-3) and Coriolis
// terms are negligible at these speeds.
TEST(CoSimulation, FingerOnSpinningDrumLagsByInertialBending) {
  const double R = 0.083, L = 0.1, side = 0.01, drum_acceleration = 5.0;  // rad/s^2
  const double omega_final = rigid::rpm_to_rad_per_s(20.0);
  rigid::WorldOptions wo;
  wo.gravity = Vec3::Zero();
  rigid::World world(wo);
  rigid::KinematicMotion spin;
  spin.rotation = rigid::MotionProfile::trapezoidal({{0.0, omega_final}}, drum_acceleration);
  spin.axis = Vec3::UnitY();
  spin.pivot = Vec3::Zero();
  const rigid::BodyId drum = world.add_kinematic_body(rigid::Cylinder{R, 0.05}, rigid::Pose{}, spin);
  WorldRigidSystem rigid_system(world);

  fe::BoxMeshSpec spec;
  spec.origin = {R, -side / 2, -side / 2};
  spec.lx = L;
  spec.ly = spec.lz = side;
  spec.nx = 20;
  spec.ny = spec.nz = 2;
  fe::MaterialParameters rubber;  // E 6.1 MPa, nu 0.49, rho 1000
  fe::Model finger(fe::make_box_mesh(spec), {fe::BlockSettings{rubber, {}, {}}});
  CoSimulation sim;
  sim.set_rigid_system(rigid_system);
  const int body = sim.add_fe_body(finger, {"finger"});
  sim.attach_nodes(body, finger.mesh().node_sets.at("xmin"), drum.index);
  sim.initialize();

  const double I = std::pow(side, 4) / 12.0, A = side * side, E = rubber.youngs_modulus;
  const double q0 = rubber.density * A * drum_acceleration * R, q1 = rubber.density * A * drum_acceleration;
  const double expected = (q0 * std::pow(L, 4) / 8.0 + 11.0 * q1 * std::pow(L, 5) / 120.0) / (E * I);
  const double f1 = 1.87510407 * 1.87510407 / (2 * std::numbers::pi * L * L) * std::sqrt(E * I / (rubber.density * A));
  const double window_start = 0.02, window_end = window_start + 4.0 / f1;
  ASSERT_LT(window_end, omega_final / drum_acceleration) << "the window must lie inside the ramp";

  const std::vector<fe::Index>& tip = finger.mesh().node_sets.at("xmax");
  double lag_integral = 0.0, window = 0.0, worst_root = 0.0;
  while (sim.time() < window_end) {
    sim.step();
    if (sim.time() < window_start) continue;
    const rigid::Pose pose = world.pose(drum);
    const double theta = std::atan2(-pose.rotation(2, 0), pose.rotation(0, 0));
    const Vec3 tangent(-std::sin(theta), 0.0, -std::cos(theta));  // direction of motion
    double lag = 0.0;
    for (fe::Index i : tip) {
      const Vec3 X(finger.mesh().x[i], finger.mesh().y[i], finger.mesh().z[i]);
      lag += -(finger.position(i) - pose.apply(X)).dot(tangent) / tip.size();
    }
    lag_integral += lag * sim.last_time_step();
    window += sim.last_time_step();
  }
  for (fe::Index i : finger.mesh().node_sets.at("xmin")) {
    const Vec3 X(finger.mesh().x[i], finger.mesh().y[i], finger.mesh().z[i]);
    worst_root = std::max(worst_root, (finger.position(i) - world.pose(drum).apply(X)).norm());
  }
  const double mean_lag = lag_integral / window;
  EXPECT_LT(worst_root, 1e-15);
  EXPECT_NEAR(mean_lag / expected, 1.0, 0.05) << "mean tip lag " << mean_lag << " m, Euler-Bernoulli " << expected;
  RecordProperty("mean_lag_over_euler_bernoulli", std::to_string(mean_lag / expected));
}
