#include "src/studies/timestep.hpp"

#include <cmath>
#include <string>
#include <string_view>
#include <utility>

#include "fe/error.hpp"
#include "src/common/text.hpp"
#include "src/io/output_files.hpp"
#include "src/studies/study_input.hpp"

namespace cosim::app {
namespace {

namespace fs = std::filesystem;
using fe::StableStepElement;

// %.10g: enough digits to round-trip the values users type (and to be diffable).
std::string num(double v) { return format_number(v, 10); }

bool is_solid(StableStepElement element) {
  return element == StableStepElement::SolidHex || element == StableStepElement::SolidTet;
}

void check_material(StableStepElement element, double E, double rho, double nu) {
  if (!std::isfinite(E) || E <= 0.0)
    throw InvalidStudyInput("E", "Young's modulus must be finite and > 0 Pa, got " + num(E));
  if (!std::isfinite(rho) || rho <= 0.0)
    throw InvalidStudyInput("rho", "density must be finite and > 0 kg/m^3, got " + num(rho));
  // Isotropic elasticity needs -1 < nu <= 1/2. The dilatational speed of solids,
  // sqrt(E (1 - nu) / ((1 + nu)(1 - 2 nu) rho)) (Table 1), is singular at nu = 1/2, so
  // solids need nu < 1/2; the bar and plate speeds sqrt(E/rho), sqrt(E/(rho (1 - nu^2)))
  // stay finite there (an incompressible shell in plane stress), so beams and shells
  // accept nu = 1/2 (the closed range [0, 0.5] of the paper's Table 3).
  if (!std::isfinite(nu) || nu <= -1.0 || nu > 0.5 || (is_solid(element) && nu == 0.5))
    throw InvalidStudyInput(
        "nu", "Poisson's ratio must satisfy -1 < nu " + std::string(is_solid(element) ? "< 0.5" : "<= 0.5") + " for " +
                  fe::to_string(element) +
                  (is_solid(element) ? " (the dilatational wave speed is singular at 0.5)" : "") + ", got " + num(nu));
}

// Table 2 of the paper: shells, L1 = 10 mm, E = 69 GPa, rho = 2700, nu = 0.33.
constexpr double kTable2E = 69e9, kTable2Rho = 2700.0, kTable2Nu = 0.33, kL1 = 0.01;

struct PaperTable2Row {
  const char* model;
  StableStepElement element;
  double l2_over_l1;
  double paper_le_over_l1, paper_dt_us, paper_steps;
};
constexpr PaperTable2Row kTable2[] = {
    {"triangular", StableStepElement::ShellTri, 1.0, 0.71, 1.32, 758},
    {"quad 1", StableStepElement::ShellQuad, 1.0, 1.0, 1.87, 535},
    {"quad 2", StableStepElement::ShellQuad, 0.5, 0.5, 0.93, 1070},
};

// Table 3 / Fig. 2: sweeps of quad 1 (a square shell). Le/L1 scales the side of the
// square (Le = A / longest side = side for a square), others held at the nominal values.
constexpr double kTable3E = 70e9, kTable3Rho = 2700.0, kTable3Ratio = 1.0, kTable3Nu = 0.3;
struct Sweep {
  const char* name;  // table3_<name>.csv
  double lo, hi;
  int count;  // evenly spaced, both ends included
};
// Steps: 10 GPa, 100 kg/m^3, 0.05, 0.01. nu = 0.5 is included: the plate speed is finite there.
constexpr Sweep kSweeps[] = {
    {"E", 10e9, 500e9, 50}, {"rho", 100.0, 5000.0, 50}, {"Le", 0.1, 2.5, 49}, {"nu", 0.0, 0.5, 51}};

const char* kTable3Header = "E_Pa,rho_kg_m3,Le_over_L1,nu,Le_m,c_m_s,dt_c_us,steps_1ms\n";

void run_table2(const fs::path& dir, TimestepStudyResult& result) {
  std::string csv = "model,element,L2/L1,Le/L1,dt_c_us,steps_1ms,c_m_s,paper_Le/L1,paper_dt_c_us,paper_steps_1ms\n";
  for (const PaperTable2Row& p : kTable2) {
    const auto s =
        fe::reference_element_stable_step(p.element, kL1, p.l2_over_l1 * kL1, kL1, kTable2E, kTable2Rho, kTable2Nu);
    Table2Row r;
    r.model = p.model;
    r.element = p.element;
    r.l2_over_l1 = p.l2_over_l1;
    r.le_over_l1 = s.characteristic_length / kL1;
    r.dt_us = s.critical_step * 1e6;
    r.steps_1ms = 1e-3 / s.critical_step;
    r.wave_speed = s.wave_speed;
    r.paper_le_over_l1 = p.paper_le_over_l1;
    r.paper_dt_us = p.paper_dt_us;
    r.paper_steps_1ms = p.paper_steps;
    csv += std::string(r.model) + "," + fe::to_string(r.element) + "," + num(r.l2_over_l1) + "," + num(r.le_over_l1) +
           "," + num(r.dt_us) + "," + num(r.steps_1ms) + "," + num(r.wave_speed) + "," + num(r.paper_le_over_l1) + "," +
           num(r.paper_dt_us) + "," + num(r.paper_steps_1ms) + "\n";
    result.table2.push_back(r);
  }
  const fs::path file = dir / "table2.csv";
  write_file_atomically(file, csv);
  result.files.push_back(file);
}

void run_table3(const fs::path& dir, TimestepStudyResult& result) {
  // Compute everything first, then write: a failure never leaves a partial set.
  std::vector<std::pair<fs::path, std::string>> files;
  for (const Sweep& sw : kSweeps) {
    std::string csv = kTable3Header;
    for (int i = 0; i < sw.count; ++i) {
      const double v = sw.lo + (sw.hi - sw.lo) * i / (sw.count - 1);
      double E = kTable3E, rho = kTable3Rho, ratio = kTable3Ratio, nu = kTable3Nu;
      const std::string_view name = sw.name;
      if (name == "E")
        E = v;
      else if (name == "rho")
        rho = v;
      else if (name == "Le")
        ratio = v;
      else
        nu = v;
      const double side = ratio * kL1;
      const auto s = fe::reference_element_stable_step(StableStepElement::ShellQuad, side, side, side, E, rho, nu);
      csv += num(E) + "," + num(rho) + "," + num(ratio) + "," + num(nu) + "," + num(s.characteristic_length) + "," +
             num(s.wave_speed) + "," + num(s.critical_step * 1e6) + "," + num(1e-3 / s.critical_step) + "\n";
    }
    files.emplace_back(dir / ("table3_" + std::string(sw.name) + ".csv"), std::move(csv));
  }
  for (const auto& [path, content] : files) {
    write_file_atomically(path, content);
    result.files.push_back(path);
  }
  result.plots_skipped = run_plots("timestep_study", dir);
  if (result.plots_skipped.empty()) result.plots.push_back(dir / "fig2_timestep_study.png");
}

}  // namespace

int max_reference_lengths(StableStepElement element) {
  switch (element) {
    case StableStepElement::Beam: return 1;
    case StableStepElement::ShellQuad:
    case StableStepElement::ShellTri: return 2;
    case StableStepElement::SolidHex:
    case StableStepElement::SolidTet: return 3;
  }
  return 0;
}

const char* reference_geometry(StableStepElement element) {
  switch (element) {
    case StableStepElement::Beam: return "beam of length a";
    case StableStepElement::ShellQuad: return "a x b rectangle";
    case StableStepElement::ShellTri: return "right triangle with legs a, b";
    case StableStepElement::SolidHex: return "a x b x c box";
    case StableStepElement::SolidTet: return "corner tet with legs a, b, c";
  }
  return "";
}

ElementStepResult compute_element_step(const ElementStepOptions& o) {
  const StableStepElement element = o.element;
  const int n = max_reference_lengths(element);
  if (o.lengths.empty())
    throw InvalidStudyInput(
        "lengths", std::string("required (") + fe::to_string(element) + ": " + reference_geometry(element) + ", in m)");
  for (double v : o.lengths)
    if (!std::isfinite(v) || v <= 0.0)
      throw InvalidStudyInput("lengths", "lengths must be finite and > 0 m, got " + num(v));
  if (static_cast<int>(o.lengths.size()) > n) {
    const std::string takes = n == 1 ? "1 length" : "1 to " + std::to_string(n) + " lengths";
    throw InvalidStudyInput("lengths", std::string(fe::to_string(element)) + " (" + reference_geometry(element) +
                                           ") takes " + takes + ", got " + std::to_string(o.lengths.size()));
  }
  check_material(element, o.E, o.rho, o.nu);
  // Missing b, c default to a (square, cube, isosceles right triangle / regular corner tet).
  std::vector<double> L = o.lengths;
  while (L.size() < 3) L.push_back(L[0]);

  ElementStepResult r;
  r.element = element;
  r.lengths = o.lengths;
  r.step = fe::reference_element_stable_step(element, L[0], L[1], L[2], o.E, o.rho, o.nu);
  r.steps_per_ms = 1e-3 / r.step.critical_step;  // number of steps to cover 1 ms (Table 2)
  // Inputs in range can still give results outside double precision (1e-320 m has
  // Le = A / Lmax underflow to 0, E = 1e308 a wave speed of inf): refuse them rather than
  // print Le = 0 or dt = inf. A result must be a normal (not denormal) number > 0.
  auto require_usable = [](double value, const char* input, const char* what, const char* unit) {
    if (!(std::isnormal(value) && value > 0.0))
      throw InvalidStudyInput(input, std::string("the inputs give ") + what + " = " +
                                         (std::isnan(value) ? std::string("nan") : num(value)) + " " + unit +
                                         ", outside double precision (normal numbers > 0); use values nearer 1 in "
                                         "SI units");
  };
  require_usable(r.step.characteristic_length, "lengths", "Le", "m");
  require_usable(r.step.wave_speed, "E", "c", "m/s");
  require_usable(r.step.critical_step, "lengths", "dt_c", "s");
  require_usable(r.steps_per_ms, "lengths", "steps per ms", "");
  return r;
}

const char* to_string(TimestepStudy study) { return study == TimestepStudy::Table2 ? "table2" : "table3"; }

TimestepStudy parse_timestep_study(const std::string& name) {
  if (name == "table2") return TimestepStudy::Table2;
  if (name == "table3") return TimestepStudy::Table3;
  throw InvalidStudyInput("study", "unknown study '" + name + "' (expected table2 or table3)");
}

TimestepStudyResult run_timestep_study(const TimestepStudyOptions& o) {
  TimestepStudyResult result;
  result.study = o.study;
  if (o.study == TimestepStudy::Table2)
    run_table2(o.out_dir, result);
  else
    run_table3(o.out_dir, result);
  return result;
}

}  // namespace cosim::app
