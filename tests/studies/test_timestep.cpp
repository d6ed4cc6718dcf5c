// The time-step study called directly (src/studies/timestep.hpp): one element against
// the closed forms of the paper's Table 1, the Table 2 rows and file against the
// paper, and inputs named by their options field (never a command-line flag).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "src/studies/study_input.hpp"
#include "src/studies/timestep.hpp"
#include "tests/support/run_command.hpp"

namespace cosim::app {
namespace {

using fe::StableStepElement;

ElementStepOptions rubber_cube() {
  ElementStepOptions o;
  o.element = StableStepElement::SolidHex;
  o.lengths = {0.004};
  o.E = 6.1e6;
  o.rho = 1000.0;
  o.nu = 0.49;
  return o;
}

// The input an InvalidStudyInput names, "" when `f` does not throw one.
template <class F>
std::string rejected_input(F&& f) {
  try {
    f();
  } catch (const InvalidStudyInput& e) {
    EXPECT_EQ(std::string(e.what()).rfind(e.input() + ": ", 0), 0u) << e.what();
    EXPECT_EQ(std::string(e.what()).find("--"), std::string::npos) << "names a flag: " << e.what();
    return e.input();
  }
  return "";
}

// A cube's Le = V / largest face = L (Table 1), so dt_c = L / c_d with the dilatational
// speed c_d = sqrt(E (1 - nu) / ((1 + nu)(1 - 2 nu) rho)); b and c default to a.
TEST(TimestepStudy, CubeStepIsLengthOverDilatationalSpeed) {
  const ElementStepOptions o = rubber_cube();
  const double cd = std::sqrt(o.E * (1 - o.nu) / ((1 + o.nu) * (1 - 2 * o.nu) * o.rho));
  const ElementStepResult r = compute_element_step(o);
  EXPECT_NEAR(r.step.characteristic_length, 0.004, 1e-15);
  EXPECT_NEAR(r.step.wave_speed, cd, 1e-9 * cd);
  EXPECT_NEAR(r.step.critical_step, 0.004 / cd, 1e-9 * 0.004 / cd);
  EXPECT_DOUBLE_EQ(r.steps_per_ms, 1e-3 / r.step.critical_step);
  EXPECT_EQ(r.lengths.size(), 1u);
}

TEST(TimestepStudy, RejectedInputsNameTheirOptionsField) {
  auto with = [](auto change) {
    ElementStepOptions o = rubber_cube();
    change(o);
    return [o] { compute_element_step(o); };
  };
  EXPECT_EQ(rejected_input(with([](ElementStepOptions& o) { o.lengths = {}; })), "lengths");
  EXPECT_EQ(rejected_input(with([](ElementStepOptions& o) { o.lengths = {0.01, -0.01}; })), "lengths");
  EXPECT_EQ(rejected_input(with([](ElementStepOptions& o) { o.lengths = {0.01, 0.01, 0.01, 0.01}; })), "lengths");
  EXPECT_EQ(rejected_input(with([](ElementStepOptions& o) { o.E = 0.0; })), "E");
  EXPECT_EQ(rejected_input(with([](ElementStepOptions& o) { o.rho = NAN; })), "rho");
  EXPECT_EQ(rejected_input(with([](ElementStepOptions& o) { o.nu = 0.5; })), "nu");  // singular for solids
  EXPECT_EQ(rejected_input([] { parse_timestep_study("table9"); }), "study");
  // Shells accept nu = 1/2 (the plate speed is finite there).
  EXPECT_EQ(rejected_input(with([](ElementStepOptions& o) {
              o.element = StableStepElement::ShellQuad;
              o.nu = 0.5;
            })),
            "");
}

// Table 2 of the paper (shells, L1 = 10 mm, E = 69 GPa, rho = 2700, nu = 0.33): Le/L1
// and dt_c to the paper's digits, c = 5355 m/s; the CSV holds the same rows.
TEST(TimestepStudy, Table2RowsMatchThePaper) {
  test::TempDir dir;
  TimestepStudyOptions o;
  o.study = TimestepStudy::Table2;
  o.out_dir = dir.path();
  const TimestepStudyResult r = run_timestep_study(o);
  ASSERT_EQ(r.table2.size(), 3u);
  for (const Table2Row& row : r.table2) {
    SCOPED_TRACE(row.model);
    EXPECT_NEAR(row.wave_speed, 5355.0, 0.5);
    EXPECT_NEAR(row.le_over_l1, row.paper_le_over_l1, 0.005);
    EXPECT_NEAR(row.dt_us, row.paper_dt_us, 0.005);
    EXPECT_NEAR(row.steps_1ms, 1e3 / row.dt_us, 1e-9 * row.steps_1ms);
  }
  EXPECT_STREQ(r.table2[0].model, "triangular");
  EXPECT_EQ(r.table2[0].element, StableStepElement::ShellTri);
  ASSERT_EQ(r.files.size(), 1u);
  EXPECT_EQ(r.files[0], dir.path() / "table2.csv");
  std::ifstream f(r.files[0]);
  std::stringstream text;
  text << f.rdbuf();
  EXPECT_EQ(text.str().rfind("model,element,L2/L1,Le/L1,dt_c_us,", 0), 0u) << text.str();
  EXPECT_NE(text.str().find("\nquad 2,shell-quad,0.5,0.5,"), std::string::npos) << text.str();
  EXPECT_TRUE(r.plots.empty());
}

}  // namespace
}  // namespace cosim::app
