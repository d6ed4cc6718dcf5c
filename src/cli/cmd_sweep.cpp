// `cosim sweep SCENE --grid KEY=VALUES ... [--set k=v ...] --out DIR [--jobs N] [--plots] [--json]`:
// one `cosim run` per case of the grids' Cartesian product (src/scene/sweep_grid.hpp),
// each in DIR/case_NNNN with its own time history, run by the executor
// (src/run/executor.hpp) in up to N worker processes. Results are in case order
// whatever order the workers finish in.
//
// Every case's scene (the scene, --set, then the case's values) is read and checked
// before the first run and before DIR is made: a bad value is one error line naming
// the --grid argument, exit 1, nothing written. A case whose run fails (a guard: exit
// 3; a signal) is a failed case with its exit code and error line, never data; the
// sweep then exits 1 after writing DIR/sweep.json and DIR/sweep.csv. SIGINT / SIGTERM
// stop the sweep: the running cases get SIGTERM and close their files, the rest are
// not started, and the table says so.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "src/cli/commands.hpp"
#include "src/common/json.hpp"
#include "src/common/text.hpp"
#include "src/io/output_files.hpp"
#include "src/run/executor.hpp"
#include "src/run/signal_stop.hpp"
#include "src/scene/parser.hpp"
#include "src/scene/sweep_grid.hpp"

namespace cosim::app {
namespace {

namespace fs = std::filesystem;

struct SweepCommand {
  std::string scene, out;
  std::vector<std::string> grids, overrides;
  int jobs = 1;
  bool plots = false;
  bool json = false;
};

// A CSV cell: quoted when it holds a comma or a quote (RFC 4180).
std::string csv_cell(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char ch : text) quoted += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return quoted + "\"";
}

void run_sweep(const SweepCommand& c) {
  // 1. Every case's scene, before any run and before --out is made.
  std::vector<GridAxis> axes;
  for (const std::string& g : c.grids) axes.push_back(parse_grid_argument(g));
  const std::vector<std::vector<std::string>> cases = grid_cases(axes);
  for (std::size_t i = 0; i < cases.size(); ++i) {
    std::vector<std::string> overrides = c.overrides;
    overrides.insert(overrides.end(), cases[i].begin(), cases[i].end());
    load_scene(c.scene, overrides);
  }
  if (c.jobs < 1) throw Error({}, "--jobs: must be >= 1, got " + std::to_string(c.jobs));
  const fs::path dir = prepare_out_dir(c.out, "--out");

  // 2. One `cosim run` per case.
  const int digits = std::max<int>(4, static_cast<int>(std::to_string(cases.size() - 1).size()));
  auto case_name = [&](std::size_t i) {
    std::string n = std::to_string(i);
    return "case_" + std::string(static_cast<std::size_t>(digits) - std::min<std::size_t>(n.size(), digits), '0') + n;
  };
  std::vector<Job> jobs;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    Job job;
    job.args = {"run", fs::absolute(c.scene).string()};
    if (!c.plots) job.args.insert(job.args.end(), {"--set", "output.plots=false"});
    for (const std::string& o : c.overrides) job.args.insert(job.args.end(), {"--set", o});
    for (const std::string& o : cases[i]) job.args.insert(job.args.end(), {"--set", o});
    job.args.insert(job.args.end(), {"--out", (dir / case_name(i)).string(), "--json", "--quiet"});
    jobs.push_back(std::move(job));
  }
  const ProcessExecutor executor(c.jobs);
  SignalStopScope signals;
  std::size_t done = 0;
  const std::vector<JobResult> results = executor.run(
      jobs,
      [&](std::size_t i, const JobResult& r) {
        ++done;
        if (!c.json)
          std::fprintf(stderr, "  [%zu/%zu] %s %s: %s (%.1f s)\n", done, cases.size(), case_name(i).c_str(),
                       join(cases[i], " ").c_str(),
                       r.exit_code == 0 ? "completed" : ("exit " + std::to_string(r.exit_code)).c_str(), r.wall_s);
      },
      SignalStopScope::token_flag());

