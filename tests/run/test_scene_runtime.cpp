// Rigid-rigid contact pairs in scene files: the parser's checks, the grasp scene's
// rigid-football variant (scenes/lbts.yaml --set football.model=rigid) built through
// SceneRuntime, and a small pallet scene whose rigid half football settles at the
// Winkler penetration (rigid_method sampled) or at m g / k (narrow_phase) and is
// carried by the moving pallet.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include "fe/mesh_io.hpp"
#include "src/run/scene_runtime.hpp"
#include "src/scene/parser.hpp"
#include "tests/support/run_command.hpp"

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
  std::string fe_method = fe_pair;
  fe_method.replace(fe_method.find("sample_spacing_m: 0.002"), 23, "rigid_method: sampled");
  EXPECT_NE(parse_error(fe_method).find("contacts.0.rigid_method: applies to rigid-rigid pairs only"),
            std::string::npos)
      << parse_error(fe_method);
  std::string bad_method = kTwoRigid;
  bad_method.replace(bad_method.find("type: static"), 12, "type: dynamic, mass_kg: 1");
  bad_method.replace(bad_method.find("{pair: [a, b]}"), 14, "{pair: [a, b], rigid_method: gjk}");
  EXPECT_NE(parse_error(bad_method).find("contacts.0.rigid_method"), std::string::npos) << parse_error(bad_method);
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
// the football's rigid-rigid pairs with pallet, drums and floor) and, without the
// equilibrium stage (the football placed touching the pallet), its first 50
// steps put the football's weight onto the pallet's springs without any finger or
// drum contact (they start away from it): the pallet's impulse balances the
// football's momentum and weight.
TEST(SceneRigidContact, GraspSceneWithRigidFootballBuilds) {
  SceneRuntime rt(load_scene(kLbts, {"football.model=rigid", "simulation.equilibrium.enabled=false"}));
  const auto& pairs = rt.simulation().contact().pairs();
  int rigid_rigid = 0;
  for (const auto& d : pairs) rigid_rigid += d.rigid_rigid_pair();
  EXPECT_EQ(rigid_rigid, 4) << "football with pallet, drum_upper, drum_lower, floor";
  for (std::size_t c = 0; c < pairs.size(); ++c)
    if (pairs[c].rigid_rigid_pair())
      EXPECT_EQ(rt.simulation().contact().rigid_rigid_method(static_cast<int>(c)),
                cosim::coupling::RigidRigidMethod::NarrowPhase)
          << pairs[c].name << ": auto takes the narrow phase for convex shapes";
  std::size_t pallet_pair = pairs.size();
  for (std::size_t c = 0; c < pairs.size(); ++c)
    if (pairs[c].name == "football-pallet") pallet_pair = c;
  ASSERT_LT(pallet_pair, pairs.size());
  // The pallet's normal impulse, sum N dt over the steps (the forces of a step act
  // over its dt; the football's force is scaled by dt_avg / dt, equal after the first
  // step, when nothing touches yet: it starts at zero gap).
  double impulse = 0.0;
  for (int i = 0; i < 50; ++i) {
    rt.simulation().step();
    impulse += rt.simulation().pair_outputs()[pallet_pair].normal_force * rt.simulation().last_time_step();
  }
  for (std::size_t c = 0; c < pairs.size(); ++c) {
    if (c != pallet_pair) {
      EXPECT_EQ(rt.simulation().pair_outputs()[c].active, 0) << pairs[c].name;
    }
  }
  // Momentum along y: the pallet is the only support of the half football (m =
  // 0.2125 kg, released at rest touching it), so J = m (g t + v_y(t)): measured
  // 0.99997, asserted within 1% (the first step's half-length velocity update).
  int football = -1;
  for (std::size_t r = 0; r < rt.spec().rigid_bodies.size(); ++r)
    if (rt.spec().rigid_bodies[r].name == "football") football = static_cast<int>(r);
  ASSERT_GE(football, 0);
  const double v_y = rt.world().linear_velocity(cosim::rigid::BodyId{football}).y();
  const double expected = 0.2125 * (9.81 * rt.simulation().time() + v_y);  // default gravity
  EXPECT_GT(impulse, 0.0) << "the football presses on the pallet";
  EXPECT_NEAR(impulse / expected, 1.0, 0.01) << impulse << " N s, v_y " << v_y;
  RecordProperty("impulse_over_momentum", std::to_string(impulse / expected));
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
  - {name: pallet, pair: [football, pallet], damping_ratio: 0.5, rigid_method: METHOD}
)";

