// Scene files (src/scene/parser.cpp): a valid scene with its defaults filled, every
// error class with its exact file:line:column and key path, did-you-mean suggestions,
// --set overrides, the generated schema documentation, the JSON round trip, and the
// `cosim check-scene` / `cosim scene-schema` commands.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <numbers>
#include <set>
#include <string>
#include <vector>

#include "src/scene/parser.hpp"
#include "tests/support/run_command.hpp"

namespace fs = std::filesystem;
using namespace cosim::app;

namespace {

// A grasp-like scene; line numbers matter for some tests below.
const char* kScene = R"(description: test scene
simulation:
  end_time_s: 0.5
  threads: 2
fe_bodies:
  - name: finger_A
    mesh:
      finger: {model: DM, length_m: 0.1143}
    damping: {alpha: 160}
    placement:
      translation_m: [0.083, 0.0762, 0]
      euler_deg: [45, -11.25, 10]
    constraints:
      fixed: [root, "x<=0.001"]
    attach_to: {body: drum, node_set: root}
    point_masses:
      - {node_set: tip_center, mass_kg: 0.00062}
  - name: football
    mesh:
      ellipsoid: {semi_axes_m: [0.122, 0.066, 0.066], divisions: 4}
    material: {rho: 275}
    placement: {translation_m: [0.6855, 0.0508, 0.184]}
    constraints:
      symmetry_planes:
        - {normal: z, at_m: 0}
rigid_bodies:
  - name: drum
    shape: {cylinder: {radius_m: 0.083, half_height_m: 0.05}}
    type: kinematic
    motion:
      rotation:
        axis: [0, 2, 0]
        profile: {kind: step, levels_rpm: [[0.75, 20]]}
  - name: pallet
    shape: {box: {half_extents_m: [0.1, 0.005, 0.025]}}
    type: kinematic
    motion:
      translation:
        direction: [1, 0, 0]
        profile:
          levels: [[0, 0.457], [1.19, 0.254]]
contacts:
  - pair: [finger_A, football]
  - pair: [football, pallet]
    mu_static: 0.5
    mu_dynamic: 0.4
probes:
  - {name: tip, kind: finger_tip, body: finger_A}
  - {name: ball, kind: body_center, body: football}
  - {name: grip, kind: contact_force, pair: [football, finger_A]}
  - {name: energy, kind: energies}
  - {name: near, kind: point, body: football, nearest_to_m: [0.122, 0, 0]}
output:
  every_s: 0.001
  fields: {every_s: 0.01, bodies: [finger_A]}
)";

// The smallest valid scene.
const char* kMinimal = "simulation:\n  end_time_s: 1\n";

// A box body and room for more lines; `tail` is appended (line 5 onwards).
std::string box_scene(const std::string& tail) {
  return "simulation: {end_time_s: 1}\n"                                      // 1
         "fe_bodies:\n"                                                       // 2
         "  - name: a\n"                                                      // 3
         "    mesh: {box: {lengths_m: [1, 1, 1], divisions: [1, 1, 1]}}\n" +  // 4
         tail;
}

SceneError parse_error(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    parse_scene(text, "scene.yaml", overrides);
  } catch (const SceneError& e) {
    return e;
  }
  ADD_FAILURE() << "no SceneError for:\n" << text;
  return SceneError("", 0, 0, "", "");
}

#define EXPECT_AT(error, line_, column_, key_)                 \
  do {                                                         \
    EXPECT_EQ((error).file(), "scene.yaml") << (error).what(); \
    EXPECT_EQ((error).line(), line_) << (error).what();        \
    EXPECT_EQ((error).column(), column_) << (error).what();    \
    EXPECT_EQ((error).key_path(), key_) << (error).what();     \
  } while (0)

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

}  // namespace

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
  EXPECT_EQ(f.constraints.fixed[0].kind, NodeSelector::Kind::Set);
  EXPECT_EQ(f.constraints.fixed[0].set, "root");
  EXPECT_EQ(f.constraints.fixed[1].kind, NodeSelector::Kind::Predicate);
  EXPECT_EQ(f.constraints.fixed[1].axis, 0);
  EXPECT_EQ(f.constraints.fixed[1].op, NodeSelector::Op::Le);
  EXPECT_DOUBLE_EQ(f.constraints.fixed[1].value, 0.001);
  ASSERT_TRUE(f.attach_to.has_value());
  EXPECT_EQ(f.attach_to->body, "drum");
  EXPECT_EQ(f.attach_to->node_set.set, "root");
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
  ASSERT_TRUE(s.probes[0].node_set.has_value());
  EXPECT_EQ(s.probes[0].node_set->set, "tip_center");  // the finger_tip default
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

