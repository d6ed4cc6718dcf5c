// `cosim impulse`: the paper's finger impulse test (Sec. III, Fig. 8) as a preset of
// the impulse scene (src/studies/impulse_preset.hpp: scenes/finger_impulse_4p5in.yaml
// with the values of these flags). A finger clamped at its root, with the sensor magnet
// as a point mass on the tip centre node, is struck on that node by a half-sine force
// pulse along -y. It runs through the same path as `cosim run` (src/studies/scene_run.hpp):
// OUT/impulse.h5 (time history: probes tip, stress, energy), OUT/impulse.xdmf and
// OUT/impulse_fields.h5 (fields), the run plots, and the run summary on stdout.
#include <cstdio>
#include <memory>
#include <string>

#include "src/cli/commands.hpp"
#include "src/cli/study_flags.hpp"
#include "src/run/signal_stop.hpp"
#include "src/studies/impulse_preset.hpp"
#include "src/studies/scene_run.hpp"

namespace cosim::app {
namespace {

struct Output {
  SceneRunOptions run;
  bool json = false, quiet = false;
};

void run_impulse(const ImpulsePresetOptions& o, Output output) {
  const SceneSpec spec = with_flag_names([&] { return impulse_scene(o); });
  output.run.progress = !output.quiet;
  SignalStopScope signals;  // SIGINT / SIGTERM / SIGHUP stop the run as in `cosim run`
  output.run.signal_flag = SignalStopScope::token_flag();
  const SceneRunResult r = run_scene(spec, output.run);
  if (output.json) {
    std::printf("%s\n", scene_run_summary(spec, r, spec.source_name).dump().c_str());
    return;
  }
  const RunStatistics& s = r.statistics;
  std::printf("%s: %ld steps (dt %.3g s) to t = %.4g s in %.2f s wall; energy error %.2g, hourglass/internal %.3f\n",
              spec.description.c_str(), static_cast<long>(s.steps), s.initial_dt_s, r.sim_time_s, r.wall_s,
              s.energy_error(), s.hourglass_ratio());
  std::printf("wrote %s\n", r.file.string().c_str());
}

}  // namespace

void register_impulse_command(CLI::App& app) {
  auto o = std::make_shared<ImpulsePresetOptions>();
  auto run = std::make_shared<Output>();
  run->run.out = "out/impulse";
  run->run.stem = "impulse";
  run->run.out_setting = "--out";
  CLI::App* cmd = app.add_subcommand(
      "impulse",
      "Finger impulse test (the impulse scene as a preset): clamped finger, tip magnet, half-sine pulse "
      "on the tip centre node; runs like `cosim run` (HDF5 time history, XDMF fields, plots, summary)");
  cmd->footer(
      "The scene is scenes/finger_impulse_4p5in.yaml with these values; `cosim run` of that file with\n"
      "--set gives the same run. Outputs: OUT/impulse.h5, OUT/impulse.xdmf + OUT/impulse_fields.h5.");
  cmd->add_option("--length-in", o->length_in, "finger length (inches; paper: 3, 4.5, 6, 8)")->capture_default_str();
  cmd->add_option("--model", o->model, "finger model: SM-A, SM-B, SM-C or DM")->capture_default_str();
  cmd->add_option("--E", o->E, "Young's modulus (Pa)")->capture_default_str();
  cmd->add_option("--nu", o->nu, "Poisson's ratio (-)")->capture_default_str();
  cmd->add_option("--rho", o->rho, "density (kg/m^3)")->capture_default_str();
  cmd->add_option("--alpha", o->alpha, "mass-proportional Rayleigh damping (1/s)")->capture_default_str();
  cmd->add_option("--beta", o->beta, "stiffness-proportional Rayleigh damping (s)")->capture_default_str();
  cmd->add_option("--impulse", o->impulse, "impulse on the tip centre node (N s), along -y")->capture_default_str();
  cmd->add_option("--pulse-ms", o->pulse_ms, "half-sine pulse duration (ms)")->capture_default_str();
  cmd->add_option("--duration", o->duration, "simulated time (s)")->capture_default_str();
  cmd->add_option("--magnet-mass", o->magnet_mass, "tip point mass (kg)")->capture_default_str();
  cmd->add_option("--hourglass", o->hourglass, "hex hourglass stiffness coefficient (-)")->capture_default_str();
  cmd->add_option("--sample-every", o->sample_every, "time-history sampling interval (s)")->capture_default_str();
  cmd->add_option("--fields-every", o->fields_every, "field snapshot interval (s), 0 = none")->capture_default_str();
  cmd->add_option("--threads", o->threads, "threads for the element loops")->capture_default_str();
  cmd->add_option("--out", run->run.out, "output directory, or FILE.h5 (as `cosim run --out`)")->capture_default_str();
  cmd->add_flag("--json", run->json, "print the run summary as JSON on stdout");
  cmd->add_flag("--quiet", run->quiet, "no progress bar");
  cmd->callback([o, run]() { run_impulse(*o, *run); });
}

}  // namespace cosim::app