SceneSpec pallet_scene(const std::string& method) {
  std::string text = kPallet;
  text.replace(text.find("METHOD"), 6, method);
  return parse_scene(text, "pallet.yaml");
}

}  // namespace

// At 0.3 s the football rests on the pallet: its centre is b - delta above the
// pallet's top, delta = sqrt(m_full g b / (K_f pi a c)) = 0.333 mm (the Winkler
// paraboloid law of tests/coupling/test_rigid_contact.cpp; the half model carries
// half the weight on half the footprint) within 3% (default 4 mm spacing: ~20
// samples in the half footprint), the pallet contact carries its weight within 2%,
// and it moves with the pallet (1e-3 m/s).
TEST(SceneRigidContact, RigidFootballRestsOnMovingPallet) {
  SceneRuntime rt(pallet_scene("sampled"));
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

// The same through the narrow phase (FCL GJK/EPA, one manifold point under the
// ellipsoid): the penetration is m_full g / k (the half model takes k / 2 for half
// the weight) = 4.17 um within 1%, the contact carries the weight within 1% and the
// football moves with the pallet (1e-3 m/s).
TEST(SceneRigidContact, RigidFootballRestsOnMovingPalletThroughTheNarrowPhase) {
  SceneRuntime rt(pallet_scene("narrow_phase"));
  rt.run();
  const double b = 0.066, m = 0.2125, g = 9.80665, k = ContactSpec{}.narrow_phase_stiffness_N_m;
  const auto& world = rt.world();
  const double top = -0.0152;
  const double centre = world.pose(cosim::rigid::BodyId{0}).translation.y();
  const double expected = 2 * m * g / k;
  EXPECT_NEAR((top + b - centre) / expected, 1.0, 0.01) << "penetration " << top + b - centre;
  EXPECT_EQ(rt.simulation().pair_outputs()[0].active, 1);
  EXPECT_NEAR(rt.simulation().pair_outputs()[0].normal_force / (m * g), 1.0, 0.01);
  EXPECT_NEAR(world.linear_velocity(cosim::rigid::BodyId{0}).x(), -0.457, 1e-3);
  RecordProperty("penetration_over_mg_k", std::to_string((top + b - centre) / expected));
}

namespace {

namespace fs = std::filesystem;
namespace fe = cosim::fe;
using cosim::test::TempDir;

// Problems only the built mesh can show are typed errors naming the scene key.
TEST(SceneRuntime, RuntimeErrorsNameTheSceneKey) {
  const std::string base = R"(
simulation: {end_time_s: 0.001}
fe_bodies:
  - name: box
    mesh: {box: {lengths_m: [0.01, 0.01, 0.01], divisions: [1, 1, 1]}}
    constraints: {fixed: [FIXED]}
rigid_bodies:
  - {name: ground, shape: {plane: {}}}
)";
  auto scene = [&](const std::string& fixed) {
    std::string s = base;
    s.replace(s.find("FIXED"), 5, fixed);
    return parse_scene(s, "inline.yaml");
  };
  try {
    SceneRuntime rt(scene("root"));
    FAIL() << "an unknown node set should throw";
  } catch (const SceneRuntimeError& e) {
    EXPECT_EQ(e.key(), "fe_bodies.0.constraints.fixed.0");
    EXPECT_NE(std::string(e.what()).find("xmin"), std::string::npos) << e.what();  // lists the mesh's sets
  }
  try {
    SceneRuntime rt(scene("\"x<=-1\""));
    FAIL() << "an empty selection should throw";
  } catch (const SceneRuntimeError& e) {
    EXPECT_EQ(e.key(), "fe_bodies.0.constraints.fixed.0");
  }
  SceneRuntime ok(scene("xmin"));
  ok.run();
  EXPECT_NEAR(ok.time(), 0.001, 1e-12);
  EXPECT_GT(ok.statistics().steps, 0);
}

}  // namespace