// ---- error classes, each with its exact location ------------------------------------

TEST(SceneParserErrors, WhatIsFileLineColumnKeyMessage) {
  const SceneError e = parse_error("simulation:\n  end_time_s: 1\n  dt_scale: 1.5\n");
  EXPECT_EQ(std::string(e.what()), "scene.yaml:3:13: simulation.dt_scale: " + e.message());
}

TEST(SceneParserErrors, YamlSyntaxError) {
  const SceneError e = parse_error("simulation:\n  end_time_s: 1\n   dt_scale: 0.5\n");
  EXPECT_EQ(e.line(), 3);
  EXPECT_EQ(e.column(), 12);
  EXPECT_EQ(e.key_path(), "");
  EXPECT_TRUE(contains(e.message(), "YAML syntax error")) << e.what();
  const SceneError flow = parse_error("simulation:\n  gravity: [0, 1\n");
  EXPECT_GE(flow.line(), 2) << flow.what();
  EXPECT_TRUE(contains(flow.message(), "YAML syntax error")) << flow.what();
}

TEST(SceneParserErrors, UnknownTopLevelKeySuggestsSimulation) {
  const SceneError e = parse_error("simulaton:\n  end_time_s: 1\n");
  EXPECT_AT(e, 1, 1, "simulaton");
  EXPECT_TRUE(contains(e.message(), "unknown key 'simulaton'")) << e.what();
  EXPECT_TRUE(contains(e.message(), "did you mean 'simulation'?")) << e.what();
}

TEST(SceneParserErrors, UnknownNestedKeySuggestsMuStatic) {
  const SceneError e = parse_error(box_scene("contacts:\n  - pair: [a, b]\n    mu_statc: 0.5\n"));
  EXPECT_AT(e, 7, 5, "contacts.0.mu_statc");
  EXPECT_TRUE(contains(e.message(), "did you mean 'mu_static'?")) << e.what();
  EXPECT_TRUE(contains(e.message(), "allowed here: name, pair, mu_static")) << e.what();
}

TEST(SceneParserErrors, UnknownKeyWithoutCloseMatchListsAllowed) {
  const SceneError e = parse_error("simulation:\n  end_time_s: 1\n  zzzzzz: 2\n");
  EXPECT_AT(e, 3, 3, "simulation.zzzzzz");
  EXPECT_FALSE(contains(e.message(), "did you mean")) << e.what();
  EXPECT_TRUE(contains(e.message(), "allowed here: end_time_s, dt_scale")) << e.what();
}

TEST(SceneParserErrors, DuplicateKey) {
  const SceneError e = parse_error("simulation:\n  end_time_s: 1\n  end_time_s: 2\n");
  EXPECT_AT(e, 3, 3, "simulation.end_time_s");
  EXPECT_TRUE(contains(e.message(), "duplicate key")) << e.what();
}

TEST(SceneParserErrors, MissingRequiredKey) {
  const SceneError e = parse_error("description: x\nsimulation:\n  dt_scale: 0.5\n");
  EXPECT_AT(e, 2, 1, "simulation.end_time_s");
  EXPECT_TRUE(contains(e.message(), "missing required key 'end_time_s'")) << e.what();
  const SceneError top = parse_error("description: x\n");
  EXPECT_AT(top, 1, 1, "simulation");
  const SceneError empty = parse_error("");
  EXPECT_AT(empty, 1, 1, "simulation");
  // In a list entry: reported at the entry.
  const SceneError name = parse_error(std::string(kMinimal) + "rigid_bodies:\n  - shape: {plane: {}}\n");
  EXPECT_AT(name, 4, 5, "rigid_bodies.0.name");
}

