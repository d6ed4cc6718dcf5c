#include "src/studies/damping.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <stdexcept>
#include <tuple>

#include "fe/modal.hpp"
#include "src/common/text.hpp"
#include "src/model/model_error.hpp"
#include "src/run/probe_sampler.hpp"
#include "src/run/run_guards.hpp"
#include "src/run/scene_runtime.hpp"
#include "src/run/stop_token.hpp"
#include "src/studies/nelder_mead.hpp"
#include "src/studies/record_comparison.hpp"
#include "src/studies/study_input.hpp"

namespace cosim::app {

namespace {

using std::numbers::pi;

std::string fe_body_names(const SceneSpec& spec) {
  std::string s;
  for (const auto& b : spec.fe_bodies) s += (s.empty() ? "" : ", ") + b.name;
  return s.empty() ? "none" : s;
}

bool is_displacement_probe(const ProbeSpec& p) { return p.kind == ProbeKind::Point || p.kind == ProbeKind::FingerTip; }

double norm3(const std::array<double, 3>& u) { return std::hypot(u[0], u[1], u[2]); }

// Two-sided standard normal quantile z with P(|Z| <= z) = p, by bisection on erf
// (P(|Z| <= z) = erf(z / sqrt 2)); the chi-square(1) quantile is z^2.
double chi_square_1_quantile(double p) {
  double lo = 0.0, hi = 40.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (std::erf(mid / std::sqrt(2.0)) < p ? lo : hi) = mid;
  }
  const double z = 0.5 * (lo + hi);
  return z * z;
}

}  // namespace

ProbeChoice choose_probe(const SceneSpec& spec, const std::string& body, const std::string& probe,
                         const std::string& probe_where) {
  ProbeChoice c;
  int body_index = -1;
  if (!body.empty()) {
    for (std::size_t i = 0; i < spec.fe_bodies.size(); ++i)
      if (spec.fe_bodies[i].name == body) body_index = static_cast<int>(i);
    if (body_index < 0)
      throw InvalidStudyInput("body", "no FE body \"" + body + "\" (the scene has: " + fe_body_names(spec) + ")");
  }
  if (!probe.empty()) {
    std::string names;
    for (std::size_t p = 0; p < spec.probes.size(); ++p) {
      const ProbeSpec& ps = spec.probes[p];
      if (is_displacement_probe(ps)) names += (names.empty() ? "" : ", ") + ps.name;
      if (ps.name != probe) continue;
      if (!is_displacement_probe(ps))
        throw InvalidStudyInput(probe_where, "probe \"" + probe + "\" is a " + to_string(ps.kind) +
                                                 " probe, not a displacement (point or finger_tip) probe");
      const FeBodySpec* b = spec.find_fe_body(ps.body);
      if (!b) throw InvalidStudyInput(probe_where, "probe \"" + probe + "\" is on \"" + ps.body + "\", not an FE body");
      const int index = static_cast<int>(b - spec.fe_bodies.data());
      if (body_index >= 0 && index != body_index)
        throw InvalidStudyInput(probe_where,
                                "probe \"" + probe + "\" is on body \"" + ps.body + "\", not on body \"" + body + "\"");
      c.body = index;
      c.probe = p;
      return c;
    }
    throw InvalidStudyInput(probe_where, "the scene has no probe \"" + probe +
                                             "\" (its displacement probes: " + (names.empty() ? "none" : names) + ")");
  }
  if (body_index < 0) {
    if (spec.fe_bodies.size() != 1)
      throw InvalidStudyInput("body", "the scene has " + std::to_string(spec.fe_bodies.size()) + " FE bodies (" +
                                          fe_body_names(spec) + "); name one");
    body_index = 0;
  }
  c.body = body_index;
  const std::string& name = spec.fe_bodies[static_cast<std::size_t>(body_index)].name;
  for (ProbeKind kind : {ProbeKind::FingerTip, ProbeKind::Point})
    for (std::size_t p = 0; p < spec.probes.size(); ++p)
      if (spec.probes[p].kind == kind && spec.probes[p].body == name) {
        c.probe = p;
        return c;
      }
  throw InvalidStudyInput("probe", "body \"" + name + "\" has no finger_tip or point probe; add one to the scene");
}

