// `cosim impulse` as a preset of the impulse scene (src/studies/impulse_preset.hpp): for
// the default options its spec is the one of scenes/finger_impulse_4p5in.yaml (the
// run plots on), and other values are the scene's --set overrides of the same keys.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "src/scene/parser.hpp"
#include "src/studies/impulse_preset.hpp"
#include "src/studies/study_input.hpp"
#include "tests/support/command_checks.hpp"
#include "tests/support/run_command.hpp"

namespace cosim::app {
namespace {

const std::string kScene = std::string(COSIM_SOURCE_DIR) + "/scenes/finger_impulse_4p5in.yaml";

// The resolved spec as JSON, without what only names where it came from (the scene's
// parameters strike.* are the file's way of writing the load; their values are in it).
// The file's initial velocity "${-strike.velocity_m_s}" is -0.0: the same velocity
// (x + -0.0 = x), written "-0"; adding 0.0 makes it +0.0.
std::string resolved(SceneSpec spec) {
  spec.parameters.clear();
  for (FeBodySpec& b : spec.fe_bodies)
    for (double& v : b.initial_velocity_m_s) v += 0.0;
  return scene_to_json(spec).dump();
}

TEST(ImpulsePreset, DefaultsAreTheImpulseScene) {
  const SceneSpec preset = impulse_scene({});
  const SceneSpec file = load_scene(kScene, {"output.plots=true"});
  EXPECT_EQ(resolved(preset), resolved(file));
  // One load convention: the impulse on the tip centre node, a 1 ms half-sine along -y.
  ASSERT_EQ(preset.fe_bodies.size(), 1u);
  ASSERT_EQ(preset.fe_bodies[0].loads.size(), 1u);
  const LoadSpec& load = preset.fe_bodies[0].loads[0];
  EXPECT_EQ(load.node_set.text, "tip_center");
  EXPECT_TRUE(load.impulse);
  EXPECT_EQ(load.effective_shape(), LoadSpec::Shape::HalfSine);
  EXPECT_DOUBLE_EQ(load.vector[1], -0.005);
  EXPECT_DOUBLE_EQ(load.duration_s, 1e-3);
  EXPECT_EQ(preset.source_name, "impulse");
  EXPECT_FALSE(preset.source_text.empty());  // the time history records the preset's scene text
}

TEST(ImpulsePreset, OptionsAreTheSceneKeys) {
  ImpulsePresetOptions o;
  o.length_in = 3.0;
  o.model = "sm-b";
  o.E = 5e6;
  o.alpha = 40.0;
  o.beta = 1e-5;
  o.impulse = 0.002;
  o.pulse_ms = 0.5;
  o.duration = 0.1;
  o.magnet_mass = 1e-3;
  o.hourglass = 0.5;
  o.sample_every = 2e-4;
  o.fields_every = 0.0;
  o.threads = 2;
  SceneSpec preset = impulse_scene(o);
  SceneSpec file = load_scene(
      kScene, {"output.plots=true", "fe_bodies.0.mesh.finger.length_m=0.0762", "fe_bodies.0.mesh.finger.model=SM-B",
               "fe_bodies.0.material.E=5e6", "fe_bodies.0.damping.alpha=40", "fe_bodies.0.damping.beta=1e-5",
               "strike.impulse_N_s=0.002", "strike.duration_s=0.5e-3", "simulation.end_time_s=0.1",
               "fe_bodies.0.point_masses.0.mass_kg=1e-3", "fe_bodies.0.hourglass.stiffness=0.5", "output.every_s=2e-4",
               "output.fields.every_s=0", "simulation.threads=2"});
  EXPECT_EQ(preset.description, "clamped 3-in SM-B finger with a tip magnet, struck at the tip (-y)");
  file.description = preset.description;
  EXPECT_EQ(resolved(preset), resolved(file));
}

TEST(ImpulsePreset, RejectedOptionsNameTheirField) {
  auto rejected = [](auto change) {
    ImpulsePresetOptions o;
    change(o);
    try {
      impulse_scene(o);
    } catch (const InvalidStudyInput& e) {
      return e.input();
    }
    return std::string();
  };
  EXPECT_EQ(rejected([](ImpulsePresetOptions& o) { o.length_in = 0.0; }), "length_in");
  EXPECT_EQ(rejected([](ImpulsePresetOptions& o) { o.model.append("X"); }), "model");
  EXPECT_EQ(rejected([](ImpulsePresetOptions& o) { o.nu = 0.5; }), "nu");
  EXPECT_EQ(rejected([](ImpulsePresetOptions& o) { o.impulse = -1.0; }), "impulse");
  EXPECT_EQ(rejected([](ImpulsePresetOptions& o) { o.pulse_ms = 0.0; }), "pulse_ms");
  EXPECT_EQ(rejected([](ImpulsePresetOptions& o) { o.threads = 0; }), "threads");
  EXPECT_EQ(rejected([](ImpulsePresetOptions& o) { o.sample_every = 0.0; }), "sample_every");
}

// The command runs the preset like `cosim run`: the time history OUT/impulse.h5 and the
// run summary; bad flags are one line naming the flag, with nothing written.
TEST(ImpulsePreset, CommandWritesTheRunOutputs) {
  test::TempDir dir;
  const std::string out = (dir.path() / "run").string();
  const auto r =
      test::run_cosim({"impulse", "--duration", "0.002", "--fields-every", "0", "--out", out, "--json", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << test::describe(r);
  EXPECT_NE(r.out.find("\"scene\": \"impulse\""), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"file\": \"" + out + "/impulse.h5\""), std::string::npos) << r.out;
  EXPECT_TRUE(std::filesystem::exists(out + "/impulse.h5"));
  EXPECT_FALSE(std::filesystem::exists(out + "/tip.csv"));  // the former command's own files are gone

  const std::string bad = (dir.path() / "bad").string();
  test::expect_one_line_error(test::run_cosim({"impulse", "--nu", "0.6", "--out", bad}), "--nu");
  test::expect_one_line_error(test::run_cosim({"impulse", "--pulse-ms", "0", "--out", bad}), "--pulse-ms");
  test::expect_one_line_error(test::run_cosim({"impulse", "--model", "SM-X", "--out", bad}), "--model");
  EXPECT_FALSE(std::filesystem::exists(bad));
}

}  // namespace
}  // namespace cosim::app
