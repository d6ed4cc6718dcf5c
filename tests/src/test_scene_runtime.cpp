// Rigid-rigid contact pairs in scene files: the parser's checks, the grasp scene's
// rigid-football variant (scenes/lbts.yaml --set football.model=rigid) built through
// SceneRuntime, and a small pallet scene whose rigid half football settles at the
// Winkler penetration and is carried by the moving pallet.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "src/scene_parser.hpp"
#include "src/scene_runtime.hpp"

using namespace cosim::app;

namespace {

const std::string kLbts = std::string(COSIM_TEST_DATA) + "/../../scenes/lbts.yaml";

std::string parse_error(const std::string& text) {
  try {
    parse_scene(text, "scene.yaml");
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}

const char* kTwoRigid = R"(
simulation: {end_time_s: 0.1}
rigid_bodies:
  - {name: a, type: static, shape: {box: {half_extents_m: [0.1, 0.1, 0.1]}}}
  - {name: b, type: kinematic, shape: {box: {half_extents_m: [0.1, 0.1, 0.1]}}}
contacts:
  - {pair: [a, b]}
)";

}  // namespace

TEST(SceneRigidContact, ParserChecksRigidRigidPairs) {
  EXPECT_NE(parse_error(kTwoRigid).find("contacts.0.pair: rigid-rigid contact needs a dynamic body"), std::string::npos)
      << parse_error(kTwoRigid);
  const std::string fe_pair = R"(
simulation: {end_time_s: 0.1}
fe_bodies:
  - name: box
    mesh: {box: {lengths_m: [0.01, 0.01, 0.01], divisions: [1, 1, 1]}}
rigid_bodies:
  - {name: ground, shape: {plane: {}}}
contacts:
  - {pair: [box, ground], sample_spacing_m: 0.002}
)";
  EXPECT_NE(parse_error(fe_pair).find("contacts.0.sample_spacing_m: applies to rigid-rigid pairs only"),
            std::string::npos)
      << parse_error(fe_pair);
  const SceneSpec s = load_scene(kLbts, {"football.model=rigid"});
  bool found = false;
  for (const RigidBodySpec& b : s.rigid_bodies)
    if (b.name == "football") {
      found = true;
      EXPECT_EQ(b.sampled_half_axis, 2);
      EXPECT_FALSE(b.sampled_half_positive);
    }
  EXPECT_TRUE(found);
  for (const ContactSpec& c : s.contacts) {
    EXPECT_EQ(c.sample_spacing_m, ContactSpec{}.sample_spacing_m);
    EXPECT_EQ(c.rigid_stiffness_N_m3, ContactSpec{}.rigid_stiffness_N_m3);
  }
}

// The grasp scene with the rigid football builds (fingers, drums, pallet, floor, and
// the football's rigid-rigid pairs with pallet, drums and floor) and its first 50
// steps put the football's weight onto the pallet's springs without any finger or
// drum contact (they start away from it).
TEST(SceneRigidContact, GraspSceneWithRigidFootballBuilds) {
  SceneRuntime rt(load_scene(kLbts, {"football.model=rigid"}));
  const auto& pairs = rt.simulation().contact().pairs();
  int rigid_rigid = 0;
  for (const auto& d : pairs) rigid_rigid += d.rigid_rigid_pair();
  EXPECT_EQ(rigid_rigid, 4) << "football with pallet, drum_upper, drum_lower, floor";
  for (int i = 0; i < 50; ++i) rt.simulation().step();
  double pallet = 0.0;
  for (std::size_t c = 0; c < pairs.size(); ++c) {
    const auto& o = rt.simulation().pair_outputs()[c];
    if (pairs[c].name == "football-pallet") pallet = o.normal_force;
    else EXPECT_EQ(o.active, 0) << pairs[c].name;
  }
  EXPECT_GT(pallet, 0.0) << "the football presses on the pallet";
}

namespace {

// The scene's football and pallet (half model: 0.2125 kg, uz rx ry locked, samples
// of z <= 0) with contact damping zeta_c = 0.5, the pallet moving at 0.457 m/s along
// -x with the football given that speed, and a small FE block far away (a scene
// needs an FE body for its time step).
const char* kPallet = R"(
simulation: {end_time_s: 0.3, gravity: [0, -9.80665, 0]}
fe_bodies:
  - name: block
    mesh: {box: {lengths_m: [0.01, 0.01, 0.01], divisions: [1, 1, 1]}}
    material: {rho: 1.0e5}
    placement: {translation_m: [0, 1, 0]}
    constraints: {fixed: ["x<=1"]}
rigid_bodies:
  - name: football
    type: dynamic
    shape: {ellipsoid: {semi_axes_m: [0.122, 0.066, 0.066]}}
    mass_kg: 0.2125
    pose: {translation_m: [0.6855, 0.0508, 0.184]}
    initial_velocity_m_s: [-0.457, 0, 0]
    locked_dofs: [uz, rx, ry]
    sampled_half: -z
  - name: pallet
    type: kinematic
    shape: {box: {half_extents_m: [0.1, 0.0025, 0.025]}}
    pose: {translation_m: [0.6855, -0.0177, 0.184]}
    motion:
      translation:
        direction: [-1, 0, 0]
        profile: {kind: step, levels: [[0, 0.457]]}
contacts:
  - {name: pallet, pair: [football, pallet], damping_ratio: 0.5}
)";

}  // namespace

// At 0.3 s the football rests on the pallet: its centre is b - delta above the
// pallet's top, delta = sqrt(m_full g b / (K_f pi a c)) = 0.333 mm (the Winkler
// paraboloid law of tests/coupling/test_rigid_contact.cpp; the half model carries
// half the weight on half the footprint) within 3% (default 4 mm spacing: ~20
// samples in the half footprint), the pallet contact carries its weight within 2%,
// and it moves with the pallet (1e-3 m/s).
TEST(SceneRigidContact, RigidFootballRestsOnMovingPallet) {
  SceneRuntime rt(parse_scene(kPallet, "pallet.yaml"));
  rt.run();
  const double a = 0.122, b = 0.066, m = 0.2125, g = 9.80665;
  const double delta = std::sqrt(2 * m * g * b / (1e8 * std::numbers::pi * a * b));
  const auto& world = rt.world();
  const double top = -0.0152;
  const double centre = world.pose(cosim::rigid::BodyId{0}).translation.y();
  EXPECT_NEAR((top + b - centre) / delta, 1.0, 0.03) << "penetration " << top + b - centre;
  EXPECT_NEAR(rt.simulation().pair_outputs()[0].normal_force / (m * g), 1.0, 0.02);
  EXPECT_NEAR(world.linear_velocity(cosim::rigid::BodyId{0}).x(), -0.457, 1e-3);
  EXPECT_NEAR(rt.time(), 0.3, 1e-9);
  RecordProperty("penetration_over_winkler", std::to_string((top + b - centre) / delta));
  RecordProperty("normal_over_weight", std::to_string(rt.simulation().pair_outputs()[0].normal_force / (m * g)));
  RecordProperty("velocity_x", std::to_string(world.linear_velocity(cosim::rigid::BodyId{0}).x()));
}