  // 3. The table.
  Json::Array rows;
  int completed = 0, failed = 0, not_run = 0;
  std::vector<std::string> columns;  // scalar summary keys, in first-seen order
  std::set<std::string> seen;
  std::vector<std::optional<Json>> summaries;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const JobResult& r = results[i];
    Json row = Json::object();
    row.set("case", static_cast<long>(i)).set("dir", (dir / case_name(i)).string());
    Json values = Json::object();
    for (const std::string& o : cases[i]) values.set(o.substr(0, o.find('=')), o.substr(o.find('=') + 1));
    row.set("values", values).set("exit_code", r.exit_code).set("wall_s", r.wall_s);
    std::optional<Json> summary = r.started ? json_from_text(r.out) : std::nullopt;
    const bool ok = r.started && r.exit_code == 0 && summary;
    row.set("status", !r.started ? "not_run" : ok ? "completed" : "failed");
    if (!r.started)
      ++not_run;
    else if (ok)
      ++completed;
    else
      ++failed;
    if (r.started && !ok) row.set("error", last_nonempty_line(r.err));
    if (summary) row.set("summary", *summary);
    rows.push_back(row);
    summaries.push_back(ok ? summary : std::nullopt);
  }
  Json grid = Json::object();
  for (const GridAxis& a : axes) grid.set(a.key, Json::array_of(a.values));
  Json out = Json::object();
  out.set("scene", c.scene)
      .set("grid", grid)
      .set("overrides", Json::array_of(c.overrides))
      .set("jobs", c.jobs)
      .set("cases", Json(std::move(rows)))
      .set("completed", completed)
      .set("failed", failed)
      .set("not_run", not_run)
      .set("out", dir.string());
  // sweep.csv: the case, its grid values, status and the summaries' scalar members.
  for (const auto& summary : summaries)
    if (summary && summary->members())
      for (const auto& [key, value] : *summary->members())
        if (value.scalar_text() && seen.insert(key).second) columns.push_back(key);
  std::string csv = "case";
  for (const GridAxis& a : axes) csv += "," + csv_cell(a.key);
  csv += ",status,exit_code";
  for (const std::string& k : columns) csv += "," + csv_cell(k);
  csv += "\n";
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const JobResult& r = results[i];
    csv += std::to_string(i);
    for (const std::string& o : cases[i]) csv += "," + csv_cell(o.substr(o.find('=') + 1));
    csv += std::string(",") +
           (!r.started     ? "not_run"
            : summaries[i] ? "completed"
                           : "failed") +
           "," + std::to_string(r.exit_code);
    for (const std::string& k : columns) {
      std::string cell;
      if (summaries[i] && summaries[i]->members())
        for (const auto& [key, value] : *summaries[i]->members())
          if (key == k) cell = value.scalar_text().value_or("");
      csv += "," + csv_cell(cell);
    }
    csv += "\n";
  }
  write_file_atomically(dir / "sweep.csv", csv);
  write_file_atomically(dir / "sweep.json", out.dump() + "\n");
  if (c.json)
    std::printf("%s\n", out.dump().c_str());
  else
    std::printf("%zu cases: %d completed, %d failed, %d not run; wrote %s\n", cases.size(), completed, failed, not_run,
                (dir / "sweep.json").string().c_str());
  if (const int s = SignalStopScope::token_flag()->load(); s != 0)
    throw Error({}, std::string("sweep stopped by ") + signal_name(s) + ": " + std::to_string(not_run) +
                        " cases not run (sweep.json lists them)");
  if (failed > 0)
    throw Error({}, std::to_string(failed) + " of " + std::to_string(cases.size()) +
                        " cases failed (sweep.json gives each one's exit code and error)");
}

}  // namespace

void register_sweep_command(CLI::App& app) {
  auto c = std::make_shared<SweepCommand>();
  CLI::App* cmd = app.add_subcommand(
      "sweep", "Run a scene once per case of a parameter grid, in parallel worker processes; a table of summaries");
  cmd->add_option("scene", c->scene, "scene file (YAML)")->required();
  cmd->add_option("--grid", c->grids, "KEY=[v1,v2,...] (a YAML flow list) or KEY=v1,v2 (repeatable: the product)")
      ->required()
      ->allow_extra_args(false);
  cmd->add_option("--set", c->overrides, "override a scene key in every case: dotted.key=value (repeatable)")
      ->allow_extra_args(false);
  cmd->add_option("--out", c->out, "output directory: case_NNNN/ per case, sweep.json, sweep.csv")->required();
  cmd->add_option("--jobs", c->jobs, "worker processes (default 1)")->capture_default_str();
  cmd->add_flag("--plots", c->plots, "draw each case's plots (off by default: output.plots=false per case)");
  cmd->add_flag("--json", c->json, "print the table as JSON on stdout");
  cmd->callback([c]() { run_sweep(*c); });
}

}  // namespace cosim::app
