// `cosim timing`: the cost of the paper's finger models (Table 5) measured through the
// real solver, and sweeps that confirm the stable step's dependence on element size and
// material, dt = a Le_min / c_d (paper Table 1, solid elements at rest: Q = 0).
//
//   cosim timing --scene S [--set k=v ...] [--body NAME] [--models DM,SM-A,SM-B,SM-C]
//                [--sim-time 0.2] [--measure-steps 200] [--repeats 5] [--json] [--out DIR]
//   cosim timing --scene S ... --sweep E=3e6,6.1e6,12.2e6 | rho=... | nu=... |
//                scale=0.5,1,2 | refine=1,2 [--json] [--out DIR]
//
// The study (what is measured and how) is src/studies/timing.hpp; this file declares
// the flags, parses --models and --sweep, prints text or JSON and writes the files.
// Files (--out DIR): timing.csv, timing.md, timing.png, or sweep_<key>.csv / .md / .png
// (python/cosim_plots/timing.py; the plot is skipped with a note when matplotlib is missing).
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "fe/error.hpp"
#include "src/cli/commands.hpp"
#include "src/cli/study_flags.hpp"
#include "src/common/json.hpp"
#include "src/common/text.hpp"
#include "src/io/output_files.hpp"
#include "src/studies/timing.hpp"

namespace cosim::app {
namespace {

namespace fs = std::filesystem;
using fe::InvalidParameter;

struct Options {
  TimingOptions study;
  std::string models = "DM,SM-A,SM-B,SM-C", sweep, out;
  bool json = false;
  CLI::Option *models_opt = nullptr, *sweep_opt = nullptr, *out_opt = nullptr;
};

// The step keys both JSON forms share: Le (m), the solver's dt and Table 1's (s).
void set_step_fields(Json& j, const MeshLengths& lengths, double dt, double stability_factor) {
  j.set("mean_Le_m", lengths.mean_le)
      .set("min_Le_m", lengths.min_le)
      .set("dt_s", dt)
      .set("dt_table1_s", lengths.dt_table1)
      .set("dt_table1_compressed_s", lengths.dt_table1_compressed)
      .set("stability_factor", stability_factor);
}

// The end of both modes: with --out, DIR/<stem>.csv and .md and the plot script; then
// `json` (completed with out and plot_skipped) with --json, else the markdown table and
// `note` on stdout.
void report(const Options& o, const std::string& stem, const std::string& csv, const std::string& md, Json json,
            const std::string& note) {
  std::string plot_note;
  if (o.out_opt->count()) {
    const fs::path dir = prepare_out_dir(o.out, "--out");
    write_file_atomically(dir / (stem + ".csv"), csv);
    write_file_atomically(dir / (stem + ".md"), md);
    plot_note = run_plots("timing", dir);
  }
  if (o.json) {
    json.set("out", o.out_opt->count() ? Json(o.out) : Json())
        .set("plot_skipped", plot_note.empty() ? Json() : Json(plot_note));
    std::printf("%s\n", json.dump().c_str());
    return;
  }
  std::printf("%s%s", md.c_str(), note.c_str());
  if (!plot_note.empty()) std::printf("plot skipped: %s\n", plot_note.c_str());
  const std::string png = plot_note.empty() ? ", " + stem + ".png" : "";
  if (o.out_opt->count())
    std::printf("wrote %s/%s.csv, %s.md%s\n", o.out.c_str(), stem.c_str(), stem.c_str(), png.c_str());
}

Json model_json(const ModelTiming& t) {
  Json j = Json::object();
  j.set("model", t.model)
      .set("element_type", t.element_type)
      .set("mean_edge_m", t.lengths.mean_edge)
      .set("nodes", static_cast<long>(t.nodes))
      .set("elements", static_cast<long>(t.elements));
  set_step_fields(j, t.lengths, t.dt, t.stability_factor);
  j.set("steps", t.steps)
      .set("step_ratio", t.step_ratio)
      .set("wall_per_step_s", t.wall_per_step)
      .set("wall_per_step_samples_s", Json::array_of(t.per_step_s))
      .set("ns_per_element_step", t.ns_per_element_step)
      .set("wall_s", t.wall)
      .set("wall_ratio", t.wall_ratio);
  if (const PaperTable5Row* p = paper_table5_row(t.model)) {
    Json paper = Json::object();
    paper.set("element", p->element)
        .set("avg_length_m", p->avg_length_mm * 1e-3)
        .set("nodes", p->nodes)
        .set("elements", p->elements)
        .set("dt_s", p->dt_us * 1e-6)
        .set("steps", p->steps)
        .set("step_ratio", p->step_ratio);
    j.set("paper_table5", std::move(paper));
  }
  return j;
}

// --out is checked (and created) before the timing runs: a bad directory fails in a
// second, not after minutes of measurement.
void check_out_first(const Options& o) {
  if (o.out_opt->count()) prepare_out_dir(o.out, "--out");
}

void run_models(const Options& o) {
  check_out_first(o);
  const ModelTimingResult r = with_flag_names([&] {
    return time_finger_models(o.study, split(o.models, ','), [&](const std::string& model) {
      if (!o.json) std::fprintf(stderr, "timing %s ...\n", model.c_str());
    });
  });
  Json j = Json::object();
  Json::Array list;
  for (const ModelTiming& t : r.models) list.push_back(model_json(t));
  j.set("scene", o.study.scene)
      .set("body", r.body)
      .set("sim_time_s", r.sim_time)
      .set("measure_steps", r.measure_steps)
      .set("repeats", r.repeats)
      .set("threads", r.threads)
      .set("reference_model", r.models[r.reference].model)
      .set("models", Json(std::move(list)));
  report(o, "timing", timing_csv(r), timing_markdown(r), std::move(j), timing_note(r));
}

// "KEY=v1,v2,..." (the keys and ranges are the study's check).
TimingSweep parse_sweep(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos) throw InvalidParameter("--sweep", "'" + text + "': " + kTimingSweepSyntax);
  TimingSweep s;
  s.key = text.substr(0, eq);
  for (const std::string& item : split(std::string_view(text).substr(eq + 1), ',')) {
    const std::optional<double> v = parse_number(item);
    if (!v)
      throw InvalidParameter("--sweep",
                             "'" + item + "' in '" + text + "' is not a number (" + kTimingSweepSyntax + ")");
    s.values.push_back(*v);
  }
  return s;
}

void run_sweep(const Options& o) {
  const TimingSweep sweep = parse_sweep(o.sweep);
  check_out_first(o);
  const SweepResult r = with_flag_names([&] { return run_timing_sweep(o.study, sweep); });
  Json::Array list;
  for (const SweepRow& row : r.rows) {
    Json j = Json::object();
    j.set("value", row.value)
        .set("elements", static_cast<long>(row.elements))
        .set("wave_speed_m_s", row.lengths.wave_speed);
    set_step_fields(j, row.lengths, row.dt, row.stability_factor);
    j.set("dt_ratio", row.dt_ratio).set("predicted_ratio", row.predicted_ratio).set("dt_c_over_Le", row.dt_c_over_le);
    list.push_back(std::move(j));
  }
  Json j = Json::object();
  j.set("scene", o.study.scene).set("body", r.body).set("sweep", r.key).set("rows", Json(std::move(list)));
  report(o, "sweep_" + r.key, sweep_csv(r), sweep_markdown(r), std::move(j), "");
}

void run(const Options& o) {
  if (o.sweep_opt->count() && o.models_opt->count())
    throw InvalidParameter("--sweep", "give either --models (model comparison) or --sweep, not both");
  if (o.sweep_opt->count())
    run_sweep(o);
  else
    run_models(o);
}

}  // namespace

