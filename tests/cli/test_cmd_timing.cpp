// End-to-end tests of `cosim timing` (src/cmd_timing.cpp) on the 4.5-in finger scene:
// the model table's JSON and files, its time steps against Table 1 computed here from
// the same meshes, the sweeps' proportionalities dt ~ Le and dt ~ sqrt(rho / E)
// through the solver, and one-line errors. Wall times are only checked to exist
// (speed belongs in benchmarks, not tests).
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "fe/stable_time_step.hpp"
#include "src/model/finger_models.hpp"
#include "tests/support/command_checks.hpp"
#include "tests/support/run_command.hpp"

using cosim::test::CommandResult;
using cosim::test::describe;
using cosim::test::expect_one_line_error;
using cosim::test::run_cosim;
using cosim::test::TempDir;

namespace {

const std::string kScene = std::string(COSIM_SOURCE_DIR) + "/scenes/finger_impulse_4p5in.yaml";
// The scene starts the finger moving; at rest every element's Table 1 step is Le / c
// (no bulk viscosity without compression), which the checks below compute exactly.
const std::string kAtRest = "fe_bodies.0.initial_velocity_m_s=[0,0,0]";

// Table 1 for the finger model's mesh, at rest: a min_e Le_e / c_d (hex Le = V / largest
// face, tet Le = smallest altitude), rubber E = 6.1 MPa, nu = 0.49, rho = 1000.
double table1_step(cosim::app::FingerModel model) {
  const cosim::fe::Mesh mesh = cosim::app::make_finger(model, {});
  const double c = cosim::fe::dilatational_wave_speed(6.1e6, 1000.0, 0.49);
  double le_min = 1e300;
  for (const auto& block : mesh.blocks) {
    const bool hex = block.type == cosim::fe::ElementType::Hex8;
    for (cosim::fe::Index e = 0; e < block.num_elements(); ++e) {
      double p[8][3];
      for (int a = 0; a < (hex ? 8 : 4); ++a) {
        const cosim::fe::Index n = block.element_nodes(e)[a];
        p[a][0] = mesh.x[n];
        p[a][1] = mesh.y[n];
        p[a][2] = mesh.z[n];
      }
      le_min =
          std::min(le_min, hex ? cosim::fe::hex_characteristic_length(p) : cosim::fe::tet_characteristic_length(p));
    }
  }
  return 0.9 * le_min / c;
}

YAML::Node sweep(const std::string& spec) {
  const CommandResult r = run_cosim({"timing", "--scene", kScene, "--set", kAtRest, "--sweep", spec, "--json"});
  EXPECT_EQ(r.exit_code, 0) << describe(r);
  return YAML::Load(r.out)["rows"];  // JSON is YAML
}

}  // namespace

TEST(CmdTiming, ModelTableMatchesTable1AndTheMeshRecipes) {
  TempDir dir("cosim-timing");
  const CommandResult r = run_cosim({"timing", "--scene", kScene, "--set", kAtRest, "--models", "SM-A,SM-B,SM-C,DM",
                                     "--measure-steps", "3", "--repeats", "2", "--json", "--out", dir.path().string()});
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  const YAML::Node j = YAML::Load(r.out);
  EXPECT_EQ(j["reference_model"].as<std::string>(), "SM-A");
  EXPECT_DOUBLE_EQ(j["sim_time_s"].as<double>(), 0.2);
  const YAML::Node models = j["models"];
  ASSERT_EQ(models.size(), 4u);
  struct Expected {
    const char* model;
    cosim::app::FingerModel id;
    long nodes, elements;
    const char* element;
  };
  // SM-A and SM-B have the paper's counts (Table 5); SM-C splits SM-A, DM is SM-A's grid.
  const Expected expected[] = {{"SM-A", cosim::app::FingerModel::SmA, 1080, 725, "hex8"},
                               {"SM-B", cosim::app::FingerModel::SmB, 5900, 4698, "hex8"},
                               {"SM-C", cosim::app::FingerModel::SmC, 1080, 4350, "tet4 nodal-pressure"},
                               {"DM", cosim::app::FingerModel::Dm, 1080, 725, "hex8"}};
  const double dt_a = models[0]["dt_s"].as<double>();
  for (std::size_t k = 0; k < 4; ++k) {
    const YAML::Node m = models[k];
    const Expected& e = expected[k];
    SCOPED_TRACE(e.model);
    EXPECT_EQ(m["model"].as<std::string>(), e.model);
    EXPECT_EQ(m["element_type"].as<std::string>(), e.element);
    EXPECT_EQ(m["nodes"].as<long>(), e.nodes);
    EXPECT_EQ(m["elements"].as<long>(), e.elements);
    const double dt = m["dt_s"].as<double>(), factor = m["stability_factor"].as<double>();
    // The solver's step is Table 1 (computed here from the generator's mesh) times the
    // global-estimate factor (1 for these meshes).
    EXPECT_NEAR(dt / (table1_step(e.id) * factor), 1.0, 1e-9);
    EXPECT_NEAR(m["dt_table1_s"].as<double>() / table1_step(e.id), 1.0, 1e-9);  // JSON has 10 digits
    const long steps = m["steps"].as<long>();
    EXPECT_EQ(steps, static_cast<long>(std::ceil(0.2 / dt)));
    EXPECT_NEAR(m["step_ratio"].as<double>() * models[0]["steps"].as<double>() / static_cast<double>(steps), 1.0, 1e-9);
    EXPECT_NEAR(m["step_ratio"].as<double>(), dt_a / dt, 2.0 / static_cast<double>(steps) + 1e-4);
    EXPECT_EQ(m["wall_per_step_samples_s"].size(), 2u);
    EXPECT_GT(m["wall_per_step_s"].as<double>(), 0.0);
    EXPECT_NEAR(m["wall_s"].as<double>(), m["wall_per_step_s"].as<double>() * steps, 1e-9 * steps);
    ASSERT_TRUE(m["paper_table5"].IsMap());
    EXPECT_GT(m["paper_table5"]["dt_s"].as<double>(), 0.0);
  }
  EXPECT_DOUBLE_EQ(models[0]["step_ratio"].as<double>(), 1.0);
  EXPECT_DOUBLE_EQ(models[0]["wall_ratio"].as<double>(), 1.0);
  for (const char* f : {"timing.csv", "timing.md"}) EXPECT_TRUE(std::filesystem::exists(dir.path() / f)) << f;
  if (j["plot_skipped"].IsNull()) EXPECT_TRUE(std::filesystem::exists(dir.path() / "timing.png"));
}

