// Scene files (src/scene/parser.cpp, read_scene.cpp, visit.hpp): a valid scene
// with its defaults filled, relative mesh files, did-you-mean suggestions, node
// selectors, and the `cosim check-scene` / `cosim scene-schema` commands. Errors:
// test_validator.cpp; --set: test_overrides.cpp; the schema: test_schema.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "src/scene/parser.hpp"
#include "tests/scene/scene_test_scenes.hpp"
#include "tests/support/run_command.hpp"

namespace fs = std::filesystem;
using namespace cosim::app;
using namespace cosim::app::scene_test;

// ---- a valid scene ---------------------------------------------------------------------

TEST(SceneParser, ParsesSceneAndFillsDefaults) {
  const SceneSpec s = parse_scene(kScene, "scenes/test.yaml");
  EXPECT_EQ(s.description, "test scene");
  EXPECT_DOUBLE_EQ(s.simulation.end_time_s, 0.5);
  EXPECT_EQ(s.simulation.threads, 2);
  EXPECT_DOUBLE_EQ(s.simulation.dt_scale, 0.9);
  EXPECT_TRUE(s.simulation.global_step_estimate);
  EXPECT_DOUBLE_EQ(s.simulation.gravity[1], -9.81);
  EXPECT_DOUBLE_EQ(s.simulation.bulk_viscosity.linear, 0.06);
  EXPECT_DOUBLE_EQ(s.simulation.bulk_viscosity.quadratic, 1.5);

  ASSERT_EQ(s.fe_bodies.size(), 2u);
  const FeBodySpec& f = s.fe_bodies[0];
  EXPECT_EQ(f.name, "finger_A");
  EXPECT_EQ(f.mesh.kind, MeshSourceSpec::Kind::Finger);
  EXPECT_EQ(f.mesh.finger.model, FingerModel::Dm);
  // The DM recipe of src/scene/finger_recipe.cpp: the spec keeps what the file says
  // (nothing), effective_finger() gives what runs.
  EXPECT_FALSE(f.mesh.finger.divisions_section.has_value());
  const FingerRecipe recipe = effective_finger(f.mesh.finger);
  EXPECT_EQ(recipe.divisions_section, 5);
  EXPECT_EQ(recipe.divisions_length, 29);
  EXPECT_EQ(recipe.rib_count, 4);
  EXPECT_DOUBLE_EQ(recipe.root_taper_scale, 1.4);
  EXPECT_NEAR(recipe.root_taper_length_m, 0.2 * 0.1143, 1e-15);
  EXPECT_NEAR(recipe.rib_width_m, 2.5 * 0.1143 / 29, 1e-15);
  EXPECT_EQ(f.element, ElementChoice::Auto);
  EXPECT_EQ(effective_element(f), ElementChoice::Hex8);
  EXPECT_EQ(effective_tet_formulation(f), cosim::fe::TetFormulation::NodalPressure);
  EXPECT_EQ(f.material.model, cosim::fe::MaterialModel::NeoHookean);
  EXPECT_DOUBLE_EQ(f.material.youngs_modulus, 6.1e6);
  EXPECT_DOUBLE_EQ(f.material.poisson_ratio, 0.49);
  EXPECT_DOUBLE_EQ(f.material.density, 1000.0);
  EXPECT_DOUBLE_EQ(f.damping.alpha, 160.0);
  EXPECT_DOUBLE_EQ(f.damping.beta, 0.0);
  EXPECT_DOUBLE_EQ(f.hourglass.stiffness, 1.0);
  EXPECT_EQ(f.placement.rotation, PlacementSpec::Rotation::Euler);
  EXPECT_DOUBLE_EQ(f.placement.euler_deg[1], -11.25);
  EXPECT_DOUBLE_EQ(f.placement.translation_m[0], 0.083);
  ASSERT_EQ(f.constraints.fixed.size(), 2u);
  const NodeSelector::Term& root = f.constraints.fixed[0].any_of.at(0).at(0);
  EXPECT_EQ(root.kind, NodeSelector::Kind::Set);
  EXPECT_EQ(root.set, "root");
  const NodeSelector::Term& x = f.constraints.fixed[1].any_of.at(0).at(0);
  EXPECT_EQ(x.kind, NodeSelector::Kind::Predicate);
  EXPECT_EQ(x.axis, 0);
  EXPECT_EQ(x.op, NodeSelector::Op::Le);
  EXPECT_DOUBLE_EQ(x.value, 0.001);
  ASSERT_TRUE(f.attach_to.has_value());
  EXPECT_EQ(f.attach_to->body, "drum");
  EXPECT_EQ(f.attach_to->node_set.text, "root");
  ASSERT_EQ(f.point_masses.size(), 1u);
  EXPECT_DOUBLE_EQ(f.point_masses[0].mass_kg, 0.00062);

  const FeBodySpec& ball = s.fe_bodies[1];
  EXPECT_EQ(ball.mesh.kind, MeshSourceSpec::Kind::Ellipsoid);
  EXPECT_EQ(ball.mesh.ellipsoid.divisions, 4);
  EXPECT_DOUBLE_EQ(ball.material.density, 275.0);
  EXPECT_EQ(ball.placement.rotation, PlacementSpec::Rotation::None);
  ASSERT_EQ(ball.constraints.symmetry_planes.size(), 1u);
  EXPECT_EQ(ball.constraints.symmetry_planes[0].normal, 2);
  EXPECT_DOUBLE_EQ(ball.constraints.symmetry_planes[0].tolerance_m, 1e-6);

  ASSERT_EQ(s.rigid_bodies.size(), 2u);
  const RigidBodySpec& drum = s.rigid_bodies[0];
  EXPECT_EQ(drum.type, RigidBodyType::Kinematic);
  EXPECT_EQ(drum.shape.kind, RigidShapeSpec::Kind::Cylinder);
  ASSERT_TRUE(drum.motion.has_value());
  EXPECT_FALSE(drum.motion->has_translation);
  ASSERT_TRUE(drum.motion->has_rotation);
  EXPECT_DOUBLE_EQ(drum.motion->axis[1], 1.0);  // normalised
  ASSERT_EQ(drum.motion->rotation.levels.size(), 1u);
  EXPECT_DOUBLE_EQ(drum.motion->rotation.levels[0].t_start, 0.75);
  EXPECT_NEAR(drum.motion->rotation.levels[0].value, 20.0 * 2.0 * std::numbers::pi / 60.0, 1e-12);  // rad/s
  const RigidBodySpec& pallet = s.rigid_bodies[1];
  ASSERT_TRUE(pallet.motion && pallet.motion->has_translation);
  EXPECT_EQ(pallet.motion->translation.kind, cosim::rigid::ProfileKind::Step);
  ASSERT_EQ(pallet.motion->translation.levels.size(), 2u);
  EXPECT_DOUBLE_EQ(pallet.motion->translation.levels[1].value, 0.254);

  ASSERT_EQ(s.contacts.size(), 2u);
  EXPECT_DOUBLE_EQ(s.contacts[0].mu_static, 0.4);
  EXPECT_DOUBLE_EQ(s.contacts[0].mu_dynamic, 0.3);
  EXPECT_DOUBLE_EQ(s.contacts[0].penalty_scale, 0.1);
  EXPECT_DOUBLE_EQ(s.contacts[1].mu_static, 0.5);

  ASSERT_EQ(s.probes.size(), 5u);
  EXPECT_EQ(s.probes[0].kind, ProbeKind::FingerTip);
  EXPECT_FALSE(s.probes[0].node_set.has_value());  // the file gives none
  ASSERT_TRUE(s.probes[0].effective_node_set().has_value());
  EXPECT_EQ(s.probes[0].effective_node_set()->text, "tip_center");  // the finger_tip default
  EXPECT_EQ(s.probes[2].kind, ProbeKind::ContactForce);
  EXPECT_EQ(s.probes[2].pair[0], "football");
  EXPECT_EQ(s.probes[3].kind, ProbeKind::Energies);
  ASSERT_TRUE(s.probes[4].nearest_to_m.has_value());
  EXPECT_FALSE(s.probes[4].node_set.has_value());

  EXPECT_DOUBLE_EQ(s.output.every_s, 0.001);
  EXPECT_DOUBLE_EQ(s.output.fields.every_s, 0.01);
  EXPECT_EQ(s.output.fields.bodies, std::vector<std::string>{"finger_A"});
  EXPECT_EQ(s.output.fields.format, FieldFormat::Xdmf);
  EXPECT_TRUE(s.output.plots);
  EXPECT_EQ(s.output.file, "");

  EXPECT_EQ(s.source_name, "scenes/test.yaml");
  EXPECT_EQ(s.source_dir, "scenes");
  EXPECT_EQ(s.source_text, kScene);
}

