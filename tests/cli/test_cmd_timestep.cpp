// End-to-end tests of `cosim timestep` (src/cmd_timestep.cpp): the built binary is run
// as a user would, and its JSON, CSV files, PNG plots and error messages are checked
// against the paper's Table 2 (shells, L1 = 10 mm, E = 69 GPa, rho = 2700, nu = 0.33)
// and the closed forms of Table 1 (dt_c = Le / c).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/run_command.hpp"

namespace fs = std::filesystem;
using cosim::test::CommandResult;
using cosim::test::describe;
using cosim::test::run_command;
using cosim::test::run_cosim;
using cosim::test::run_shell;
using cosim::test::TempDir;

namespace {

// The number under "key" in a flat JSON object (our output: "key": 1.234e-06).
double json_number(const std::string& json, const std::string& key) {
  const std::regex re("\"" + key + "\"\\s*:\\s*(-?[0-9][0-9.eE+-]*)");
  std::smatch m;
  if (!std::regex_search(json, m, re)) {
    ADD_FAILURE() << "no number \"" << key << "\" in " << json;
    return NAN;
  }
  return std::stod(m[1].str());
}

// stdout of --json: one object and nothing else.
bool is_json_object(const std::string& s) {
  return s.size() >= 3 && s.front() == '{' && s.compare(s.size() - 2, 2, "}\n") == 0 &&
         s.find("\n{") == std::string::npos;
}

// Runs `cosim timestep --element ... --json` and checks that stdout is one JSON object.
CommandResult element_json(const std::string& element, const std::string& lengths, const std::string& E,
                           const std::string& rho, const std::string& nu) {
  auto r =
      run_cosim({"timestep", "--element", element, "--lengths", lengths, "--E", E, "--rho", rho, "--nu", nu, "--json"});
  EXPECT_EQ(r.exit_code, 0) << describe(r);
  EXPECT_TRUE(r.err.empty()) << describe(r);
  EXPECT_TRUE(is_json_object(r.out)) << describe(r);
  EXPECT_NE(r.out.find("\"element\": \"" + element + "\""), std::string::npos) << r.out;
  return r;
}

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::size_t col(const std::string& name) const {
    for (std::size_t k = 0; k < header.size(); ++k)
      if (header[k] == name) return k;
    ADD_FAILURE() << "no column " << name;
    return 0;
  }
  std::vector<double> numbers(const std::string& name) const {
    const std::size_t k = col(name);
    std::vector<double> out;
    for (const auto& r : rows) out.push_back(std::stod(r.at(k)));
    return out;
  }
};

Csv read_csv(const fs::path& path) {
  std::ifstream f(path);
  EXPECT_TRUE(f) << "cannot open " << path;
  Csv csv;
  std::string line;
  bool first = true;
  while (std::getline(f, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    if (first)
      csv.header = cells;
    else
      csv.rows.push_back(cells);
    first = false;
  }
  return csv;
}

bool has_temp_files(const fs::path& dir) {
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().find(".tmp") != std::string::npos) return true;
  return false;
}

bool matplotlib_available() { return run_shell("/usr/bin/python3 -c 'import matplotlib' 2>/dev/null").exit_code == 0; }

bool is_png(const fs::path& path) {
  std::ifstream f(path, std::ios::binary);
  char sig[8] = {};
  f.read(sig, 8);
  return f && std::string(sig, 8) == std::string("\x89PNG\r\n\x1a\n", 8) && fs::file_size(path) > 1000;
}

void expect_close_rel(double value, double expected, double rel, const std::string& what) {
  EXPECT_NEAR(value, expected, std::abs(expected) * rel) << what;
}

// dt_c along a sweep must be strictly monotonic (increasing when `up`).
void expect_monotonic(const std::vector<double>& v, bool up, const std::string& what) {
  for (std::size_t i = 1; i < v.size(); ++i)
    EXPECT_TRUE(up ? v[i] > v[i - 1] : v[i] < v[i - 1]) << what << " not monotonic at row " << i;
}

}  // namespace

TEST(TimestepCommand, BinaryExists) { ASSERT_TRUE(fs::exists(COSIM_BINARY)) << COSIM_BINARY; }

