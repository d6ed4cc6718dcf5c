// The sim-to-real diagnosis (src/diagnosis/diagnose.hpp) on synthetic records of a
// small clamped rubber beam (tests/diagnosis/small_beam_rig.hpp) whose cause the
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
#include "tests/diagnosis/small_beam_rig.hpp"
#include "tests/support/run_command.hpp"

namespace cosim::app::diagnosis {
namespace {

namespace fs = std::filesystem;

struct Rig {
  test::TempDir dir{"cosim-diagnose"};
  explicit Rig(double true_factor) {
    small_beam::write_rig(dir.path(), true_factor);
    std::ofstream(dir.path() / "effects.yaml") << small_beam::effects_yaml();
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
    o.fit_pair_runs = 10;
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
  // The two best together: the load factor stays 1.25 +- 0.05 and creep, which the
  // records do not have, stays near zero (g < 0.05 of its 0.4 range); together they
  // close at least what the load alone closes, less the optimiser's tolerance.
  const Json* pair = r.find("pair");
  ASSERT_TRUE(pair && pair->members()) << r.dump();
  const Json::Array& names = *pair->find("effects")->items();
  const Json::Array& values = *pair->find("values")->items();
  for (std::size_t i = 0; i < 2; ++i) {
    if (names[i].scalar_text() == "load_mass") EXPECT_NEAR(values[i].number().value_or(0.0), 1.25, 0.05) << r.dump();
    if (names[i].scalar_text() == "creep") EXPECT_LT(values[i].number().value_or(1.0), 0.05) << r.dump();
  }
  EXPECT_GE(pair->find("shrinkage")->number().value_or(0.0), first.find("shrinkage")->number().value_or(1.0) - 0.02)
      << r.dump();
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
TEST(Diagnose, ACauseInEveryRecordDoesNotHideUnderTheCalibrationsResidual) {
  // A clean calibration (residual 2 x its 3 um noise) is the model-form error as it is.
  EXPECT_DOUBLE_EQ(model_form_error(6e-6, 3e-6, 3.0), 6e-6);
  // A 22 Hz fixture resonance in every record leaves the calibration 48 um off at 2.7 um
  // noise: the allowance stops at 3 x the noise, so a 45 um diagnosed gap is a gap
  // (1.5 x 8.1 um), where the uncapped 1.5 x 48 um called it none.
  const double tolerance = 1.5 * model_form_error(48e-6, 2.7e-6, 3.0);
  EXPECT_NEAR(tolerance, 1.5 * 8.1e-6, 1e-12);
  EXPECT_GT(45e-6, tolerance);
  // Without a noise estimate the residual stands.
  EXPECT_DOUBLE_EQ(model_form_error(48e-6, std::nan(""), 3.0), 48e-6);
}

}  // namespace cosim::app::diagnosis