// The schema table is the source of the defaults; the structs' initialisers must agree.
TEST(SceneParser, SchemaDefaultsMatchStructInitializers) {
  const std::string text =
      "simulation: {end_time_s: 1}\n"
      "fe_bodies:\n"
      "  - name: f\n"
      "    mesh: {finger: {}}\n"
      "  - name: e\n"
      "    mesh: {ellipsoid: {semi_axes_m: [1, 1, 1]}}\n"
      "rigid_bodies:\n"
      "  - name: r\n"
      "    shape: {plane: {}}\n"
      "contacts:\n"
      "  - pair: [f, r]\n";
  const SceneSpec s = parse_scene(text, "defaults.yaml");
  const SimulationSpec sim;
  EXPECT_EQ(s.simulation.dt_scale, sim.dt_scale);
  EXPECT_EQ(s.simulation.mass_scaling_target_dt_s, sim.mass_scaling_target_dt_s);
  EXPECT_EQ(s.simulation.threads, sim.threads);
  EXPECT_EQ(s.simulation.global_step_estimate, sim.global_step_estimate);
  EXPECT_EQ(s.simulation.gravity, sim.gravity);
  EXPECT_EQ(s.simulation.bulk_viscosity.linear, sim.bulk_viscosity.linear);
  EXPECT_EQ(s.simulation.bulk_viscosity.quadratic, sim.bulk_viscosity.quadratic);

  const FeBodySpec& f = s.fe_bodies[0];
  const FingerGeneratorSpec finger;
  EXPECT_EQ(f.mesh.finger.model, finger.model);
  EXPECT_EQ(f.mesh.finger.length_m, finger.length_m);
  EXPECT_EQ(f.mesh.finger.semi_axis_y_m, finger.semi_axis_y_m);
  EXPECT_EQ(f.mesh.finger.semi_axis_z_m, finger.semi_axis_z_m);
  EXPECT_EQ(f.mesh.finger.divisions_section, finger.divisions_section);  // none: the SM-A recipe
  EXPECT_EQ(f.mesh.finger.divisions_length, finger.divisions_length);
  EXPECT_EQ(f.mesh.finger.rib_count, finger.rib_count);
  EXPECT_EQ(f.mesh.finger.root_taper_scale, finger.root_taper_scale);
  const FeBodySpec body;
  EXPECT_EQ(f.tet_formulation, body.tet_formulation);
  EXPECT_EQ(f.material.model, body.material.model);
  EXPECT_EQ(f.material.youngs_modulus, body.material.youngs_modulus);
  EXPECT_EQ(f.material.poisson_ratio, body.material.poisson_ratio);
  EXPECT_EQ(f.material.density, body.material.density);
  EXPECT_EQ(f.hourglass.stiffness, body.hourglass.stiffness);
  EXPECT_EQ(f.hourglass.viscous, body.hourglass.viscous);
  EXPECT_EQ(f.damping.alpha, body.damping.alpha);
  EXPECT_EQ(f.damping.beta, body.damping.beta);
  EXPECT_EQ(f.placement.translation_m, body.placement.translation_m);
  EXPECT_EQ(f.initial_velocity_m_s, body.initial_velocity_m_s);
  EXPECT_EQ(s.fe_bodies[1].mesh.ellipsoid.divisions, EllipsoidGeneratorSpec{}.divisions);

  const RigidBodySpec rigid;
  EXPECT_EQ(s.rigid_bodies[0].type, rigid.type);
  EXPECT_EQ(s.rigid_bodies[0].shape.kind, RigidShapeSpec::Kind::Plane);
  const ContactSpec contact;
  EXPECT_EQ(s.contacts[0].mu_static, contact.mu_static);
  EXPECT_EQ(s.contacts[0].mu_dynamic, contact.mu_dynamic);
  EXPECT_EQ(s.contacts[0].decay, contact.decay);
  EXPECT_EQ(s.contacts[0].penalty_scale, contact.penalty_scale);
  EXPECT_EQ(s.contacts[0].damping_ratio, contact.damping_ratio);
  EXPECT_EQ(s.contacts[0].thickness_m, contact.thickness_m);
  const OutputSpec out;
  EXPECT_EQ(s.output.file, out.file);
  EXPECT_EQ(s.output.every_s, out.every_s);
  EXPECT_EQ(s.output.fields.every_s, out.fields.every_s);
  EXPECT_EQ(s.output.fields.format, out.fields.format);
  EXPECT_EQ(s.output.plots, out.plots);
  EXPECT_EQ(s.output.keep_partial, out.keep_partial);
  const SymmetryPlaneSpec plane;
  EXPECT_EQ(plane.tolerance_m, 1e-6);
}