// Table 2 from three single-element calls. dt_c to 3 digits; the paper computed the
// step counts from dt_c already rounded (1 ms / 1.32 us = 758), so ours (757.3, 535.5,
// 1071.0) agree within 0.15%.
TEST(TimestepCommand, Table2ShellsMatchPaper) {
  struct Case {
    std::string element, lengths;
    double le_over_l1, dt_us, steps;
  };
  const double L1 = 0.01;
  for (const Case& c : {Case{"shell-tri", "0.01,0.01", 0.71, 1.32, 758}, Case{"shell-quad", "0.01", 1.0, 1.87, 535},
                        Case{"shell-quad", "0.01,0.005", 0.5, 0.93, 1070}}) {
    SCOPED_TRACE(c.element + " " + c.lengths);
    const auto r = element_json(c.element, c.lengths, "69e9", "2700", "0.33");
    EXPECT_NEAR(json_number(r.out, "c"), 5355, 0.5);  // Table 2's c
    EXPECT_NEAR(json_number(r.out, "Le") / L1, c.le_over_l1, 0.005);
    const double dt = json_number(r.out, "dt_c");
    EXPECT_NEAR(dt * 1e6, c.dt_us, 0.005);
    const double steps = json_number(r.out, "steps_per_ms");
    EXPECT_NEAR(steps, 1e-3 / dt, 1e-6 * steps);
    expect_close_rel(steps, c.steps, 1.5e-3, "steps for 1 ms");
  }
}

// A cube's Le = V / largest face = L (Table 1), so dt_c = L / c_d with the dilatational
// speed c_d = sqrt(E (1 - nu) / ((1 + nu)(1 - 2 nu) rho)); rubber as in Table 5.
TEST(TimestepCommand, SolidHexCubeIsLengthOverDilatationalSpeed) {
  const double L = 0.004, E = 6.1e6, rho = 1000, nu = 0.49;
  const double cd = std::sqrt(E * (1 - nu) / ((1 + nu) * (1 - 2 * nu) * rho));
  const auto r = element_json("solid-hex", "0.004", "6.1e6", "1000", "0.49");
  expect_close_rel(json_number(r.out, "c"), cd, 1e-8, "c");
  expect_close_rel(json_number(r.out, "Le"), L, 1e-8, "Le");
  expect_close_rel(json_number(r.out, "dt_c"), L / cd, 1e-8, "dt_c");
  // A box: V / largest face = the shortest edge.
  const auto box = element_json("solid-hex", "0.03,0.01,0.02", "6.1e6", "1000", "0.49");
  expect_close_rel(json_number(box.out, "Le"), 0.01, 1e-8, "box Le");
}

// The corner tet (legs a, b, c along the axes): Le = minimum altitude = 3 V / largest
// face. With equal legs the largest face is the slanted equilateral one and the
// altitude onto it is a / sqrt(3); in general 1 / sqrt(1/a^2 + 1/b^2 + 1/c^2).
TEST(TimestepCommand, SolidTetCornerTetIsMinimumAltitude) {
  const double a = 0.01;
  const auto r = element_json("solid-tet", "0.01", "70e9", "2700", "0.3");
  expect_close_rel(json_number(r.out, "Le"), a / std::sqrt(3.0), 1e-8, "Le");
  const double cd = std::sqrt(70e9 * 0.7 / (1.3 * 0.4 * 2700));
  expect_close_rel(json_number(r.out, "dt_c"), a / std::sqrt(3.0) / cd, 1e-8, "dt_c");
  const auto g = element_json("solid-tet", "0.01,0.02,0.03", "70e9", "2700", "0.3");
  expect_close_rel(json_number(g.out, "Le"), 1.0 / std::sqrt(1e4 + 1.0 / 4e-4 + 1.0 / 9e-4), 1e-8, "Le abc");
}

TEST(TimestepCommand, BeamIsLengthOverBarSpeed) {
  const auto r = element_json("beam", "0.02", "210e9", "7700", "0.28");
  expect_close_rel(json_number(r.out, "dt_c"), 0.02 / std::sqrt(210e9 / 7700), 1e-8, "dt_c");
}