TEST(SceneParserErrors, WrongTypeStringWhereNumber) {
  const SceneError e = parse_error("simulation:\n  end_time_s: fast\n");
  EXPECT_AT(e, 2, 15, "simulation.end_time_s");
  EXPECT_TRUE(contains(e.message(), "expected a number (s), got 'fast'")) << e.what();
  const SceneError quoted = parse_error("simulation:\n  end_time_s: \"1\"\n");
  EXPECT_AT(quoted, 2, 15, "simulation.end_time_s");
  EXPECT_TRUE(contains(quoted.message(), "quoted string")) << quoted.what();
  const SceneError integer = parse_error("simulation:\n  end_time_s: 1\n  threads: 2.5\n");
  EXPECT_AT(integer, 3, 12, "simulation.threads");
  EXPECT_TRUE(contains(integer.message(), "expected an integer")) << integer.what();
  const SceneError boolean = parse_error("simulation:\n  end_time_s: 1\n  global_step_estimate: maybe\n");
  EXPECT_AT(boolean, 3, 25, "simulation.global_step_estimate");
  const SceneError map = parse_error("simulation: 3\n");
  EXPECT_AT(map, 1, 13, "simulation");
  EXPECT_TRUE(contains(map.message(), "expected a map")) << map.what();
}

TEST(SceneParserErrors, ListOfWrongLength) {
  const SceneError e = parse_error("simulation:\n  end_time_s: 1\n  gravity: [0, -9.81]\n");
  EXPECT_AT(e, 3, 12, "simulation.gravity");
  EXPECT_TRUE(contains(e.message(), "expected a list of 3 numbers, got a list of 2")) << e.what();
  const SceneError element = parse_error("simulation:\n  end_time_s: 1\n  gravity: [0, down, 0]\n");
  EXPECT_AT(element, 3, 16, "simulation.gravity.1");
  const SceneError pair = parse_error(box_scene("contacts:\n  - pair: [a]\n"));
  EXPECT_AT(pair, 6, 11, "contacts.0.pair");
}

TEST(SceneParserErrors, OutOfRangeNamesRangeAndUnit) {
  const SceneError e = parse_error("simulation:\n  end_time_s: 1\n  dt_scale: 1.5\n");
  EXPECT_AT(e, 3, 13, "simulation.dt_scale");
  EXPECT_TRUE(contains(e.message(), "must be in (0, 1], got 1.5")) << e.what();
  const SceneError unit = parse_error("simulation:\n  end_time_s: -2\n");
  EXPECT_AT(unit, 2, 15, "simulation.end_time_s");
  EXPECT_TRUE(contains(unit.message(), "must be > 0 s, got -2 s")) << unit.what();
  const SceneError nu = parse_error(box_scene("    material: {nu: 0.5}\n"));
  EXPECT_AT(nu, 5, 20, "fe_bodies.0.material.nu");
  EXPECT_TRUE(contains(nu.message(), "in (-1, 0.5)")) << nu.what();
  const SceneError divisions = parse_error(
      "simulation: {end_time_s: 1}\nfe_bodies:\n  - name: a\n    mesh: {box: {lengths_m: [1, 1, 1], divisions: [1, 0, "
      "1]}}\n");
  EXPECT_AT(divisions, 4, 55, "fe_bodies.0.mesh.box.divisions.1");
}

TEST(SceneParserErrors, UnknownEnumValueListsAllowed) {
  const SceneError e = parse_error(box_scene("  - name: f\n    mesh: {finger: {model: SM-X}}\n"));
  EXPECT_AT(e, 6, 28, "fe_bodies.1.mesh.finger.model");
  EXPECT_TRUE(contains(e.message(), "unknown value 'SM-X'")) << e.what();
  EXPECT_TRUE(contains(e.message(), "allowed: SM-A, SM-B, SM-C, DM")) << e.what();
  const SceneError c = parse_error(box_scene("  - name: f\n    mesh: {finger: {model: sm-b}}\n"));
  EXPECT_TRUE(contains(c.message(), "did you mean 'SM-B'?")) << c.what();
}

