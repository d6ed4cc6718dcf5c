// End-to-end tests of `cosim modal` (src/cmd_modal.cpp): the built binary on a
// generated rubber cantilever (JSON keys, ascending frequencies against
// Euler-Bernoulli, mode kinds), on a tet mesh read from an .inp file, the human table,
// and one-line errors naming the offending flag or file.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <regex>
#include <string>
#include <vector>

#include "fe/mesh_generators.hpp"
#include "fe/mesh_io.hpp"
#include "tests/support/command_checks.hpp"
#include "tests/support/run_command.hpp"

using cosim::test::CommandResult;
using cosim::test::describe;
using cosim::test::expect_one_line_error;
using cosim::test::run_command;
using cosim::test::run_cosim;
using cosim::test::TempDir;

namespace {

// The scalar array under "key" (our JSON prints scalar arrays on one line).
std::vector<std::string> json_array(const std::string& json, const std::string& key) {
  const std::regex re("\"" + key + "\"\\s*:\\s*\\[([^\\]]*)\\]");
  std::smatch m;
  if (!std::regex_search(json, m, re)) {
    ADD_FAILURE() << "no array \"" << key << "\" in " << json;
    return {};
  }
  std::vector<std::string> out;
  const std::string body = m[1].str();
  const std::regex item("\\s*(\"[^\"]*\"|[^,\\s]+)\\s*(,|$)");
  for (auto it = std::sregex_iterator(body.begin(), body.end(), item); it != std::sregex_iterator(); ++it) {
    std::string s = (*it)[1].str();
    if (s.size() >= 2 && s.front() == '"') s = s.substr(1, s.size() - 2);
    out.push_back(s);
  }
  return out;
}

std::string json_scalar(const std::string& json, const std::string& key) {
  const std::regex re("\"" + key + "\"\\s*:\\s*(\"[^\"]*\"|[^,\\s\\n}]+)");
  std::smatch m;
  if (!std::regex_search(json, m, re)) {
    ADD_FAILURE() << "no \"" << key << "\" in " << json;
    return {};
  }
  std::string s = m[1].str();
  if (s.size() >= 2 && s.front() == '"') s = s.substr(1, s.size() - 2);
  return s;
}

// Rubber cantilever 100 x 10 x 10 mm, 20 x 2 x 2 hexes, clamped at x = 0.
const std::vector<std::string> kCantilever = {
    "modal", "--box", "0.1,0.01,0.01,20,2,2", "--E", "6.1e6", "--nu", "0.49", "--rho", "1000", "--fix", "x<=0.0"};

std::vector<std::string> with(std::vector<std::string> base, const std::vector<std::string>& more) {
  base.insert(base.end(), more.begin(), more.end());
  return base;
}

// Euler-Bernoulli first bending frequency of the cantilever above (Hz).
double euler_bernoulli() {
  const double L = 0.1, h = 0.01, E = 6.1e6, rho = 1000.0;
  return 1.87510407 * 1.87510407 / (2 * std::numbers::pi * L * L) * std::sqrt(E * h * h / 12.0 / rho);
}

}  // namespace

TEST(CmdModal, BoxCantileverJsonHasAscendingFrequenciesAndKinds) {
  const CommandResult r = run_cosim(with(kCantilever, {"--modes", "6", "--json"}));
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  EXPECT_TRUE(r.err.empty()) << describe(r);
  ASSERT_TRUE(r.out.size() > 2 && r.out.front() == '{' && r.out.compare(r.out.size() - 2, 2, "}\n") == 0) << r.out;

  const auto f = json_array(r.out, "frequencies_hz");
  const auto kinds = json_array(r.out, "kinds");
  ASSERT_EQ(f.size(), 6u) << r.out;
  ASSERT_EQ(kinds.size(), 6u) << r.out;
  for (std::size_t k = 1; k < f.size(); ++k) EXPECT_LE(std::stod(f[k - 1]), std::stod(f[k])) << r.out;
  // 3% of Euler-Bernoulli (the library tests check the physics in detail).
  EXPECT_NEAR(std::stod(f[0]) / euler_bernoulli(), 1.0, 0.03) << r.out;
  EXPECT_EQ(kinds[0], "bending");
  EXPECT_EQ(kinds[1], "bending");
  EXPECT_NE(std::find(kinds.begin(), kinds.end(), "torsion"), kinds.end()) << r.out;
  EXPECT_NE(std::find(kinds.begin(), kinds.end(), "elongation"), kinds.end()) << r.out;
  EXPECT_EQ(json_scalar(r.out, "nodes"), std::to_string(21 * 3 * 3));
  EXPECT_EQ(json_scalar(r.out, "elements"), "80");
  EXPECT_EQ(json_scalar(r.out, "fixed_nodes"), "9");
  EXPECT_EQ(json_scalar(r.out, "free_dofs"), std::to_string(3 * 20 * 9));
  EXPECT_EQ(json_scalar(r.out, "element_type"), "hex8");
  EXPECT_EQ(json_scalar(r.out, "material"), "neo-hookean");
  EXPECT_EQ(json_array(r.out, "angular_frequencies").size(), 6u);
}

