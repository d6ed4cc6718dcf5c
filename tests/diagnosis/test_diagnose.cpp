// The sim-to-real diagnosis (src/diagnosis/diagnose.hpp) on synthetic records of a
// small clamped rubber beam (10 x 2 x 2 hexes, f1 about 6 Hz) whose cause the
// diagnosis is not told: records made by the solver with a known effect (the true
// load is 25% heavier than stated) must be `explained` by that effect with its value,
// and records made by the baseline itself must be `no_gap`. The records are the tip's
// vertical displacement (a displacement channel), 0.5 s at 200 Hz with 5 um noise.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "src/diagnosis/diagnose.hpp"
#include "src/scene/effect_library.hpp"
#include "src/scene/parser.hpp"
#include "src/studies/damping.hpp"
#include "tests/support/run_command.hpp"

namespace cosim::app::diagnosis {
namespace {

namespace fs = std::filesystem;

const char* kScene =
    "parameters: {load.mass_kg: 0.0, load.mass_factor: 1.0}\n"
    "simulation: {end_time_s: 0.5, gravity: [0, -9.81, 0]}\n"
    "fe_bodies:\n"
    "  - name: beam\n"
    "    mesh: {box: {lengths_m: [0.1, 0.01, 0.01], divisions: [10, 2, 2], origin_m: [0, -0.005, -0.005]}}\n"
    "    material: {model: neo-hookean, E: 3.0e6, nu: 0.45, rho: 1000}\n"
    "    damping: {alpha: 4}\n"
    "    constraints: {fixed: [\"x<=0\"]}\n"
    "    point_masses: [{node_set: \"x>=0.1\", mass_kg: \"${load.mass_kg * load.mass_factor}\"}]\n"
    "probes:\n"
    "  - {name: tip, kind: point, body: beam, nearest_to_m: [0.1, 0, 0.005]}\n"
    "output: {every_s: 1.0e-3, plots: false}\n";

// The tip's y displacement of the scene with `overrides`, sampled at 200 Hz from 0.1 s
// before the release (at rest), with seeded noise, as a CSV.
void write_record(const fs::path& dir, const std::string& name, const std::vector<std::string>& overrides,
                  unsigned seed) {
  std::ofstream(dir / "scene.yaml") << kScene;
  const SceneSpec truth = load_scene((dir / "scene.yaml").string(), overrides);
  const ProbeHistory h = simulate_probe(truth, 0, 0.52, 5e-4);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 5e-6);
  std::ostringstream csv;
  csv << "t_s,tip_y_m\n";
  for (int k = 0; k <= 120; ++k) {
    const double t_file = k / 200.0, t = t_file - 0.1;
    double u = 0.0;
    if (t > 0.0) u = displacement_at(h, t)[1];
    csv << t_file << "," << u + noise(rng) << "\n";
  }
  std::ofstream(dir / name) << csv.str();
}

struct Rig {
  test::TempDir dir{"cosim-diagnose"};
  explicit Rig(double true_factor) {
    write_record(dir.path(), "gravity.csv", {"load.mass_kg=0"}, 1);
    write_record(dir.path(), "load_a.csv", {"load.mass_kg=0.004", "load.mass_factor=" + std::to_string(true_factor)},
                 2);
    write_record(dir.path(), "load_b.csv", {"load.mass_kg=0.006", "load.mass_factor=" + std::to_string(true_factor)},
                 3);
    std::ofstream(dir.path() / "map.yaml") << "time_column: t_s\n"
                                              "displacements: {tip: {y: tip_y_m}}\n"
                                              "channel: {displacement: tip, probe: tip}\n"
                                              "frame: {fit: identity}\n"
                                              "release: {detect: time, time_s: 0.1, baseline_s: 0.05}\n";
    std::ofstream(dir.path() / "effects.yaml")
        << "calibrate:\n"
           "  - {name: E, set: \"fe_bodies[beam].material.E\", start: 2.6e6, min: 1.0e6, max: 1.0e7, scale: log}\n"
           "effects:\n"
           "  - name: load_mass\n"
           "    doc: the true load differs from the stated one\n"
           "    parameters: [{name: factor, set: load.mass_factor, baseline: 1, min: 0.7, max: 1.5}]\n"
           "  - name: creep\n"
           "    doc: one Prony term\n"
           "    parameters: [{name: g, set: \"fe_bodies[beam].material.prony\", value: \"[{g: {value}, tau_s: "
           "0.05}]\",\n"
           "                  baseline: 0, min: 0, max: 0.4}]\n";
    std::ofstream(dir.path() / "records.yaml") << "scene: scene.yaml\nmap: map.yaml\neffects: effects.yaml\n"
                                                  "calibrate: [{file: gravity.csv, set: {load.mass_kg: 0}}]\n"
                                                  "diagnose: [{file: load_a.csv, set: {load.mass_kg: 0.004}}]\n"
                                                  "heldout: [{file: load_b.csv, set: {load.mass_kg: 0.006}}]\n";
  }
  Json diagnose() const {
    DiagnoseOptions o;
    o.records = (dir.path() / "records.yaml").string();
    o.out = (dir.path() / "out").string();
    o.binary = COSIM_BINARY;
    o.jobs = 2;
    o.max_calibration_runs = 12;
    o.fit_top = 2;
    o.fit_runs = 14;
    return diagnosis::diagnose(o);
  }
};

std::string text(const Json& j, const std::string& key) {
  const Json* v = j.find(key);
  return v ? v->scalar_text().value_or(v->dump(0)) : "(none)";
}

TEST(Diagnose, AHeavierTrueLoadIsExplainedByTheLoadMassEffectWithItsValue) {
  const Rig rig(1.25);
  const Json r = rig.diagnose();
  EXPECT_EQ(text(r, "verdict"), "explained") << r.dump();
  EXPECT_EQ(text(r, "best"), "load_mass") << r.dump();
  // The calibration on the unloaded record recovers E (3.0 MPa) within 2%.
  EXPECT_NEAR(r.find("calibrated")->find("E")->number().value_or(0.0), 3.0e6, 0.06e6) << r.dump();
  const Json& first = r.find("ranking")->items()->front();
  EXPECT_EQ(text(first, "effect"), "load_mass");
  EXPECT_NEAR(first.find("value")->number().value_or(0.0), 1.25, 0.05) << r.dump();
  EXPECT_GT(first.find("heldout_shrinkage")->number().value_or(0.0), 0.7) << r.dump();
  EXPECT_EQ(first.find("at_bound")->dump(0), "false") << "1.25 lies well inside [0.7, 1.5]";
  EXPECT_EQ(r.find("failed_runs")->number(), 0.0);
  EXPECT_TRUE(fs::exists(rig.dir.path() / "out" / "runs"));
}

TEST(Diagnose, RecordsOfTheBaselineItselfHaveNoGap) {
  const Rig rig(1.0);
  const Json r = rig.diagnose();
  EXPECT_EQ(text(r, "verdict"), "no_gap") << r.dump();
  EXPECT_EQ(r.find("best")->dump(0), "null");
}

// The shipped records file and effect library of the real beam: every record reads,
// every effect's overrides load on the scene at both ends of their ranges, and at its
// baseline each effect sets nothing.
TEST(EffectLibrary, TheShippedBeamLibraryChecksOnTheRealBeamRecords) {
  DiagnoseOptions o;
  o.records = std::string(COSIM_SOURCE_DIR) + "/data/realbeam/records.yaml";
  EXPECT_NO_THROW(check_diagnose_inputs(o));
  const EffectLibrary lib = load_effect_library(std::string(COSIM_SOURCE_DIR) + "/scenes/effects/beam.yaml");
  EXPECT_GE(lib.effects.size(), 6u);
  for (const Effect& e : lib.effects) {
    std::vector<double> baseline;
    for (const EffectParameter& p : e.parameters) baseline.push_back(p.baseline);
    EXPECT_TRUE(e.overrides(baseline).empty()) << e.name;
  }
}

// The shipped finger library and map on the 4.5-in finger scene, with a tip record in
// the map's layout (a damped 12 Hz ring-down): every effect's overrides load.
TEST(EffectLibrary, TheShippedFingerLibraryChecksOnTheFingerScene) {
  test::TempDir dir("cosim-finger");
  std::ofstream csv(dir.path() / "tip.csv");
  csv << "t_s,tip_y_m\n";
  for (int k = 0; k <= 200; ++k) {
    const double t = k * 5e-4;
    csv << t << "," << -1e-3 * std::exp(-10.0 * t) * std::sin(2 * 3.14159265358979 * 12.0 * t) << "\n";
  }
  csv.close();
  const std::string root = COSIM_SOURCE_DIR;
  std::ofstream(dir.path() / "records.yaml") << "scene: " << root << "/scenes/finger_impulse_4p5in.yaml\n"
                                             << "map: " << root << "/data/finger/map.yaml\n"
                                             << "effects: " << root << "/scenes/effects/finger.yaml\n"
                                             << "diagnose: [{file: tip.csv}]\n";
  DiagnoseOptions o;
  o.records = (dir.path() / "records.yaml").string();
  EXPECT_NO_THROW(check_diagnose_inputs(o));
}

TEST(EffectLibrary, ReadsEffectsAndRefusesBadOnes) {
  test::TempDir dir("cosim-effects");
  auto load = [&](const std::string& text) {
    std::ofstream(dir.path() / "e.yaml") << text;
    return load_effect_library((dir.path() / "e.yaml").string());
  };
  const EffectLibrary lib = load(
      "effects:\n"
      "  - {name: creep, doc: d, parameters: [{set: a.b, value: \"[{g: {value}}]\", baseline: 0, min: 0, max: 1}],\n"
      "     with: {c.d: 2}}\n");
  ASSERT_EQ(lib.effects.size(), 1u);
  EXPECT_TRUE(lib.effects[0].overrides({0.0}).empty()) << "at its baseline an effect sets nothing";
  EXPECT_EQ(lib.effects[0].overrides({0.25}), (std::vector<std::string>{"c.d=2", "a.b=[{g: 0.25}]"}));
  auto error_of = [&](const std::string& text) {
    try {
      load(text);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_NE(error_of("effects: []\n").find("non-empty"), std::string::npos);
  EXPECT_NE(error_of("effects:\n  - {name: a, doc: d, parameters: [{set: k, baseline: 2, min: 0, max: 1}]}\n")
                .find("effects.0.parameters.0.baseline: must lie in [min, max]"),
            std::string::npos);
  EXPECT_NE(
      error_of("effects:\n  - {name: a, doc: d, parameters: [{set: k, baseline: 0, min: 0, max: 1, scale: log}]}\n")
          .find("must be > 0 on a log scale"),
      std::string::npos);
  EXPECT_NE(error_of("effects:\n  - {name: a, doc: d, parameters: [{set: k, value: x, baseline: 0, min: 0, max: 1}]}\n")
                .find("{value}"),
            std::string::npos);
  EXPECT_NE(
      error_of("effects:\n  - {name: a, parameters: [{set: k, baseline: 0, min: 0, max: 1}]}\n").find("doc: missing"),
      std::string::npos);
}

}  // namespace
}  // namespace cosim::app::diagnosis