TEST(TimestepCommand, HumanOutputAndHelpGiveUnits) {
  const auto r = run_cosim(
      {"timestep", "--element", "shell-quad", "--lengths", "0.01", "--E", "69e9", "--rho", "2700", "--nu", "0.33"});
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  EXPECT_EQ(r.out.find('{'), std::string::npos) << r.out;
  for (const char* unit : {" m\n", "m/s", " s ", "us"}) EXPECT_NE(r.out.find(unit), std::string::npos) << unit;
  const auto help = run_cosim({"timestep", "--help"});
  ASSERT_EQ(help.exit_code, 0) << describe(help);
  for (const char* word : {"--element", "--lengths", "--study", "Pa", "kg/m^3", "m/s"})
    EXPECT_NE(help.out.find(word), std::string::npos) << word << " not in help:\n" << help.out;
}

TEST(TimestepCommand, Table2StudyWritesCsvWithPaperValues) {
  TempDir tmp;
  const fs::path dir = tmp.path() / "new" / "table2";  // created if missing
  const auto r = run_cosim({"timestep", "--study", "table2", "--out", dir.string(), "--json"});
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  EXPECT_TRUE(is_json_object(r.out)) << r.out;
  EXPECT_NE(r.out.find("table2.csv"), std::string::npos) << r.out;
  const Csv csv = read_csv(dir / "table2.csv");
  ASSERT_EQ(csv.rows.size(), 3u);
  for (const char* col :
       {"element", "L2/L1", "Le/L1", "dt_c_us", "steps_1ms", "paper_Le/L1", "paper_dt_c_us", "paper_steps_1ms"})
    csv.col(col);
  const auto le = csv.numbers("Le/L1"), dt = csv.numbers("dt_c_us"), steps = csv.numbers("steps_1ms");
  const auto paper_le = csv.numbers("paper_Le/L1"), paper_dt = csv.numbers("paper_dt_c_us"),
             paper_steps = csv.numbers("paper_steps_1ms");
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(le[i], paper_le[i], 0.005) << "row " << i;
    EXPECT_NEAR(dt[i], paper_dt[i], 0.005) << "row " << i;
    expect_close_rel(steps[i], paper_steps[i], 1.5e-3, "steps row " + std::to_string(i));
  }
  EXPECT_EQ(csv.rows[0][csv.col("element")], "shell-tri");
  EXPECT_EQ(csv.rows[2][csv.col("L2/L1")], "0.5");
  EXPECT_FALSE(has_temp_files(dir));
}