namespace {

// Placement, symmetry planes, point masses, initial velocity and attach_to with
// damping relative to the carrying body: a 40 x 6 x 6 mm bar placed by a 90 deg turn
// about z (its local +x along world +y) and lifted by 0.1 m, its local x = 0 end
// attached to a drum turning at 60 rpm about world y, alpha = 200 1/s.
TEST(SceneRuntime, PlacementConstraintsAndAttachmentAreApplied) {
  const SceneSpec spec = parse_scene(R"(
simulation: {end_time_s: 0.005, gravity: [0, 0, 0]}
fe_bodies:
  - name: bar
    mesh: {box: {lengths_m: [0.04, 0.006, 0.006], divisions: [8, 1, 1], origin_m: [0, -0.003, -0.003]}}
    damping: {alpha: 200}
    placement: {translation_m: [0, 0.1, 0], rotation: {axis: [0, 0, 1], angle_deg: 90}}
    attach_to: {body: drum, node_set: "x<=0"}
    point_masses: [{node_set: xmax, mass_kg: 0.001}]
  - name: slab
    mesh: {box: {lengths_m: [0.01, 0.01, 0.01], divisions: [2, 2, 2]}}
    constraints: {symmetry_planes: [{normal: x, at_m: 0.5}]}
    placement: {translation_m: [0.5, 0, 0]}
    initial_velocity_m_s: [0.3, 0.2, 0]
rigid_bodies:
  - name: drum
    type: kinematic
    shape: {cylinder: {radius_m: 0.01, half_height_m: 0.01}}
    pose: {translation_m: [0, 0.1, 0]}
    motion: {rotation: {axis: [0, 1, 0], pivot_m: [0, 0.1, 0], profile: {levels_rpm: [[0, 60]]}}}
probes:
  - {name: tip, kind: point, body: bar, node_set: xmax}
  - {name: drum_centre, kind: body_center, body: drum}
)",
                                     "inline.yaml");
  SceneRuntime rt(spec);
  const fe::Model& bar = rt.fe_model(0);
  // Placed: local (0.04, y, z) -> world (-y, 0.1 + 0.04, z).
  double top = -1.0;
  for (fe::Index i = 0; i < bar.num_nodes(); ++i) top = std::max(top, bar.mesh().y[i]);
  EXPECT_NEAR(top, 0.14, 1e-12);
  EXPECT_NEAR(bar.total_mass(), 0.04 * 0.006 * 0.006 * 1000.0 + 0.001, 1e-9);
  // Symmetry plane x = 0.5 (world): those nodes keep x fixed, the rest move with 0.3 m/s.
  const fe::Model& slab = rt.fe_model(1);
  unsigned fixed_x = 0;
  for (fe::Index i = 0; i < slab.num_nodes(); ++i) fixed_x += (slab.fixed_mask()[i] & 1u) ? 1u : 0u;
  EXPECT_EQ(fixed_x, 9u);
  rt.run();
  EXPECT_NEAR(rt.time(), 0.005, 1e-12);
  // The attached end (world y = 0.1 plane) turned with the drum: 60 rpm for 5 ms.
  const double angle = 2.0 * 3.14159265358979323846 * 0.005;
  for (fe::Index i = 0; i < bar.num_nodes(); ++i) {
    if (std::abs(bar.mesh().y[i] - 0.1) > 1e-12) continue;
    const double X = bar.mesh().x[i], Z = bar.mesh().z[i];
    EXPECT_NEAR(bar.position(i).x(), std::cos(angle) * X + std::sin(angle) * Z, 1e-12);
    EXPECT_NEAR(bar.position(i).z(), -std::sin(angle) * X + std::cos(angle) * Z, 1e-12);
  }
  double my = 0.0, m = 0.0;
  for (fe::Index i = 0; i < slab.num_nodes(); ++i) {
    if (std::abs(slab.mesh().x[i] - 0.5) < 1e-9) {
      EXPECT_NEAR(slab.position(i).x(), 0.5, 1e-15);
    }
    my += slab.nodal_mass()[i] * (slab.position(i).y() - slab.mesh().y[i]);
    m += slab.nodal_mass()[i];
  }
  // The slab's centre of mass moved with the initial velocity's free y component.
  EXPECT_NEAR(my / m, 0.2 * 0.005, 1e-9);
  EXPECT_NEAR(rt.probe_values(1)[1], 0.1, 1e-12);  // drum centre stays on its axis
}

}  // namespace

