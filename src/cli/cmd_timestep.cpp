// `cosim timestep`: the critical time step of one element (paper Table 1), and the
// paper's Table 2 and Table 3 / Fig. 2 studies written as CSV files (and PNG plots).
//
//   cosim timestep --element E --lengths a[,b[,c]] --E Pa --rho kg/m3 --nu - [--json]
//   cosim timestep --study table2|table3 --out DIR [--json]
//
// The study is src/studies/timestep.hpp; this file declares the flags, fills its
// options, and prints text or JSON.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "fe/error.hpp"
#include "fe/stable_time_step.hpp"
#include "src/cli/commands.hpp"
#include "src/cli/study_flags.hpp"
#include "src/common/json.hpp"
#include "src/common/text.hpp"
#include "src/io/output_files.hpp"
#include "src/studies/timestep.hpp"

namespace cosim::app {
namespace {

namespace fs = std::filesystem;
using fe::InvalidParameter;
using fe::StableStepElement;

std::string num(double v, int digits = 10) { return format_number(v, digits); }

struct Options {
  std::string element, lengths, study, out;
  double E = 0.0, rho = 0.0, nu = 0.0;
  bool json = false;
  CLI::Option *element_opt = nullptr, *lengths_opt = nullptr, *E_opt = nullptr, *rho_opt = nullptr, *nu_opt = nullptr,
              *study_opt = nullptr, *out_opt = nullptr;
};

// "a[,b[,c]]" as numbers (their range is the study's check).
std::vector<double> parse_lengths(const std::string& text) {
  if (trim(text).empty()) throw InvalidParameter("--lengths", "empty (expected a[,b[,c]] in m)");
  std::vector<double> out;
  for (const std::string& item : split(text, ',')) {
    const std::optional<double> v = parse_number(item);
    if (!v)
      throw InvalidParameter("--lengths",
                             "'" + trim(item) + "' in '" + text + "' is not a number (expected a[,b[,c]] in m)");
    out.push_back(*v);
  }
  return out;
}

void run_element(const Options& o) {
  if (o.out_opt->count()) throw InvalidParameter("--out", "only used with --study (a single element writes no files)");
  ElementStepOptions options;
  options.element = fe::parse_stable_step_element(o.element.c_str());
  if (!o.lengths_opt->count())
    throw InvalidParameter("--lengths", std::string("required with --element (") + fe::to_string(options.element) +
                                            ": " + reference_geometry(options.element) + ", in m)");
  for (const CLI::Option* opt : {o.E_opt, o.rho_opt, o.nu_opt})
    if (!opt->count()) throw InvalidParameter(opt->get_name(), "required with --element");
  options.lengths = parse_lengths(o.lengths);
  options.E = o.E;
  options.rho = o.rho;
  options.nu = o.nu;
  const ElementStepResult r = with_flag_names([&] {
    try {
      return compute_element_step(options);
    } catch (const InvalidStudyInput& e) {
      if (e.input() != "lengths") throw;
      throw InvalidStudyInput(e.input(), e.reason() + " in '" + o.lengths + "'");  // the text the user typed
    }
  });
  const fe::ElementStableStep& s = r.step;

  if (o.json) {
    Json j = Json::object();
    j.set("element", fe::to_string(r.element));
    j.set("Le", s.characteristic_length);
    j.set("c", s.wave_speed);
    j.set("dt_c", s.critical_step);
    j.set("steps_per_ms", r.steps_per_ms);
    std::printf("%s\n", j.dump().c_str());
    return;
  }
  std::string dims;
  for (std::size_t k = 0; k < r.lengths.size(); ++k) dims += (k ? " x " : "") + num(r.lengths[k], 6);
  std::printf("element       %s (%s: %s m)\n", fe::to_string(r.element), reference_geometry(r.element), dims.c_str());
  std::printf("material      E = %s Pa, rho = %s kg/m^3, nu = %s\n", num(o.E, 6).c_str(), num(o.rho, 6).c_str(),
              num(o.nu, 6).c_str());
  std::printf("Le            %s m\n", num(s.characteristic_length, 6).c_str());
  std::printf("c             %s m/s\n", num(s.wave_speed, 6).c_str());
  std::printf("dt_c          %s s (%s us, at rest: Q = 0)\n", num(s.critical_step, 6).c_str(),
              num(s.critical_step * 1e6, 6).c_str());
  std::printf("steps per ms  %s\n", num(r.steps_per_ms, 6).c_str());
}

Json files_json(const std::vector<fs::path>& files) {
  Json::Array names;
  for (const fs::path& f : files) names.emplace_back(f.string());
  return Json(std::move(names));
}

void print_table2(const TimestepStudyResult& r, bool json) {
  Json::Array array;
  if (!json)
    std::printf(
        "Table 2 (L1 = 10 mm, E = 69 GPa, rho = 2700 kg/m^3, nu = 0.33); paper in brackets\n"
        "%-11s %-10s %6s %13s %15s %17s\n",
        "model", "element", "L2/L1", "Le/L1", "dt_c (us)", "steps for 1 ms");
  for (const Table2Row& row : r.table2) {
    Json j = Json::object();
    j.set("model", row.model);
    j.set("element", fe::to_string(row.element));
    j.set("L2/L1", row.l2_over_l1);
    j.set("Le/L1", row.le_over_l1);
    j.set("dt_c_us", row.dt_us);
    j.set("steps_1ms", row.steps_1ms);
    j.set("c", row.wave_speed);
    j.set("paper_Le/L1", row.paper_le_over_l1);
    j.set("paper_dt_c_us", row.paper_dt_us);
    j.set("paper_steps_1ms", row.paper_steps_1ms);
    array.push_back(std::move(j));
    if (!json)
      std::printf("%-11s %-10s %6.2f %6.3f [%4.2f] %7.3f [%4.2f] %8.1f [%4.0f]\n", row.model,
                  fe::to_string(row.element), row.l2_over_l1, row.le_over_l1, row.paper_le_over_l1, row.dt_us,
                  row.paper_dt_us, row.steps_1ms, row.paper_steps_1ms);
  }
  if (json) {
    Json out = Json::object();
    out.set("study", "table2");
    out.set("files", files_json(r.files));
    out.set("rows", Json(std::move(array)));
    std::printf("%s\n", out.dump().c_str());
    return;
  }
  for (const fs::path& f : r.files) std::printf("wrote %s\n", f.c_str());
}

void print_table3(const TimestepStudyResult& r, bool json) {
  if (!r.plots_skipped.empty())
    std::fprintf(stderr, "cosim: warning: plots skipped: %s (the CSV files are written)\n", r.plots_skipped.c_str());
  if (json) {
    Json out = Json::object();
    out.set("study", "table3");
    out.set("files", files_json(r.files));
    out.set("plots", files_json(r.plots));
    out.set("plots_skipped", r.plots_skipped.empty() ? Json(nullptr) : Json(r.plots_skipped));
    std::printf("%s\n", out.dump().c_str());
    return;
  }
  for (const fs::path& f : r.files) std::printf("wrote %s\n", f.c_str());
  for (const fs::path& f : r.plots) std::printf("wrote %s\n", f.c_str());
}

void run_study(const Options& o) {
  for (const CLI::Option* opt : {o.lengths_opt, o.E_opt, o.rho_opt, o.nu_opt})
    if (opt->count()) throw InvalidParameter(opt->get_name(), "not used with --study (the studies fix their inputs)");
  TimestepStudyOptions options;
  options.study = with_flag_names([&] { return parse_timestep_study(o.study); });
  if (!o.out_opt->count()) throw InvalidParameter("--out", "required with --study (output directory)");
  options.out_dir = prepare_out_dir(o.out, "--out");
  const TimestepStudyResult r = run_timestep_study(options);
  if (r.study == TimestepStudy::Table2)
    print_table2(r, o.json);
  else
    print_table3(r, o.json);
}

}  // namespace

void register_timestep_command(CLI::App& app) {
  auto o = std::make_shared<Options>();
  CLI::App* cmd =
      app.add_subcommand("timestep",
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
  o->element_opt =
      cmd->add_option("--element", o->element, "Element type: beam, shell-quad, shell-tri, solid-hex, solid-tet");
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
      throw InvalidParameter("--study", "cannot be combined with --element (they are mutually exclusive: give one)");
    if (!element && !study)
      throw InvalidParameter("--element", "give --element (one element) or --study (table2|table3)");
    if (element)
      run_element(*o);
    else
      run_study(*o);
  });
}

}  // namespace cosim::app