// Table 3 sweeps (quad 1, L1 = 10 mm): dt_c = Le sqrt(rho (1 - nu^2) / E), so dt_c
// falls with E and nu, grows with rho and Le, and dt_c sqrt(E), dt_c / sqrt(rho),
// dt_c / Le stay constant along their sweeps.
TEST(TimestepCommand, Table3StudyWritesSweepsAndPlots) {
  TempDir tmp;
  const fs::path dir = tmp.path() / "t3";
  const auto r = run_cosim({"timestep", "--study", "table3", "--out", dir.string(), "--json"});
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  EXPECT_TRUE(is_json_object(r.out)) << describe(r);

  const std::map<std::string, std::size_t> counts = {{"E", 50}, {"rho", 50}, {"Le", 49}, {"nu", 51}};
  for (const auto& [name, n] : counts) {
    SCOPED_TRACE(name);
    const Csv csv = read_csv(dir / ("table3_" + name + ".csv"));
    ASSERT_EQ(csv.rows.size(), n);
    const auto E = csv.numbers("E_Pa"), rho = csv.numbers("rho_kg_m3"), ratio = csv.numbers("Le_over_L1"),
               nu = csv.numbers("nu"), dt = csv.numbers("dt_c_us"), Le = csv.numbers("Le_m");
    if (name == "E") {
      EXPECT_DOUBLE_EQ(E.front(), 10e9);
      EXPECT_DOUBLE_EQ(E.back(), 500e9);
      expect_monotonic(dt, false, "dt(E)");
      for (std::size_t i = 0; i < n; ++i)
        expect_close_rel(dt[i] * std::sqrt(E[i]), dt[0] * std::sqrt(E[0]), 1e-8, "dt sqrt(E)");
    } else if (name == "rho") {
      EXPECT_DOUBLE_EQ(rho.front(), 100);
      EXPECT_DOUBLE_EQ(rho.back(), 5000);
      expect_monotonic(dt, true, "dt(rho)");
      for (std::size_t i = 0; i < n; ++i)
        expect_close_rel(dt[i] / std::sqrt(rho[i]), dt[0] / std::sqrt(rho[0]), 1e-8, "dt / sqrt(rho)");
    } else if (name == "Le") {
      EXPECT_DOUBLE_EQ(ratio.front(), 0.1);
      EXPECT_DOUBLE_EQ(ratio.back(), 2.5);
      expect_monotonic(dt, true, "dt(Le)");
      for (std::size_t i = 0; i < n; ++i) {
        expect_close_rel(Le[i], ratio[i] * 0.01, 1e-8, "Le = (Le/L1) L1");
        expect_close_rel(dt[i] / Le[i], dt[0] / Le[0], 1e-8, "dt / Le");
      }
    } else {
      EXPECT_DOUBLE_EQ(nu.front(), 0.0);
      EXPECT_DOUBLE_EQ(nu.back(), 0.5);  // finite for shells
      expect_monotonic(dt, false, "dt(nu)");
      for (std::size_t i = 0; i < n; ++i)
        expect_close_rel(dt[i] / std::sqrt(1 - nu[i] * nu[i]), dt[0], 1e-8, "dt / sqrt(1 - nu^2)");
    }
    // The nominal point (E 70 GPa, rho 2700, Le/L1 1, nu 0.3): 1.87 us like quad 1.
    int nominal = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (std::abs(E[i] - 70e9) < 1 && std::abs(rho[i] - 2700) < 1e-6 && std::abs(ratio[i] - 1) < 1e-9 &&
          std::abs(nu[i] - 0.3) < 1e-9) {
        EXPECT_NEAR(dt[i], 0.01 * std::sqrt(2700 * (1 - 0.09) / 70e9) * 1e6, 1e-8);
        ++nominal;
      }
    }
    EXPECT_EQ(nominal, 1) << "the sweep should pass through the nominal point once";
  }
  EXPECT_FALSE(has_temp_files(dir));
  const fs::path png = dir / "fig2_timestep_study.png";
  if (matplotlib_available()) {
    EXPECT_TRUE(is_png(png)) << png << "\n" << describe(r);
    EXPECT_NE(r.out.find("fig2_timestep_study.png"), std::string::npos) << r.out;
  } else {
    EXPECT_NE(r.err.find("plots skipped"), std::string::npos) << describe(r);
  }
}