namespace {

// A mesh file (relative to the scene's directory) split into tets by element: tet4.
TEST(SceneRuntime, MeshFileWithHexToTetSplit) {
  const SceneSpec spec = parse_scene(R"(
simulation: {end_time_s: 0.0001}
fe_bodies:
  - {name: part, mesh: {file: two_hexes.msh}, element: tet4}
)",
                                     std::string(COSIM_TEST_DATA) + "/inline.yaml");
  SceneRuntime rt(spec);
  const fe::Mesh hex = fe::read_mesh(std::string(COSIM_TEST_DATA) + "/two_hexes.msh");
  EXPECT_EQ(rt.fe_model(0).num_elements(), 6 * hex.num_elements());
  for (const auto& block : rt.fe_model(0).mesh().blocks) EXPECT_EQ(block.type, fe::ElementType::Tet4);
  rt.run();
  EXPECT_GT(rt.statistics().steps, 0);
}

}  // namespace

namespace {

// A rigid body with a closed OBJ surface (a 20 mm cube, quads fanned into triangles).
TEST(SceneRuntime, RigidMeshShapeFromObj) {
  TempDir dir("cosim-run-obj");
  {
    std::ofstream obj(dir.path() / "cube.obj");
    obj << "# cube\n";
    for (int v = 0; v < 8; ++v) {
      const int x = (v == 1 || v == 2 || v == 5 || v == 6) ? 1 : -1;
      const int y = (v == 2 || v == 3 || v == 6 || v == 7) ? 1 : -1;
      obj << "v " << 0.01 * x << " " << 0.01 * y << " " << (v >= 4 ? 0.01 : -0.01) << "\n";
    }
    obj << "f 1 4 3 2\nf 5 6 7 8\nf 1/1 2/2 6/6 5/5\nf 3 4 8 7\nf 1 5 8 4\nf -7 -6 -2 -3\n";
  }
  const SceneSpec spec = parse_scene(R"(
simulation: {end_time_s: 0.0001}
fe_bodies:
  - {name: box, mesh: {box: {lengths_m: [0.01, 0.01, 0.01], divisions: [1, 1, 1], origin_m: [0, 0.02, 0]}}}
rigid_bodies:
  - {name: cube, shape: {mesh: {file: cube.obj}}}
contacts:
  - {pair: [box, cube]}
)",
                                     (dir.path() / "inline.yaml").string());
  SceneRuntime rt(spec);
  const cosim::rigid::Shape& shape = rt.world().shape(cosim::rigid::BodyId{0});
  ASSERT_TRUE(std::holds_alternative<cosim::rigid::TriangleMesh>(shape));
  EXPECT_EQ(std::get<cosim::rigid::TriangleMesh>(shape).triangles.size(), 12u);
  EXPECT_NEAR(cosim::rigid::signed_distance(shape, Eigen::Vector3d::Zero()).distance, -0.01, 1e-12);
  EXPECT_NEAR(cosim::rigid::signed_distance(shape, Eigen::Vector3d(0.03, 0, 0)).distance, 0.02, 1e-12);
  rt.run();
  EXPECT_GT(rt.statistics().steps, 0);
}

}  // namespace

