// `cosim diagnose evaluate`: the gap of a scene on every record of a records file
// (src/diagnosis/evaluate.hpp), each record aligned as its channel map says and no
// model parameter fitted, so that anyone can check a correction on records it never saw.
//
//   cosim diagnose evaluate RECORDS.yaml [--set k=v ...] [--out DIR] [--json]
//
// Every input (records file, map, CSVs, scenes with their overrides) is read and
// checked before the first run and before --out is touched; the files under --out are
// written whole at the end (evaluate.json and one <role>_<index>.csv per record).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "src/cli/commands.hpp"
#include "src/cli/study_flags.hpp"
#include "src/common/json.hpp"
#include "src/common/text.hpp"
#include "src/diagnosis/diagnose.hpp"
#include "src/diagnosis/evaluate.hpp"
#include "src/io/output_files.hpp"
#include "src/run/signal_stop.hpp"

namespace cosim::app {
namespace {

namespace fs = std::filesystem;
using diagnosis::Gap;
using diagnosis::GapPart;
using diagnosis::RecordEvaluation;

struct EvaluateCommand {
  std::string records, out;
  std::vector<std::string> overrides, roles;
  bool json = false;
};

Json optional_number(const std::optional<double>& v) { return v ? Json(*v) : Json(); }

Json parts_json(const std::vector<GapPart>& parts, const char* lo, const char* hi) {
  Json::Array list;
  for (const GapPart& p : parts) {
    Json j = Json::object();
    j.set("name", p.name).set(lo, p.start_s).set(hi, p.end_s).set("rms_m", p.rms_m).set("share", p.share);
    list.push_back(j);
  }
  return Json(std::move(list));
}

Json gap_json(const Gap& g) {
  Json::Array features;
  for (const auto& f : g.features) {
    Json j = Json::object();
    j.set("name", f.name)
        .set("unit", f.unit)
        .set("measured", optional_number(f.measured))
        .set("simulated", optional_number(f.simulated))
        .set("difference", optional_number(f.difference()))
        .set("relative", optional_number(f.relative()));
    if (!f.not_readable.empty()) j.set("not_readable", f.not_readable);
    features.push_back(j);
  }
  Json largest = Json::object();
  largest.set("window", g.largest_window).set("band", g.largest_band).set("feature", g.largest_feature);
  Json j = Json::object();
  j.set("rms_m", g.rms_m)
      .set("noise_m", g.noise_m)
      .set("noise_source", g.noise_source)
      .set("within_noise", g.within_noise)
      .set("onset_s", optional_number(g.onset_s))
      .set("f1_hz", g.f1_hz)
      .set("peak_frequency_hz", g.peak_frequency_hz)
      .set("largest", largest)
      .set("windows", parts_json(g.windows, "start_s", "end_s"))
      .set("bands", parts_json(g.bands, "low_hz", "high_hz"))
      .set("features", Json(std::move(features)));
  return j;
}

Json record_json(const RecordEvaluation& r) {
  Json j = Json::object();
  j.set("role", r.entry.role)
      .set("file", r.entry.file)
      .set("overrides", Json::array_of(r.overrides))
      .set("probe", r.probe)
      .set("release_time_s", r.record.release_time_s)
      .set("frame_fit_rms_m", r.record.frame_fit_rms_m)
      .set("completed", r.failure.empty())
      .set("steps", static_cast<long>(r.steps))
      .set("wall_s", r.wall_s);
  if (!r.failure.empty()) {
    j.set("failure", r.failure);
    return j;
  }
  j.set("t0_s", r.compared.t0_s)
      .set("rms_m", r.compared.rms_m)
      .set("samples", static_cast<long>(r.compared.time_s.size()))
      .set("gap", gap_json(r.gap));
  return j;
}

void run_evaluate(const EvaluateCommand& c) {
  // 1. Every input, before the first run and before --out is made.
  const RecordsFile file = load_records_file(c.records);
  diagnosis::EvaluateOptions options;
  options.overrides = c.overrides;
  options.roles = c.roles;
  // Every input read (and its errors thrown) now, before --out, and only once.
  const std::vector<diagnosis::PreparedRecord> prepared = diagnosis::prepare_records(file, c.overrides, c.roles);
  fs::path dir;
  if (!c.out.empty()) dir = prepare_out_dir(c.out, "--out");

  // 2. The runs.
  const diagnosis::EvaluationResult result =
      diagnosis::evaluate_records(file, prepared, options, [&](const RecordEvaluation& r) {
        if (c.json) return;
        if (!r.failure.empty()) {
          std::fprintf(stderr, "  %-9s %s: run failed: %s\n", r.entry.role.c_str(), r.entry.file.c_str(),
                       r.failure.c_str());
          return;
        }
        std::fprintf(stderr, "  %-9s %s: rms %.3f mm (noise %.3f mm), t0 %+.4f s, most in %s / %s / %s%s\n",
                     r.entry.role.c_str(), r.entry.file.c_str(), r.compared.rms_m * 1e3, r.gap.noise_m * 1e3,
                     r.compared.t0_s, r.gap.largest_window.c_str(), r.gap.largest_band.c_str(),
                     r.gap.largest_feature.c_str(), r.gap.within_noise ? " (within noise)" : "");
      });

  // 3. Report.
  Json::Array records;
  for (const RecordEvaluation& r : result.records) records.push_back(record_json(r));
  Json out = Json::object();
  out.set("records_file", c.records)
      .set("scene", file.scene)
      .set("map", file.map)
      .set("overrides", Json::array_of(c.overrides))
      .set("t0_max_s", file.t0_max_s)
      .set("sample_every_s", file.sample_every_s)
      .set("records", Json(std::move(records)))
      .set("runs", result.runs)
      .set("failed_runs", result.failed_runs)
      .set("wall_s", result.wall_s);
  if (!dir.empty()) {
    out.set("out", dir.string());
    int index = 0;
    std::string role;
    for (const RecordEvaluation& r : result.records) {
      index = r.entry.role == role ? index + 1 : 0;
      role = r.entry.role;
      if (r.failure.empty())
        write_file_atomically(dir / (role + "_" + std::to_string(index) + ".csv"), compared_csv(r.compared));
    }
    write_file_atomically(dir / "evaluate.json", out.dump() + "\n");
  }
  if (c.json) {
    std::printf("%s\n", out.dump().c_str());
  } else {
    std::printf("%d records, %d runs failed, %.1f s\n", result.runs, result.failed_runs, result.wall_s);
  }
  // A run that failed leaves a record without a gap: the evaluation is not whole.
  if (result.failed_runs > 0)
    throw Error({}, std::to_string(result.failed_runs) + " of " + std::to_string(result.runs) +
                        " record runs failed (see \"failure\" per record)" + (c.json ? "" : "; rerun with --json"));
}

struct DiagnoseCommand {
  diagnosis::DiagnoseOptions options;
  bool json = false;
};

// report.md: the verdict, where, the ranking and the gap before and after, in words.
std::string markdown_report(const Json& r) {
  auto text = [&](const Json* j) { return j ? j->scalar_text().value_or(j->dump(0)) : std::string(); };
  auto mm = [&](const Json* j) {
    const auto v = j ? j->number() : std::nullopt;
    return v ? format_number(*v * 1e3, 4) + " mm" : std::string("-");
  };
  auto percent = [&](const Json* j) {
    const auto v = j ? j->number() : std::nullopt;
    return v ? format_number(100.0 * *v, 3) + "%" : std::string("-");
  };
  std::string md = "# Sim-to-real diagnosis\n\n";
  md += "Records: `" + text(r.find("records")) + "`; effects: `" + text(r.find("effects")) + "`.\n\n";
  md += "**Verdict: " + text(r.find("verdict")) + "**";
  if (const Json* b = r.find("best"); b && b->scalar_text() && !b->scalar_text()->empty())
    md += " (best: `" + text(b) + "`)";
  md += "\n\n";
  if (const Json* d = r.find("description"); d && !text(d).empty()) md += "Residual: " + text(d) + ".\n\n";
  const Json* where = r.find("where");
  if (where && where->members())
    md += "Where (first diagnosed record, calibrated baseline): window `" + text(where->find("window")) + "`, band `" +
          text(where->find("band")) + "`, feature `" + text(where->find("feature")) + "`, onset " +
          text(where->find("onset_s")) + " s.\n\n";
  md += "Calibrated: `" + text(r.find("calibrated")) + "` (calibration RMS " + mm(r.find("calibration_rms_m")) +
        ").\n\n| effect | value | interval | screen | shrinkage (diagnosed) | shrinkage (held out) "
        "|\n|---|---|---|---|---|---|\n";
  if (const Json* ranking = r.find("ranking"); ranking && ranking->items())
    for (const Json& e : *ranking->items())
      md += "| " + text(e.find("effect")) + " | " + text(e.find("value")) +
            (text(e.find("at_bound")) == "true" ? " (at its range's bound)" : "") + " | " +
            e.find("interval")->dump(0) + " | " + format_number(e.find("screen_score")->number().value_or(0.0), 3) +
            " | " + percent(e.find("shrinkage")) + " | " + percent(e.find("heldout_shrinkage")) + " |\n";
  const Json* before = r.find("gap_before");
  const Json* after = r.find("gap_after");
  md += "\nGap (RMS): diagnosed " + mm(before->find("diagnose_rms_m")) + " -> " + mm(after->find("diagnose_rms_m")) +
        ", held out " + mm(before->find("heldout_rms_m")) + " -> " + mm(after->find("heldout_rms_m")) + " (with `" +
        text(after->find("effect")) + "`).\n";
  if (const Json* p = r.find("pair"); p && p->members())
    md += "\nThe two best together (" + p->find("effects")->dump(0) + " = " + p->find("values")->dump(0) +
          "): shrinkage " + percent(p->find("shrinkage")) + " diagnosed, " + percent(p->find("heldout_shrinkage")) +
          " held out.\n";
  if (const Json* c = r.find("collinear"); c && c->items() && !c->items()->empty())
    md += "\nIndistinguishable on these records (|cos| of the signatures): " + c->dump(0) + "\n";
  md += "\n" + text(r.find("runs")) + " runs (" + text(r.find("failed_runs")) + " failed), " +
        format_number(r.find("wall_s")->number().value_or(0.0), 3) + " s.\n";
  return md;
}

void run_diagnose(DiagnoseCommand& c) {
  if (c.options.jobs < 1) throw InvalidStudyInput("jobs", "must be >= 1, got " + std::to_string(c.options.jobs));
  diagnosis::check_diagnose_inputs(c.options);  // every input before --out is made
  const fs::path dir = prepare_out_dir(c.options.out, "--out");
  c.options.out = dir.string();
  SignalStopScope signals;
  c.options.stop = SignalStopScope::token_flag();
  if (!c.json) c.options.log = [](const std::string& line) { std::fprintf(stderr, "  %s\n", line.c_str()); };
  const Json report = diagnosis::diagnose(c.options);
  write_file_atomically(dir / "diagnosis.json", report.dump() + "\n");
  write_file_atomically(dir / "report.md", markdown_report(report));
  if (c.json) {
    std::printf("%s\n", report.dump().c_str());
  } else {
    std::printf("%s", markdown_report(report).c_str());
  }
}

}  // namespace

void register_diagnose_command(CLI::App& app) {
  CLI::App* diagnose =
      app.add_subcommand("diagnose", "Sim-to-real gap diagnosis on measured records (records file, YAML)");
  diagnose->require_subcommand(0, 1);
  auto dc = std::make_shared<DiagnoseCommand>();
  diagnose->add_option("records", dc->options.records, "records file (YAML)");
  diagnose->add_option("--effects", dc->options.effects, "effect library (YAML; default: the records file's effects)");
  diagnose->add_option("--set", dc->options.overrides, "override a scene key in every run: dotted.key=value")
      ->allow_extra_args(false);
  diagnose->add_option("--jobs", dc->options.jobs, "worker processes")->capture_default_str();
  diagnose->add_option("--out", dc->options.out, "output directory: diagnosis.json, report.md, runs/");
  diagnose->add_option("--max-calibration-runs", dc->options.max_calibration_runs, "runs of the calibration")
      ->capture_default_str();
  diagnose->add_option("--fit-top", dc->options.fit_top, "effects fitted with the full simulator")
      ->capture_default_str();
  diagnose->add_option("--fit-runs", dc->options.fit_runs, "candidates per fitted effect")->capture_default_str();
  diagnose
      ->add_option("--fit-pair-runs", dc->options.fit_pair_runs,
                   "candidates of the fit of the two best effects together (0: none)")
      ->capture_default_str();
  diagnose
      ->add_option("--explained-shrinkage", dc->options.explained_shrinkage,
                   "held-out shrinkage from which a gap is explained")
      ->capture_default_str();
  diagnose->add_flag("--json", dc->json, "print only JSON on stdout");
  diagnose->callback([diagnose, dc]() {
    if (!diagnose->get_subcommands().empty()) return;
    if (dc->options.records.empty()) throw Error({}, "diagnose: give a records file (or a subcommand: evaluate)");
    if (dc->options.out.empty()) throw Error({}, "--out: required");
    with_flag_names([&] { run_diagnose(*dc); }, {{"max_calibration_runs", "--max-calibration-runs"},
                                                 {"fit_top", "--fit-top"},
                                                 {"fit_runs", "--fit-runs"},
                                                 {"fit_pair_runs", "--fit-pair-runs"},
                                                 {"explained_shrinkage", "--explained-shrinkage"}});
  });
  auto ev = std::make_shared<EvaluateCommand>();
  CLI::App* evaluate = diagnose->add_subcommand(
      "evaluate",
      "The gap of the scene (with --set overrides) on every record of the records file: each aligned (frame, "
      "release, time offset), no model parameter fitted; gap by window, feature and band, noise, onset");
  evaluate->add_option("records", ev->records, "records file (YAML): scene, map, calibrate/diagnose/heldout records")
      ->required();
  evaluate->add_option("--set", ev->overrides, "override a scene key on every record: dotted.key=value (repeatable)")
      ->allow_extra_args(false);
  evaluate->add_option("--role", ev->roles, "only the records of this role: calibrate, diagnose, heldout (repeatable)")
      ->allow_extra_args(false);
  evaluate->add_option("--out", ev->out, "write evaluate.json and <role>_<index>.csv (t, measured, simulated) here");
  evaluate->add_flag("--json", ev->json, "print only JSON on stdout");
  evaluate->callback([ev]() { with_flag_names([&] { run_evaluate(*ev); }, {{"roles", "--role"}}); });
}

}  // namespace cosim::app