// Linear elastic gives the same reference tangent as Neo-Hookean (to the printed digits).
TEST(CmdModal, LinearElasticMatchesNeoHookeanAtReference) {
  const CommandResult nh = run_cosim(with(kCantilever, {"--modes", "2", "--json"}));
  const CommandResult le = run_cosim(with(kCantilever, {"--modes", "2", "--json", "--material", "linear-elastic"}));
  ASSERT_EQ(nh.exit_code, 0) << describe(nh);
  ASSERT_EQ(le.exit_code, 0) << describe(le);
  const auto a = json_array(nh.out, "frequencies_hz"), b = json_array(le.out, "frequencies_hz");
  ASSERT_EQ(a.size(), 2u);
  ASSERT_EQ(b.size(), 2u);
  EXPECT_NEAR(std::stod(a[0]) / std::stod(b[0]), 1.0, 1e-8);
}

// "x<=0 && y==0" fixes one line of nodes (the z edge at x = y = 0), which leaves the
// rotation about that line free: the first mode is rigid.
TEST(CmdModal, CombinedPredicateAndRigidMode) {
  const CommandResult r = run_cosim({"modal", "--box", "0.1,0.01,0.01,20,2,2", "--E", "6.1e6", "--nu", "0.49", "--rho",
                                     "1000", "--fix", "x<=0 && y==0", "--modes", "2", "--json"});
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  EXPECT_EQ(json_scalar(r.out, "fixed_nodes"), "3");
  EXPECT_EQ(json_scalar(r.out, "rigid_modes"), "1");
  EXPECT_EQ(json_array(r.out, "kinds").at(0), "rigid");
  // The comma form is the same predicate.
  const CommandResult c = run_cosim({"modal", "--box", "0.1,0.01,0.01,20,2,2", "--E", "6.1e6", "--nu", "0.49", "--rho",
                                     "1000", "--fix", "x<=0,y==0", "--modes", "1", "--json"});
  ASSERT_EQ(c.exit_code, 0) << describe(c);
  EXPECT_EQ(json_scalar(c.out, "fixed_nodes"), "3");
}

