// Scene parameters (src/scene/parameters.hpp): the expression evaluator, ${...}
// substitution, `when:` conditions, parameters in scene files with --set, and the
// applied loads (fe_bodies[].loads) they are used for (their run against Newton's
// second law: tests/model/test_scene_runtime.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "src/scene/parameters.hpp"
#include "src/scene/parser.hpp"

using namespace cosim::app;

namespace {

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

SceneParameters declared(const std::vector<std::pair<std::string, std::string>>& values) {
  SceneParameters p;
  for (const auto& [name, text] : values) p.declare(name, text);
  p.resolve();
  return p;
}

SceneError parse_error(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    parse_scene(text, "scene.yaml", overrides);
  } catch (const SceneError& e) {
    return e;
  }
  ADD_FAILURE() << "no SceneError for\n" << text;
  return SceneError("", 0, 0, "", "");
}

const char* kScene = R"(parameters:
  len: 0.1
  half: ${len / 2}
  load.mass_kg: 0.0
  ball.model: rigid
simulation: {end_time_s: 0.01}
fe_bodies:
  - name: beam
    mesh: {box: {lengths_m: ["${len}", 0.02, 0.02], divisions: [5, 1, 1]}}
    constraints: {fixed: ["x<=0"]}
    point_masses: [{node_set: "x>=${len}", mass_kg: "${load.mass_kg}"}]
  - name: ball
    when: "${ball.model} == deformable"
    mesh: {box: {lengths_m: [0.01, 0.01, 0.01], divisions: [1, 1, 1], origin_m: [0.3, 0, 0]}}
rigid_bodies:
  - name: ball
    when: "${ball.model} != deformable"
    shape: {box: {half_extents_m: [0.01, 0.01, 0.01]}}
    pose: {translation_m: ["${half * 4}", 0, 0]}
output: {plots: false}
)";

}  // namespace

TEST(SceneExpressions, PrecedenceFunctionsAndConstants) {
  const SceneParameters p = declared({{"r", "0.083"}, {"a.deg", "30"}});
  EXPECT_DOUBLE_EQ(p.evaluate("1 + 2 * 3"), 7.0);
  EXPECT_DOUBLE_EQ(p.evaluate("(1 + 2) * 3"), 9.0);
  EXPECT_DOUBLE_EQ(p.evaluate("2 ^ 3 ^ 2"), 512.0);  // right-associative
  EXPECT_DOUBLE_EQ(p.evaluate("-2 ^ 2"), -4.0);      // unary minus binds looser than ^
  EXPECT_DOUBLE_EQ(p.evaluate("10 / 4 - 1e-1"), 2.4);
  EXPECT_NEAR(p.evaluate("r * cos(a.deg * pi / 180)"), 0.083 * std::sqrt(3.0) / 2.0, 1e-16);
  EXPECT_DOUBLE_EQ(p.evaluate("atan2(1, 1)"), std::numbers::pi / 4);
  EXPECT_DOUBLE_EQ(p.evaluate("max(r, 0.1) + min(2, 3) + abs(-1) + sqrt(16)"), 0.1 + 2 + 1 + 4);
}

TEST(SceneExpressions, ErrorsNameThePlace) {
  const SceneParameters p = declared({{"r", "0.083"}, {"name", "rigid"}});
  auto message = [&](const std::string& e) -> std::string {
    try {
      p.evaluate(e);
    } catch (const ExpressionError& err) {
      return err.what();
    }
    return "no error";
  };
  EXPECT_TRUE(contains(message("rr * 2"), "unknown parameter 'rr'")) << message("rr * 2");
  EXPECT_TRUE(contains(message("rr * 2"), "known: r, name"));
  EXPECT_TRUE(contains(message("1 / 0"), "division by zero"));
  EXPECT_TRUE(contains(message("(1 + 2"), "expected ')'"));
  EXPECT_TRUE(contains(message("2 * name"), "is the text 'rigid', not a number"));
  EXPECT_TRUE(contains(message("cosh(1)"), "unknown function 'cosh'"));
  EXPECT_TRUE(contains(message("atan2(1)"), "takes 2 arguments"));
  EXPECT_TRUE(contains(message("sqrt(-1)"), "not finite"));
  EXPECT_TRUE(contains(message("1 2"), "at character 3"));
}