ProbeHistory simulate_probe(SceneSpec spec, std::size_t probe, double end_time_s, double every_s,
                            const std::function<bool(double, const std::array<double, 3>&)>& keep_going) {
  spec.simulation.end_time_s = end_time_s;
  spec.output.fields.every_s = 0.0;
  SceneRuntime runtime(spec);
  // The run layer's probe record: the first step end at or after each multiple of
  // every_s (src/run/sample_clock.hpp); `keep_going` false stops after that step.
  ProbeSampler sampler(probe, every_s, end_time_s, keep_going);
  // The run guards (src/run/run_guards.hpp) as in `cosim run`: a run that goes wrong
  // is an error, never a record to compare.
  check_added_mass(runtime.model());
  RunGuardObserver guards(runtime.model());
  RunObserver* const observers[] = {&guards, &sampler};
  StopToken stop;
  const auto wall_start = std::chrono::steady_clock::now();
  runtime.run(observers, stop);
  if (const RunGuardError* error = guards.error()) throw *error;
  ProbeHistory h;
  ProbeRecord record = sampler.take_record();
  h.time_s = std::move(record.time_s);
  h.displacement_m = std::move(record.values);
  h.steps = runtime.simulation().step_count();
  h.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return h;
}

double first_bending_omega(const SceneSpec& spec, int body) {
  SceneRuntime runtime(spec);
  const fe::ModalResult modes = fe::compute_modes(runtime.fe_model(body), 6);
  for (std::size_t m = 0; m < modes.kinds.size(); ++m)
    if (modes.kinds[m] == fe::ModeKind::Bending) return modes.angular_frequencies[m];
  ErrorContext where;
  where.key = "fe_bodies." + std::to_string(body);
  throw StudyError(where, "none of the 6 lowest modes is a bending mode");
}

double sdof_detectable_zeta(double threshold, double periods) {
  // exp(-pi z / sqrt(1 - z^2)) = threshold  <=>  z = L / sqrt(pi^2 + L^2), L = -ln threshold.
  const double L = -std::log(threshold);
  const double by_threshold = L / std::sqrt(pi * pi + L * L);
  // Zero crossing of the SDOF free response at pi / omega_d within periods 2 pi / omega.
  const double by_time = std::sqrt(std::max(0.0, 1.0 - 1.0 / (4.0 * periods * periods)));
  return std::min(by_threshold, by_time);
}

CriticalResult critical_alpha(const SceneSpec& spec, const CriticalOptions& o,
                              const std::function<void(const CriticalRun&)>& on_run) {
  if (!(o.threshold > 0.0 && o.threshold < 1.0)) throw InvalidStudyInput("threshold", "must be in (0, 1)");
  if (!(o.periods >= 1.0 && o.periods <= 100.0)) throw InvalidStudyInput("periods", "must be in [1, 100]");
  if (!(o.relative_tolerance > 0.0 && o.relative_tolerance < 1.0))
    throw InvalidStudyInput("relative_tolerance", "must be in (0, 1)");
  const ProbeChoice choice = choose_probe(spec, o.body, o.probe);
  const auto& g = spec.simulation.gravity;
  if (g[0] != 0.0 || g[1] != 0.0 || g[2] != 0.0)
    throw InvalidStudyInput("simulation.gravity",
                            "the criterion needs a free vibration about the initial state (rest position u = 0), "
                            "but gravity is on; use an impulse scene or set simulation.gravity to [0, 0, 0]");

  CriticalResult result;
  result.omega1 = first_bending_omega(spec, choice.body);
  const double period = 2.0 * pi / result.omega1;
  result.run_length_s = o.periods * period;
  result.sdof_detectable_zeta = sdof_detectable_zeta(o.threshold, o.periods);
  const double every = o.sample_every_s > 0.0 ? o.sample_every_s : period / 200.0;

  auto run = [&](double alpha) {
    SceneSpec s = spec;
    s.fe_bodies[static_cast<std::size_t>(choice.body)].damping.alpha = alpha;
    CriticalRun r;
    r.alpha = alpha;
    std::array<double, 3> e{0.0, 0.0, 0.0};
    const ProbeHistory h =
        simulate_probe(s, choice.probe, result.run_length_s, every, [&](double, const std::array<double, 3>& u) {
          const double n = norm3(u);
          if (n > r.peak_m) {  // a new peak: the overshoot is counted after it
            r.peak_m = n;
            for (int c = 0; c < 3; ++c) e[c] = u[c] / n;
            r.overshoot = 0.0;
            return true;
          }
          const double along = u[0] * e[0] + u[1] * e[1] + u[2] * e[2];
          r.overshoot = std::max(r.overshoot, -along / r.peak_m);
          r.oscillatory = r.overshoot > o.threshold;
          return !r.oscillatory;
        });
    r.end_time_s = h.time_s.back();
    r.steps = h.steps;
    if (r.peak_m <= 0.0)
      throw StudyError("the probe " + spec.probes[choice.probe].name +
                       " does not move: the scene needs an initial velocity or a load");
    result.runs.push_back(r);
    if (on_run) on_run(r);
    if (static_cast<int>(result.runs.size()) > o.max_runs)
      throw StudyError("damping critical: no bracket within " + std::to_string(o.max_runs) + " runs");
    return r.oscillatory;
  };

  // Bracket around the SDOF value 2 omega1, widening by 1.5 until it holds.
  double low = 0.8 * 2.0 * result.omega1, high = 1.25 * 2.0 * result.omega1;
  bool high_known = false;  // high already seen not to oscillate
  while (!run(low)) {
    high = low;
    high_known = true;
    low /= 1.5;
  }
  while (!high_known && run(high)) {
    low = high;
    high *= 1.5;
  }
  while (high - low > o.relative_tolerance * 0.5 * (low + high)) {
    const double mid = 0.5 * (low + high);
    (run(mid) ? low : high) = mid;
  }
  result.bracket_low = low;
  result.bracket_high = high;
  result.alpha_cr = 0.5 * (low + high);
  return result;
}

