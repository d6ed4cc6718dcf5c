// `cosim damping critical|fit`: damping identification on explicit runs of a scene
// (src/studies/damping.hpp).
//
//   cosim damping critical --scene S [--set k=v ...] [--body B] [--probe P] [--json]
//     alpha_cr by bracketing and bisection (criterion in src/studies/damping.hpp).
//   cosim damping fit --scene S --measured DATA.csv --map MAP.yaml [--fit alpha,E,t0]
//                     [--validate-on OTHER.csv --validate-set k=v ...] [--out DIR] [--json]
//     least-squares fit of the probe named by the map to the measured channel.
//
// Inputs (scene, overrides, map, CSV) are all read and checked before the first run
// and before any file is written; files under --out are written whole at the end.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "fe/error.hpp"
#include "src/cli/commands.hpp"
#include "src/cli/study_flags.hpp"
#include "src/common/json.hpp"
#include "src/io/output_files.hpp"
#include "src/scene/parser.hpp"
#include "src/studies/damping.hpp"

namespace cosim::app {
namespace {

namespace fs = std::filesystem;
using std::numbers::pi;

struct CriticalCommand {
  std::string scene;
  std::vector<std::string> overrides;
  CriticalOptions options;
  bool json = false;
};

struct FitCommand {
  std::string scene, measured, map, fit = "alpha", validate_on, out;
  std::vector<std::string> overrides, validate_overrides;
  FitOptions options;
  bool no_interval = false;
  bool json = false;
};

// Numbers that cannot be read are JSON null (Json writes non-finite numbers so).
double or_nan(double v, const std::string& reason) { return reason.empty() ? v : std::nan(""); }

void run_critical(const CriticalCommand& c) {
  const SceneSpec spec = load_scene(c.scene, c.overrides);
  const ProbeChoice choice = choose_probe(spec, c.options.body, c.options.probe);
  const CriticalResult r = critical_alpha(spec, c.options, [&](const CriticalRun& run) {
    if (!c.json)
      std::fprintf(stderr, "  alpha %9.3f 1/s: %s (overshoot %.3g of the %.3g mm peak, %.3f s simulated)\n", run.alpha,
                   run.oscillatory ? "oscillatory    " : "not oscillatory", run.overshoot, run.peak_m * 1e3,
                   run.end_time_s);
  });
  Json::Array list;
  for (const CriticalRun& run : r.runs) {
    Json j = Json::object();
    j.set("alpha", run.alpha)
        .set("oscillatory", run.oscillatory)
        .set("overshoot", run.overshoot)
        .set("peak_m", run.peak_m)
        .set("end_time_s", run.end_time_s)
        .set("steps", static_cast<long>(run.steps));
    list.push_back(j);
  }
  Json out = Json::object();
  out.set("scene", c.scene)
      .set("body", spec.fe_bodies[static_cast<std::size_t>(choice.body)].name)
      .set("probe", spec.probes[choice.probe].name)
      .set("alpha_cr", r.alpha_cr)
      .set("omega1", r.omega1)
      .set("f1_hz", r.omega1 / (2.0 * pi))
      .set("two_omega1", 2.0 * r.omega1)
      .set("alpha_cr_over_two_omega1", r.alpha_cr / (2.0 * r.omega1))
      .set("bracket", Json::array_of(std::vector<double>{r.bracket_low, r.bracket_high}))
      .set("tolerance", c.options.relative_tolerance)
      .set("threshold", c.options.threshold)
      .set("periods", c.options.periods)
      .set("run_length_s", r.run_length_s)
      .set("sdof_detectable_zeta", r.sdof_detectable_zeta)
      .set("runs", static_cast<long>(r.runs.size()))
      .set("run_log", Json(std::move(list)));
  if (c.json) {
    std::printf("%s\n", out.dump().c_str());
  } else {
    std::printf(
        "alpha_cr = %.4g 1/s (bracket [%.4g, %.4g], %zu runs); omega1 = %.4g rad/s (%.3f Hz), "
        "alpha_cr / (2 omega1) = %.3f\n",
        r.alpha_cr, r.bracket_low, r.bracket_high, r.runs.size(), r.omega1, r.omega1 / (2.0 * pi),
        r.alpha_cr / (2.0 * r.omega1));
  }
}

Json ring_down_pair(const ComparedRecord& c) {
  const RingDown& s = c.simulated_ring_down;
  const RingDown& m = c.measured_ring_down;
  Json j = Json::object();
  j.set("rms_m", c.rms_m)
      .set("t0_s", c.t0_s)
      .set("freq_hz_sim", or_nan(s.frequency_hz, s.frequency_not_applicable))
      .set("freq_hz_meas", or_nan(m.frequency_hz, m.frequency_not_applicable))
      .set("static_m_sim", s.static_m)
      .set("static_m_meas", m.static_m)
      .set("zeta_sim", or_nan(s.zeta, s.zeta_not_applicable))
      .set("zeta_meas", or_nan(m.zeta, m.zeta_not_applicable));
  if (!s.frequency_not_applicable.empty()) j.set("freq_sim_not_applicable", s.frequency_not_applicable);
  if (!m.frequency_not_applicable.empty()) j.set("freq_meas_not_applicable", m.frequency_not_applicable);
  if (!s.zeta_not_applicable.empty()) j.set("zeta_sim_not_applicable", s.zeta_not_applicable);
  if (!m.zeta_not_applicable.empty()) j.set("zeta_meas_not_applicable", m.zeta_not_applicable);
  if (m.frequency_hz > 0.0 && s.frequency_hz > 0.0) j.set("freq_error", s.frequency_hz / m.frequency_hz - 1.0);
  if (m.static_m > 0.0) j.set("static_error", s.static_m / m.static_m - 1.0);
  if (m.zeta > 0.0 && s.zeta > 0.0) j.set("zeta_error", s.zeta / m.zeta - 1.0);
  return j;
}

void run_fit(FitCommand& c) {
  // 1. Every input, before the first run.
  c.options.parameters = parse_fit_parameters(c.fit);
  c.options.confidence_interval = !c.no_interval;
  const ChannelMap map = load_channel_map(c.map);
  const SceneSpec spec = load_scene(c.scene, c.overrides);
  const ProbeChoice choice =
      choose_probe(spec, c.options.body, map.channel_probe, map.channel_probe_where + ": channel.probe");
  const MeasuredChannel record = read_measured_channel(c.measured, map);
  std::optional<SceneSpec> validation_spec;
  std::optional<MeasuredChannel> validation_record;
  if (!c.validate_on.empty()) {
    std::vector<std::string> overrides = c.overrides;
    overrides.insert(overrides.end(), c.validate_overrides.begin(), c.validate_overrides.end());
    validation_spec = load_scene(c.scene, overrides);
    choose_probe(*validation_spec, c.options.body, map.channel_probe, map.channel_probe_where + ": channel.probe");
    validation_record = read_measured_channel(c.validate_on, map);
  } else if (!c.validate_overrides.empty()) {
    throw fe::InvalidParameter("--validate-set", "needs --validate-on");
  }
  fs::path dir;
  if (!c.out.empty()) dir = prepare_out_dir(c.out, "--out");

  // 2. The fit.
  const FitResult r = fit_damping(spec, choice.probe, record, c.options, validation_spec ? &*validation_spec : nullptr,
                                  validation_record ? &*validation_record : nullptr, [&](const FitProgress& p) {
                                    if (!c.json)
                                      std::fprintf(stderr,
                                                   "  [%s %3d] alpha %.5g 1/s, beta %.3g s, E %.6g Pa, t0 %+.4f s: "
                                                   "rms %.4g mm\n",
                                                   p.stage, p.evaluation, p.alpha, p.beta, p.E, p.t0_s, p.rms_m * 1e3);
                                  });

  // 3. Report.
  const RingDown& meas = r.fit.measured_ring_down;
  std::vector<std::string> names;
  for (FitParameter p : r.fitted) names.emplace_back(to_string(p));
  Json log_dec = Json::object();
  if (meas.zeta_not_applicable.empty() && meas.frequency_not_applicable.empty()) {
    // For a mass-proportional model zeta = alpha / (2 omega): alpha = 2 zeta omega.
    log_dec.set("zeta", meas.zeta)
        .set("freq_hz", meas.frequency_hz)
        .set("alpha_equivalent", 2.0 * meas.zeta * 2.0 * pi * meas.frequency_hz);
  } else {
    log_dec.set("not_applicable",
                meas.zeta_not_applicable.empty() ? meas.frequency_not_applicable : meas.zeta_not_applicable);
  }
  Json out = Json::object();
  out.set("scene", c.scene)
      .set("measured", c.measured)
      .set("probe", map.channel_probe)
      .set("fitted", Json::array_of(names))
      .set("alpha", r.alpha)
      .set("beta", r.beta)
      .set("E", r.E)
      .set("t0_s", r.t0_s)
      .set("rms_m", r.fit.rms_m)
      .set("rss_m2", r.rss_m2)
      .set("samples", static_cast<long>(r.samples));
  if (r.ci_high > 0.0) {
    Json ci = Json::object();
    ci.set("low", r.ci_low)
        .set("high", r.ci_high)
        .set("confidence", c.options.confidence)
        .set("method",
             "profile of the misfit in alpha (other physical parameters at their optimum, t0 re-optimised): "
             "RSS <= RSS_min (1 + chi2_1(confidence) / (n_eff - k)), n_eff = 3 n (1 - r1) / (1 + r1)")
        .set("rss_threshold_m2", r.rss_threshold_m2)
        .set("effective_samples", r.effective_samples)
        .set("lag1_autocorrelation", r.lag1_autocorrelation);
    out.set("alpha_ci", ci);
  }
  out.set("omega1", r.omega1)
      .set("zeta1", r.zeta1)
      .set("class", r.zeta1 < 1.0 ? "underdamped" : "overdamped")
      .set("log_decrement", log_dec)
      .set("fit_record", ring_down_pair(r.fit))
      .set("release_time_s", record.release_time_s)
      .set("frame_fit_rms_m", record.frame_fit_rms_m);
  if (record.gravity_in_scene) {
    const auto& g = *record.gravity_in_scene;
    out.set("gravity_direction_scene", Json::array_of(std::vector<double>{g.x(), g.y(), g.z()}));
  }
  if (r.validation) {
    Json v = ring_down_pair(*r.validation);
    v.set("measured", c.validate_on)
        .set("overrides", Json::array_of(c.validate_overrides))
        .set("release_time_s", validation_record->release_time_s);
    out.set("validation", v);
  }
  out.set("evaluations", r.evaluations).set("failed_evaluations", r.failed_evaluations);
  if (r.failed_evaluations > 0) out.set("last_failure", r.last_failure);

  if (!dir.empty()) {
    write_file_atomically(dir / "fit.csv", compared_csv(r.fit));
    if (r.validation) write_file_atomically(dir / "validation.csv", compared_csv(*r.validation));
    write_file_atomically(dir / "fit.json", out.dump() + "\n");
    const std::string note = run_plots("damping_fit", dir);
    if (!note.empty()) std::fprintf(stderr, "cosim damping fit: plots skipped: %s\n", note.c_str());
    out.set("out", dir.string());
  }
  if (c.json) {
    std::printf("%s\n", out.dump().c_str());
  } else {
    std::printf("alpha = %.4g 1/s", r.alpha);
    if (r.ci_high > 0.0)
      std::printf(" (%.0f%% interval [%.4g, %.4g])", 100 * c.options.confidence, r.ci_low, r.ci_high);
    std::printf(", beta = %.3g s, E = %.6g Pa, t0 = %+.4f s: rms %.3f mm over %zu samples; zeta1 = %.3f (%s)\n", r.beta,
                r.E, r.t0_s, r.fit.rms_m * 1e3, r.samples, r.zeta1, r.zeta1 < 1.0 ? "underdamped" : "overdamped");
    auto line = [](const char* what, const ComparedRecord& cr) {
      const RingDown& s = cr.simulated_ring_down;
      const RingDown& m = cr.measured_ring_down;
      std::printf(
          "%s: rms %.3f mm; frequency %.3f / %.3f Hz, static %.2f / %.2f mm, zeta %.4f / %.4f "
          "(simulated / measured)\n",
          what, cr.rms_m * 1e3, s.frequency_hz, m.frequency_hz, s.static_m * 1e3, m.static_m * 1e3, s.zeta, m.zeta);
    };
    line("fit record", r.fit);
    if (r.validation) line("validation", *r.validation);
  }
}

}  // namespace

void register_damping_command(CLI::App& app) {
  CLI::App* damping = app.add_subcommand("damping", "Damping identification: critical alpha, fit to measured data");
  damping->require_subcommand(1);

  auto cr = std::make_shared<CriticalCommand>();
  CLI::App* critical = damping->add_subcommand(
      "critical",
      "alpha_cr: the mass-proportional Rayleigh coefficient between oscillatory and non-oscillatory "
      "free response of the scene's probe (bracketing and bisection on explicit runs)");
  critical->add_option("--scene", cr->scene, "scene file (YAML): a free vibration (initial velocity, no gravity)")
      ->required();
  critical->add_option("--set", cr->overrides, "override a scene key: dotted.key=value (repeatable)")
      ->allow_extra_args(false);
  critical->add_option("--body", cr->options.body, "FE body (default: the only one)");
  critical->add_option("--probe", cr->options.probe, "displacement probe (default: the body's finger_tip probe)");
  critical
      ->add_option("--threshold", cr->options.threshold, "overshoot beyond which a run is oscillatory (- of the peak)")
      ->capture_default_str();
  critical->add_option("--periods", cr->options.periods, "run length in periods of mode 1")->capture_default_str();
  critical->add_option("--tolerance", cr->options.relative_tolerance, "final bracket width relative to alpha_cr")
      ->capture_default_str();
  critical->add_flag("--json", cr->json, "print only JSON on stdout");
  critical->callback([cr]() { with_flag_names([&] { run_critical(*cr); }, {{"relative_tolerance", "--tolerance"}}); });

  auto fc = std::make_shared<FitCommand>();
  CLI::App* fit = damping->add_subcommand(
      "fit", "Fit alpha (and beta, E, a time offset) so that the scene's probe follows a measured channel");
  fit->add_option("--scene", fc->scene, "scene file (YAML)")->required();
  fit->add_option("--set", fc->overrides, "override a scene key (fit and validation): dotted.key=value")
      ->allow_extra_args(false);
  fit->add_option("--measured", fc->measured, "measured record (CSV)")->required();
  fit->add_option("--map", fc->map, "channel map (YAML): columns, probe, frame, release")->required();
  fit->add_option("--fit", fc->fit, "parameters to fit: alpha, beta, E, t0 (comma-separated)")->capture_default_str();
  fit->add_option("--validate-on", fc->validate_on, "a second record to predict with the fitted model (CSV)");
  fit->add_option("--validate-set", fc->validate_overrides, "scene override for the validation run: dotted.key=value")
      ->allow_extra_args(false);
  fit->add_option("--max-evals", fc->options.max_evaluations, "explicit runs for the fit itself")
      ->capture_default_str();
  fit->add_option("--sample-every", fc->options.sample_every_s, "simulated probe sampling (s)")->capture_default_str();
  fit->add_option("--t0-max", fc->options.bounds.t0_max_s, "bound on |t0| (s)")->capture_default_str();
  fit->add_option("--confidence", fc->options.confidence, "of the interval on alpha")->capture_default_str();
  fit->add_flag("--no-interval", fc->no_interval, "skip the profile interval on alpha (saves about 12 runs)");
  fit->add_option("--body", fc->options.body, "FE body (default: the probe's)");
  fit->add_option("--out", fc->out, "write fit.csv, validation.csv, fit.json and fit.png here");
  fit->add_flag("--json", fc->json, "print only JSON on stdout");
  fit->callback([fc]() {
    with_flag_names([&] { run_fit(*fc); }, {{"parameters", "--fit"},
                                            {"sample_every_s", "--sample-every"},
                                            {"max_evaluations", "--max-evals"},
                                            {"t0_max_s", "--t0-max"}});
  });
}

}  // namespace cosim::app
