// CalculiX cross-check (src/io/calculix.hpp): the deck holds our lumped mass, our
// constraints and fields ccx can read; the .dat eigenvalue table parses; and (long,
// needs ccx on PATH) ccx agrees with `cosim modal`:
//  - same formulation: constant-strain tets (C3D4) with our lumped mass as MASS
//    elements: the same discrete eigenproblem, so the frequencies agree to ccx's
//    printed digits and ARPACK's tolerance (1e-5 asked);
//  - different formulations, both near convergence: our one-point FB hexes against
//    ccx's incompatible-mode C3D8I on the 8-in SM-A finger at nu = 0.49: the bending
//    modes within 1%; the first torsion mode within 10% (8.5% on this 5 x 5 section,
//    2.3% on SM-B's 9 x 9, our hexes from above and C3D8I from below).
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "fe/error.hpp"
#include "fe/mesh_generators.hpp"
#include "fe/mesh_io.hpp"
#include "fe/model.hpp"
#include "src/io/calculix.hpp"
#include "tests/support/run_command.hpp"

using cosim::app::CalculixDeckOptions;
using cosim::app::CalculixMass;
using cosim::test::describe;
using cosim::test::run_cosim;
using cosim::test::run_shell;
using cosim::test::TempDir;

namespace {

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A clamped 4 x 1 x 1 hex bar, 10 mm, with a point mass at one tip node.
cosim::fe::Model make_bar(bool point_mass) {
  cosim::fe::BoxMeshSpec spec;
  spec.lx = 0.04;
  spec.ly = spec.lz = 0.01;
  spec.nx = 4;
  cosim::fe::Mesh mesh = cosim::fe::make_box_mesh(spec);
  const std::vector<cosim::fe::Index> root = mesh.node_sets.at("xmin");
  const cosim::fe::Index tip = mesh.node_sets.at("xmax").front();
  cosim::fe::BlockSettings block;
  block.material.youngs_modulus = 6.1e6;
  block.material.poisson_ratio = 0.3;
  block.material.density = 1000.0;
  cosim::fe::ModelOptions options;
  options.global_step_estimate = false;
  cosim::fe::Model model(std::move(mesh), {block}, options);
  model.fix_nodes(root);
  if (point_mass) model.add_point_mass(tip, 1e-3);
  model.initialize();
  return model;
}

}  // namespace