TEST(SceneParserErrors, AlternativesExcludeEachOther) {
  const SceneError both = parse_error(
      "simulation: {end_time_s: 1}\nfe_bodies:\n  - name: a\n    mesh:\n      finger: {}\n      ellipsoid: "
      "{semi_axes_m: [1, 1, 1]}\n");
  EXPECT_AT(both, 6, 7, "fe_bodies.0.mesh.ellipsoid");
  EXPECT_TRUE(contains(both.message(), "give only one of box, finger, ellipsoid, file")) << both.what();
  const SceneError none = parse_error("simulation: {end_time_s: 1}\nfe_bodies:\n  - name: a\n    mesh: {}\n");
  EXPECT_AT(none, 4, 5, "fe_bodies.0.mesh");
  EXPECT_TRUE(contains(none.message(), "give one of box, finger, ellipsoid, file")) << none.what();
  const SceneError rotation =
      parse_error(box_scene("    placement: {euler_deg: [0, 0, 0], rotation: {axis: [0, 0, 1], angle_deg: 3}}\n"));
  EXPECT_AT(rotation, 5, 39, "fe_bodies.0.placement.rotation");
}

TEST(SceneParserErrors, CrossReferences) {
  const SceneError contact =
      parse_error(box_scene("contacts:\n  - pair: [a, drun]\nrigid_bodies:\n  - {name: drum, shape: {plane: {}}}\n"));
  EXPECT_AT(contact, 6, 15, "contacts.0.pair.1");
  EXPECT_TRUE(contains(contact.message(), "no body named 'drun' (did you mean 'drum'?)")) << contact.what();
  const SceneError duplicate = parse_error(box_scene("rigid_bodies:\n  - {name: a, shape: {plane: {}}}\n"));
  EXPECT_AT(duplicate, 6, 12, "rigid_bodies.0.name");
  EXPECT_TRUE(contains(duplicate.message(), "duplicate body name 'a'")) << duplicate.what();
  const SceneError attach = parse_error(box_scene("    attach_to: {body: drum, node_set: xmin}\n"));
  EXPECT_AT(attach, 5, 23, "fe_bodies.0.attach_to.body");
  const SceneError mu = parse_error(
      box_scene("rigid_bodies:\n  - {name: g, shape: {plane: {}}}\ncontacts:\n  - {pair: [a, g], mu_static: 0.2}\n"));
  EXPECT_AT(mu, 8, 5, "contacts.0.mu_dynamic");
  EXPECT_TRUE(contains(mu.message(), "must be <= mu_static (0.2), got 0.3")) << mu.what();
  const SceneError fields = parse_error(box_scene("output: {fields: {bodies: [b]}}\n"));
  EXPECT_AT(fields, 5, 28, "output.fields.bodies.0");
}

TEST(SceneParserErrors, ProbeKinds) {
  const SceneError key = parse_error(box_scene("probes:\n  - {name: e, kind: energies, body: a}\n"));
  EXPECT_AT(key, 6, 37, "probes.0.body");
  EXPECT_TRUE(contains(key.message(), "does not apply to a energies probe")) << key.what();
  const SceneError body = parse_error(box_scene("probes:\n  - {name: s, kind: max_stress}\n"));
  EXPECT_AT(body, 6, 5, "probes.0.body");
  const SceneError point = parse_error(box_scene("probes:\n  - {name: p, kind: point, body: a}\n"));
  EXPECT_AT(point, 6, 5, "probes.0");
  const SceneError pair = parse_error(box_scene("probes:\n  - {name: c, kind: contact_force, pair: [a, a]}\n"));
  EXPECT_AT(pair, 6, 42, "probes.0.pair");
  EXPECT_TRUE(contains(pair.message(), "no contacts entry")) << pair.what();
  const SceneError dup =
      parse_error(box_scene("probes:\n  - {name: e, kind: energies}\n  - {name: e, kind: energies}\n"));
  EXPECT_AT(dup, 7, 12, "probes.1.name");
}

