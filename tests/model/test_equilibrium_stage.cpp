// The initial equilibrium stage (simulation.equilibrium; coupling::CoSimulation::
// run_equilibrium_stage, run by SceneModel's constructor): a rubber box placed on a
// plane with its bottom touching starts at rest carrying its weight, and a stage cut
// short fails with its typed error.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>

#include "src/model/model_error.hpp"
#include "src/model/scene_model.hpp"
#include "src/scene/parser.hpp"
#include "src/scene/spec.hpp"
#include "tests/support/run_command.hpp"

namespace cosim::app {
namespace {

// 20 x 10 x 20 mm rubber box (rho 1000: m = 4 g) standing on the plane y = 0, no
// initial gap: without the stage it would sink into the penalty spring and bounce.
std::string resting_box(const std::string& equilibrium) {
  return "simulation:\n"
         "  end_time_s: 1\n"
         "  gravity: [0, -9.81, 0]\n"
         "  equilibrium: " +
         equilibrium +
         "\n"
         "fe_bodies:\n"
         "  - name: box\n"
         "    mesh: {box: {lengths_m: [0.02, 0.01, 0.02], divisions: [4, 2, 4], origin_m: [-0.01, 0, -0.01]}}\n"
         "    material: {model: neo-hookean, E: 6.1e6, nu: 0.49, rho: 1000}\n"
         "rigid_bodies:\n"
         "  - {name: ground, type: static, shape: {plane: {}}}\n"
         "contacts:\n"
         "  - {pair: [box, ground], mu_static: 0.4, mu_dynamic: 0.3, penalty_scale: 0.1}\n";
}

constexpr double kWeight = 1000 * 0.02 * 0.01 * 0.02 * 9.81;  // N

double normal_force(const SceneModel& m) { return m.simulation().pair_outputs().at(0).normal_force; }

// The smallest and largest normal force over the steps up to `end` (s).
std::pair<double, double> force_range_until(SceneModel& model, double end) {
  double low = normal_force(model), high = low;
  while (model.time() < end) {
    model.advance(end);
    low = std::min(low, normal_force(model));
    high = std::max(high, normal_force(model));
  }
  return {low, high};
}

// At rest from t = 0: the first step's normal force within 0.5% of `weight`, and
// within 2% over every step to 0.1 s.
void expect_rests_carrying(SceneModel& model, double weight) {
  model.advance(1.0);
  EXPECT_NEAR(normal_force(model), weight, 0.005 * weight);
  const auto [low, high] = force_range_until(model, 0.1);
  EXPECT_GT(low, 0.98 * weight) << "min " << low << " N, weight " << weight << " N";
  EXPECT_LT(high, 1.02 * weight) << "max " << high << " N, weight " << weight << " N";
}

// After the stage the box carries its weight from the first step (0.5%) and goes on
// doing so for 0.1 s (2%): no alpha damping on the box, so any energy the stage left
// would show as the bounce the issue describes (0 to 2 W). The stage's final kinetic
// energy is within its tolerance of the peak, the clock starts at 0.
TEST(EquilibriumStage, BoxRestsOnThePlaneCarryingItsWeight) {
  SceneModel model(parse_scene(
      resting_box("{enabled: true, max_time_s: 0.5, damping_alpha: 1500, kinetic_energy_tolerance: 1.0e-4}"),
      "box.yaml"));
  ASSERT_TRUE(model.equilibrium().has_value());
  const coupling::EquilibriumStageReport& r = *model.equilibrium();
  EXPECT_TRUE(r.converged);
  EXPECT_GT(r.steps, 0);
  EXPECT_GT(r.peak_kinetic, 0.0);
  EXPECT_LE(r.final_kinetic, 1e-4 * r.peak_kinetic);
  ASSERT_EQ(r.settle_displacement.size(), 1u);
  EXPECT_GT(r.settle_displacement[0], 0.0);
  EXPECT_LT(r.centre_displacement[0].y(), 0.0);  // it sank into the spring and sagged
  EXPECT_EQ(model.time(), 0.0);
  EXPECT_EQ(model.simulation().step_count(), 0);

  expect_rests_carrying(model, kWeight);
}

// The box carrying a 4 g mass 5 mm above its top face (a rigid cluster with the top
// nodes: offset and rotary inertia): the stage relaxes the cluster with the box, and
// after it the plane carries both weights from the first step (0.5%) and for 0.1 s
// (2%), as for the box alone. Before, such a body was refused.
TEST(EquilibriumStage, BoxWithAnOffsetMassRestsCarryingBothWeights) {
  std::string scene =
      resting_box("{enabled: true, max_time_s: 0.5, damping_alpha: 1500, kinetic_energy_tolerance: 1.0e-4}");
  const std::string material = "    material: {model: neo-hookean, E: 6.1e6, nu: 0.49, rho: 1000}\n";
  scene.replace(scene.find(material), material.size(),
                material +
                    "    point_masses:\n"
                    "      - {node_set: \"y>=0.00999\", mass_kg: 0.004, offset_m: [0, 0.005, 0], "
                    "inertia_kg_m2: [1.0e-8, 1.0e-8, 1.0e-8]}\n");
  SceneModel model(parse_scene(scene, "box.yaml"));
  ASSERT_EQ(model.fe_model(0).rigid_clusters().size(), 1u);
  ASSERT_TRUE(model.equilibrium().has_value());
  EXPECT_TRUE(model.equilibrium()->converged);
  EXPECT_LE(model.equilibrium()->final_kinetic, 1e-4 * model.equilibrium()->peak_kinetic);
  const double weight = kWeight + 0.004 * 9.81;
  expect_rests_carrying(model, weight);
}

// The same box without the stage bounces: the force leaves the 2% band (the test
// above can fail).
TEST(EquilibriumStage, WithoutTheStageTheBoxBounces) {
  SceneModel model(parse_scene(resting_box("{enabled: false}"), "box.yaml"));
  EXPECT_FALSE(model.equilibrium().has_value());
  double low = 1e9, high = 0.0;
  while (model.time() < 0.02) {
    model.advance(0.02);
    low = std::min(low, normal_force(model));
    high = std::max(high, normal_force(model));
  }
  EXPECT_TRUE(low < 0.98 * kWeight || high > 1.02 * kWeight) << low << " " << high;
}

// A stage too short to settle: EquilibriumStageError naming the setting and the body.
TEST(EquilibriumStage, StageThatDoesNotSettleIsATypedError) {
  try {
    SceneModel model(parse_scene(resting_box("{enabled: true, max_time_s: 0.002, hold_time_s: 0.001}"), "box.yaml"));
    FAIL() << "the stage should not settle in 2 ms";
  } catch (const EquilibriumStageError& e) {
    EXPECT_EQ(e.context().key, "simulation.equilibrium.max_time_s");
    EXPECT_EQ(e.context().body, "box");
    EXPECT_NE(std::string(e.what()).find("did not settle"), std::string::npos) << e.what();
  }
}

// Through the command: exit code 1, one line naming the setting and the body, no
// file left (the stage runs before any file exists).
TEST(EquilibriumStage, CommandRefusesAStageThatDoesNotSettle) {
  cosim::test::TempDir dir("cosim-equilibrium");
  const std::filesystem::path scene = dir.path() / "box.yaml", out = dir.path() / "out";
  std::ofstream(scene) << resting_box("{enabled: true, max_time_s: 0.002, hold_time_s: 0.001}");
  const cosim::test::CommandResult r = cosim::test::run_cosim({"run", scene.string(), "--out", out.string()});
  EXPECT_EQ(r.exit_code, 1) << cosim::test::describe(r);
  EXPECT_NE(r.err.find("simulation.equilibrium.max_time_s"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("body box"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

// The grasp's football (scenes/football_drop.yaml, coarser: 6 divisions) dropped 20 mm
// onto a plane comes to rest through its Prony term (g = 0.5, tau = 2 ms; alpha 0).
// Bound: a bouncing ball of restitution e comes to rest after the fall sqrt(2 h / g)
// plus the flights 2 e v1 / (g (1 - e)), v1 = sqrt(2 g h): 0.575 s for e = 0.8 (the
// Prony term's loss at the impact is tan(delta) <= 0.35, e = exp(-pi zeta) = 0.57 at
// zeta = tan(delta) / 2; e = 0.8 is zeta = 0.07, 40% of that), plus about 10 ms for
// each of the impacts: 0.65 s. Measured: e about 0.7, at rest from about 0.45 s. From
// then on the normal force is the mesh's weight within 2% (the mesh's mass, slightly
// less than the analytic half ellipsoid's).
TEST(EquilibriumStage, DroppedFootballComesToRest) {
  SceneModel model(load_scene(std::string(COSIM_SOURCE_DIR) + "/scenes/football_drop.yaml",
                              {"football.divisions=6", "simulation.end_time_s=0.75"}));
  const double weight = model.fe_model(0).physical_mass() * 9.80665;
  const double h = 0.02, g = 9.80665, e = 0.8, v1 = std::sqrt(2 * g * h);
  const double bound = std::sqrt(2 * h / g) + 2 * e * v1 / (g * (1 - e)) + 0.075;
  ASSERT_NEAR(bound, 0.65, 0.005);
  double last_outside = 0.0;
  while (model.time() < 0.75) {
    model.advance(0.75);
    if (std::abs(normal_force(model) / weight - 1.0) > 0.02) last_outside = model.time();
  }
  EXPECT_GT(last_outside, 0.3);  // it did bounce
  EXPECT_LT(last_outside, bound) << "at rest (within 2% of the weight " << weight << " N) only from " << last_outside
                                 << " s";
}

}  // namespace
}  // namespace cosim::app
