// SceneModel (src/model/scene_model.cpp) on bodies far from the usual scale, and the
// context of the FE engine's state errors once they reach the application.
#include "src/model/scene_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "src/model/model_error.hpp"
#include "src/scene/parser.hpp"

namespace cosim::app {
namespace {

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

std::string box_scene(double size_m, double rho, const std::string& extra = "") {
  const std::string l = std::to_string(size_m);
  return "simulation: {end_time_s: 1}\n"
         "fe_bodies:\n"
         "  - name: block\n"
         "    mesh: {box: {lengths_m: [" +
         l + ", " + l + ", " + l +
         "], divisions: [2, 2, 2]}}\n"
         "    material: {model: neo-hookean, E: 6.1e6, nu: 0.49, rho: " +
         std::to_string(rho) + "}\n" + extra;
}

double stable_step(const std::string& scene) {
  return SceneModel(parse_scene(scene, "box.yaml")).fe_model(0).stable_time_step();
}

// The start-up estimate of the highest frequency probes the internal force with a
// displacement sized by the mesh, not by the mass normalisation: a 1 um box and a box
// of rho = 1e-6 kg/m^3 build (both were refused as "element inverted at step 0"), and
// their steps follow the wave speed's scaling, dt ~ L sqrt(rho / E) (Table 1): the
// 1 um box steps 1e-4 of the 10 mm box's, rho = 1e-6 steps sqrt(1e-9) of rho = 1000's.
TEST(SceneModelScale, StableStepScalesWithSizeAndDensity) {
  const double reference = stable_step(box_scene(0.01, 1000));
  ASSERT_GT(reference, 0.0);
  EXPECT_NEAR(stable_step(box_scene(1e-6, 1000)) / reference, 1e-4, 1e-4 * 1e-6);
  EXPECT_NEAR(stable_step(box_scene(0.01, 1e-6)) / reference, std::sqrt(1e-9), std::sqrt(1e-9) * 1e-6);
  // A run of the tiny box steps without an error.
  SceneModel tiny(parse_scene(box_scene(1e-6, 1000), "tiny.yaml"));
  for (int k = 0; k < 20; ++k) tiny.advance(1.0);
  EXPECT_GT(tiny.time(), 0.0);
}

// An element crushed during a run is reported with the body, its setting, the step and
// the time (the engine's message alone named only "element 0").
TEST(SceneModelErrors, InvertedElementNamesTheBody) {
  const std::string scene = box_scene(0.01, 1000,
                                      "    constraints: {fixed: [xmin]}\n"
                                      "    initial_velocity_m_s: [-300, 0, 0]\n");
  SceneModel model(parse_scene(scene, "crush.yaml"));
  try {
    for (int k = 0; k < 10000; ++k) model.advance(1.0);
    FAIL() << "the box should invert";
  } catch (const FeStateError& e) {
    EXPECT_EQ(e.context().key, "fe_bodies.0");
    EXPECT_EQ(e.context().body, "block");
    EXPECT_GE(e.context().step, 0);
    EXPECT_GE(e.context().time_s, 0.0);
    EXPECT_TRUE(contains(e.what(), "fe_bodies.0: body block, step ")) << e.what();
    EXPECT_TRUE(contains(e.message(), "inverted") || contains(e.message(), "non-finite")) << e.what();
  }
}

// A velocity at or above the body's dilatational wave speed is refused by its key;
// 1e300 m/s used to surface as "dt: time step must be > 0 s" a step later.
TEST(SceneModelErrors, VelocityOutOfRangeNamesTheKey) {
  // Rubber of the paper: c = sqrt(E (1 - nu) / ((1 + nu) (1 - 2 nu) rho)) = 323.1 m/s.
  const double c = std::sqrt(6.1e6 * 0.51 / (1.49 * 0.02 * 1000.0));
  for (const std::string v : {"1e300", "400"}) {
    try {
      SceneModel model(parse_scene(box_scene(0.01, 1000, "    initial_velocity_m_s: [0, " + v + ", 0]\n"), "v.yaml"));
      FAIL() << v << " m/s should be refused";
    } catch (const SceneRuntimeError& e) {
      EXPECT_EQ(e.key(), "fe_bodies.0.initial_velocity_m_s");
      EXPECT_TRUE(contains(e.what(), "out of range")) << e.what();
      EXPECT_TRUE(contains(e.what(), "c = 323.104 m/s")) << e.what() << " (c = " << c << ")";
    }
  }
  EXPECT_NO_THROW(SceneModel(parse_scene(box_scene(0.01, 1000, "    initial_velocity_m_s: [0, 300, 0]\n"), "v.yaml")));
  // Its kin: a dynamic rigid body thrown at the FE body (it flew at 1e300 m/s without a
  // word).
  const std::string thrown = box_scene(0.01, 1000) +
                             "rigid_bodies:\n"
                             "  - name: brick\n"
                             "    type: dynamic\n"
                             "    mass_kg: 0.1\n"
                             "    shape: {box: {half_extents_m: [0.01, 0.01, 0.01]}}\n"
                             "    pose: {translation_m: [0, 0.05, 0]}\n"
                             "    initial_velocity_m_s: [0, -1e300, 0]\n"
                             "contacts:\n"
                             "  - pair: [block, brick]\n";
  try {
    SceneModel model(parse_scene(thrown, "thrown.yaml"));
    FAIL() << "1e300 m/s into an FE body should be refused";
  } catch (const SceneRuntimeError& e) {
    EXPECT_EQ(e.key(), "rigid_bodies.0.initial_velocity_m_s");
    EXPECT_TRUE(contains(e.what(), "FE body \"block\" it contacts (contacts.0.pair)")) << e.what();
  }
}

}  // namespace
}  // namespace cosim::app