TEST(SceneParserErrors, RigidBodyTypes) {
  const SceneError mass =
      parse_error(std::string(kMinimal) +
                  "rigid_bodies:\n  - name: b\n    type: dynamic\n    shape: {box: {half_extents_m: [1, 1, 1]}}\n");
  EXPECT_AT(mass, 4, 5, "rigid_bodies.0.mass_kg");
  const SceneError stat =
      parse_error(std::string(kMinimal) +
                  "rigid_bodies:\n  - name: b\n    mass_kg: 2\n    shape: {box: {half_extents_m: [1, 1, 1]}}\n");
  EXPECT_AT(stat, 5, 14, "rigid_bodies.0.mass_kg");
  const SceneError motion = parse_error(std::string(kMinimal) +
                                        "rigid_bodies:\n  - name: b\n    shape: {plane: {}}\n    motion:\n      "
                                        "translation: {profile: {levels: [[0, 1]]}}\n");
  EXPECT_AT(motion, 7, 7, "rigid_bodies.0.motion");
}

TEST(SceneParserErrors, ProfileChecks) {
  const std::string head = std::string(kMinimal) +
                           "rigid_bodies:\n  - name: b\n    shape: {plane: {}}\n    type: kinematic\n    motion:\n     "
                           " translation:\n        profile:\n";
  // Line 10 onwards.
  const SceneError a_max = parse_error(head + "          kind: trapezoidal\n          levels: [[0, 1]]\n");
  EXPECT_AT(a_max, 10, 11, "rigid_bodies.0.motion.translation.profile.a_max");
  EXPECT_TRUE(contains(a_max.message(), "> 0 for a trapezoidal")) << a_max.what();
  const SceneError overlap =
      parse_error(head + "          kind: trapezoidal\n          a_max: 1\n          levels: [[0, 1], [0.5, 0]]\n");
  EXPECT_AT(overlap, 12, 29, "rigid_bodies.0.motion.translation.profile.levels.1.0");
  const SceneError order = parse_error(head + "          levels: [[1, 1], [0.5, 0]]\n");
  EXPECT_AT(order, 10, 29, "rigid_bodies.0.motion.translation.profile.levels.1.0");
  EXPECT_TRUE(contains(order.message(), "increase strictly")) << order.what();
  const SceneError rpm = parse_error(std::string(kMinimal) +
                                     "rigid_bodies:\n  - name: b\n    shape: {plane: {}}\n    type: kinematic\n    "
                                     "motion:\n      rotation:\n        profile: {kind: step}\n");
  EXPECT_AT(rpm, 9, 9, "rigid_bodies.0.motion.rotation.profile");
  EXPECT_TRUE(contains(rpm.message(), "give one of levels_rpm, levels_rad_s")) << rpm.what();
  const SceneError axis =
      parse_error(std::string(kMinimal) +
                  "rigid_bodies:\n  - name: b\n    shape: {plane: {}}\n    type: kinematic\n    motion:\n      "
                  "rotation:\n        axis: [0, 0, 0]\n        profile: {levels_rad_s: [[0, 1]]}\n");
  EXPECT_AT(axis, 9, 15, "rigid_bodies.0.motion.rotation.axis");
  EXPECT_TRUE(contains(axis.message(), "zero vector")) << axis.what();
}

TEST(SceneParserErrors, NodeSelectors) {
  const SceneError e = parse_error(box_scene("    constraints: {fixed: [\"x<=\"]}\n"));
  EXPECT_AT(e, 5, 27, "fe_bodies.0.constraints.fixed.0");
  const SceneError axis = parse_error(box_scene("    constraints: {fixed: [\"w<0\"]}\n"));
  EXPECT_TRUE(contains(axis.message(), "must be x, y or z")) << axis.what();
  const SceneError name = parse_error(box_scene("    constraints: {fixed: [\"two words\"]}\n"));
  EXPECT_TRUE(contains(name.message(), "neither a node set name")) << name.what();
}

// ---- overrides ---------------------------------------------------------------------------