// The deck: MASS elements carry exactly our nodal masses (point mass included), one
// *BOUNDARY line per fixed DOF, every real within ccx's 20-character fields.
TEST(Calculix, LumpedDeckCarriesOurMassAndConstraints) {
  TempDir dir("cosim-ccx");
  const cosim::fe::Model model = make_bar(true);
  CalculixDeckOptions o;
  o.modes = 4;
  const std::string deck = (dir.path() / "bar.inp").string();
  const std::string mesh_file = cosim::app::write_calculix_frequency_deck(model, deck, o);
  EXPECT_EQ(mesh_file, (dir.path() / "bar_mesh.inp").string());
  EXPECT_EQ(cosim::fe::read_mesh(mesh_file).num_elements(), 4);

  // Parse the MASS element sets and *MASS values back.
  std::istringstream in(read_text(deck));
  std::map<std::string, int> elements_in_set;
  std::map<std::string, double> mass_of_set;
  std::string line, set, mode;
  int boundary_lines = 0;
  bool include = false, frequency = false;
  while (std::getline(in, line)) {
    if (line.rfind("*INCLUDE, INPUT=bar_mesh.inp", 0) == 0) include = true;
    if (line.rfind("*FREQUENCY", 0) == 0) frequency = true;
    if (line[0] == '*') {
      mode = line;
      if (auto p = line.find("ELSET="); p != std::string::npos) set = line.substr(p + 6);
      continue;
    }
    for (std::size_t a = 0, b; a < line.size(); a = b + 1) {
      b = line.find(',', a);
      if (b == std::string::npos) b = line.size();
      EXPECT_LE(b - a, 21u) << "field longer than ccx's 20 characters: " << line;
    }
    if (mode.rfind("*ELEMENT, TYPE=MASS", 0) == 0) ++elements_in_set[set];
    if (mode.rfind("*MASS,", 0) == 0) mass_of_set[set] = std::stod(line);
    if (mode == "*BOUNDARY") ++boundary_lines;
  }
  EXPECT_TRUE(include);
  EXPECT_TRUE(frequency);
  double deck_mass = 0.0;
  int mass_elements = 0;
  for (const auto& [name, n] : elements_in_set) {
    deck_mass += n * mass_of_set.at(name);
    mass_elements += n;
  }
  EXPECT_EQ(mass_elements, model.num_nodes());
  EXPECT_NEAR(deck_mass / model.total_mass(), 1.0, 1e-12);
  EXPECT_EQ(boundary_lines, 3 * 4);  // the four root nodes, x, y and z each

  // Consistent mass cannot hold the point mass: refused, naming the reason.
  o.mass = CalculixMass::Consistent;
  try {
    cosim::app::write_calculix_frequency_deck(model, deck, o);
    ADD_FAILURE() << "expected InvalidParameter";
  } catch (const cosim::fe::InvalidParameter& e) {
    EXPECT_NE(std::string(e.what()).find("point masses"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(cosim::app::write_calculix_frequency_deck(make_bar(false), deck, o));
  EXPECT_NE(read_text(deck).find("1.0000000000000e+03"), std::string::npos);  // the real density
}

TEST(Calculix, EigenvalueTableParses) {
  const std::string dat =
      "\n     E I G E N V A L U E   O U T P U T\n\n"
      " MODE NO    EIGENVALUE                       FREQUENCY   \n"
      "                                     REAL PART            IMAGINARY PART\n"
      "                           (RAD/TIME)      (CYCLES/TIME     (RAD/TIME)\n\n"
      "      1   0.9189883E+04   0.9586388E+02   0.1525723E+02   0.0000000E+00\n"
      "      2   0.1109424E+05   0.1053292E+03   0.1676363E+02   0.0000000E+00\n"
      "\n     P A R T I C I P A T I O N   F A C T O R S\n\n"
      "      1   0.1000000E+01   0.0000000E+00   0.0000000E+00   0.0000000E+00\n";
  std::istringstream in(dat);
  const std::vector<double> f = cosim::app::parse_calculix_frequencies(in, "x.dat");
  ASSERT_EQ(f.size(), 2u);
  EXPECT_DOUBLE_EQ(f[0], 15.25723);
  EXPECT_DOUBLE_EQ(f[1], 16.76363);
  std::istringstream none("no table here\n");
  EXPECT_THROW(cosim::app::parse_calculix_frequencies(none, "x.dat"), cosim::fe::Error);
}

// ---------------------------------------------------------------- long: ccx itself

namespace {

struct Comparison {
  std::vector<double> ours, ccx;
  std::vector<std::string> kinds;
};

// `cosim modal ARGS --json --export-inp DIR/check.inp`, then ccx in DIR.
Comparison compare_with_ccx(const TempDir& dir, std::vector<std::string> args) {
  Comparison c;
  if (std::system("command -v ccx > /dev/null 2>&1") != 0) {
    ADD_FAILURE() << "ccx not on PATH: apt-get install -y calculix-ccx (tools/verify.sh installs it)";
    return c;
  }
  const std::string deck = (dir.path() / "check.inp").string();
  args.insert(args.begin(), "modal");
  for (const char* a : {"--json", "--export-inp"}) args.emplace_back(a);
  args.push_back(deck);
  const auto r = run_cosim(args);
  if (r.exit_code != 0) {
    ADD_FAILURE() << describe(r);
    return c;
  }
  const YAML::Node j = YAML::Load(r.out);  // JSON is YAML
  for (const auto& f : j["frequencies_hz"]) c.ours.push_back(f.as<double>());
  for (const auto& k : j["kinds"]) c.kinds.push_back(k.as<std::string>());
  const auto ccx = run_shell("cd '" + dir.path().string() + "' && ccx -i check > ccx.log 2>&1");
  if (ccx.exit_code != 0) {
    ADD_FAILURE() << "ccx failed:\n" << read_text((dir.path() / "ccx.log").string());
    return c;
  }
  c.ccx = cosim::app::read_calculix_frequencies((dir.path() / "check.dat").string());
  return c;
}

}  // namespace

TEST(Calculix, ConstantStrainTetsMatchC3D4WithOurLumpedMassLong) {
  TempDir dir("cosim-ccx");
  const std::string scene = (dir.path() / "bar.yaml").string();
  std::ofstream(scene) << "simulation: {end_time_s: 0.01, gravity: [0, 0, 0]}\n"
                          "fe_bodies:\n"
                          "  - name: bar\n"
                          "    mesh: {box: {lengths_m: [0.1, 0.01, 0.01], divisions: [20, 3, 3]}}\n"
                          "    element: tet4\n"
                          "    tet_formulation: constant-strain\n"
                          "    material: {model: linear-elastic, E: 6.1e6, nu: 0.3, rho: 1000}\n"
                          "    constraints: {fixed: [\"x<=0\"]}\n";
  const Comparison c = compare_with_ccx(dir, {"--scene", scene, "--modes", "5"});
  ASSERT_EQ(c.ours.size(), 5u);
  ASSERT_GE(c.ccx.size(), 5u);
  for (std::size_t k = 0; k < 5; ++k)
    EXPECT_NEAR(c.ours[k] / c.ccx[k], 1.0, 1e-5) << "mode " << k + 1 << ": " << c.ours[k] << " vs " << c.ccx[k];
}

TEST(Calculix, OnePointHexFingerNearC3D8ILong) {
  TempDir dir("cosim-ccx");
  const std::string scene = std::string(COSIM_SOURCE_DIR) + "/scenes/finger_modal_8in.yaml";
  const Comparison c = compare_with_ccx(dir, {"--scene", scene, "--modes", "5", "--inp-hex-type", "C3D8I"});
  ASSERT_EQ(c.ours.size(), 5u);
  ASSERT_GE(c.ccx.size(), 5u);
  for (std::size_t k = 0; k < 5; ++k) {
    const double tolerance = c.kinds[k] == "bending" ? 0.01 : 0.10;
    EXPECT_NEAR(c.ours[k] / c.ccx[k], 1.0, tolerance)
        << "mode " << k + 1 << " (" << c.kinds[k] << "): " << c.ours[k] << " vs " << c.ccx[k];
  }
  EXPECT_EQ(c.kinds[4], "torsion");
}