// Moved from tests/scene/test_parameters.cpp: it runs the scene (the model layer).
// A free rubber cube (no gravity) struck by a half-sine impulse on its +x face: its
// momentum afterwards is the impulse (Newton II); a constant force F for time t moves
// its centre of mass by F t^2 / (2 m).
TEST(SceneLoads, ImpulseAndForceObeyNewton) {
  const std::string scene = R"(simulation: {end_time_s: 0.004, gravity: [0, 0, 0]}
fe_bodies:
  - name: cube
    mesh: {box: {lengths_m: [0.02, 0.02, 0.02], divisions: [2, 2, 2]}}
    loads:
      - {node_set: xmax, impulse_N_s: [-0.002, 0.001, 0], duration_s: 1.0e-3, start_s: 0.5e-3}
      - {node_set: ymin, force_N: [0, 0, 0.5], start_s: 0.002}
output: {plots: false}
)";
  SceneRuntime rt(parse_scene(scene, "cube.yaml"));
  rt.run();
  const cosim::fe::Model& m = rt.fe_model(0);
  double mass = 0.0, p[3] = {0, 0, 0}, moved_z = 0.0;
  for (cosim::fe::Index i = 0; i < m.num_nodes(); ++i) {
    const double mi = m.nodal_mass()[static_cast<std::size_t>(i)];
    mass += mi;
    for (int c = 0; c < 3; ++c) p[c] += mi * m.velocities()[c][static_cast<std::size_t>(i)];
    moved_z += mi * m.displacement(i).z();
  }
  moved_z /= mass;
  EXPECT_NEAR(mass, 8e-6 * 1000, 1e-12);
  // Momentum: the impulse in x and y (the midpoint-rule sum of a half-sine over ~250
  // steps is within 1e-4 of its integral); in z the force F acting for the last 2 ms.
  EXPECT_NEAR(p[0], -0.002, 0.002 * 1e-3);
  EXPECT_NEAR(p[1], 0.001, 0.001 * 1e-3);
  EXPECT_NEAR(p[2], 0.5 * 0.002, 0.5 * 0.002 * 1e-2);
  // Displacement of the centre of mass in z: F t^2 / (2 m), t = 2 ms.
  EXPECT_NEAR(moved_z, 0.5 * 0.002 * 0.002 / (2.0 * mass), 0.02 * 0.5 * 0.002 * 0.002 / (2.0 * mass));
}

// The scene's friction convention names are the contact layer's, and the settings that
// choose engine forms reach the built model.
TEST(SceneRuntime, EngineChoicesReachTheModel) {
  for (const auto& e : kFrictionConventionNames) {
    const auto engine = e.value == FrictionConvention::LsDyna ? cosim::coupling::FrictionConvention::LsDyna
                                                              : cosim::coupling::FrictionConvention::StickSlip;
    EXPECT_STREQ(cosim::coupling::to_string(engine), e.name);
  }
  const SceneSpec spec = parse_scene(R"(
simulation: {end_time_s: 0.001, global_step_interval: 7}
fe_bodies:
  - name: box
    mesh: {box: {lengths_m: [0.01, 0.01, 0.01], divisions: [1, 1, 1]}}
    hourglass: {form: flanagan-belytschko}
rigid_bodies:
  - {name: ground, shape: {plane: {}}}
contacts:
  - {pair: [box, ground], friction_convention: lsdyna}
)",
                                     "inline.yaml");
  EXPECT_EQ(spec.simulation.global_step_interval, 7);
  EXPECT_EQ(spec.contacts[0].friction_convention, FrictionConvention::LsDyna);
  SceneRuntime rt(spec);
  EXPECT_EQ(rt.fe_model(0).block_settings().front().hourglass.form, cosim::fe::HourglassForm::FlanaganBelytschko);
}