TEST(SceneParser, MinimalSceneAndEmptyLists) {
  const SceneSpec s = parse_scene(std::string(kMinimal) + "fe_bodies:\nprobes: []\n", "m.yaml");
  EXPECT_TRUE(s.fe_bodies.empty());
  EXPECT_TRUE(s.probes.empty());
  EXPECT_EQ(s.source_dir, ".");
}

TEST(SceneParser, SmCFingerIsTets) {
  const SceneSpec s = parse_scene(box_scene("  - name: c\n    mesh: {finger: {model: SM-C}}\n"), "c.yaml");
  EXPECT_EQ(effective_element(s.fe_bodies[1]), ElementChoice::Tet4);
  const SceneError e = parse_error(box_scene("  - name: c\n    mesh: {finger: {model: SM-C}}\n    element: hex8\n"));
  EXPECT_AT(e, 7, 14, "fe_bodies.1.element");
}

TEST(SceneParser, LinearElasticTetsUseConstantStrain) {
  const SceneSpec s = parse_scene(box_scene("    element: tet4\n    material: {model: linear-elastic}\n"), "t.yaml");
  EXPECT_EQ(s.fe_bodies[0].element, ElementChoice::Tet4);
  EXPECT_EQ(effective_tet_formulation(s.fe_bodies[0]), cosim::fe::TetFormulation::ConstantStrain);
  const SceneError e =
      parse_error(box_scene("    material: {model: linear-elastic}\n    tet_formulation: nodal-pressure\n"));
  EXPECT_AT(e, 6, 22, "fe_bodies.0.tet_formulation");
}