void register_timing_command(CLI::App& app) {
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "timing",
      "Cost of the finger models (paper Table 5) through the real solver: dt, steps, measured wall time; "
      "or sweeps of E, rho, nu and element size confirming dt proportional to Le / c_d");
  cmd->footer(
      "Examples:\n"
      "  cosim timing --scene scenes/finger_impulse_4p5in.yaml --models DM,SM-A,SM-B,SM-C --out out/timing\n"
      "  cosim timing --scene scenes/finger_impulse_4p5in.yaml --sweep E=3.05e6,6.1e6,12.2e6 --json\n"
      "  cosim timing --scene scenes/finger_impulse_4p5in.yaml --sweep scale=0.5,1,2 --out out/timing\n"
      "Sweep keys: E (Pa), rho (kg/m^3), nu (-) of the body's material; scale (every length of a\n"
      "generated mesh times the factor, divisions held); refine (divisions times a whole number).");
  cmd->add_option("--scene", o->study.scene, "Scene file (YAML)")->required();
  cmd->add_option("--set", o->study.overrides, "Override a scene key: dotted.key=value (repeatable)")
      ->allow_extra_args(false);
  cmd->add_option("--body", o->study.body, "The FE body to time (default: the only one)");
  o->models_opt = cmd->add_option("--models", o->models, "Finger models, comma-separated (default DM,SM-A,SM-B,SM-C)");
  cmd->add_option("--sim-time", o->study.sim_time,
                  "Simulated time the steps and wall are extrapolated to (s, default 0.2)");
  cmd->add_option("--measure-steps", o->study.measure_steps, "Steps per timed repeat (default 200)");
  cmd->add_option("--repeats", o->study.repeats, "Timed repeats; the median is reported (default 5)");
  o->sweep_opt = cmd->add_option("--sweep", o->sweep, "KEY=v1,v2,...: E, rho, nu, scale or refine");
  o->out_opt = cmd->add_option("--out", o->out, "Write CSV, markdown and PNG to this directory");
  cmd->add_flag("--json", o->json, "Print only JSON on stdout");
  cmd->callback([o] { run(*o); });
}

}  // namespace cosim::app