TEST(SceneOverrides, ChangeValues) {
  const std::vector<std::string> sets = {
      "simulation.dt_scale=0.5",
      "fe_bodies.1.damping.alpha=120",  // the football has no damping block: created
      "simulation.gravity=[0,-9.80665,0]",
      "simulation.bulk_viscosity.linear=0.1",
      "rigid_bodies.0.motion.rotation.profile.levels_rpm=[[0.5, 30]]",
      "contacts.1.mu_static=0.6",
      "fe_bodies.0.mesh.finger.model=SM-B",
      "output.fields.format=vtu",
      "description=overridden",
      "fe_bodies.0.placement.euler_deg.2=5",
  };
  const SceneSpec s = parse_scene(kScene, "scene.yaml", sets);
  EXPECT_DOUBLE_EQ(s.simulation.dt_scale, 0.5);
  EXPECT_DOUBLE_EQ(s.fe_bodies[1].damping.alpha, 120.0);
  EXPECT_DOUBLE_EQ(s.fe_bodies[0].damping.alpha, 160.0);
  EXPECT_DOUBLE_EQ(s.simulation.gravity[1], -9.80665);
  EXPECT_DOUBLE_EQ(s.simulation.bulk_viscosity.linear, 0.1);
  EXPECT_NEAR(s.rigid_bodies[0].motion->rotation.levels[0].value, std::numbers::pi, 1e-12);
  EXPECT_DOUBLE_EQ(s.contacts[1].mu_static, 0.6);
  EXPECT_EQ(s.fe_bodies[0].mesh.finger.model, FingerModel::SmB);
  EXPECT_EQ(effective_finger(s.fe_bodies[0].mesh.finger).divisions_section, 9);  // the SM-B recipe
  EXPECT_EQ(s.output.fields.format, FieldFormat::Vtu);
  EXPECT_EQ(s.description, "overridden");
  EXPECT_DOUBLE_EQ(s.fe_bodies[0].placement.euler_deg[2], 5.0);
  EXPECT_DOUBLE_EQ(s.fe_bodies[0].placement.euler_deg[1], -11.25);
  EXPECT_EQ(s.overrides, sets);
  EXPECT_EQ(s.source_text, kScene);  // the original text, not the overridden tree
}

TEST(SceneOverrides, IndexIntoDefaultList) {
  const SceneSpec s = parse_scene(kMinimal, "scene.yaml", {"simulation.gravity.1=-1"});
  EXPECT_EQ(s.simulation.gravity, (Vec3d{0.0, -1.0, 0.0}));
}

TEST(SceneOverrides, LastOneWins) {
  const SceneSpec s = parse_scene(kMinimal, "scene.yaml", {"simulation.threads=3", "simulation.threads=4"});
  EXPECT_EQ(s.simulation.threads, 4);
}

TEST(SceneOverrides, BadValuesNameSet) {
  const SceneError range = parse_error(kScene, {"simulation.dt_scale=2"});
  EXPECT_EQ(range.override_arg(), "simulation.dt_scale=2");
  EXPECT_EQ(range.key_path(), "simulation.dt_scale");
  EXPECT_EQ(range.line(), 0);
  EXPECT_EQ(std::string(range.what()),
            "scene.yaml: --set simulation.dt_scale=2: simulation.dt_scale: out of range: must be in (0, 1], got 2");
  const SceneError type = parse_error(kScene, {"fe_bodies.0.damping.alpha=lots"});
  EXPECT_EQ(type.override_arg(), "fe_bodies.0.damping.alpha=lots");
  EXPECT_EQ(type.key_path(), "fe_bodies.0.damping.alpha");
  const SceneError length = parse_error(kScene, {"simulation.gravity=[0,-9.81]"});
  EXPECT_EQ(length.override_arg(), "simulation.gravity=[0,-9.81]");
  EXPECT_TRUE(contains(length.message(), "list of 3")) << length.what();
  const SceneError element = parse_error(kScene, {"simulation.gravity.0=x"});
  EXPECT_EQ(element.override_arg(), "simulation.gravity.0=x");
  // A map given as a value: its missing keys are the override's fault too.
  const SceneError map = parse_error(kScene, {"simulation={threads: 2}"});
  EXPECT_EQ(map.override_arg(), "simulation={threads: 2}");
  EXPECT_EQ(map.key_path(), "simulation.end_time_s");
  // A key created by an override that conflicts with the file's sibling.
  const SceneError conflict = parse_error(kScene, {"fe_bodies.0.mesh.box.lengths_m=[1, 1, 1]"});
  EXPECT_EQ(conflict.override_arg(), "fe_bodies.0.mesh.box.lengths_m=[1, 1, 1]");
  EXPECT_TRUE(contains(conflict.message(), "exclude each other")) << conflict.what();
  // Errors elsewhere in the file still point into the file.
  const SceneError file = parse_error("simulation:\n  end_time_s: -1\n", {"simulation.threads=2"});
  EXPECT_EQ(file.override_arg(), "");
  EXPECT_EQ(file.line(), 2);
}

