// `cosim diagnose evaluate` end to end on the real beam's records (data/realbeam),
// cut to 0.6 s after the release so each record's run takes about a second: the gap
// on every record, a --set that moves it, a failed run reported as a failed record
// (non-zero exit), and one-line errors naming the file and line for bad records.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "tests/support/command_checks.hpp"
#include "tests/support/run_command.hpp"

namespace cosim::app {
namespace {

namespace fs = std::filesystem;
using test::run_cosim;

const std::string source_dir = COSIM_SOURCE_DIR;

// The rows of a realbeam record up to `t_end` (s, file time).
std::string record_until(const std::string& name, double t_end) {
  std::ifstream in(source_dir + "/data/realbeam/" + name);
  std::string line, out;
  std::getline(in, line);
  out = line + "\n";
  while (std::getline(in, line) && std::stod(line.substr(0, line.find(','))) <= t_end + 1e-9) out += line + "\n";
  return out;
}

struct Records {
  test::TempDir dir{"cosim-diagnose"};
  fs::path file = dir.path() / "records.yaml";
  explicit Records(const std::string& gravity_csv = record_until("gravity_a.csv", 1.3)) {
    std::ofstream(dir.path() / "gravity.csv") << gravity_csv;
    std::ofstream(dir.path() / "load52.csv") << record_until("load52_a.csv", 1.05);
    write(
        "calibrate: [{file: gravity.csv, set: {load.mass_kg: 0}}]\n"
        "diagnose: [{file: load52.csv, set: {load.mass_kg: 0.052}}]\n");
  }
  void write(const std::string& roles, const std::string& map = source_dir + "/data/realbeam/map.yaml") const {
    std::ofstream(file) << "scene: " << source_dir << "/scenes/realbeam.yaml\nmap: " << map << "\n" << roles;
  }
};

// The number after "key": at or after `from` in a JSON text.
double number_after(const std::string& json, const std::string& key, std::size_t from = 0) {
  const std::size_t at = json.find("\"" + key + "\":", from);
  if (at == std::string::npos) return std::nan("");
  const std::size_t value = json.find_first_not_of(' ', at + key.size() + 3);
  return std::stod(json.substr(value));
}

TEST(CmdDiagnoseEvaluate, GapOfTheRealBeamOnEveryRecord) {
  const Records r;
  const fs::path out = r.dir.path() / "out";
  const test::CommandResult run =
      run_cosim({"diagnose", "evaluate", r.file.string(), "--set", "fe_bodies[beam].material.E=270100", "--set",
                 "fe_bodies[beam].damping.alpha=6.57", "--out", out.string(), "--json"});
  ASSERT_EQ(run.exit_code, 0) << test::describe(run);
  EXPECT_EQ(number_after(run.out, "runs"), 2);
  EXPECT_EQ(number_after(run.out, "failed_runs"), 0);
  const std::size_t calibrate = run.out.find("\"role\": \"calibrate\"");
  const std::size_t diagnose = run.out.find("\"role\": \"diagnose\"");
  ASSERT_NE(calibrate, std::string::npos) << run.out;
  ASSERT_NE(diagnose, std::string::npos) << run.out;
  // The calibrated model follows the self-weight record within 0.6 mm (static 6.5 mm,
  // first 0.6 s); the 52 g record departs further (its static sag is ~10% more than
  // the model's, README "Rig effects on the real beam").
  const double rms_gravity = number_after(run.out, "rms_m", calibrate);
  const double rms_load = number_after(run.out, "rms_m", diagnose);
  EXPECT_LT(rms_gravity, 6e-4) << run.out;
  EXPECT_GT(rms_load, rms_gravity) << run.out;
  EXPECT_LE(std::abs(number_after(run.out, "t0_s", calibrate)), 0.05);
  // The motion capture's noise is micrometres; the ring-down's frequency the rig's.
  EXPECT_LT(number_after(run.out, "noise_m", calibrate), 2e-5);
  EXPECT_NEAR(number_after(run.out, "f1_hz", calibrate), 7.6, 0.3);
  EXPECT_NEAR(number_after(run.out, "f1_hz", diagnose), 4.3, 0.3);
  for (const char* name : {"evaluate.json", "calibrate_0.csv", "diagnose_0.csv"})
    EXPECT_TRUE(fs::exists(out / name)) << name;

  // A stiffer beam sags less: its gap on the self-weight record grows.
  const test::CommandResult stiff =
      run_cosim({"diagnose", "evaluate", r.file.string(), "--set", "fe_bodies[beam].material.E=540000", "--json"});
  ASSERT_EQ(stiff.exit_code, 0) << test::describe(stiff);
  EXPECT_GT(number_after(stiff.out, "rms_m", stiff.out.find("\"role\": \"calibrate\"")), 2 * rms_gravity);
}

TEST(CmdDiagnoseEvaluate, ARunTheGuardsStopIsAFailedRecordNotAGap) {
  const Records r;
  // Mass scaling to a 1 ms step adds far more than 5% mass: the added-mass guard.
  const test::CommandResult run = run_cosim(
      {"diagnose", "evaluate", r.file.string(), "--set", "simulation.mass_scaling_target_dt_s=1e-3", "--json"});
  EXPECT_EQ(run.exit_code, 1) << test::describe(run);
  EXPECT_EQ(number_after(run.out, "failed_runs"), 2) << run.out;
  EXPECT_NE(run.out.find("\"completed\": false"), std::string::npos);
  EXPECT_NE(run.out.find("added"), std::string::npos) << run.out;
  EXPECT_EQ(run.out.find("\"gap\""), std::string::npos) << run.out;
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
}

TEST(CmdDiagnoseEvaluate, BadRecordsAreRefusedWithFileAndLineBeforeAnyRun) {
  {  // a NaN in a row of the CSV
    std::string csv = record_until("gravity_a.csv", 1.3);
    const std::size_t row3 = csv.find("\n0.02,") + 1;
    csv.replace(csv.find(',', row3) + 1, 9, "nan");
    const Records r(csv);
    const fs::path out = r.dir.path() / "out";
    const test::CommandResult run = run_cosim({"diagnose", "evaluate", r.file.string(), "--out", out.string()});
    test::expect_one_line_error(run, "gravity.csv:4:2");
    EXPECT_FALSE(fs::exists(out));
  }
  {  // time that does not increase
    std::string csv = record_until("gravity_a.csv", 1.3);
    csv.replace(csv.find("\n0.03,") + 1, 4, "0.01");
    const Records r(csv);
    test::expect_one_line_error(run_cosim({"diagnose", "evaluate", r.file.string()}), "gravity.csv:5");
  }
  {  // a gap: the frames from 0.05 to 0.09 s lost
    std::string csv = record_until("gravity_a.csv", 1.3);
    const std::size_t from = csv.find("\n0.05,") + 1, to = csv.find("\n0.10,") + 1;
    csv.erase(from, to - from);
    const Records r(csv);
    test::expect_one_line_error(run_cosim({"diagnose", "evaluate", r.file.string()}), "gravity.csv:7:1");
    test::expect_one_line_error(run_cosim({"diagnose", "evaluate", r.file.string()}), "a gap in the record");
  }
  {  // a missing record file: the records file's line
    const Records r;
    r.write("diagnose:\n  - {file: missing.csv}\n");
    test::expect_one_line_error(run_cosim({"diagnose", "evaluate", r.file.string()}), "records.yaml:4:");
  }
  {  // a map naming a probe the scene does not have
    const Records r;
    std::ifstream in(source_dir + "/data/realbeam/map.yaml");
    std::string map((std::istreambuf_iterator<char>(in)), {});
    map.replace(map.find("probe: m0"), 9, "probe: m9");
    std::ofstream(r.dir.path() / "map.yaml") << map;
    r.write("diagnose: [{file: load52.csv}]\n", (r.dir.path() / "map.yaml").string());
    test::expect_one_line_error(run_cosim({"diagnose", "evaluate", r.file.string()}), "no probe \"m9\"");
  }
  {  // a record's override naming no scene key: the scene's error and which record
    const Records r;
    r.write("diagnose: [{file: load52.csv, set: {load.mas_kg: 0.052}}]\n");
    test::expect_one_line_error(run_cosim({"diagnose", "evaluate", r.file.string()}), "diagnose record at");
  }
}

// The blind check's commands refuse bad input with one line and exit 1 before writing
// anything: a count below 1, a library without a blind: section, options out of range,
// a directory that is not a blind set.
TEST(CmdBlind, BadInputIsRefusedWithOneLineAndNothingWritten) {
  test::TempDir dir("cosim-blind-cli");
  const std::string records = std::string(COSIM_SOURCE_DIR) + "/data/realbeam/records.yaml";
  const std::string library = std::string(COSIM_SOURCE_DIR) + "/scenes/effects/beam.yaml";
  const fs::path out = dir.path() / "set";
  test::expect_one_line_error(run_cosim({"blind", "make", "--records", records, "--n", "0", "--out", out.string()}),
                              "--n");
  std::ofstream(dir.path() / "plain.yaml") << "effects:\n  - {name: a, doc: d, parameters: [{set: load.mass_factor, "
                                              "baseline: 1, min: 0.5, max: 2}]}\n";
  test::expect_one_line_error(run_cosim({"blind", "make", "--records", records, "--effects",
                                         (dir.path() / "plain.yaml").string(), "--n", "2", "--out", out.string()}),
                              "has no blind: section");
  test::expect_one_line_error(run_cosim({"blind", "score", dir.path().string()}), "cases.json");
  test::expect_one_line_error(
      run_cosim({"diagnose", records, "--effects", library, "--fit-runs", "0", "--out", out.string()}), "--fit-runs");
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(dir.path() / "set.partial"));
}

}  // namespace
}  // namespace cosim::app