TEST(SceneExpressions, SubstitutionKeepsTextAndMarksSingleNumbers) {
  const SceneParameters p = declared({{"len", "0.1"}, {"model", "rigid"}, {"twice", "${len * 2}"}});
  bool numeric = false;
  EXPECT_EQ(p.substitute("x>=${len}", &numeric), "x>=0.10000000000000001");
  EXPECT_FALSE(numeric);
  EXPECT_EQ(p.substitute(" ${twice} ", &numeric), " 0.20000000000000001 ");
  EXPECT_TRUE(numeric);
  EXPECT_EQ(p.substitute("${model} == rigid", &numeric), "rigid == rigid");
  EXPECT_FALSE(numeric);
  EXPECT_EQ(p.substitute("no references", &numeric), "no references");
  EXPECT_THROW(p.substitute("${len"), ExpressionError);
  // A parameter may only use the ones declared before it.
  SceneParameters q;
  q.declare("a", "${b}");
  q.declare("b", "1");
  try {
    q.resolve();
    ADD_FAILURE() << "forward reference accepted";
  } catch (const ExpressionError& e) {
    EXPECT_TRUE(contains(e.what(), "declared later")) << e.what();
  }
}

TEST(SceneExpressions, Conditions) {
  EXPECT_TRUE(evaluate_condition("rigid == rigid"));
  EXPECT_FALSE(evaluate_condition("rigid != rigid"));
  EXPECT_TRUE(evaluate_condition(" true "));
  EXPECT_FALSE(evaluate_condition("false"));
  EXPECT_TRUE(evaluate_condition("1e-3 == 0.001"));  // numbers compare as numbers
  EXPECT_TRUE(evaluate_condition("2 > 1.5"));
  EXPECT_FALSE(evaluate_condition("2 <= 1.5"));
  EXPECT_THROW(evaluate_condition("rigid < 2"), ExpressionError);
  EXPECT_THROW(evaluate_condition("maybe"), ExpressionError);
  EXPECT_THROW(evaluate_condition("== x"), ExpressionError);
}

TEST(SceneFileParameters, SubstitutedAndSwitchedByWhen) {
  const SceneSpec rigid = parse_scene(kScene, "scene.yaml");
  ASSERT_EQ(rigid.fe_bodies.size(), 1u);
  ASSERT_EQ(rigid.rigid_bodies.size(), 1u);
  EXPECT_DOUBLE_EQ(rigid.fe_bodies[0].mesh.box.lengths_m[0], 0.1);
  EXPECT_DOUBLE_EQ(rigid.rigid_bodies[0].pose.translation_m[0], 0.2);  // quoted "${half * 4}" is a number
  EXPECT_EQ(rigid.fe_bodies[0].point_masses[0].node_set.any_of.at(0).at(0).value, 0.1);
  EXPECT_EQ(rigid.fe_bodies[0].point_masses[0].mass_kg, 0.0);  // 0 kg allowed (no mass)

  const SceneSpec deformable =
      parse_scene(kScene, "scene.yaml", {"ball.model=deformable", "parameters.load.mass_kg=0.052", "len=0.2"});
  ASSERT_EQ(deformable.fe_bodies.size(), 2u);
  EXPECT_EQ(deformable.fe_bodies[1].name, "ball");
  EXPECT_TRUE(deformable.rigid_bodies.empty());
  EXPECT_DOUBLE_EQ(deformable.fe_bodies[0].point_masses[0].mass_kg, 0.052);
  EXPECT_DOUBLE_EQ(deformable.fe_bodies[0].mesh.box.lengths_m[0], 0.2);
  ASSERT_EQ(deformable.parameters.size(), 4u);
  EXPECT_EQ(deformable.parameters[1].first, "half");
  EXPECT_EQ(deformable.parameters[1].second, "0.10000000000000001");

  // The resolved scene as JSON parses back to the same scene.
  const std::string json = scene_to_json(deformable).dump();
  EXPECT_EQ(scene_to_json(parse_scene(json, "scene.json")).dump(), json);
}

