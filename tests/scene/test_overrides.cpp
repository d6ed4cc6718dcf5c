// --set overrides addressing list entries by name (src/scene/overrides.cpp):
// `fe_bodies[box].material.E=2e6` as well as `fe_bodies.0.material.E=2e6`.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "src/scene/parser.hpp"

using namespace cosim::app;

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
