// The rig boundary conditions' keys at their defaults (a constant gravity history,
// an instant release at t = 0 of nodes that are free anyway, an elastic support with
// k = c = 0) run today's model bit for bit: every dataset of `cosim run` on the real
// beam equals the plain scene's. And their bad values fail naming the key (and file:line
// where the validator sees them).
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

const std::string kScene = std::string(COSIM_TEST_DATA) + "/../../scenes/realbeam.yaml";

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

// Every dataset of a file as doubles, by path.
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

TEST(CmdRunRig, DefaultRigKeysGiveTodaysRunBitForBit) {
  TempDir dir("cosim-rig");
  std::string scene = read_text(kScene);
  scene =
      replaced(scene, "  gravity: [0, 0, -9.81]\n", "  gravity: [0, 0, -9.81]\n  gravity_history: {shape: constant}\n");
  scene = replaced(scene, "      fixed: [\"x<=-0.1\"]\n",
                   "      fixed: [\"x<=-0.1\"]\n"
                   "      release: [{node_set: \"x>=0\", start_s: 0, duration_s: 0}]\n"
                   "      elastic: [{node_set: \"x>=0\"}]\n");
  const fs::path with_keys = dir.path() / "realbeam.yaml";
  std::ofstream(with_keys) << scene;
  const std::vector<std::string> common = {"--set", "simulation.end_time_s=0.05"};
  auto run = [&](const std::string& file, const std::string& out) {
    std::vector<std::string> args = {COSIM_BINARY, "run", file, "--out", (dir.path() / out).string()};
    args.insert(args.end(), common.begin(), common.end());
    return run_command(args);
  };
  const CommandResult plain = run(kScene, "plain"), keyed = run(with_keys.string(), "keyed");
  ASSERT_EQ(plain.exit_code, 0) << describe(plain);
  ASSERT_EQ(keyed.exit_code, 0) << describe(keyed);
  const auto a = all_datasets(dir.path() / "plain" / "realbeam.h5");
  const auto b = all_datasets(dir.path() / "keyed" / "realbeam.h5");
  ASSERT_FALSE(a.empty());
  ASSERT_EQ(a.size(), b.size());
  for (const auto& [name, values] : a) {
    ASSERT_TRUE(b.count(name)) << name;
    const std::vector<double>& other = b.at(name);
    ASSERT_EQ(values.size(), other.size()) << name;
    EXPECT_EQ(std::memcmp(values.data(), other.data(), values.size() * sizeof(double)), 0) << name << " differs";
  }
}

TEST(CmdRunRig, BadRigValuesNameTheKeyAndLine) {
  TempDir dir("cosim-rig-bad");
  const std::string text = read_text(kScene);
  // Values the validator refuses name file:line; what only the built model can see
  // (a node set's nodes) names the key, as every model-layer error does.
  struct Case {
    std::string from, to, expect;
    bool located = true;
  };
  const std::vector<Case> cases = {
      {"      fixed: [\"x<=-0.1\"]\n", "      fixed: [\"x<=-0.1\"]\n      release: [{node_set: \"x<=-0.1\"}]\n",
       "fe_bodies.0.constraints.release.0.node_set: node 0 is also held by fe_bodies.0.constraints.fixed.0", false},
      {"      fixed: [\"x<=-0.1\"]\n",
       "      fixed: [\"x<=-0.1\"]\n      release: [{node_set: \"x>=0\", duration_s: -1}]\n", "duration_s"},
      {"      fixed: [\"x<=-0.1\"]\n", "      fixed: [\"x<=-0.1\"]\n      elastic: [{node_set: \"x>=5\", k_N_m: 1}]\n",
       "fe_bodies.0.constraints.elastic.0.node_set", false},
      {"      fixed: [\"x<=-0.1\"]\n", "      fixed: [\"x<=-0.1\"]\n      elastic: [{node_set: \"x>=0\", k_N_m: -1}]\n",
       "k_N_m"},
      {"      fixed: [\"x<=-0.1\"]\n",
       "      fixed: [\"x<=-0.1\"]\n      elastic: [{node_set: \"x>=0\", k_N_m: 1, body: drum}]\n", "body"},
      {"  gravity: [0, 0, -9.81]\n",
       "  gravity: [0, 0, -9.81]\n  gravity_history: {shape: tabulated, table: [[0, 1], [0, 2]]}\n", "increase"},
      {"  gravity: [0, 0, -9.81]\n", "  gravity: [0, 0, -9.81]\n  gravity_history: {shape: tabulated}\n", "table"},
      {"  gravity: [0, 0, -9.81]\n", "  gravity: [0, 0, -9.81]\n  gravity_history: {shape: ramp, start_s: -1}\n",
       "start_s"},
  };
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const fs::path file = dir.path() / ("bad" + std::to_string(k) + ".yaml");
    std::ofstream(file) << replaced(text, cases[k].from, cases[k].to);
    const CommandResult r = run_command({COSIM_BINARY, "run", file.string(), "--out", (dir.path() / "out").string(),
                                         "--set", "simulation.end_time_s=0.001"});
    EXPECT_NE(r.exit_code, 0) << describe(r);
    EXPECT_NE(r.err.find(cases[k].expect), std::string::npos) << k << ": " << r.err;
    if (cases[k].located)
      EXPECT_NE(r.err.find(file.filename().string() + ":"), std::string::npos) << k << " names no file:line: " << r.err;
  }
}

}  // namespace
