// The blind check (src/diagnosis/blind.hpp) on the small beam of
// tests/diagnosis/small_beam_rig.hpp: `make` writes cases in the template's layout
// with the cause sealed apart, each drawn effect leaving at least 3 x the noise, the
// same set for the same seed; `score` diagnoses each case without its label and
// scores the answers (a heavier true load named with its value, a case without a
// cause found to have no gap).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "src/diagnosis/blind.hpp"
#include "src/scene/effect_library.hpp"
#include "src/scene/sweep_grid.hpp"
#include "src/studies/measured_record.hpp"
#include "tests/diagnosis/small_beam_rig.hpp"
#include "tests/support/run_command.hpp"

namespace cosim::app::diagnosis {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The small beam's library with a truth form for load_mass (the same key on a finer
// mesh) and a blind section; creep has no truth form, so it is never drawn.
std::string blind_library(const std::string& shares, const std::string& ool_range = "min: 3.0e-5, max: 6.0e-5") {
  return small_beam::effects_yaml("    truth: {doc: the true factor, set: load.mass_factor, min: 1.2, max: 1.4}\n") +
         "blind:\n"
         "  set: {\"fe_bodies[beam].mesh.box.divisions\": \"[12, 2, 2]\"}\n"
         "  calibrate_spread: 0.1\n"
         "  shares: " +
         shares +
         "\n"
         "  out_of_library:\n"
         "    - {name: second_resonance, doc: a 30 Hz ring from 0.1 s, post: resonance, f_hz: 30, zeta: 0.02,\n"
         "       onset_s: 0.1, " +
         ool_range + "}\n";
}

struct Template {
  test::TempDir dir{"cosim-blind"};
  explicit Template(const std::string& library) {
    small_beam::write_rig(dir.path(), 1.0);
    std::ofstream(dir.path() / "effects.yaml") << library;
  }
  BlindMakeOptions make(const std::string& out, unsigned long long seed, int n) const {
    BlindMakeOptions o;
    o.records = (dir.path() / "records.yaml").string();
    o.out = (dir.path() / out).string();
    o.seed = seed;
    o.cases = n;
    return o;
  }
};

// sigma of a column's samples before t_end from second differences.
double noise_before(const CsvTable& t, std::size_t column, double t_end) {
  double sum = 0.0;
  int n = 0;
  const std::vector<double>& time = t.values[0];
  const std::vector<double>& x = t.values[column];
  for (std::size_t i = 1; i + 1 < x.size() && time[i + 1] < t_end; ++i, ++n)
    sum += std::pow(x[i + 1] - 2.0 * x[i] + x[i - 1], 2);
  return std::sqrt(sum / (6.0 * n));
}

TEST(BlindMake, WritesCasesInTheTemplatesLayoutWithTheCauseSealedApart) {
  const Template rig(blind_library("{none: 0.25, out_of_library: 0.25}"));
  const Json manifest = make_blind_set(rig.make("set", 7, 4));
  const fs::path set = rig.dir.path() / "set";
  ASSERT_EQ(manifest.find("cases")->items()->size(), 4u);
  const Json labels = *json_from_text(slurp(set / "sealed" / "labels.json"));
  int in_library = 0, none = 0, out = 0;
  double written_noise = 0.0, template_noise = 0.0;
  const CsvTable template_record = read_csv_table((rig.dir.path() / "load_a.csv").string());
  for (const Json& label : *labels.find("cases")->items()) {
    const std::string kind = label.find("kind")->scalar_text().value_or("");
    const std::string cause = label.find("cause")->scalar_text().value_or("");
    in_library += kind == "in_library";
    none += kind == "none";
    out += kind == "out_of_library";
    const fs::path dir = set / label.find("case")->scalar_text().value_or("");
    // Nothing the diagnosis reads names the cause.
    const std::string records = slurp(dir / "records.yaml");
    EXPECT_EQ(records.find("load_mass"), std::string::npos);
    EXPECT_EQ(records.find("resonance"), std::string::npos);
    EXPECT_EQ(records.find("mass_factor"), std::string::npos) << records;
    // The template's layout and time axis, and its noise (5 um) before the release.
    const CsvTable written = read_csv_table((dir / "diagnose_0.csv").string());
    EXPECT_EQ(written.columns, template_record.columns);
    ASSERT_EQ(written.rows(), template_record.rows());
    EXPECT_EQ(written.values[0], template_record.values[0]);
    // Before the release (0.1 s, offset by at most t0_max / 4 = 12.5 ms).
    written_noise += noise_before(written, 1, 0.085) / 4.0;
    template_noise = label.find("noise_m")->number().value_or(0.0);
    if (kind == "none") {
      EXPECT_EQ(cause, "none");
      continue;
    }
    // A drawn effect leaves at least 3 x the noise on the diagnosed record.
    const double noise = label.find("noise_m")->number().value_or(0.0);
    EXPECT_GE(label.find("signature_m")->number().value_or(0.0), 3.0 * noise) << label.dump();
    EXPECT_EQ(label.find("weak")->dump(0), "false");
    const double value = label.find("value")->number().value_or(0.0);
    if (kind == "in_library") {
      EXPECT_EQ(cause, "load_mass");
      EXPECT_GE(value, 1.2);
      EXPECT_LE(value, 1.4);
    } else {
      EXPECT_EQ(cause, "second_resonance");
      EXPECT_GE(value, 3e-5);
    }
    const double e = label.find("calibrated")->find("E")->number().value_or(0.0);
    EXPECT_GE(e, 2.6e6 * std::exp(-0.1) * (1 - 1e-12));
    EXPECT_LE(e, 2.6e6 * std::exp(0.1) * (1 + 1e-12));
  }
  // The written noise is the template's own level: its estimate from the 20 frames
  // before the release (relative spread about 25%) is 5 um within 50%, and the
  // written records' (4 x 17 frames) is that estimate within 30%.
  EXPECT_NEAR(template_noise, small_beam::kNoise_m, 0.5 * small_beam::kNoise_m);
  EXPECT_NEAR(written_noise, template_noise, 0.3 * template_noise);
  EXPECT_EQ(in_library, 2);
  EXPECT_EQ(none, 1);
  EXPECT_EQ(out, 1);

  // The same seed makes the same set; another seed another one.
  make_blind_set(rig.make("again", 7, 4));
  make_blind_set(rig.make("other", 8, 1));
  for (int k = 0; k < 4; ++k) {
    const std::string name = "case_00" + std::to_string(k);
    EXPECT_EQ(slurp(set / name / "diagnose_0.csv"), slurp(rig.dir.path() / "again" / name / "diagnose_0.csv"));
  }
  EXPECT_NE(slurp(set / "case_000" / "diagnose_0.csv"),
            slurp(rig.dir.path() / "other" / "case_000" / "diagnose_0.csv"));
  EXPECT_EQ(slurp(set / "sealed" / "labels.json"), slurp(rig.dir.path() / "again" / "sealed" / "labels.json"));
}

TEST(BlindMake, AnEffectTooSmallForTheNoiseIsDrawnAgainAndMarkedWeakAtTheTop) {
  // An out-of-library ring of 1e-7 to 2e-6 m cannot reach 3 x 5 um: drawn again, then
  // taken at the top of its range and marked weak.
  const Template rig(blind_library("{none: 0, out_of_library: 1}", "min: 1.0e-7, max: 2.0e-6"));
  make_blind_set(rig.make("set", 3, 1));
  const Json labels = *json_from_text(slurp(rig.dir.path() / "set" / "sealed" / "labels.json"));
  const Json& label = labels.find("cases")->items()->front();
  EXPECT_EQ(label.find("weak")->dump(0), "true");
  EXPECT_EQ(label.find("value")->number(), 2.0e-6);
  EXPECT_EQ(label.find("draws")->number(), 9.0);
  EXPECT_LT(label.find("signature_m")->number().value_or(1.0), 3.0 * small_beam::kNoise_m);
}

TEST(BlindMake, RefusesBadInputsAndLeavesNothing) {
  const Template rig(small_beam::effects_yaml());
  auto error_of = [&](BlindMakeOptions o) {
    try {
      make_blind_set(o);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_NE(error_of(rig.make("set", 1, 2)).find("has no blind: section"), std::string::npos);
  EXPECT_NE(error_of(rig.make("set", 1, 0)).find("--n"), std::string::npos);
  std::ofstream(rig.dir.path() / "effects.yaml") << blind_library("{none: 0.5, out_of_library: 0}");
  fs::create_directories(rig.dir.path() / "full");
  std::ofstream(rig.dir.path() / "full" / "x") << "x";
  EXPECT_NE(error_of(rig.make("full", 1, 2)).find("not an empty directory"), std::string::npos);
  EXPECT_FALSE(fs::exists(rig.dir.path() / "set"));
  EXPECT_FALSE(fs::exists(rig.dir.path() / "set.partial"));
  EXPECT_FALSE(fs::exists(rig.dir.path() / "full.partial"));
}

TEST(BlindMake, TheLibrarysTruthFormsAndBlindSectionAreChecked) {
  test::TempDir dir("cosim-blind-lib");
  auto error_of = [&](const std::string& effect_extra, const std::string& blind = "") {
    std::ofstream(dir.path() / "e.yaml") << small_beam::effects_yaml(effect_extra) << blind;
    try {
      load_effect_library((dir.path() / "e.yaml").string());
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_EQ(error_of("    truth: {set: load.mass_factor, min: 1.2, max: 1.4}\n"), "(no error)");
  EXPECT_NE(error_of("    truth: {set: a, post: drift, min: 0, max: 1}\n").find("give either set"), std::string::npos);
  EXPECT_NE(error_of("    truth: {post: shake, min: 0, max: 1}\n").find("is not one of: lowpass2, resonance, drift"),
            std::string::npos);
  EXPECT_NE(error_of("    truth: {post: resonance, min: 0, max: 1}\n").find("f_hz"), std::string::npos);
  EXPECT_NE(error_of("    truth: {post: drift, f_hz: 3, min: 0, max: 1}\n").find("only a resonance takes it"),
            std::string::npos);
  EXPECT_NE(error_of("    truth: {set: a, max: 1}\n").find("min"), std::string::npos);
  const std::string e = error_of("", "blind:\n  out_of_library: [{name: creep, post: drift, min: 0, max: 1}]\n");
  EXPECT_NE(e.find("already an effect's name"), std::string::npos) << e;
  EXPECT_NE(e.find("e.yaml:"), std::string::npos) << "the error names the file and line: " << e;
  EXPECT_NE(error_of("", "blind:\n  shares: {none: 0.7, out_of_library: 0.5}\n").find("sum <= 1"), std::string::npos);
}

// The shipped libraries' truth forms and blind sections load on their templates (the
// real beam's records, the finger's template) at both ends of every truth range.
TEST(BlindMake, TheShippedTemplatesAndTruthFormsCheck) {
  const std::string root = COSIM_SOURCE_DIR;
  BlindMakeOptions beam;
  beam.records = root + "/data/realbeam/records.yaml";
  beam.effects = root + "/scenes/effects/beam.yaml";
  beam.cases = 30;
  EXPECT_NO_THROW(check_blind_make_inputs(beam));
  BlindMakeOptions finger;
  finger.records = root + "/data/finger/blind_template/records.yaml";
  finger.cases = 12;
  EXPECT_NO_THROW(check_blind_make_inputs(finger));
  for (const std::string& file : {beam.effects, root + "/scenes/effects/finger.yaml"}) {
    const EffectLibrary lib = load_effect_library(file);
    ASSERT_TRUE(lib.blind) << file;
    EXPECT_FALSE(lib.blind->set.empty()) << "the truth model is not the fitted one: " << file;
    EXPECT_GE(lib.blind->out_of_library.size(), 2u) << file;
    for (const Effect& e : lib.effects) EXPECT_TRUE(e.truth) << e.name << " in " << file << " has no truth form";
  }
}

TEST(BlindScore, DiagnosesEachCaseWithoutItsLabelAndScoresTheAnswers) {
  const Template rig(blind_library("{none: 0.5, out_of_library: 0}"));
  make_blind_set(rig.make("set", 11, 2));
  BlindScoreOptions o;
  o.dir = (rig.dir.path() / "set").string();
  o.diagnosis.jobs = 2;
  o.diagnosis.max_calibration_runs = 12;
  o.diagnosis.fit_top = 2;
  o.diagnosis.fit_runs = 14;
  o.diagnosis.fit_pair_runs = 0;  // the pair fit is the diagnosis's own test's
  o.diagnosis.binary = COSIM_BINARY;
  const Json score = score_blind_set(o);
  EXPECT_EQ(score.find("in_library")->find("n")->number(), 1.0) << score.dump();
  EXPECT_EQ(score.find("in_library")->find("top1")->number(), 1.0) << score.dump();
  EXPECT_EQ(score.find("none")->find("no_gap")->number(), 1.0) << score.dump();
  // The true factor is recovered within 5% (the truth's finer mesh is absorbed by E).
  EXPECT_LT(score.find("parameter_error")->find("median")->number().value_or(1.0), 0.05) << score.dump();
  EXPECT_GE(score.find("median_heldout_shrinkage")->number().value_or(0.0), 0.7) << score.dump();
  EXPECT_EQ(score.find("acceptance")->find("top1_at_least_0.9")->dump(0), "true");
  EXPECT_TRUE(fs::exists(rig.dir.path() / "set" / "score.md"));
  // A second score reads the diagnoses back (an interrupted score resumes).
  const Json again = score_blind_set(o);
  EXPECT_EQ(again.find("reused_diagnoses")->number(), 2.0);
  EXPECT_EQ(again.find("in_library")->dump(0), score.find("in_library")->dump(0));
}

}  // namespace
}  // namespace cosim::app::diagnosis