TEST(SceneParser, MeshFileRelativeToScene) {
  cosim::test::TempDir dir("scene-parser");
  std::ofstream(dir.path() / "part.msh") << "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n";
  const std::string text = std::string(kMinimal) + "fe_bodies:\n  - name: p\n    mesh: {file: part.msh}\n";
  std::ofstream(dir.path() / "s.yaml") << text;
  const SceneSpec s = load_scene((dir.path() / "s.yaml").string());
  EXPECT_EQ(s.fe_bodies[0].mesh.kind, MeshSourceSpec::Kind::File);
  EXPECT_EQ(fs::path(s.fe_bodies[0].mesh.file), (dir.path() / "part.msh").lexically_normal());
  EXPECT_EQ(s.fe_bodies[0].element, ElementChoice::Auto);

  const std::string missing = std::string(kMinimal) + "fe_bodies:\n  - name: p\n    mesh: {file: nothere.msh}\n";
  const SceneError e = parse_error(missing);
  EXPECT_AT(e, 5, 18, "fe_bodies.0.mesh.file");
  EXPECT_TRUE(contains(e.message(), "file not found")) << e.what();

  const SceneError ext = parse_error(std::string(kMinimal) + "fe_bodies:\n  - name: p\n    mesh: {file: part.stl}\n");
  EXPECT_AT(ext, 5, 18, "fe_bodies.0.mesh.file");
  EXPECT_TRUE(contains(ext.message(), ".msh or .inp")) << ext.what();
}