TEST(SceneOverrides, UnknownKeysSuggest) {
  const SceneError e = parse_error(kScene, {"simulation.dt_scal=0.5"});
  EXPECT_EQ(e.override_arg(), "simulation.dt_scal=0.5");
  EXPECT_EQ(e.key_path(), "simulation.dt_scal");
  EXPECT_TRUE(contains(e.message(), "did you mean 'dt_scale'?")) << e.what();
  EXPECT_TRUE(contains(e.what(), "--set simulation.dt_scal=0.5")) << e.what();
  const SceneError nested = parse_error(kScene, {"contacts.0.mu_statc=0.5"});
  EXPECT_EQ(nested.key_path(), "contacts.0.mu_statc");
  EXPECT_TRUE(contains(nested.message(), "did you mean 'mu_static'?")) << nested.what();
  const SceneError top = parse_error(kScene, {"simulaton.end_time_s=1"});
  EXPECT_TRUE(contains(top.message(), "did you mean 'simulation'?")) << top.what();
}

TEST(SceneOverrides, MalformedArguments) {
  EXPECT_TRUE(contains(parse_error(kScene, {"simulation.dt_scale"}).message(), "expected KEY=VALUE"));
  EXPECT_TRUE(contains(parse_error(kScene, {"=3"}).message(), "expected KEY=VALUE"));
  EXPECT_TRUE(contains(parse_error(kScene, {"simulation..dt_scale=1"}).message(), "empty key segment"));
  const SceneError index = parse_error(kScene, {"fe_bodies.5.damping.alpha=1"});
  EXPECT_EQ(index.key_path(), "fe_bodies.5");
  EXPECT_TRUE(contains(index.message(), "0..1 of fe_bodies (2 entries)")) << index.what();
  const SceneError word = parse_error(kScene, {"fe_bodies.first.name=x"});
  EXPECT_TRUE(contains(word.message(), "expected a list index")) << word.what();
  const SceneError leaf = parse_error(kScene, {"simulation.threads.x=1"});
  EXPECT_TRUE(contains(leaf.message(), "has no keys")) << leaf.what();
  const SceneError yaml = parse_error(kScene, {"simulation.gravity=[0, 1"});
  EXPECT_TRUE(contains(yaml.message(), "not valid YAML")) << yaml.what();
  const SceneError missing_list = parse_error(kMinimal, {"probes.0.name=x"});
  EXPECT_TRUE(contains(missing_list.message(), "no probes")) << missing_list.what();
}

// ---- schema, JSON, helpers ---------------------------------------------------------------

TEST(SceneSchema, MarkdownListsEveryKey) {
  const std::string md = scene_schema_markdown();
  EXPECT_EQ(md.rfind("| key | type | unit | default | range / values | required | description |", 0), 0u);
  std::size_t rows = 0;
  for (const SchemaEntry& e : scene_schema()) {
    EXPECT_TRUE(contains(md, "| `" + e.path + "` |")) << e.path;
    ++rows;
  }
  std::size_t lines = 0;
  for (char c : md) lines += c == '\n';
  EXPECT_EQ(lines, rows + 2);
  EXPECT_TRUE(contains(md, "| `simulation.dt_scale` | number | - | `0.9` | (0, 1] |  |")) << md;
  EXPECT_TRUE(contains(md, "`SM-A` \\| `SM-B` \\| `SM-C` \\| `DM`")) << md;
  EXPECT_TRUE(contains(md, "| `simulation.end_time_s` | number | s |  | > 0 | yes |")) << md;
  EXPECT_TRUE(contains(md, "| `fe_bodies[].mesh.finger.divisions_section` | integer | - | model's recipe |")) << md;
}

