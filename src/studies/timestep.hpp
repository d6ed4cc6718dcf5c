#pragma once
// The critical time step of explicit central differences for one reference element
// (paper Table 1) and the paper's Table 2 and Table 3 / Fig. 2 studies (`cosim
// timestep`). Formulas (wave speeds, characteristic lengths, dt_c = Le / c at rest)
// are those of fe/stable_time_step.hpp, i.e. the paper's Table 1 after Hallquist,
// LS-DYNA Theory Manual, sec. 19; this unit validates the inputs, picks the reference
// geometry and writes the study files. Errors are InvalidStudyInput naming the
// options field ("lengths", "E", "rho", "nu").
#include <filesystem>
#include <string>
#include <vector>

#include "fe/stable_time_step.hpp"

namespace cosim::app {

// ---- one element ----------------------------------------------------------------------

// How many edge lengths the element's reference geometry takes (beam 1, shells 2,
// solids 3) and what they are ("a x b rectangle").
int max_reference_lengths(fe::StableStepElement element);
const char* reference_geometry(fe::StableStepElement element);

struct ElementStepOptions {
  fe::StableStepElement element = fe::StableStepElement::SolidHex;
  std::vector<double> lengths;  // a[, b[, c]] (m); missing b, c default to a
  double E = 0.0;               // Young's modulus (Pa)
  double rho = 0.0;             // density (kg/m^3)
  double nu = 0.0;              // Poisson's ratio (-)
};
struct ElementStepResult {
  fe::StableStepElement element = fe::StableStepElement::SolidHex;
  std::vector<double> lengths;  // as given (1 to max_reference_lengths entries)
  fe::ElementStableStep step;   // Le (m), c (m/s), dt_c (s), at rest (Q = 0)
  double steps_per_ms = 0.0;    // 1e-3 s / dt_c (Table 2)
};
ElementStepResult compute_element_step(const ElementStepOptions& options);

// ---- the paper's studies --------------------------------------------------------------

enum class TimestepStudy { Table2, Table3 };
const char* to_string(TimestepStudy study);
// "table2" | "table3"; InvalidStudyInput("study") otherwise.
TimestepStudy parse_timestep_study(const std::string& name);

struct TimestepStudyOptions {
  TimestepStudy study = TimestepStudy::Table2;
  std::filesystem::path out_dir;  // an existing, writable directory
};

// One row of Table 2 (shells, L1 = 10 mm, E = 69 GPa, rho = 2700, nu = 0.33): ours and
// the paper's values.
struct Table2Row {
  const char* model = "";
  fe::StableStepElement element = fe::StableStepElement::ShellQuad;
  double l2_over_l1 = 0.0, le_over_l1 = 0.0, dt_us = 0.0, steps_1ms = 0.0, wave_speed = 0.0;
  double paper_le_over_l1 = 0.0, paper_dt_us = 0.0, paper_steps_1ms = 0.0;
};

struct TimestepStudyResult {
  TimestepStudy study = TimestepStudy::Table2;
  std::vector<Table2Row> table2;             // Table2 only
  std::vector<std::filesystem::path> files;  // CSV files written, in order
  std::vector<std::filesystem::path> plots;  // PNG plots written (Table3)
  std::string plots_skipped;                 // why the Table3 plots were not made ("" = made)
};

// Table2: OUT/table2.csv. Table3: OUT/table3_{E,rho,Le,nu}.csv (sweeps of quad 1, a
// square shell) and OUT/fig2_timestep_study.png (python/cosim_plots/timestep_study.py; skipped
// with a reason when python/matplotlib are missing). Everything is computed before the
// first file is written; each file is written atomically.
TimestepStudyResult run_timestep_study(const TimestepStudyOptions& options);

}  // namespace cosim::app