TEST(SceneParser, LoadSceneUnreadableFile) {
  try {
    load_scene("/nonexistent/scene.yaml");
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/scene.yaml");
    EXPECT_EQ(e.line(), 0);
    EXPECT_TRUE(contains(e.what(), "cannot read")) << e.what();
  }
}

// A directory given as the scene is named as such (an ifstream reads it as an empty
// file, which reported "missing key simulation").
TEST(SceneParser, LoadSceneDirectory) {
  cosim::test::TempDir dir("scene-dir");
  try {
    load_scene(dir.path().string());
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_EQ(e.line(), 0);
    EXPECT_TRUE(contains(e.what(), "is a directory, not a scene file")) << e.what();
  }
}

// Nested aliases ("billion laughs") expand exponentially in the tree's walks; the count
// stops at kMaxSceneNodes, so the refusal is immediate and names where it stopped.
TEST(SceneParser, AliasBombAndDeepNestingAreRefused) {
  std::string bomb = "a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int k = 1; k <= 9; ++k) {  // a9 expands to 10^10 nodes
    // Built with append(): GCC 12 warns falsely (-Wrestrict) on "x" + std::string.
    const std::string previous = std::to_string(k - 1), name = std::to_string(k);
    bomb.append("a").append(name).append(": &a").append(name).append(" [");
    for (int i = 0; i < 10; ++i) bomb.append(i ? ", *a" : "*a").append(previous);
    bomb.append("]\n");
  }
  const SceneError e = parse_error(std::string(kMinimal) + bomb);
  EXPECT_TRUE(contains(e.message(), "expands to more than 100000 YAML nodes")) << e.what();
  EXPECT_GT(e.line(), 2);  // at the node where the count crossed the limit

  std::string deep = "x: ";
  for (int k = 0; k < 80; ++k) deep += "[";
  for (int k = 0; k < 80; ++k) deep += "]";
  const SceneError d = parse_error(std::string(kMinimal) + deep + "\n");
  EXPECT_TRUE(contains(d.message(), "nests deeper than 64 levels")) << d.what();
  EXPECT_EQ(d.line(), 3);
  // A --set value is counted too.
  const SceneError o = parse_error(kMinimal, {"description=" + deep.substr(3)});
  EXPECT_TRUE(contains(o.message(), "nests deeper than 64 levels")) << o.what();
}

// ---- helpers ----------------------------------------------------------------------------

TEST(SceneHelpers, EditDistanceAndSuggestions) {
  EXPECT_EQ(edit_distance("simulaton", "simulation"), 1);
  EXPECT_EQ(edit_distance("mu_statc", "mu_static"), 1);
  EXPECT_EQ(edit_distance("mu_sattic", "mu_static"), 1);  // transposition
  EXPECT_EQ(edit_distance("abc", "abc"), 0);
  EXPECT_EQ(edit_distance("", "abc"), 3);
  EXPECT_EQ(did_you_mean("simulaton", {"simulation", "fe_bodies", "output"}), "simulation");
  EXPECT_EQ(did_you_mean("rigidbodies", {"rigid_bodies", "fe_bodies"}), "rigid_bodies");
  EXPECT_EQ(did_you_mean("E", {"nu", "rho", "model"}), "");
  EXPECT_EQ(did_you_mean("xyzzy", {"simulation", "output"}), "");
}

// ---- the commands (skipped until main.cpp registers them) ---------------------------------

namespace {
bool scene_commands_registered() {
  const auto r = cosim::test::run_command({COSIM_BINARY, "--help"});
  return contains(r.out, "check-scene");
}
}  // namespace