// ---- fitting -------------------------------------------------------------------------

const char* to_string(FitParameter p) {
  switch (p) {
    case FitParameter::Alpha: return "alpha";
    case FitParameter::Beta: return "beta";
    case FitParameter::E: return "E";
    case FitParameter::TimeOffset: return "t0";
  }
  return "";
}

std::vector<FitParameter> parse_fit_parameters(const std::string& list) {
  std::vector<FitParameter> out;
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t end = std::min(list.find(',', start), list.size());
    const std::string name = list.substr(start, end - start);
    FitParameter p;
    if (name == "alpha")
      p = FitParameter::Alpha;
    else if (name == "beta")
      p = FitParameter::Beta;
    else if (name == "E")
      p = FitParameter::E;
    else if (name == "t0")
      p = FitParameter::TimeOffset;
    else
      throw InvalidStudyInput("parameters", "\"" + name + "\" is not one of alpha, beta, E, t0");
    if (std::find(out.begin(), out.end(), p) != out.end())
      throw InvalidStudyInput("parameters", name + " is listed twice");
    out.push_back(p);
    start = end + 1;
  }
  if (std::find(out.begin(), out.end(), FitParameter::Alpha) == out.end() &&
      std::find(out.begin(), out.end(), FitParameter::Beta) == out.end())
    throw InvalidStudyInput("parameters", "fit alpha or beta (a damping parameter)");
  return out;
}

namespace {

struct PhysicalValues {
  double alpha, beta, E;
  bool operator<(const PhysicalValues& o) const { return std::tie(alpha, beta, E) < std::tie(o.alpha, o.beta, o.E); }
};

void apply(SceneSpec& spec, int body, const PhysicalValues& v) {
  FeBodySpec& b = spec.fe_bodies[static_cast<std::size_t>(body)];
  b.damping.alpha = v.alpha;
  b.damping.beta = v.beta;
  b.material.youngs_modulus = v.E;
}

}  // namespace

