// `cosim run SCENE [--set key=value ...] [--out DIR] [--restart FILE [--allow-thread-change]]
// [--json] [--quiet]`: runs a scene
// file (src/scene/parser.hpp) through src/studies/scene_run.hpp, which says what it writes.
// A bad scene or --set leaves nothing behind (one error line, exit 1). A progress bar
// on stderr (terminals only; --quiet turns it off) and a summary on stdout: text, or
// JSON with --json (scene_run_summary: steps, dt_s, energy_error = max |balance error|
// over the run / the run's largest energy, hourglass_ratio = peak hourglass / peak
// internal energy, max_penetration_mm, contact impulses = time integrals of the normal
// force, ...).
// Stops (README "Failure modes"): a run guard ends the run with its one-line error and
// exit 3 (the summary, completed: false, still printed); SIGINT / SIGTERM / SIGHUP stop
// it at the next step, with one line saying what became of the files, and exit 130 /
// 143 / 129.
// --restart FILE resumes from a checkpoint (output.checkpoint_every_s; README
// "Checkpoint and restart"): a checkpoint that is not one, is damaged, of another
// version, of another structure or thread count is one error line, exit 1, no files.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "src/cli/commands.hpp"
#include "src/run/signal_stop.hpp"
#include "src/scene/parser.hpp"
#include "src/studies/scene_run.hpp"

namespace cosim::app {
namespace {

namespace fs = std::filesystem;

struct RunOptions {
  std::string scene;
  std::vector<std::string> overrides;
  std::string out = "out";
  bool json = false;
  bool quiet = false;
  std::string restart;
  bool allow_thread_change = false;
};

void print_summary(const SceneSpec& spec, const SceneRunResult& r, const std::string& scene) {
  const RunStatistics& s = r.statistics;
  std::printf(
      "%s: %ld steps (dt %.3g s) to t = %.4g s in %.2f s wall; energy error %.2g, hourglass/internal %.3f, "
      "max penetration %.3g mm\n",
      scene.c_str(), static_cast<long>(s.steps), s.initial_dt_s, r.sim_time_s, r.wall_s, s.energy_error(),
      s.hourglass_ratio(), s.max_penetration_m * 1e3);
  for (std::size_t c = 0; c < spec.contacts.size(); ++c)
    std::printf("  contact %s%s%s-%s: impulse %.4g N s, peak normal force %.4g N\n", spec.contacts[c].name.c_str(),
                spec.contacts[c].name.empty() ? "" : " ", spec.contacts[c].pair[0].c_str(),
                spec.contacts[c].pair[1].c_str(), s.contact_impulse_Ns[c], s.peak_normal_force_N[c]);
  if (s.has_lift)
    std::printf("  lift: max %.3g mm, %.3g s above %.3g mm (%.3g to %.3g s)\n", s.lift_max_m * 1e3, s.lift_duration_s,
                spec.analysis.lift->threshold_m * 1e3, s.lift_start_s, s.lift_end_s);
  if (!spec.analysis.release_contacts.empty()) std::printf("  release: %.4g s\n", s.release_time_s);
  if (s.has_rest) {
    const auto& rest = *spec.analysis.rest;
    std::printf("  rest on %s (weight %.4g N, within %.3g %%): ", rest.support.c_str(), s.rest_weight_N,
                100.0 * rest.tolerance);
    if (s.rest_steady_from_start_s > 0.0)
      std::printf("from t = 0 to %.4g s", s.rest_steady_from_start_s);
    else
      std::printf("not at t = 0");
    if (s.rest_from_s < 0.0)
      std::printf("; not at the end\n");
    else if (!spec.analysis.release_contacts.empty() && s.release_time_s >= 0.0)
      std::printf("; from %.4g s to the end (%.3g s after release)\n", s.rest_from_s,
                  std::max(0.0, s.rest_from_s - s.release_time_s));
    else
      std::printf("; from %.4g s to the end\n", s.rest_from_s);
  }
  for (std::size_t b = 0; b < r.fe_bodies.size(); ++b)
    if (r.added_mass_fraction[b] > 0.0)
      std::printf("  mass scaling: %s +%.3g %% mass\n", r.fe_bodies[b].c_str(), 100.0 * r.added_mass_fraction[b]);
  if (!r.completed) std::printf("  stopped at t = %.6g s: %s\n", r.sim_time_s, r.stop_reason.c_str());
  if (r.files_kept) std::printf("wrote %s%s\n", r.file.string().c_str(), r.completed ? "" : " (incomplete)");
}

void run_command(const RunOptions& o) {
  const SceneSpec spec = load_scene(o.scene, o.overrides);
  SceneRunOptions options;
  options.out = o.out;
  options.stem = fs::path(o.scene).stem().string();
  options.progress = !o.quiet;
  options.out_setting = "--out";
  options.restart = o.restart;
  options.allow_thread_change = o.allow_thread_change;
  options.restart_setting = "--restart";
  SignalStopScope signals;
  options.signal_flag = SignalStopScope::token_flag();
  auto summary = [&](const SceneRunResult& result) {
    if (o.json)
      std::printf("%s\n", scene_run_summary(spec, result, o.scene).dump().c_str());
    else
      print_summary(spec, result, o.scene);
    std::fflush(stdout);
  };
  try {
    summary(run_scene(spec, options));
  } catch (const RunStoppedError& stopped) {
    summary(stopped.result());
    throw;
  }
}

}  // namespace

void register_run_command(CLI::App& app) {
  auto o = std::make_shared<RunOptions>();
  CLI::App* cmd = app.add_subcommand("run",
                                     "Run a scene file: co-simulation of FE and rigid bodies with contact; "
                                     "time history (HDF5), field snapshots and a summary");
  cmd->add_option("scene", o->scene, "scene file (YAML)")->required();
  cmd->add_option("--set", o->overrides, "override a scene key: dotted.key=value (repeatable)")
      ->allow_extra_args(false);
  cmd->add_option("--out", o->out, "output directory, or FILE.h5: the time history's path (fields and plots beside it)")
      ->capture_default_str();
  cmd->add_option("--restart", o->restart,
                  "resume from a checkpoint (output.checkpoint_every_s): the scene (with --set) must have its "
                  "structure; the run goes on to simulation.end_time_s");
  cmd->add_flag("--allow-thread-change", o->allow_thread_change,
                "with --restart: accept a checkpoint written with another simulation.threads (bit for bit only where "
                "results do not depend on the thread count)");
  cmd->add_flag("--json", o->json, "print the summary as JSON on stdout");
  cmd->add_flag("--quiet", o->quiet, "no progress bar");
  cmd->callback([o]() { run_command(*o); });
}

}  // namespace cosim::app