TEST(SceneFileParameters, ErrorsNameLineColumnOrOverride) {
  std::string bad = kScene;
  bad.replace(bad.find("${len / 2}"), 10, "${lenn / 2}");
  const SceneError e1 = parse_error(bad);
  EXPECT_EQ(e1.line(), 3);
  EXPECT_EQ(e1.column(), 9);
  EXPECT_TRUE(contains(e1.message(), "unknown parameter 'lenn'")) << e1.what();

  std::string bad_use = kScene;
  bad_use.replace(bad_use.find("${half * 4}"), 11, "${haf * 4}");
  const SceneError e2 = parse_error(bad_use);
  EXPECT_EQ(e2.line(), 19);
  EXPECT_EQ(e2.key_path(), "rigid_bodies.0.pose.translation_m.0");

  const SceneError e3 = parse_error(kScene, {"parameters.lenn=1"});
  EXPECT_EQ(e3.override_arg(), "parameters.lenn=1");
  EXPECT_TRUE(contains(e3.message(), "did you mean 'len'?")) << e3.what();
  const SceneError e4 = parse_error(kScene, {"ball.modl=rigid"});
  EXPECT_TRUE(contains(e4.message(), "did you mean 'ball.model'?")) << e4.what();
  const SceneError e5 = parse_error(kScene, {"len=[1, 2]"});
  EXPECT_TRUE(contains(e5.message(), "a number or a text")) << e5.what();
  const SceneError e7 = parse_error("parameters: {simulation.x: 1}\nsimulation: {end_time_s: 1}\n");
  EXPECT_TRUE(contains(e7.message(), "would shadow the scene key 'simulation'")) << e7.what();
  const SceneError e8 = parse_error("simulation: {end_time_s: \"${t}\"}\n");
  EXPECT_TRUE(contains(e8.message(), "unknown parameter 't'")) << e8.what();
  const SceneError e9 =
      parse_error("simulation: {end_time_s: 1}\nprobes: [{name: e, kind: energies, when: \"1 < x\"}]\n");
  EXPECT_EQ(e9.key_path(), "probes.0.when");
  EXPECT_EQ(e9.line(), 2);
}

TEST(SceneLoads, ParsedWithHistoriesAndChecked) {
  const std::string base =
      "simulation: {end_time_s: 0.01}\nfe_bodies:\n  - name: b\n    mesh: {box: {lengths_m: [0.01, "
      "0.01, 0.01], divisions: [1, 1, 1]}}\n    loads: ";
  const SceneSpec s = parse_scene(base +
                                      "[{node_set: xmax, impulse_N_s: [0, -0.005, 0], duration_s: 1e-3}, "
                                      "{node_set: xmin, force_N: [1, 0, 0], shape: ramp, duration_s: 0.002}]\n",
                                  "scene.yaml");
  ASSERT_EQ(s.fe_bodies[0].loads.size(), 2u);
  const LoadSpec& impulse = s.fe_bodies[0].loads[0];
  EXPECT_TRUE(impulse.impulse);
  EXPECT_EQ(impulse.shape, LoadSpec::Shape::Auto);
  EXPECT_EQ(impulse.effective_shape(), LoadSpec::Shape::HalfSine);  // auto for an impulse
  // Peak of the half-sine: J pi / (2 T).
  EXPECT_NEAR(impulse.force_at(0.5e-3)[1], -0.005 * std::numbers::pi / 2e-3, 1e-12);
  EXPECT_EQ(impulse.force_at(1.5e-3)[1], 0.0);
  const LoadSpec& ramp = s.fe_bodies[0].loads[1];
  EXPECT_NEAR(ramp.force_at(0.001)[0], 0.5, 1e-15);
  EXPECT_EQ(ramp.force_at(1.0)[0], 1.0);

  const SceneError both = parse_error(base + "[{node_set: xmax, force_N: [1, 0, 0], impulse_N_s: [1, 0, 0]}]\n");
  EXPECT_TRUE(contains(both.message(), "exclude each other")) << both.what();
  const SceneError none = parse_error(base + "[{node_set: xmax}]\n");
  EXPECT_TRUE(contains(none.message(), "give one of force_N, impulse_N_s")) << none.what();
  const SceneError no_duration = parse_error(base + "[{node_set: xmax, impulse_N_s: [1, 0, 0]}]\n");
  EXPECT_EQ(no_duration.key_path(), "fe_bodies.0.loads.0.duration_s");
  const SceneError ramp_impulse =
      parse_error(base + "[{node_set: xmax, impulse_N_s: [1, 0, 0], shape: ramp, duration_s: 1}]\n");
  EXPECT_EQ(ramp_impulse.key_path(), "fe_bodies.0.loads.0.shape");
}

