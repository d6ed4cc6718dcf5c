// `cosim timestep`: the critical time step of one element (paper Table 1), and the
// paper's Table 2 and Table 3 / Fig. 2 studies written as CSV files (and PNG plots).
//
//   cosim timestep --element E --lengths a[,b[,c]] --E Pa --rho kg/m3 --nu - [--json]
//   cosim timestep --study table2|table3 --out DIR [--json]
//
// Formulas (wave speeds, characteristic lengths, dt_c = Le / c at rest) are those of
// fe/stable_time_step.hpp, i.e. the paper's Table 1 after Hallquist, LS-DYNA Theory
// Manual, sec. 19. This file only validates input, picks the reference geometry and
// writes the results.
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "fe/error.hpp"
#include "fe/stable_time_step.hpp"
#include "src/cli/commands.hpp"
#include "src/common/json.hpp"
#include "src/io/output_files.hpp"


namespace cosim::app {
namespace {

namespace fs = std::filesystem;
using fe::InvalidParameter;
using fe::StableStepElement;

// %g with enough digits to round-trip the values users type (and to be diffable).
std::string num(double v, int digits = 10) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

// ---------------------------------------------------------------- input checks

// Parses "a[,b[,c]]"; every entry must be a finite number > 0 (metres).
std::vector<double> parse_lengths(const std::string& text) {
  std::vector<double> out;
  std::string_view rest(text);
  if (rest.empty()) throw InvalidParameter("--lengths", "empty (expected a[,b[,c]] in m)");
  while (true) {
    const auto comma = rest.find(',');
    std::string_view item = rest.substr(0, comma);
    while (!item.empty() && item.front() == ' ') item.remove_prefix(1);
    while (!item.empty() && item.back() == ' ') item.remove_suffix(1);
    if (item.size() > 1 && item.front() == '+') item.remove_prefix(1);  // from_chars takes no '+'
    double v = 0.0;
    const auto [end, ec] = std::from_chars(item.data(), item.data() + item.size(), v);
    if (item.empty() || ec != std::errc() || end != item.data() + item.size())
      throw InvalidParameter("--lengths", "'" + std::string(item) + "' in '" + text +
                                              "' is not a number (expected a[,b[,c]] in m)");
    if (!std::isfinite(v) || v <= 0.0)
      throw InvalidParameter("--lengths", "lengths must be finite and > 0 m, got " + std::string(item) +
                                              " in '" + text + "'");
    out.push_back(v);
    if (comma == std::string_view::npos) break;
    rest.remove_prefix(comma + 1);
  }
  return out;
}

int max_lengths(StableStepElement element) {
  switch (element) {
    case StableStepElement::Beam: return 1;
    case StableStepElement::ShellQuad:
    case StableStepElement::ShellTri: return 2;
    case StableStepElement::SolidHex:
    case StableStepElement::SolidTet: return 3;
  }
  return 0;
}

const char* geometry_of(StableStepElement element) {
  switch (element) {
    case StableStepElement::Beam: return "beam of length a";
    case StableStepElement::ShellQuad: return "a x b rectangle";
    case StableStepElement::ShellTri: return "right triangle with legs a, b";
    case StableStepElement::SolidHex: return "a x b x c box";
    case StableStepElement::SolidTet: return "corner tet with legs a, b, c";
  }
  return "";
}

bool is_solid(StableStepElement element) {
  return element == StableStepElement::SolidHex || element == StableStepElement::SolidTet;
}

void check_material(StableStepElement element, double E, double rho, double nu) {
  if (!std::isfinite(E) || E <= 0.0)
    throw InvalidParameter("--E", "Young's modulus must be finite and > 0 Pa, got " + num(E));
  if (!std::isfinite(rho) || rho <= 0.0)
    throw InvalidParameter("--rho", "density must be finite and > 0 kg/m^3, got " + num(rho));
  // Isotropic elasticity needs -1 < nu <= 1/2. The dilatational speed of solids,
  // sqrt(E (1 - nu) / ((1 + nu)(1 - 2 nu) rho)) (Table 1), is singular at nu = 1/2, so
  // solids need nu < 1/2; the bar and plate speeds sqrt(E/rho), sqrt(E/(rho (1 - nu^2)))
  // stay finite there (an incompressible shell in plane stress), so beams and shells
  // accept nu = 1/2 (the closed range [0, 0.5] of the paper's Table 3).
  if (!std::isfinite(nu) || nu <= -1.0 || nu > 0.5 || (is_solid(element) && nu == 0.5))
    throw InvalidParameter(
        "--nu", "Poisson's ratio must satisfy -1 < nu " + std::string(is_solid(element) ? "< 0.5" : "<= 0.5") +
                    " for " + fe::to_string(element) +
                    (is_solid(element) ? " (the dilatational wave speed is singular at 0.5)" : "") + ", got " +
                    num(nu));
}

// ---------------------------------------------------------------- files

// ---------------------------------------------------------------- single element

struct Options {
  std::string element, lengths, study, out;
  double E = 0.0, rho = 0.0, nu = 0.0;
  bool json = false;
  CLI::Option *element_opt = nullptr, *lengths_opt = nullptr, *E_opt = nullptr, *rho_opt = nullptr,
              *nu_opt = nullptr, *study_opt = nullptr, *out_opt = nullptr;
};

void run_element(const Options& o) {
  if (o.out_opt->count())
    throw InvalidParameter("--out", "only used with --study (a single element writes no files)");
  const StableStepElement element = fe::parse_stable_step_element(o.element.c_str());
  if (!o.lengths_opt->count())
    throw InvalidParameter("--lengths", std::string("required with --element (") + fe::to_string(element) +
                                            ": " + geometry_of(element) + ", in m)");
  for (const CLI::Option* opt : {o.E_opt, o.rho_opt, o.nu_opt})
    if (!opt->count()) throw InvalidParameter(opt->get_name(), "required with --element");
  std::vector<double> L = parse_lengths(o.lengths);
  const int n = max_lengths(element);
  if (static_cast<int>(L.size()) > n) {
    const std::string takes = n == 1 ? "1 length" : "1 to " + std::to_string(n) + " lengths";
    throw InvalidParameter("--lengths", std::string(fe::to_string(element)) + " (" + geometry_of(element) +
                                            ") takes " + takes + ", got " + std::to_string(L.size()) +
                                            " in '" + o.lengths + "'");
  }
  check_material(element, o.E, o.rho, o.nu);
  // Missing b, c default to a (square, cube, isosceles right triangle / regular corner tet).
  while (L.size() < 3) L.push_back(L[0]);

  const fe::ElementStableStep s =
      fe::reference_element_stable_step(element, L[0], L[1], L[2], o.E, o.rho, o.nu);
  const double steps_per_ms = 1e-3 / s.critical_step;  // number of steps to cover 1 ms (Table 2)

  if (o.json) {
    Json j = Json::object();
    j.set("element", fe::to_string(element));
    j.set("Le", s.characteristic_length);
    j.set("c", s.wave_speed);
    j.set("dt_c", s.critical_step);
    j.set("steps_per_ms", steps_per_ms);
    std::printf("%s\n", j.dump().c_str());
    return;
  }
  std::string dims;
  for (int k = 0; k < n; ++k) dims += (k ? " x " : "") + num(L[k], 6);
  std::printf("element       %s (%s: %s m)\n", fe::to_string(element), geometry_of(element), dims.c_str());
  std::printf("material      E = %s Pa, rho = %s kg/m^3, nu = %s\n", num(o.E, 6).c_str(),
              num(o.rho, 6).c_str(), num(o.nu, 6).c_str());
  std::printf("Le            %s m\n", num(s.characteristic_length, 6).c_str());
  std::printf("c             %s m/s\n", num(s.wave_speed, 6).c_str());
  std::printf("dt_c          %s s (%s us, at rest: Q = 0)\n", num(s.critical_step, 6).c_str(),
              num(s.critical_step * 1e6, 6).c_str());
  std::printf("steps per ms  %s\n", num(steps_per_ms, 6).c_str());
}

// ---------------------------------------------------------------- studies

// Table 2 of the paper: shells, L1 = 10 mm, E = 69 GPa, rho = 2700, nu = 0.33.
constexpr double kTable2E = 69e9, kTable2Rho = 2700.0, kTable2Nu = 0.33, kL1 = 0.01;

struct Table2Row {
  const char* model;
  StableStepElement element;
  double l2_over_l1;
  double paper_le_over_l1, paper_dt_us, paper_steps;
};
constexpr Table2Row kTable2[] = {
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

Json run_table2(const fs::path& dir, bool json) {
  std::string csv =
      "model,element,L2/L1,Le/L1,dt_c_us,steps_1ms,c_m_s,paper_Le/L1,paper_dt_c_us,paper_steps_1ms\n";
  Json::Array array;
  if (!json)
    std::printf("Table 2 (L1 = 10 mm, E = 69 GPa, rho = 2700 kg/m^3, nu = 0.33); paper in brackets\n"
                "%-11s %-10s %6s %13s %15s %17s\n",
                "model", "element", "L2/L1", "Le/L1", "dt_c (us)", "steps for 1 ms");
  for (const Table2Row& r : kTable2) {
    const auto s = fe::reference_element_stable_step(r.element, kL1, r.l2_over_l1 * kL1, kL1, kTable2E,
                                                     kTable2Rho, kTable2Nu);
    const double le_ratio = s.characteristic_length / kL1;
    const double dt_us = s.critical_step * 1e6;
    const double steps = 1e-3 / s.critical_step;
    csv += std::string(r.model) + "," + fe::to_string(r.element) + "," + num(r.l2_over_l1) + "," +
           num(le_ratio) + "," + num(dt_us) + "," + num(steps) + "," + num(s.wave_speed) + "," +
           num(r.paper_le_over_l1) + "," + num(r.paper_dt_us) + "," + num(r.paper_steps) + "\n";
    Json row = Json::object();
    row.set("model", r.model);
    row.set("element", fe::to_string(r.element));
    row.set("L2/L1", r.l2_over_l1);
    row.set("Le/L1", le_ratio);
    row.set("dt_c_us", dt_us);
    row.set("steps_1ms", steps);
    row.set("c", s.wave_speed);
    row.set("paper_Le/L1", r.paper_le_over_l1);
    row.set("paper_dt_c_us", r.paper_dt_us);
    row.set("paper_steps_1ms", r.paper_steps);
    array.push_back(std::move(row));
    if (!json)
      std::printf("%-11s %-10s %6.2f %6.3f [%4.2f] %7.3f [%4.2f] %8.1f [%4.0f]\n", r.model,
                  fe::to_string(r.element), r.l2_over_l1, le_ratio, r.paper_le_over_l1, dt_us, r.paper_dt_us,
                  steps, r.paper_steps);
  }
  const fs::path file = dir / "table2.csv";
  write_file_atomically(file, csv);
  Json out = Json::object();
  out.set("study", "table2");
  out.set("files", Json(Json::Array{Json(file.string())}));
  out.set("rows", Json(std::move(array)));
  if (!json) std::printf("wrote %s\n", file.c_str());
  return out;
}

Json run_table3(const fs::path& dir, bool json) {
  // Compute everything first, then write: a failure never leaves a partial set.
  std::vector<std::pair<fs::path, std::string>> files;
  for (const Sweep& sw : kSweeps) {
    std::string csv = kTable3Header;
    for (int i = 0; i < sw.count; ++i) {
      const double v = sw.lo + (sw.hi - sw.lo) * i / (sw.count - 1);
      double E = kTable3E, rho = kTable3Rho, ratio = kTable3Ratio, nu = kTable3Nu;
      const std::string_view name = sw.name;
      if (name == "E") E = v;
      else if (name == "rho") rho = v;
      else if (name == "Le") ratio = v;
      else nu = v;
      const double side = ratio * kL1;
      const auto s = fe::reference_element_stable_step(StableStepElement::ShellQuad, side, side, side, E, rho, nu);
      csv += num(E) + "," + num(rho) + "," + num(ratio) + "," + num(nu) + "," + num(s.characteristic_length) +
             "," + num(s.wave_speed) + "," + num(s.critical_step * 1e6) + "," + num(1e-3 / s.critical_step) +
             "\n";
    }
    files.emplace_back(dir / ("table3_" + std::string(sw.name) + ".csv"), std::move(csv));
  }
  Json::Array names;
  for (const auto& [path, content] : files) {
    write_file_atomically(path, content);
    names.emplace_back(path.string());
    if (!json) std::printf("wrote %s\n", path.c_str());
  }
  const std::string skipped = run_plots("timestep_study", dir);
  Json::Array plots;
  if (skipped.empty()) {
    const fs::path png = dir / "fig2_timestep_study.png";
    plots.emplace_back(png.string());
    if (!json) std::printf("wrote %s\n", png.c_str());
  } else {
    std::fprintf(stderr, "cosim: warning: plots skipped: %s (the CSV files are written)\n", skipped.c_str());
  }
  Json out = Json::object();
  out.set("study", "table3");
  out.set("files", Json(std::move(names)));
  out.set("plots", Json(std::move(plots)));
  out.set("plots_skipped", skipped.empty() ? Json(nullptr) : Json(skipped));
  return out;
}

void run_study(const Options& o) {
  for (const CLI::Option* opt : {o.lengths_opt, o.E_opt, o.rho_opt, o.nu_opt})
    if (opt->count())
      throw InvalidParameter(opt->get_name(), "not used with --study (the studies fix their inputs)");
  if (o.study != "table2" && o.study != "table3")
    throw InvalidParameter("--study", "unknown study '" + o.study + "' (expected table2 or table3)");
  if (!o.out_opt->count()) throw InvalidParameter("--out", "required with --study (output directory)");
  const fs::path dir = prepare_out_dir(o.out, "--out");
  Json result = o.study == "table2" ? run_table2(dir, o.json) : run_table3(dir, o.json);
  if (o.json) std::printf("%s\n", result.dump().c_str());
}

}  // namespace

void register_timestep_command(CLI::App& app) {
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "timestep",
      "Critical time step of explicit central differences (paper Table 1): one element, or the "
      "paper's Table 2 / Table 3 studies.");
  cmd->footer(
      "Units: SI. Lengths in m, --E in Pa, --rho in kg/m^3, --nu dimensionless; output Le in m,\n"
      "c in m/s, dt_c in s (Q = 0, element at rest), steps_per_ms = 1e-3 s / dt_c.\n"
      "Geometry from --lengths a[,b[,c]] (b, c default to a): beam length a; shell-quad a x b\n"
      "rectangle; shell-tri right triangle with legs a, b; solid-hex a x b x c box; solid-tet\n"
      "corner tet with legs a, b, c. Solids need nu < 0.5, beams and shells nu <= 0.5.\n"
      "Studies: table2 = the paper's Table 2 (shells, L1 = 10 mm, E 69 GPa, rho 2700, nu 0.33);\n"
      "table3 = Table 3 / Fig. 2 sweeps of quad 1 (a square of side (Le/L1) x 10 mm): E 10-500 GPa,\n"
      "rho 100-5000 kg/m^3, Le/L1 0.1-2.5, nu 0-0.5, others at 70 GPa, 2700, 1, 0.3; plots need\n"
      "/usr/bin/python3 with numpy and matplotlib (skipped with a warning otherwise).\n"
      "Examples:\n"
      "  cosim timestep --element shell-tri --lengths 0.01 --E 69e9 --rho 2700 --nu 0.33 --json\n"
      "  cosim timestep --study table3 --out out/timestep");
  o->element_opt = cmd->add_option("--element", o->element,
                                   "Element type: beam, shell-quad, shell-tri, solid-hex, solid-tet");
  o->lengths_opt = cmd->add_option("--lengths", o->lengths, "Edge lengths a[,b[,c]] in m (b, c default to a)");
  o->E_opt = cmd->add_option("--E", o->E, "Young's modulus in Pa (> 0)");
  o->rho_opt = cmd->add_option("--rho", o->rho, "Density in kg/m^3 (> 0)");
  o->nu_opt = cmd->add_option("--nu", o->nu, "Poisson's ratio (-1 < nu < 0.5; <= 0.5 for beams, shells)");
  o->study_opt = cmd->add_option("--study", o->study,
                                 "table2: paper Table 2 shells -> DIR/table2.csv; table3: Table 3 sweeps "
                                 "-> DIR/table3_{E,rho,Le,nu}.csv and DIR/fig2_timestep_study.png");
  o->out_opt = cmd->add_option("--out", o->out, "Output directory of --study (created if missing)");
  cmd->add_flag("--json", o->json, "Print only JSON on stdout");
  cmd->callback([o] {
    const bool element = o->element_opt->count() > 0, study = o->study_opt->count() > 0;
    if (element && study)
      throw InvalidParameter("--study",
                             "cannot be combined with --element (they are mutually exclusive: give one)");
    if (!element && !study)
      throw InvalidParameter("--element", "give --element (one element) or --study (table2|table3)");
    if (element) run_element(*o);
    else run_study(*o);
  });
}

}  // namespace cosim::app