TEST(SceneCommands, CheckSceneJsonAndErrors) {
  if (!scene_commands_registered()) GTEST_SKIP() << "check-scene is not registered in main.cpp yet";
  cosim::test::TempDir dir("check-scene");
  const fs::path scene = dir.path() / "grasp.yaml";
  std::ofstream(scene) << kScene;
  auto r = cosim::test::run_command({COSIM_BINARY, "check-scene", scene.string(), "--json", "--set",
                                     "simulation.dt_scale=0.5", "--set", "fe_bodies.0.damping.alpha=120"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  EXPECT_EQ(r.out.front(), '{');
  EXPECT_TRUE(contains(r.out, "\"dt_scale\": 0.5")) << r.out;
  EXPECT_TRUE(contains(r.out, "\"alpha\": 120")) << r.out;

  r = cosim::test::run_command({COSIM_BINARY, "check-scene", scene.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "OK")) << r.out;

  r = cosim::test::run_command({COSIM_BINARY, "check-scene", scene.string(), "--set", "simulation.dt_scal=1"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_TRUE(contains(r.err, "--set simulation.dt_scal=1")) << r.err;
  EXPECT_TRUE(contains(r.err, "did you mean 'dt_scale'?")) << r.err;

  std::ofstream(dir.path() / "bad.yaml") << "simulaton:\n  end_time_s: 1\n";
  r = cosim::test::run_command({COSIM_BINARY, "check-scene", (dir.path() / "bad.yaml").string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(contains(r.err, "bad.yaml:1:1: simulaton: unknown key")) << r.err;
}

// check-scene builds the meshes: it prints their quality and refuses an inverted one.
TEST(SceneCommands, CheckSceneReportsMeshQuality) {
  if (!scene_commands_registered()) GTEST_SKIP() << "check-scene is not registered in main.cpp yet";
  cosim::test::TempDir dir("check-scene-mesh");
  const fs::path scene = dir.path() / "box.yaml";
  std::ofstream(scene) << box_scene("");
  auto r = cosim::test::run_command({COSIM_BINARY, "check-scene", scene.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "mesh a: 1 hex8 elements, 8 nodes; scaled Jacobian 1..1, edges 1..1 m, max aspect 1"))
      << r.out;
  // A unit hex with its corner (1, 1, 1) pushed in to (0.3, 0.3, 0.3): positive volume,
  // a negative corner Jacobian.
  std::ofstream(dir.path() / "folded.inp") << "*NODE\n1, 0, 0, 0\n2, 1, 0, 0\n3, 1, 1, 0\n4, 0, 1, 0\n"
                                              "5, 0, 0, 1\n6, 1, 0, 1\n7, 0.3, 0.3, 0.3\n8, 0, 1, 1\n"
                                              "*ELEMENT, TYPE=C3D8R, ELSET=all\n1, 1, 2, 3, 4, 5, 6, 7, 8\n";
  std::ofstream(dir.path() / "folded.yaml")
      << "simulation: {end_time_s: 1}\nfe_bodies:\n  - name: f\n    mesh: {file: folded.inp}\n";
  r = cosim::test::run_command({COSIM_BINARY, "check-scene", (dir.path() / "folded.yaml").string()});
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_TRUE(contains(r.err, "fe_bodies.0.mesh: 1 of 1 elements are inverted or degenerate")) << r.err;
  r = cosim::test::run_command({COSIM_BINARY, "check-scene", dir.path().string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(contains(r.err, "is a directory")) << r.err;
}

TEST(SceneCommands, SceneSchemaPrintsMarkdown) {
  if (!scene_commands_registered()) GTEST_SKIP() << "scene-schema is not registered in main.cpp yet";
  const auto r = cosim::test::run_command({COSIM_BINARY, "scene-schema"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, scene_schema_markdown());
  const auto j = cosim::test::run_command({COSIM_BINARY, "scene-schema", "--json"});
  ASSERT_EQ(j.exit_code, 0) << j.err;
  EXPECT_TRUE(contains(j.out, "\"key\": \"simulation.end_time_s\"")) << j.out;
}

// The README's scene file reference is the schema table itself: regenerate it with
// `cosim scene-schema` when a key changes.