// The cosine and tabulated histories (fe/time_history.hpp): a tabulated impulse is its
// table's integral, a table that never returns to 0 cannot carry one, and the gravity
// history reads the same vocabulary.
TEST(SceneLoads, CosineAndTabulatedHistories) {
  const std::string base =
      "simulation: {end_time_s: 0.01}\nfe_bodies:\n  - name: b\n    mesh: {box: {lengths_m: [0.01, "
      "0.01, 0.01], divisions: [1, 1, 1]}}\n    loads: ";
  const SceneSpec s = parse_scene(
      base +
          "[{node_set: xmax, impulse_N_s: [0, 0, 0.004], shape: tabulated, start_s: 0.001, table: [[0, 0], "
          "[0.001, 1], [0.003, 0]]}, {node_set: xmin, force_N: [2, 0, 0], shape: cosine, duration_s: 0.002}]\n",
      "scene.yaml");
  const LoadSpec& pulse = s.fe_bodies[0].loads[0];
  // Triangle of area 0.0015 s: peak force J / 0.0015 at tau = 1 ms (t = 2 ms).
  EXPECT_NEAR(pulse.force_at(0.002)[2], 0.004 / 0.0015, 1e-12);
  EXPECT_NEAR(pulse.force_at(0.003)[2], 0.5 * 0.004 / 0.0015, 1e-12);
  EXPECT_EQ(pulse.force_at(0.01)[2], 0.0);
  const LoadSpec& rise = s.fe_bodies[0].loads[1];
  EXPECT_NEAR(rise.force_at(0.001)[0], 1.0, 1e-15);  // half way: (1 - cos(pi / 2)) / 2 = 0.5
  EXPECT_EQ(rise.force_at(0.005)[0], 2.0);

  const SceneError endless =
      parse_error(base + "[{node_set: xmax, impulse_N_s: [1, 0, 0], shape: tabulated, table: [[0, 0], [1, 1]]}]\n");
  EXPECT_EQ(endless.key_path(), "fe_bodies.0.loads.0.table");
  const SceneError cosine_impulse =
      parse_error(base + "[{node_set: xmax, impulse_N_s: [1, 0, 0], shape: cosine, duration_s: 1}]\n");
  EXPECT_EQ(cosine_impulse.key_path(), "fe_bodies.0.loads.0.shape");
  const SceneError backwards =
      parse_error(base + "[{node_set: xmax, force_N: [1, 0, 0], shape: tabulated, table: [[0.2, 0], [0.1, 1]]}]\n");
  EXPECT_TRUE(contains(backwards.message(), "increase strictly")) << backwards.what();
  const SceneError untabled = parse_error(base + "[{node_set: xmax, force_N: [1, 0, 0], table: [[0, 1]]}]\n");
  EXPECT_TRUE(contains(untabled.key_path(), "table")) << untabled.what();

  const SceneSpec g = parse_scene(
      "simulation: {end_time_s: 0.01, gravity_history: {shape: cosine, start_s: 0.001, duration_s: 0.002}}\n",
      "scene.yaml");
  ASSERT_TRUE(g.simulation.gravity_history);
  EXPECT_NEAR(g.simulation.gravity_history->history().at(0.002), 0.5, 1e-15);
  const SceneError half_sine = parse_error("simulation: {end_time_s: 0.01, gravity_history: {shape: half_sine}}\n");
  EXPECT_EQ(half_sine.key_path(), "simulation.gravity_history.duration_s");
}