TEST(CmdModal, HumanOutputIsATable) {
  const CommandResult r = run_cosim(with(kCantilever, {"--modes", "3"}));
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  EXPECT_NE(r.out.find("mode"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("f (Hz)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("bending"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("189 nodes"), std::string::npos) << r.out;
  EXPECT_TRUE(r.err.empty()) << describe(r);
}

// A tet mesh from an .inp file, both tet formulations, and the generated finger.
TEST(CmdModal, TetMeshFileAndFinger) {
  TempDir dir("cosim-modal");
  cosim::fe::BoxMeshSpec spec;
  spec.lx = 0.1;
  spec.ly = 0.01;
  spec.lz = 0.01;
  spec.nx = 20;
  spec.ny = 2;
  spec.nz = 2;
  const std::string file = (dir.path() / "tets.inp").string();
  cosim::fe::write_inp(cosim::fe::split_hex_to_tets(cosim::fe::make_box_mesh(spec)), file);
  for (const char* formulation : {"nodal-pressure", "constant-strain"}) {
    const CommandResult r =
        run_cosim({"modal", "--mesh", file, "--E", "6.1e6", "--nu", "0.49", "--rho", "1000", "--fix", "x<=0.0",
                   "--modes", "2", "--element-formulation", formulation, "--json"});
    ASSERT_EQ(r.exit_code, 0) << formulation << describe(r);
    EXPECT_EQ(json_scalar(r.out, "element_type"), "tet4");
    EXPECT_EQ(json_scalar(r.out, "tet_formulation"), formulation);
    EXPECT_EQ(json_scalar(r.out, "elements"), std::to_string(6 * 80));
    EXPECT_EQ(json_array(r.out, "kinds").at(0), "bending") << r.out;
  }
  const CommandResult f = run_cosim({"modal", "--finger", "0.114,0.0076,0.012,3,12", "--E", "6.1e6", "--nu", "0.49",
                                     "--rho", "1000", "--fix", "x==0", "--modes", "2", "--json"});
  ASSERT_EQ(f.exit_code, 0) << describe(f);
  EXPECT_EQ(json_scalar(f.out, "fixed_nodes"), "16");
  EXPECT_EQ(json_array(f.out, "kinds").at(0), "bending") << f.out;
}

TEST(CmdModal, ErrorsAreOneLineNamingTheFlagOrFile) {
  expect_one_line_error(run_cosim({"modal", "--box", "0.1,0.01,0.01,20,2,2", "--E", "6.1e6", "--nu", "0.49", "--rho",
                                   "1000", "--fix", "x<<0"}),
                        "--fix");
  expect_one_line_error(run_cosim({"modal", "--box", "0.1,0.01,0.01,20,2,2", "--E", "6.1e6", "--nu", "0.49", "--rho",
                                   "1000", "--fix", "w<=0"}),
                        "--fix");
  expect_one_line_error(run_cosim({"modal", "--box", "0.1,0.01,0.01,20,2,2", "--E", "6.1e6", "--nu", "0.49", "--rho",
                                   "1000", "--fix", "x<=abc"}),
                        "--fix");
  // A valid predicate that selects nothing.
  expect_one_line_error(run_cosim({"modal", "--box", "0.1,0.01,0.01,20,2,2", "--E", "6.1e6", "--nu", "0.49", "--rho",
                                   "1000", "--fix", "x<=-0.01"}),
                        "--fix");
  expect_one_line_error(run_cosim({"modal", "--mesh", "/nonexistent/finger.msh", "--E", "6.1e6", "--nu", "0.49",
                                   "--rho", "1000", "--fix", "x<=0"}),
                        "/nonexistent/finger.msh");
  expect_one_line_error(run_cosim({"modal", "--box", "0.1,0.01,0.01,20,2,2", "--E", "6.1e6", "--nu", "0.5", "--rho",
                                   "1000", "--fix", "x<=0"}),
                        "--nu");
  expect_one_line_error(run_cosim({"modal", "--box", "0.1,0.01,0.01,20,2,2", "--E", "-1", "--nu", "0.3", "--rho",
                                   "1000", "--fix", "x<=0"}),
                        "--E");
  expect_one_line_error(run_cosim(with(kCantilever, {"--modes", "0"})), "--modes");
  expect_one_line_error(run_cosim(with(kCantilever, {"--modes", "100000"})), "--modes");
  expect_one_line_error(
      run_cosim({"modal", "--box", "0.1,0.01,20,2,2", "--E", "6.1e6", "--nu", "0.3", "--rho", "1000", "--fix", "x<=0"}),
      "--box");
  expect_one_line_error(run_cosim({"modal", "--E", "6.1e6", "--nu", "0.3", "--rho", "1000", "--fix", "x<=0"}),
                        "--mesh");
  expect_one_line_error(run_cosim(with(kCantilever, {"--element-formulation", "quadratic"})), "--element-formulation");
}

// ---------------------------------------------------------------- --scene

namespace {

std::string write_text(const TempDir& dir, const std::string& name, const std::string& text) {
  const std::string path = (dir.path() / name).string();
  std::ofstream(path) << text;
  return path;
}

// A clamped 4.5-in SM-A-type finger with a tip mass, as a scene and as flags: the same
// mesh (the generator's), material and root.
const char* kFingerScene = R"(simulation: {end_time_s: 0.01, gravity: [0, 0, 0]}
fe_bodies:
  - name: finger
    mesh:
      finger: {model: SM-A, length_m: 0.1143}
    material: {model: neo-hookean, E: 6.1e6, nu: 0.49, rho: 1000}
    constraints:
      fixed: [root]
  - name: block
    mesh:
      box: {lengths_m: [0.01, 0.01, 0.01], divisions: [2, 2, 2], origin_m: [0.5, 0, 0]}
)";

}  // namespace

// The scene's body gives exactly the modes of the same body given by flags (same
// generator, material and clamped root x = 0), to the printed digits.
TEST(CmdModal, SceneBodyEqualsTheSameBodyFromFlags) {
  TempDir dir("cosim-modal-scene");
  const std::string scene = write_text(dir, "finger.yaml", kFingerScene);
  const CommandResult s = run_cosim({"modal", "--scene", scene, "--body", "finger", "--modes", "6", "--json"});
  const CommandResult m = run_cosim({"modal", "--finger", "0.1143,0.0076,0.012,5,29", "--E", "6.1e6", "--nu", "0.49",
                                     "--rho", "1000", "--fix", "x<=0", "--modes", "6", "--json"});
  ASSERT_EQ(s.exit_code, 0) << describe(s);
  ASSERT_EQ(m.exit_code, 0) << describe(m);
  const auto fs = json_array(s.out, "frequencies_hz"), fm = json_array(m.out, "frequencies_hz");
  ASSERT_EQ(fs.size(), 6u);
  ASSERT_EQ(fm.size(), 6u);
  for (std::size_t k = 0; k < 6; ++k) EXPECT_NEAR(std::stod(fs[k]) / std::stod(fm[k]), 1.0, 1e-9) << k;
  EXPECT_EQ(json_array(s.out, "kinds"), json_array(m.out, "kinds"));
  EXPECT_EQ(json_scalar(s.out, "nodes"), "1080");
  EXPECT_EQ(json_scalar(s.out, "elements"), "725");
  EXPECT_EQ(json_scalar(s.out, "fixed_nodes"), json_scalar(m.out, "fixed_nodes"));
  EXPECT_EQ(json_scalar(s.out, "body"), "finger");
}

// --set reaches the body (here its model: SM-C is the tet split of SM-A, 6 per hex),
// and a point mass of the scene lowers the first frequency.
TEST(CmdModal, SceneOverridesAndPointMassesReachTheBody) {
  TempDir dir("cosim-modal-scene");
  const std::string scene = write_text(dir, "finger.yaml", kFingerScene);
  const CommandResult c = run_cosim({"modal", "--scene", scene, "--body", "finger", "--modes", "1", "--json", "--set",
                                     "fe_bodies.0.mesh.finger.model=SM-C"});
  ASSERT_EQ(c.exit_code, 0) << describe(c);
  EXPECT_EQ(json_scalar(c.out, "elements"), "4350");
  EXPECT_EQ(json_scalar(c.out, "tet_formulation"), "nodal-pressure");
  const CommandResult plain = run_cosim({"modal", "--scene", scene, "--body", "finger", "--modes", "1", "--json"});
  const CommandResult heavy =
      run_cosim({"modal", "--scene", scene, "--body", "finger", "--modes", "1", "--json", "--set",
                 "fe_bodies.0.point_masses=[{node_set: tip_center, mass_kg: 6.22e-4}]"});
  ASSERT_EQ(plain.exit_code, 0) << describe(plain);
  ASSERT_EQ(heavy.exit_code, 0) << describe(heavy);
  const double f0 = std::stod(json_array(plain.out, "frequencies_hz").at(0));
  const double f1 = std::stod(json_array(heavy.out, "frequencies_hz").at(0));
  EXPECT_LT(f1, f0);
  // Rayleigh's quotient with the first cantilever mode unchanged: its modal mass for a
  // unit tip deflection is m / 4 (integral of phi^2 over the length with phi(L) = 1),
  // so f1 / f0 ~ sqrt((m / 4) / (m / 4 + m_tip)); the shape change with the tip mass is
  // second order (Blevins, Formulas for Natural Frequency and Mode Shape, table 8-8).
  const double mass = std::stod(json_scalar(plain.out, "mass"));
  EXPECT_NEAR(f1 / f0, std::sqrt(0.25 * mass / (0.25 * mass + 6.22e-4)), 0.01);
}

TEST(CmdModal, SceneErrorsAreOneLine) {
  TempDir dir("cosim-modal-scene");
  const std::string scene = write_text(dir, "finger.yaml", kFingerScene);
  expect_one_line_error(run_cosim({"modal", "--scene", scene, "--body", "fnger"}), "did you mean 'finger'");
  expect_one_line_error(run_cosim({"modal", "--scene", scene}), "--body");  // two FE bodies, none named
  expect_one_line_error(run_cosim({"modal", "--scene", scene, "--body", "finger", "--E", "5e6"}), "--E");
  expect_one_line_error(run_cosim({"modal", "--scene", scene, "--body", "finger", "--fix", "x<=0"}), "--fix");
  expect_one_line_error(
      run_cosim({"modal", "--scene", scene, "--body", "finger", "--set", "fe_bodies.0.mesh.finger.model=SM-X"}),
      "SM-X");
  expect_one_line_error(run_cosim(with(kCantilever, {"--body", "finger"})), "--body");
  expect_one_line_error(run_cosim({"modal", "--scene", (dir.path() / "missing.yaml").string()}), "missing.yaml");
  expect_one_line_error(run_cosim({"modal", "--scene", scene, "--body", "finger", "--export-inp",
                                   (dir.path() / "d.inp").string(), "--inp-mass", "heavy"}),
                        "--inp-mass");
}
