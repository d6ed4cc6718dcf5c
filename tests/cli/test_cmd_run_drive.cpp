// Drives of commanded rotations end to end (`cosim run` on scenes/drum_drive.yaml):
// `model: ideal` runs the scene without a drive block bit for bit; the pi_torque drum
// spins up at its torque limit (the `drive` probe in the HDF5 history); a run
// restarted from its checkpoint continues bit for bit; bad drive values fail naming
// file:line or the key.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "src/io/hdf5_support.hpp"
#include "tests/support/run_command.hpp"

namespace fs = std::filesystem;
using cosim::test::CommandResult;
using cosim::test::describe;
using cosim::test::run_command;
using cosim::test::TempDir;
namespace h5 = cosim::app::h5;

namespace {

const std::string kScene = std::string(COSIM_TEST_DATA) + "/../../scenes/drum_drive.yaml";
const std::string kDriveBlock =
    "        drive:\n"
    "          model: pi_torque\n"
    "          inertia_kg_m2: \"${drive.inertia_kg_m2}\"\n"
    "          kp_N_m_s_rad: \"${drive.kp_N_m_s_rad}\"\n"
    "          ki_N_m_rad: \"${drive.ki_N_m_rad}\"\n"
    "          torque_limit_N_m: \"${drive.torque_limit_N_m}\"\n";

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

std::map<std::string, std::vector<double>> all_datasets(const fs::path& path) {
  std::map<std::string, std::vector<double>> out;
  h5::silence_errors();
  h5::Handle file = h5::open_file_read(path);
  auto visit = [](hid_t, const char* name, const H5O_info_t* info, void* data) -> herr_t {
    if (info->type == H5O_TYPE_DATASET) static_cast<std::vector<std::string>*>(data)->push_back(name);
    return 0;
  };
  std::vector<std::string> names;
  H5Ovisit2(file.get(), H5_INDEX_NAME, H5_ITER_INC, visit, &names, H5O_INFO_BASIC);
  for (const std::string& name : names) out["/" + name] = h5::read_doubles(file.get(), "/" + name);
  return out;
}

void expect_same_bits(const std::map<std::string, std::vector<double>>& a,
                      const std::map<std::string, std::vector<double>>& b) {
  ASSERT_FALSE(a.empty());
  ASSERT_EQ(a.size(), b.size());
  for (const auto& [name, values] : a) {
    ASSERT_TRUE(b.count(name)) << name;
    const std::vector<double>& other = b.at(name);
    ASSERT_EQ(values.size(), other.size()) << name;
    EXPECT_EQ(std::memcmp(values.data(), other.data(), values.size() * sizeof(double)), 0) << name << " differs";
  }
}

CommandResult run(const TempDir& dir, const fs::path& scene, const std::string& out, std::vector<std::string> extra) {
  std::vector<std::string> args = {COSIM_BINARY,
                                   "run",
                                   scene.string(),
                                   "--out",
                                   (dir.path() / out).string(),
                                   "--set",
                                   "simulation.end_time_s=0.004"};
  args.insert(args.end(), extra.begin(), extra.end());
  return run_command(args);
}

}  // namespace

TEST(CmdRunDrive, IdealDriveRunsTheSceneWithoutADriveBitForBit) {
  TempDir dir("cosim-drive-ideal");
  const std::string text = read_text(kScene);
  const fs::path none = dir.path() / "none.yaml", ideal = dir.path() / "ideal.yaml";
  std::ofstream(none) << replaced(text, kDriveBlock, "");
  std::ofstream(ideal) << replaced(text, kDriveBlock, "        drive: {model: ideal}\n");
  const CommandResult a = run(dir, none, "none", {}), b = run(dir, ideal, "ideal", {});
  ASSERT_EQ(a.exit_code, 0) << describe(a);
  ASSERT_EQ(b.exit_code, 0) << describe(b);
  expect_same_bits(all_datasets(dir.path() / "none" / "none.h5"), all_datasets(dir.path() / "ideal" / "ideal.h5"));
}