TEST(SceneSchema, EntriesAreConsistent) {
  std::set<std::string> paths;
  for (const SchemaEntry& e : scene_schema()) {
    EXPECT_TRUE(paths.insert(e.path).second) << "duplicate " << e.path;
    EXPECT_FALSE(e.doc.empty()) << e.path;
    // Parents come first.
    const std::size_t dot = e.path.rfind('.');
    if (dot != std::string::npos) {
      std::string parent = e.path.substr(0, dot);
      if (parent.size() > 2 && parent.compare(parent.size() - 2, 2, "[]") == 0) parent.resize(parent.size() - 2);
      EXPECT_TRUE(paths.count(parent)) << e.path;
    }
    if (e.required) {
      EXPECT_TRUE(e.default_value.empty()) << e.path << ": required with a default";
    }
    if (e.type == SchemaType::Enum) {
      EXPECT_FALSE(e.enum_values.empty()) << e.path;
      if (!e.default_value.empty()) {
        EXPECT_NE(std::find(e.enum_values.begin(), e.enum_values.end(), e.default_value), e.enum_values.end())
            << e.path;
      }
    }
    if ((e.type == SchemaType::Number || e.type == SchemaType::Integer) && !e.default_value.empty()) {
      const double v = std::stod(e.default_value);
      if (e.has_min) {
        EXPECT_TRUE(e.min_open ? v > e.min : v >= e.min) << e.path;
      }
      if (e.has_max) {
        EXPECT_TRUE(e.max_open ? v < e.max : v <= e.max) << e.path;
      }
    }
  }
}

TEST(SceneSchema, JsonRoundTrip) {
  const SceneSpec s = parse_scene(kScene, "scene.yaml");
  const std::string json = scene_to_json(s).dump();
  const SceneSpec back = parse_scene(json, "scene.json");
  EXPECT_EQ(scene_to_json(back).dump(), json);
  EXPECT_NEAR(back.rigid_bodies[0].motion->rotation.levels[0].value, s.rigid_bodies[0].motion->rotation.levels[0].value,
              1e-9);
}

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

TEST(SceneHelpers, NodeSelectorParsing) {
  const NodeSelector a = parse_node_selector("x<=0");
  EXPECT_EQ(a.kind, NodeSelector::Kind::Predicate);
  EXPECT_TRUE(a.matches({0.0, 5.0, 5.0}, 1e-9));
  EXPECT_TRUE(a.matches({1e-10, 0, 0}, 1e-9));
  EXPECT_FALSE(a.matches({1e-3, 0, 0}, 1e-9));
  const NodeSelector b = parse_node_selector(" y > 0.01 ");
  EXPECT_EQ(b.axis, 1);
  EXPECT_EQ(b.op, NodeSelector::Op::Gt);
  EXPECT_FALSE(b.matches({0, 0.01, 0}, 1e-9));
  const NodeSelector c = parse_node_selector("z==-2.5e-3");
  EXPECT_EQ(c.op, NodeSelector::Op::Eq);
  EXPECT_DOUBLE_EQ(c.value, -2.5e-3);
  EXPECT_EQ(parse_node_selector("tip_center").kind, NodeSelector::Kind::Set);
  EXPECT_THROW(parse_node_selector("x=>1"), std::invalid_argument);
  EXPECT_THROW(parse_node_selector("x<1m"), std::invalid_argument);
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
TEST(SceneSchema, ReadmeHasTheCurrentTable) {
  std::ifstream in(std::string(COSIM_TEST_DATA) + "/../../README.md");
  ASSERT_TRUE(in) << "README.md not found";
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_TRUE(contains(text.str(), scene_schema_markdown()))
      << "README.md's scene file reference differs from `cosim scene-schema`; paste its output there";
}
