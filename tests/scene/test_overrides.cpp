// --set overrides (src/scene/overrides.cpp): values, list entries by index
// (`fe_bodies.0.material.E=2e6`) and by name (`fe_bodies[box].material.E=2e6`), errors
// that name the argument.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "src/scene/parser.hpp"
#include "tests/scene/scene_test_scenes.hpp"

using namespace cosim::app;
using namespace cosim::app::scene_test;

namespace {

const char* kTwoBodies = R"(simulation: {end_time_s: 1}
fe_bodies:
  - name: finger
    mesh: {finger: {}}
  - name: box
    mesh: {box: {lengths_m: [1, 1, 1], divisions: [1, 1, 1]}}
rigid_bodies:
  - name: floor
    shape: {plane: {}}
contacts:
  - {name: low, pair: [box, floor]}
  - {name: side, pair: [finger, floor], when: "false"}
  - {name: side, pair: [finger, box]}
probes:
  - {name: e, kind: energies}
)";

SceneError set_error(const std::vector<std::string>& overrides) {
  try {
    parse_scene(kTwoBodies, "scene.yaml", overrides);
  } catch (const SceneError& e) {
    return e;
  }
  ADD_FAILURE() << "no SceneError for " << overrides.front();
  return SceneError("", 0, 0, "", "");
}

}  // namespace

TEST(SceneOverridesByName, ChangesThatEntryOnly) {
  const SceneSpec s = parse_scene(kTwoBodies, "scene.yaml", {"fe_bodies[box].material.E=2e6"});
  EXPECT_EQ(s.fe_bodies[1].material.youngs_modulus, 2e6);
  EXPECT_EQ(s.fe_bodies[0].material.youngs_modulus, FeBodySpec{}.material.youngs_modulus);
  // The same as by index, and the overrides are kept as given.
  const SceneSpec by_index = parse_scene(kTwoBodies, "scene.yaml", {"fe_bodies.1.material.E=2e6"});
  EXPECT_EQ(scene_to_json(s).dump(), scene_to_json(by_index).dump());
  EXPECT_EQ(s.overrides, std::vector<std::string>{"fe_bodies[box].material.E=2e6"});
}

TEST(SceneOverridesByName, EveryEntryOfTheNameAndNestedLists) {
  // Both `side` contacts (variants chosen by `when:`) get the value.
  const SceneSpec s = parse_scene(kTwoBodies, "scene.yaml",
                                  {"contacts[side].mu_static=0.9", "fe_bodies[finger].damping.alpha=40",
                                   "fe_bodies[finger].constraints.fixed=[root]", "probes[e].name=energy"});
  ASSERT_EQ(s.contacts.size(), 2u);
  EXPECT_EQ(s.contacts[0].mu_static, ContactSpec{}.mu_static);
  EXPECT_EQ(s.contacts[1].mu_static, 0.9);
  EXPECT_EQ(s.fe_bodies[0].damping.alpha, 40.0);
  EXPECT_EQ(s.fe_bodies[1].damping.alpha, 0.0);
  ASSERT_EQ(s.fe_bodies[0].constraints.fixed.size(), 1u);
  EXPECT_EQ(s.probes[0].name, "energy");
}

TEST(SceneOverridesByName, UnknownNameListsTheNames) {
  const SceneError e = set_error({"fe_bodies[bx].material.E=2e6"});
  EXPECT_EQ(e.override_arg(), "fe_bodies[bx].material.E=2e6");
  EXPECT_EQ(e.key_path(), "fe_bodies");
  EXPECT_EQ(e.message(), "no entry named 'bx' (did you mean 'box'?); fe_bodies names: finger, box");
  EXPECT_EQ(std::string(e.what()),
            "scene.yaml: --set fe_bodies[bx].material.E=2e6: fe_bodies: no entry named 'bx' (did you mean "
            "'box'?); fe_bodies names: finger, box");

  const SceneError list = set_error({"analysis[x].body=box"});
  EXPECT_EQ(list.message(), "the scene has no list analysis");
  const SceneError syntax = set_error({"fe_bodies[box.material.E=1"});
  EXPECT_TRUE(syntax.message().find("expected LIST[NAME]") != std::string::npos) << syntax.what();
  // A value error in a named entry names the --set argument and the index path.
  const SceneError value = set_error({"fe_bodies[box].material.E=-1"});
  EXPECT_EQ(value.override_arg(), "fe_bodies[box].material.E=-1");
  EXPECT_EQ(value.key_path(), "fe_bodies.1.material.E");
}

// ---- by index -----------------------------------------------------------------------------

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
