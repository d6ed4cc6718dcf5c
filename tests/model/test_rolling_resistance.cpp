// Rolling resistance of a contact pair (contacts[].rolling_resistance_m;
// coupling/rolling_resistance.cpp) on a rubber ball thrown along a plane: it slides,
// rolls, decelerates at the closed-form rate of a moment eta N and stops for good,
// with the energy balance closed; and the keys' refusals.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "fe/nodal_rigid_body.hpp"
#include "src/model/scene_model.hpp"
#include "src/scene/parser.hpp"
#include "src/scene/scene_error.hpp"
#include "src/scene/spec.hpp"

namespace cosim::app {
namespace {

constexpr double kRadius = 0.05;  // m
constexpr double kGravity = 9.81;

// A full rubber ball (R = 50 mm, 512 hexes, E 10 MPa, nu 0.3, rho 1000) settled on the
// plane y = 0 by the equilibrium stage (it rests 0.8 mm deep in the penalty springs,
// hence the overlap guard's wider fraction) and then thrown along x at 0.2 m/s
// without spin.
std::string thrown_ball(double eta) {
  return "simulation:\n"
         "  end_time_s: 0.5\n"
         "  gravity: [0, -9.81, 0]\n"
         "  equilibrium: {enabled: true, max_time_s: 0.5, damping_alpha: 1000}\n"
         "  guards: {initial_overlap_element_fraction: 0.1}\n"
         "fe_bodies:\n"
         "  - name: ball\n"
         "    mesh: {ellipsoid: {semi_axes_m: [0.05, 0.05, 0.05], divisions: 8}}\n"
         "    material: {model: neo-hookean, E: 1.0e7, nu: 0.3, rho: 1000}\n"
         "    placement: {translation_m: [0, 0.05, 0]}\n"
         "    initial_velocity_m_s: [0.2, 0, 0]\n"
         "rigid_bodies:\n"
         "  - {name: ground, type: static, shape: {plane: {}}}\n"
         "contacts:\n"
         "  - {pair: [ball, ground], mu_static: 0.4, mu_dynamic: 0.3, damping_ratio: 0.5, rolling_resistance_m: " +
         std::to_string(eta) + "}\n";
}

fe::NodalRigidBody ball(const SceneModel& m) { return fe::nodal_rigid_body(m.fe_model(0)); }

// Rolling without slip against a moment eta N = eta m g: (I + m R^2) dw/dt = -eta m g,
// so the centre decelerates at a = eta g / (R (1 + I / (m R^2))) (I about the centre;
// a solid sphere's 2/5 gives 5/7 eta g / R). I is the mesh's lumped inertia.
double rolling_deceleration(const fe::NodalRigidBody& b, double eta) {
  const double k = b.inertia(2, 2) / (b.mass * kRadius * kRadius);
  return eta * kGravity / (kRadius * (1.0 + k));
}

struct Samples {
  double v_early = 0.0, v_late = 0.0;  // centre speed at t1, t2 (m/s)
  double x_stop = 0.0, x_end = 0.0;    // centre x at the stop check and at the end
  double v_end = 0.0;                  // |v_x| at the end (it rings vertically on the springs)
  double energy_error = 0.0;           // relative balance error at the end
  double max_moment_ratio = 0.0;       // largest |M| / (eta N) over the steps
};

Samples run_ball(double eta, double t1, double t2, double t_stop) {
  SceneModel model(parse_scene(thrown_ball(eta), "ball.yaml"));
  Samples s;
  auto run_to = [&](double t) {
    while (model.time() < t - 1e-12) {
      model.advance(t);
      const coupling::ContactPairOutput& o = model.simulation().pair_outputs().at(0);
      if (eta > 0.0 && o.normal_force > 0.0)
        s.max_moment_ratio = std::max(s.max_moment_ratio, o.rolling_moment / (eta * o.normal_force));
    }
  };
  run_to(t1);
  s.v_early = ball(model).velocity.linear.x();
  run_to(t2);
  s.v_late = ball(model).velocity.linear.x();
  run_to(t_stop);
  s.x_stop = ball(model).velocity.centre.x();
  run_to(0.5);
  s.x_end = ball(model).velocity.centre.x();
  s.v_end = std::abs(ball(model).velocity.linear.x());
  s.energy_error = model.simulation().energies().relative_balance_error();
  return s;
}

// eta = 3 mm (eta / R = 0.06): the ball slides until w R = v (at about 0.023 s with
// mu_d 0.3), then rolls from about 0.133 m/s decelerating at a (0.416 m/s^2 with the
// mesh's inertia) and stops near 0.34 s. Measured between 0.05 and 0.25 s, inside the
// rolling phase, the deceleration is within 8% of a: the faceted 8-division ball's
// own rolling (eta = 0) changes its speed by up to 5% over that time as its nodes
// come into and out of contact, which bounds how closely a coarse ball can follow a
// smooth sphere's law. The ball is then at rest for good: from 0.4 to 0.5 s its centre
// moves less than 0.02 mm and its rolling speed is below 0.5 mm/s, while without rolling
// resistance it still rolls at over 0.1 m/s. While it rolls, the moment is eta N
// exactly (never above), and the energy balance closes within 0.5% of the peak.
TEST(RollingResistance, ThrownBallDeceleratesAtTheClosedFormRateAndStops) {
  const double eta = 0.003, t1 = 0.05, t2 = 0.25;
  const Samples free = run_ball(0.0, t1, t2, 0.4);
  const Samples resisted = run_ball(eta, t1, t2, 0.4);

  SceneModel reference(parse_scene(thrown_ball(eta), "ball.yaml"));
  const double expected = rolling_deceleration(ball(reference), eta);
  const double measured = (resisted.v_early - resisted.v_late) / (t2 - t1);
  EXPECT_NEAR(measured, expected, 0.08 * expected) << "measured " << measured << " m/s^2";
  EXPECT_LT(std::abs(free.v_early - free.v_late), 0.05 * free.v_early) << "the free ball's own rolling";
  EXPECT_GT(resisted.v_late, 0.01) << "still rolling at t2";
  EXPECT_LT(std::abs(resisted.x_end - resisted.x_stop), 2e-5);
  EXPECT_LT(resisted.v_end, 5e-4);
  EXPECT_GT(free.v_end, 0.1) << "without rolling resistance the ball rolls on";
  EXPECT_LE(resisted.max_moment_ratio, 1.0 + 1e-12);
  EXPECT_GT(resisted.max_moment_ratio, 1.0 - 1e-12);
  EXPECT_LT(resisted.energy_error, 0.005);
  EXPECT_LT(free.energy_error, 0.005);
}

// Refused with the key's path: a negative length, and rolling resistance on a
// rigid-rigid pair.
TEST(RollingResistance, BadKeysAreRefusedNamingThem) {
  try {
    parse_scene(thrown_ball(-0.001), "ball.yaml");
    FAIL() << "a negative rolling_resistance_m was accepted";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("rolling_resistance_m"), std::string::npos) << e.what();
  }
  const std::string rigid_pair =
      "simulation: {end_time_s: 0.1, gravity: [0, -9.81, 0]}\n"
      "rigid_bodies:\n"
      "  - {name: ground, type: static, shape: {plane: {}}}\n"
      "  - {name: cube, type: dynamic, mass_kg: 1, shape: {box: {half_extents_m: [0.01, 0.01, 0.01]}},\n"
      "     pose: {translation_m: [0, 0.01, 0]}}\n"
      "contacts:\n"
      "  - {pair: [cube, ground], rolling_resistance_m: 0.001}\n";
  try {
    parse_scene(rigid_pair, "cube.yaml");
    FAIL() << "rolling resistance on a rigid-rigid pair was accepted";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("rolling_resistance_m"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace cosim::app