// Saturated from t = 0 (kp e = 1.05 N m > 0.3 N m): rate = T_max t / (I + J_finger),
// the finger's inertia J_finger (its free nodes about the axis) a few % of I = 0.008
// kg m^2; commanded rate 20 rpm, commanded angle its integral; motor torque = T_max.
TEST(CmdRunDrive, PiTorqueDrumSpinsUpAtItsLimitInTheProbe) {
  TempDir dir("cosim-drive-probe");
  const CommandResult r = run(dir, kScene, "out", {});
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  h5::silence_errors();
  h5::Handle file = h5::open_file_read(dir.path() / "out" / "drum_drive.h5");
  const std::vector<double> time = h5::read_doubles(file.get(), "/time");
  const std::vector<double> drum = h5::read_doubles(file.get(), "/probes/drum");
  ASSERT_EQ(drum.size(), 6 * time.size());
  const double t = time.back(), limit = 0.3, inertia = 0.008, command = 20.0 * 2.0 * 3.14159265358979323846 / 60.0;
  const double* last = drum.data() + 6 * (time.size() - 1);
  EXPECT_NEAR(last[0], command * t, 1e-12);                 // commanded_angle
  EXPECT_NEAR(last[2], command, 1e-12);                     // commanded_rate
  EXPECT_LT(last[3], limit / inertia * t * 1.0001);         // rate: at most the bare drum's
  EXPECT_GT(last[3], 0.9 * limit / inertia * t);            // the finger's inertia takes < 10%
  EXPECT_NEAR(last[1], 0.5 * last[3] * t, 0.05 * last[1]);  // angle of a constant acceleration
  EXPECT_EQ(last[4], limit);                                // motor_torque
  EXPECT_LT(last[5], 0.0);                                  // load_torque resists
}

TEST(CmdRunDrive, RestartFromACheckpointContinuesBitForBit) {
  TempDir dir("cosim-drive-restart");
  const std::vector<std::string> every = {"--set", "output.checkpoint_every_s=0.002", "--set", "output.every_s=2.0e-4"};
  const CommandResult plain = run(dir, kScene, "plain", every);
  ASSERT_EQ(plain.exit_code, 0) << describe(plain);
  const fs::path checkpoint = dir.path() / "plain" / "drum_drive.checkpoint.h5";
  ASSERT_TRUE(fs::exists(checkpoint));
  std::vector<std::string> restart = every;
  restart.insert(restart.end(), {"--restart", checkpoint.string()});
  const CommandResult again = run(dir, kScene, "again", restart);
  ASSERT_EQ(again.exit_code, 0) << describe(again);
  expect_same_bits(all_datasets(dir.path() / "plain" / "drum_drive.h5"),
                   all_datasets(dir.path() / "again" / "drum_drive.h5"));
}

TEST(CmdRunDrive, BadDriveValuesNameTheKeyAndLine) {
  TempDir dir("cosim-drive-bad");
  const std::string text = read_text(kScene);
  struct Case {
    std::string from, to, expect;
    bool located = true;
  };
  const std::vector<Case> cases = {
      {kDriveBlock, "        drive: {model: lag, tau_s: -0.1}\n", "tau_s"},
      {kDriveBlock, "        drive: {model: pi_torque, inertia_kg_m2: 0, kp_N_m_s_rad: 1}\n", "inertia_kg_m2"},
      {kDriveBlock, "        drive: {model: pi_torque, kp_N_m_s_rad: 1}\n", "inertia_kg_m2"},
      {kDriveBlock, "        drive: {model: pi_torque, inertia_kg_m2: 1}\n", "kp_N_m_s_rad"},
      {kDriveBlock, "        drive: {model: lag, tau_s: 0.1, kp_N_m_s_rad: 1}\n", "kp_N_m_s_rad"},
      {kDriveBlock, "        drive: {model: pid}\n", "model"},
      // A motion (and so a drive) on a static body.
      {"    type: static\n    shape: {box:",
       "    type: static\n    motion: {rotation: {profile: {levels_rpm: [[0, 1]]}, drive: {model: lag, tau_s: 1}}}\n"
       "    shape: {box:",
       "motion"},
      // What only the built model sees names the key: a speed loop too stiff for the
      // step, a drum lighter than the finger's roots.
      {"drive.kp_N_m_s_rad: 0.5", "drive.kp_N_m_s_rad: 5000", "rigid_bodies.0.motion.rotation.drive.kp_N_m_s_rad",
       false},
      {"  drive.inertia_kg_m2: 0.008      # an aluminium drum 83 mm x 40 mm (2.3 kg), m r^2 / 2\n"
       "  drive.kp_N_m_s_rad: 0.5\n",
       "  drive.inertia_kg_m2: 1.0e-9\n  drive.kp_N_m_s_rad: 1.0e-9\n",
       "rigid_bodies.0.motion.rotation.drive.inertia_kg_m2", false},
  };
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const fs::path file = dir.path() / ("bad" + std::to_string(k) + ".yaml");
    std::ofstream(file) << replaced(text, cases[k].from, cases[k].to);
    const CommandResult r = run(dir, file, "out" + std::to_string(k), {});
    EXPECT_NE(r.exit_code, 0) << describe(r);
    EXPECT_NE(r.err.find(cases[k].expect), std::string::npos) << k << ": " << r.err;
    if (cases[k].located)
      EXPECT_NE(r.err.find(file.filename().string() + ":"), std::string::npos) << k << " names no file:line: " << r.err;
    EXPECT_FALSE(fs::exists(dir.path() / ("out" + std::to_string(k)) / ("bad" + std::to_string(k) + ".h5")));
  }
}