FitResult fit_damping(const SceneSpec& spec, std::size_t probe, const MeasuredChannel& record, const FitOptions& o,
                      const SceneSpec* validation_spec, const MeasuredChannel* validation_record,
                      const std::function<void(const FitProgress&)>& on_evaluation) {
  if (o.parameters.empty()) throw InvalidStudyInput("parameters", "nothing to fit");
  if (!(o.sample_every_s > 0.0 && std::isfinite(o.sample_every_s)))
    throw InvalidStudyInput("sample_every_s",
                            "sample interval must be finite and > 0 s, got " + format_number(o.sample_every_s));
  if (!(o.confidence > 0.0 && o.confidence < 1.0)) throw InvalidStudyInput("confidence", "must be in (0, 1)");
  const ProbeChoice choice = choose_probe(spec, o.body, spec.probes.at(probe).name);
  const int body = choice.body;
  auto fitted = [&](FitParameter p) {
    return std::find(o.parameters.begin(), o.parameters.end(), p) != o.parameters.end();
  };
  const bool fit_t0 = fitted(FitParameter::TimeOffset);
  // A negative or zero bound would fix t0 at 0 while the report says it was fitted.
  if (!(std::isfinite(o.bounds.t0_max_s) && o.bounds.t0_max_s >= 0.0) || (fit_t0 && o.bounds.t0_max_s == 0.0))
    throw InvalidStudyInput("t0_max_s", std::string("the bound on |t0| must be finite and ") +
                                            (fit_t0 ? "> 0 s when t0 is fitted" : ">= 0 s") + ", got " +
                                            format_number(o.bounds.t0_max_s));
  const double t0_max = fit_t0 ? o.bounds.t0_max_s : 0.0;

  const FeBodySpec& b0 = spec.fe_bodies[static_cast<std::size_t>(body)];
  const double E0 = b0.material.youngs_modulus;
  // Physical parameters searched by Nelder-Mead, on log scales mapped to [0, 1].
  struct Axis {
    FitParameter p;
    double log_min, log_max;
  };
  std::vector<Axis> axes;
  for (FitParameter p : o.parameters) {
    if (p == FitParameter::Alpha) axes.push_back({p, std::log(o.bounds.alpha_min), std::log(o.bounds.alpha_max)});
    if (p == FitParameter::Beta) axes.push_back({p, std::log(o.bounds.beta_min), std::log(o.bounds.beta_max)});
    if (p == FitParameter::E) axes.push_back({p, std::log(E0 / o.bounds.E_factor), std::log(E0 * o.bounds.E_factor)});
  }

  // Nelder-Mead's first simplex is n + 1 runs: a smaller budget would still spend them.
  const int simplex_runs = static_cast<int>(axes.size()) + 1;
  if (o.max_evaluations < simplex_runs)
    throw InvalidStudyInput("max_evaluations", "must be >= " + std::to_string(simplex_runs) +
                                                   " (the first simplex of " + std::to_string(axes.size()) +
                                                   " fitted parameter" + (axes.size() == 1 ? "" : "s") + " takes " +
                                                   std::to_string(simplex_runs) + " runs), got " +
                                                   std::to_string(o.max_evaluations));
  const RecordComparison misfit(record, o.before_release_s);
  if (misfit.samples() < 8) {
    ErrorContext where;
    where.file = record.file;
    throw StudyError(where, "fewer than 8 samples to fit after the release");
  }
  const double end_time = misfit.end_time() + t0_max + o.sample_every_s;

  FitResult result;
  result.fitted = o.parameters;
  std::map<PhysicalValues, std::pair<ProbeHistory, std::pair<double, double>>> cache;  // -> history, (t0, rss)
  const char* stage = "fit";
  auto evaluate = [&](const PhysicalValues& v) -> const std::pair<ProbeHistory, std::pair<double, double>>& {
    if (const auto it = cache.find(v); it != cache.end()) return it->second;
    SceneSpec s = spec;
    apply(s, body, v);
    ProbeHistory h;
    std::pair<double, double> offset{0.0, std::numeric_limits<double>::infinity()};
    try {
      h = simulate_probe(s, probe, end_time, o.sample_every_s);
      offset = misfit.best_offset(h, t0_max, o.sample_every_s);
    } catch (const RunGuardError& e) {
      // A run the guards stopped, or whose FE state failed, is a failed evaluation
      // (infinite misfit), never data.
      ++result.failed_evaluations;
      result.last_failure = e.what();
    } catch (const FeStateError& e) {
      ++result.failed_evaluations;
      result.last_failure = e.what();
    }
    ++result.evaluations;
    if (on_evaluation)
      on_evaluation({result.evaluations, v.alpha, v.beta, v.E, offset.first,
                     std::sqrt(offset.second / static_cast<double>(misfit.samples())), stage});
    return cache.emplace(v, std::pair{std::move(h), offset}).first->second;
  };
  PhysicalValues start{b0.damping.alpha, b0.damping.beta, E0};
  // Start alpha from the record's own log decrement, alpha = 2 zeta omega (beta = 0).
  {
    const RingDown rd = analyse_ring_down(record.time_s, record.displacement_m, o.ring_down);
    if (fitted(FitParameter::Alpha) && rd.zeta > 0.0 && rd.frequency_hz > 0.0)
      start.alpha = 2.0 * rd.zeta * 2.0 * pi * rd.frequency_hz;
    if (fitted(FitParameter::Alpha) && start.alpha <= 0.0) start.alpha = 1.0;
    if (fitted(FitParameter::Beta) && start.beta <= 0.0) start.beta = 1e-5;
  }
  auto to_values = [&](const std::vector<double>& x) {
    PhysicalValues v = start;
    for (std::size_t i = 0; i < axes.size(); ++i) {
      const double value = std::exp(axes[i].log_min + std::clamp(x[i], 0.0, 1.0) * (axes[i].log_max - axes[i].log_min));
      (axes[i].p == FitParameter::Alpha ? v.alpha : axes[i].p == FitParameter::Beta ? v.beta : v.E) = value;
    }
    return v;
  };
  std::vector<double> x0(axes.size());
  for (std::size_t i = 0; i < axes.size(); ++i) {
    const double value = axes[i].p == FitParameter::Alpha  ? start.alpha
                         : axes[i].p == FitParameter::Beta ? start.beta
                                                           : start.E;
    x0[i] = std::clamp((std::log(value) - axes[i].log_min) / (axes[i].log_max - axes[i].log_min), 0.0, 1.0);
  }

  auto f = [&](const std::vector<double>& x) { return evaluate(to_values(x)).second.second; };
  const std::vector<double> best = minimize_in_unit_box(
      f, x0, [&] { return result.evaluations < o.max_evaluations; }, 4 * o.max_evaluations);
  const PhysicalValues fit = to_values(best);
  const auto& [history, offset] = evaluate(fit);
  if (!std::isfinite(offset.second))
    throw StudyError("every fit evaluation was stopped by a run guard; the last: " + result.last_failure);
  result.alpha = fit.alpha;
  result.beta = fit.beta;
  result.E = fit.E;
  result.t0_s = offset.first;
  result.rss_m2 = offset.second;
  result.samples = misfit.samples();
  result.fit = misfit.compare(history, offset.first, o.ring_down);
  result.lag1_autocorrelation = std::clamp(misfit.lag1_autocorrelation(history, offset.first), 0.0, 0.999);
  const double observations =
      static_cast<double>(std::count(record.components.begin(), record.components.end(), true) * result.samples);
  result.effective_samples = observations * (1.0 - result.lag1_autocorrelation) / (1.0 + result.lag1_autocorrelation);

  // Profile interval on alpha (the other physical parameters at their optimum, t0
  // re-optimised at each point): alpha with RSS(alpha) <= RSS_min (1 + q / (n_eff - k)),
  // q the chi-square(1) quantile, the likelihood-ratio region of a least-squares fit
  // (Bates & Watts 1988, sec. 6.1) with the residuals' AR(1) effective sample count.
  if (o.confidence_interval && fitted(FitParameter::Alpha)) {
    stage = "interval";
    const double k = static_cast<double>(o.parameters.size());
    const double dof = std::max(1.0, result.effective_samples - k);
    result.rss_threshold_m2 = result.rss_m2 * (1.0 + chi_square_1_quantile(o.confidence) / dof);
    auto rss_at = [&](double alpha) {
      PhysicalValues v = fit;
      v.alpha = alpha;
      return evaluate(v).second.second;
    };
    for (int side : {-1, 1}) {
      double inside = std::log(fit.alpha), step = 0.05, outside = 0.0;
      const double limit = side < 0 ? std::log(o.bounds.alpha_min) : std::log(o.bounds.alpha_max);
      bool bounded = false;
      while (true) {
        const double trial = inside + side * step;
        if ((side < 0 && trial <= limit) || (side > 0 && trial >= limit)) break;
        if (rss_at(std::exp(trial)) > result.rss_threshold_m2) {
          outside = trial;
          bounded = true;
          break;
        }
        inside = trial;
        step *= 2.0;
      }
      double edge = limit;
      if (bounded) {
        for (int i = 0; i < 5; ++i) {
          const double mid = 0.5 * (inside + outside);
          (rss_at(std::exp(mid)) > result.rss_threshold_m2 ? outside : inside) = mid;
        }
        edge = 0.5 * (inside + outside);
      }
      (side < 0 ? result.ci_low : result.ci_high) = std::exp(edge);
    }
  }

  SceneSpec fitted_spec = spec;
  apply(fitted_spec, body, fit);
  result.omega1 = first_bending_omega(fitted_spec, body);
  // Rayleigh: zeta = (alpha / omega + beta omega) / 2 (paper Sec. II.B).
  result.zeta1 = 0.5 * (fit.alpha / result.omega1 + fit.beta * result.omega1);

  if (validation_spec && validation_record) {
    stage = "validation";
    const ProbeChoice vc = choose_probe(*validation_spec, o.body, spec.probes[probe].name);
    SceneSpec v = *validation_spec;
    apply(v, vc.body, fit);
    const RecordComparison vm(*validation_record, o.before_release_s);
    const ProbeHistory h = simulate_probe(v, vc.probe, vm.end_time() + t0_max + o.sample_every_s, o.sample_every_s);
    ++result.evaluations;
    // The validation record's own release time is aligned the same way (t0 is a time
    // origin, not a model parameter).
    const auto voffset = vm.best_offset(h, t0_max, o.sample_every_s);
    result.validation = vm.compare(h, voffset.first, o.ring_down);
    if (on_evaluation)
      on_evaluation({result.evaluations, fit.alpha, fit.beta, fit.E, voffset.first, result.validation->rms_m, stage});
  }
  return result;
}

}  // namespace cosim::app