// dt ~ sqrt(rho / E) and, through c_d, the nu dependence: the solver's ratios against
// Table 1's, to 1e-9 (the same element stays the smallest; the factor stays 1).
TEST(CmdTiming, SweepsOfMaterialScaleTheStepLikeTheWaveSpeed) {
  const YAML::Node e = sweep("E=3.05e6,6.1e6,24.4e6");
  ASSERT_EQ(e.size(), 3u);
  for (const auto& row : e) {
    const double E = row["value"].as<double>();
    EXPECT_NEAR(row["dt_ratio"].as<double>(), std::sqrt(3.05e6 / E), 1e-9 * std::sqrt(3.05e6 / E)) << E;
  }
  const YAML::Node rho = sweep("rho=500,1000,4000");
  ASSERT_EQ(rho.size(), 3u);
  for (const auto& row : rho) {
    const double value = row["value"].as<double>();
    EXPECT_NEAR(row["dt_ratio"].as<double>(), std::sqrt(value / 500.0), 1e-9 * std::sqrt(value / 500.0)) << value;
  }
  const YAML::Node nu = sweep("nu=0.3,0.45,0.49");
  ASSERT_EQ(nu.size(), 3u);
  const double c0 = cosim::fe::dilatational_wave_speed(6.1e6, 1000.0, 0.3);
  for (const auto& row : nu) {
    const double v = row["value"].as<double>();
    const double expected = c0 / cosim::fe::dilatational_wave_speed(6.1e6, 1000.0, v);
    EXPECT_NEAR(row["dt_ratio"].as<double>(), expected, 1e-9 * expected) << v;
    EXPECT_NEAR(row["dt_c_over_Le"].as<double>(), 0.9, 1e-9) << v;  // a = 0.9, Q = 0 at rest
  }
}

// dt ~ Le: every length of the finger scaled with its divisions held scales every
// element, so Le_min and dt scale by the factor exactly; refinement follows Le_min.
TEST(CmdTiming, SweepsOfElementSizeScaleTheStepLikeLe) {
  const YAML::Node s = sweep("scale=0.5,1,2");
  ASSERT_EQ(s.size(), 3u);
  for (const auto& row : s) {
    const double f = row["value"].as<double>() / 0.5;
    EXPECT_NEAR(row["dt_ratio"].as<double>(), f, 1e-9 * f);
    EXPECT_NEAR(row["min_Le_m"].as<double>() / s[0]["min_Le_m"].as<double>(), f, 1e-9 * f);
    EXPECT_EQ(row["elements"].as<long>(), 725);
  }
  const YAML::Node r = sweep("refine=1,2");
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[1]["elements"].as<long>(), 8 * 725);
  EXPECT_NEAR(r[1]["dt_ratio"].as<double>(), r[1]["predicted_ratio"].as<double>(), 1e-9);
  EXPECT_LT(r[1]["dt_ratio"].as<double>(), 0.5);  // the Fong map's corner cells shrink faster than 1/k
}

TEST(CmdTiming, BadInputIsAOneLineError) {
  expect_one_line_error(run_cosim({"timing", "--scene", kScene, "--models", "SM-A,SM-X"}), "SM-X");
  expect_one_line_error(run_cosim({"timing", "--scene", kScene, "--body", "fingr"}), "did you mean 'finger'");
  expect_one_line_error(run_cosim({"timing", "--scene", kScene, "--sweep", "G=1,2"}), "--sweep");
  expect_one_line_error(run_cosim({"timing", "--scene", kScene, "--sweep", "E=6e6"}), "--sweep");
  expect_one_line_error(run_cosim({"timing", "--scene", kScene, "--sweep", "nu=0.3,0.5"}), "--sweep");
  expect_one_line_error(run_cosim({"timing", "--scene", kScene, "--sweep", "E=1e6,abc"}), "abc");
  expect_one_line_error(run_cosim({"timing", "--scene", kScene, "--sweep", "E=1e6,2e6", "--models", "SM-A"}),
                        "--sweep");
  expect_one_line_error(run_cosim({"timing", "--scene", kScene, "--measure-steps", "0"}), "--measure-steps");
  expect_one_line_error(run_cosim({"timing", "--scene", kScene, "--set", "fe_bodies.0.material.nu=0.7"}),
                        "fe_bodies.0.material.nu");
  const std::string block = std::string(COSIM_SOURCE_DIR) + "/scenes/block_drop.yaml";
  expect_one_line_error(run_cosim({"timing", "--scene", block, "--models", "SM-A", "--body", "box"}),
                        "not a generated finger");
  // --out is checked before the timing runs: no "timing SM-A ..." progress line first,
  // and nothing is measured.
  TempDir dir("cosim-timing-out");
  const std::string file = (dir.path() / "a-file").string();
  std::ofstream(file) << "x\n";
  expect_one_line_error(run_cosim({"timing", "--scene", kScene, "--models", "SM-A", "--out", file}),
                        "--out: '" + file + "' exists and is not a directory");
}