// Without matplotlib (hidden here by a stub package that fails to import) the CSVs are
// still written and the command warns and succeeds.
TEST(TimestepCommand, Table3SkipsPlotsWithoutMatplotlib) {
  TempDir tmp;
  fs::create_directories(tmp.path() / "stub" / "matplotlib");
  std::ofstream(tmp.path() / "stub" / "matplotlib" / "__init__.py") << "raise ImportError('hidden by the test')\n";
  const fs::path dir = tmp.path() / "out";
  const auto r = run_shell("PYTHONPATH='" + (tmp.path() / "stub").string() +
                           "' '" COSIM_BINARY "' timestep --study table3 --json --out '" + dir.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  EXPECT_NE(r.err.find("cosim: warning: plots skipped"), std::string::npos) << describe(r);
  EXPECT_NE(r.out.find("\"plots_skipped\": \""), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("hidden by the test"), std::string::npos) << "script output leaked into stdout: " << r.out;
  for (const char* name : {"E", "rho", "Le", "nu"})
    EXPECT_TRUE(fs::exists(dir / ("table3_" + std::string(name) + ".csv"))) << name;
  EXPECT_FALSE(fs::exists(dir / "fig2_timestep_study.png"));
  EXPECT_FALSE(has_temp_files(dir));
}

// Bad input: non-zero exit, nothing on stdout, one line on stderr naming the flag.
TEST(TimestepCommand, BadInputFailsWithOneLineNamingTheFlag) {
  TempDir tmp;
  const std::string file = (tmp.path() / "a-file").string();
  std::ofstream(file) << "x\n";
  struct Case {
    std::vector<std::string> args;
    std::string flag;
  };
  const std::vector<std::string> mat = {"--E", "70e9", "--rho", "2700", "--nu", "0.3"};
  auto with = [&](std::vector<std::string> a, bool material = true) {
    a.insert(a.begin(), "timestep");
    if (material) a.insert(a.end(), mat.begin(), mat.end());
    return a;
  };
  const std::vector<Case> cases = {
      {{"timestep", "--element", "solid-hex", "--lengths", "0.01", "--E", "70e9", "--rho", "2700", "--nu", "0.5"},
       "--nu"},
      {{"timestep", "--element", "solid-tet", "--lengths", "0.01", "--E", "70e9", "--rho", "2700", "--nu", "0.5"},
       "--nu"},
      {{"timestep", "--element", "shell-quad", "--lengths", "0.01", "--E", "70e9", "--rho", "2700", "--nu", "-1"},
       "--nu"},
      {{"timestep", "--element", "shell-quad", "--lengths", "0.01", "--E", "-1", "--rho", "2700", "--nu", "0.3"},
       "--E"},
      {{"timestep", "--element", "shell-quad", "--lengths", "0.01", "--E", "70e9", "--rho", "0", "--nu", "0.3"},
       "--rho"},
      {with({"--element", "shell-quad"}), "--lengths"},
      {with({"--element", "brick", "--lengths", "0.01"}), "--element"},
      {with({"--element", "beam", "--lengths", "0.01,0.02"}), "--lengths"},
      {with({"--element", "solid-hex", "--lengths", "0.01,0.01,0.01,0.01"}), "--lengths"},
      {with({"--element", "solid-hex", "--lengths", "0.01,-0.01"}), "--lengths"},
      {with({"--element", "shell-tri", "--lengths", "0.01,abc"}), "--lengths"},
      {with({"--element", "shell-quad", "--lengths", "0.01", "--study", "table2"}), "--element"},
      {with({"--study", "table2", "--out", tmp.path().string()}), "--E"},
      {with({"--study", "table9", "--out", tmp.path().string()}, false), "--study"},
      {with({"--study", "table2"}, false), "--out"},
      {with({"--study", "table2", "--out", file}, false), "--out"},
      {with({"--study", "table2", "--out", file + "/sub"}, false), "--out"},
      {with({}, false), "--element"},
      // In range, but the results are not (Le = A / Lmax underflows; E / rho overflows).
      {with({"--element", "shell-quad", "--lengths", "1e-320"}), "--lengths"},
      {with({"--element", "solid-hex", "--lengths", "1e-200"}), "--lengths"},
      {{"timestep", "--element", "beam", "--lengths", "0.01", "--E", "1e308", "--rho", "1e-300", "--nu", "0.3"}, "--E"},
  };
  for (const Case& c : cases) {
    std::string line;
    for (const auto& a : c.args) line += a + " ";
    SCOPED_TRACE(line);
    const auto r = run_cosim(c.args);
    EXPECT_NE(r.exit_code, 0) << describe(r);
    EXPECT_TRUE(r.out.empty()) << describe(r);
    ASSERT_FALSE(r.err.empty()) << describe(r);
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "not one line: " << r.err;
    EXPECT_EQ(r.err.rfind("cosim: error: ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(c.flag), std::string::npos) << r.err;
  }
  // A result outside double precision is refused, not printed as "Le -nan m".
  const auto tiny = run_cosim(with({"--element", "shell-quad", "--lengths", "1e-320"}));
  EXPECT_NE(tiny.err.find("the inputs give Le = nan m, outside double precision"), std::string::npos) << tiny.err;
  // The exclusive pair is named in full.
  const auto both = run_cosim(with({"--element", "beam", "--lengths", "0.01", "--study", "table2"}));
  EXPECT_NE(both.err.find("--study"), std::string::npos) << both.err;
  EXPECT_NE(both.err.find("--element"), std::string::npos) << both.err;
  EXPECT_NE(both.err.find("mutually exclusive"), std::string::npos) << both.err;
  // Nothing was written next to the file given as --out.
  EXPECT_FALSE(fs::exists(tmp.path() / "table2.csv"));
}
