// The records file of a diagnosis (src/scene/records_file.hpp): roles, overrides,
// paths relative to the file, and one error naming file:line:column and the key for
// each kind of bad input.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "src/common/error.hpp"
#include "src/scene/records_file.hpp"
#include "tests/support/run_command.hpp"

namespace cosim::app {
namespace {

namespace fs = std::filesystem;

struct RecordsDir {
  test::TempDir dir{"cosim-records"};
  RecordsDir() {
    fs::create_directories(dir.path() / "rig");
    for (const char* name : {"scene.yaml", "rig/map.yaml", "rig/a.csv", "rig/b.csv"}) std::ofstream(dir.path() / name);
  }
  std::string write(const std::string& text) const {
    const fs::path p = dir.path() / "records.yaml";
    std::ofstream(p) << text;
    return p.string();
  }
};

// The message of the error `load_records_file` throws for `text`.
std::string error_of(const RecordsDir& d, const std::string& text) {
  try {
    load_records_file(d.write(text));
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(RecordsFile, ReadsRolesOverridesAndResolvesPathsAgainstTheFile) {
  RecordsDir d;
  const RecordsFile f = load_records_file(
      d.write("scene: scene.yaml\n"
              "map: rig/map.yaml\n"
              "calibrate: [{file: rig/a.csv, set: {load.mass_kg: 0, \"fe_bodies[beam].damping.alpha\": 6.5}}]\n"
              "diagnose:\n"
              "  - {file: rig/b.csv, set: {load.mass_kg: 0.052}}\n"
              "heldout:\n"
              "  - {file: rig/a.csv, set: {hand.angles: [30, 35]}}\n"
              "align: {t0_max_s: 0.02}\n"
              "sample_every_s: 2.0e-3\n"));
  EXPECT_EQ(f.scene, (d.dir.path() / "scene.yaml").lexically_normal().string());
  EXPECT_EQ(f.map, (d.dir.path() / "rig/map.yaml").lexically_normal().string());
  ASSERT_EQ(f.calibrate.size(), 1u);
  EXPECT_EQ(f.calibrate[0].file, (d.dir.path() / "rig/a.csv").lexically_normal().string());
  EXPECT_EQ(f.calibrate[0].overrides,
            (std::vector<std::string>{"load.mass_kg=0", "fe_bodies[beam].damping.alpha=6.5"}));
  EXPECT_EQ(f.calibrate[0].role, "calibrate");
  ASSERT_EQ(f.diagnose.size(), 1u);
  EXPECT_EQ(f.diagnose[0].overrides, std::vector<std::string>{"load.mass_kg=0.052"});
  EXPECT_NE(f.diagnose[0].where.find("records.yaml:5:5"), std::string::npos) << f.diagnose[0].where;
  ASSERT_EQ(f.heldout.size(), 1u);
  EXPECT_EQ(f.heldout[0].overrides, std::vector<std::string>{"hand.angles=[30, 35]"});
  EXPECT_DOUBLE_EQ(f.t0_max_s, 0.02);
  EXPECT_DOUBLE_EQ(f.sample_every_s, 2e-3);
  EXPECT_EQ(f.all().size(), 3u);
  EXPECT_EQ(f.all()[1]->role, "diagnose");
}

TEST(RecordsFile, BadInputNamesLineColumnAndKey) {
  RecordsDir d;
  const std::string head = "scene: scene.yaml\nmap: rig/map.yaml\n";
  EXPECT_NE(error_of(d, "map: rig/map.yaml\ndiagnose: [{file: rig/a.csv}]\n").find("scene: missing"),
            std::string::npos);
  const std::string absent = error_of(d, head + "diagnose: [{file: rig/none.csv}]\n");
  EXPECT_NE(absent.find("records.yaml:3:19: diagnose.0.file: the record"), std::string::npos) << absent;
  EXPECT_NE(absent.find("does not exist"), std::string::npos) << absent;
  const std::string unknown = error_of(d, head + "diagnose: [{file: rig/a.csv, sets: {}}]\n");
  EXPECT_NE(unknown.find("records.yaml:3:30: diagnose.0.sets: unknown key"), std::string::npos) << unknown;
  const std::string nested = error_of(d, head + "diagnose: [{file: rig/a.csv, set: {a: {b: 1}}}]\n");
  EXPECT_NE(nested.find("diagnose.0.set.a: must be a scalar"), std::string::npos) << nested;
  EXPECT_NE(error_of(d, head).find("no records"), std::string::npos);
  EXPECT_NE(error_of(d, head + "diagnose: [{file: rig/a.csv}]\nalign: {t0_max_s: -1}\n").find("align.t0_max_s"),
            std::string::npos);
  EXPECT_NE(error_of(d, head + "diagnose: [{file: rig}]\n").find("is a directory"), std::string::npos);
  EXPECT_NE(error_of(d, head + "diagnose: [{file: rig/a.csv}\n").find("records.yaml:"), std::string::npos);
  EXPECT_NE(error_of(d, "scene: scene.yaml\nmap: rig/none.yaml\ndiagnose: [{file: rig/a.csv}]\n")
                .find("records.yaml:2:6: map: the channel map"),
            std::string::npos);
}

}  // namespace
}  // namespace cosim::app
