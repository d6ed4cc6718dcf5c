#include "src/diagnosis/diagnose.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <sstream>

#include "src/common/error.hpp"
#include "src/common/text.hpp"
#include "src/diagnosis/evaluate.hpp"
#include "src/io/output_files.hpp"
#include "src/run/executor.hpp"
#include "src/scene/effect_library.hpp"
#include "src/scene/parser.hpp"
#include "src/scene/records_file.hpp"
#include "src/scene/sweep_grid.hpp"
#include "src/studies/least_squares.hpp"
#include "src/studies/measured_record.hpp"
#include "src/studies/study_input.hpp"

namespace cosim::app::diagnosis {

namespace {

namespace fs = std::filesystem;

// One record's compared series as the evaluation wrote it: t, measured x y z, simulated x y z.
struct Series {
  std::string role, file;
  std::vector<double> time_s;
  std::vector<std::array<double, 6>> rows;
};

struct Candidate {
  std::vector<std::string> overrides;
  std::vector<std::string> roles;
};

struct Outcome {
  bool ok = false;
  std::string failure;
  std::vector<Series> records;
  std::optional<Json> report;  // the evaluation's JSON
  std::string dir;
};

double rss_of(const Outcome& o, const std::string& role) {
  if (!o.ok) return std::numeric_limits<double>::infinity();
  double sum = 0.0;
  for (const Series& s : o.records)
    if (s.role == role)
      for (const auto& r : s.rows)
        for (int c = 0; c < 3; ++c) sum += (r[3 + c] - r[c]) * (r[3 + c] - r[c]);
  return sum;
}

std::size_t samples_of(const Outcome& o, const std::string& role) {
  std::size_t n = 0;
  for (const Series& s : o.records)
    if (s.role == role) n += s.rows.size();
  return n;
}

// The simulated (or measured, `measured`) components of `role`'s records, concatenated.
Eigen::VectorXd stacked(const Outcome& o, const std::string& role, bool measured) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(3 * samples_of(o, role)));
  Eigen::Index k = 0;
  for (const Series& s : o.records)
    if (s.role == role)
      for (const auto& r : s.rows)
        for (int c = 0; c < 3; ++c) v[k++] = r[(measured ? 0 : 3) + c];
  return v;
}

Eigen::VectorXd stacked(const Outcome& o, const std::vector<std::string>& roles, bool measured) {
  std::vector<Eigen::VectorXd> parts;
  Eigen::Index n = 0;
  for (const std::string& r : roles) {
    parts.push_back(stacked(o, r, measured));
    n += parts.back().size();
  }
  Eigen::VectorXd v(n);
  Eigen::Index at = 0;
  for (const auto& p : parts) {
    v.segment(at, p.size()) = p;
    at += p.size();
  }
  return v;
}

double rss_of(const Outcome& o, const std::vector<std::string>& roles) {
  double sum = 0.0;
  for (const std::string& r : roles) sum += rss_of(o, r);
  return sum;
}

// Residual vectors (simulated - measured, the roles' compared components stacked) of
// a batch's outcomes; none for a failed candidate.
std::vector<std::optional<Eigen::VectorXd>> residuals_of(const std::vector<Outcome>& outcomes,
                                                         const std::vector<std::string>& roles) {
  std::vector<std::optional<Eigen::VectorXd>> out;
  for (const Outcome& o : outcomes)
    out.push_back(o.ok ? std::optional<Eigen::VectorXd>(stacked(o, roles, false) - stacked(o, roles, true))
                       : std::nullopt);
  return out;
}

// The fits' Levenberg-Marquardt settings: `budget` candidates; as many trial steps per
// iteration as the workers take at once beside a candidate's `roles` records (one job
// each), so that a trial never waits for a free worker.
LeastSquaresOptions least_squares_options(int budget, int jobs, std::size_t roles) {
  LeastSquaresOptions l;
  l.max_evaluations = budget;
  l.difference_step = 0.03;
  l.trial_steps = std::max(1, jobs / static_cast<int>(std::max<std::size_t>(roles, 1)));
  return l;
}

// Runs candidates as `cosim diagnose evaluate` jobs, caching them by their arguments.
class CandidateRunner {
 public:
  CandidateRunner(const DiagnoseOptions& o, fs::path runs_dir)
      : o_(o), executor_(o.jobs, o.binary), runs_dir_(std::move(runs_dir)) {}

  // One job per (candidate, role), so that a candidate's records run side by side;
  // the outcomes of a candidate's roles are merged in the order of its roles.
  std::vector<Outcome> run(const std::vector<Candidate>& batch) {
    std::vector<Job> jobs;
    std::vector<fs::path> dirs;
    for (const Candidate& c : batch)
      for (const std::string& role : c.roles) {
        const std::string key = role + "|" + join(c.overrides, "|");
        if (cache_.count(key)) continue;
        std::string number = std::to_string(runs_);
        number.insert(0, number.size() < 4 ? 4 - number.size() : 0, '0');
        const fs::path dir = runs_dir_ / ("run_" + number);
        ++runs_;
        Job job;
        job.args = {"diagnose", "evaluate", o_.records, "--role", role};
        for (const std::string& x : o_.overrides) job.args.insert(job.args.end(), {"--set", x});
        for (const std::string& x : c.overrides) job.args.insert(job.args.end(), {"--set", x});
        job.args.insert(job.args.end(), {"--out", dir.string(), "--json"});
        jobs.push_back(std::move(job));
        dirs.push_back(dir);
        cache_[key] = Outcome{};  // filled below
        pending_.push_back(key);
      }
    const std::vector<JobResult> results = executor_.run(jobs, {}, o_.stop);
    for (std::size_t j = 0; j < results.size(); ++j) cache_[pending_[j]] = read_outcome(results[j], dirs[j]);
    pending_.clear();
    if (o_.stop && o_.stop->load() != 0) throw Error({}, "diagnosis stopped by a signal");
    std::vector<Outcome> out;
    for (const Candidate& c : batch) {
      Outcome merged;
      merged.ok = true;
      Json::Array records;
      for (const std::string& role : c.roles) {
        const Outcome& part = cache_.at(role + "|" + join(c.overrides, "|"));
        if (!part.ok && merged.ok) {
          merged.ok = false;
          merged.failure = part.failure;
        }
        merged.records.insert(merged.records.end(), part.records.begin(), part.records.end());
        if (const Json* r = part.report ? part.report->find("records") : nullptr; r && r->items())
          records.insert(records.end(), r->items()->begin(), r->items()->end());
      }
      merged.report = Json::object();
      merged.report->set("records", Json(std::move(records)));
      out.push_back(std::move(merged));
    }
    return out;
  }
  Outcome run_one(const Candidate& c) { return run({c}).front(); }
  int runs() const { return runs_; }
  int failed() const { return failed_; }

 private:
  Outcome read_outcome(const JobResult& r, const fs::path& dir) {
    Outcome o;
    o.dir = dir.string();
    o.report = r.started ? json_from_text(r.out) : std::nullopt;
    if (!r.started || !o.report) {
      o.failure = r.started ? last_nonempty_line(r.err) : "not run";
      ++failed_;
      return o;
    }
    const Json* records = o.report->find("records");
    std::map<std::string, int> index;
    for (const Json& rec : records && records->items() ? *records->items() : Json::Array{}) {
      const std::string role = rec.find("role")->scalar_text().value_or("");
      const int i = index[role]++;
      if (rec.find("failure")) {
        o.failure = rec.find("failure")->scalar_text().value_or("failed");
        continue;
      }
      Series s;
      s.role = role;
      s.file = rec.find("file")->scalar_text().value_or("");
      const CsvTable t = read_csv_table((dir / (role + "_" + std::to_string(i) + ".csv")).string());
      s.time_s = t.values[0];
      s.rows.resize(t.rows());
      for (std::size_t k = 0; k < t.rows(); ++k)
        for (int c = 0; c < 6; ++c)
          s.rows[k][static_cast<std::size_t>(c)] = t.values[static_cast<std::size_t>(c + 1)][k];
      o.records.push_back(std::move(s));
    }
    o.ok = o.failure.empty() && r.exit_code == 0;
    if (!o.ok) {
      if (o.failure.empty()) o.failure = last_nonempty_line(r.err);
      ++failed_;
    }
    return o;
  }

  const DiagnoseOptions& o_;
  ProcessExecutor executor_;
  fs::path runs_dir_;
  std::map<std::string, Outcome> cache_;
  std::vector<std::string> pending_;
  int runs_ = 0, failed_ = 0;
};

// Unit coordinate u in [0, 1] <-> a parameter's value on its scale.
double value_at(const EffectParameter& p, double u) {
  u = std::clamp(u, 0.0, 1.0);
  return p.log_scale ? std::exp(std::log(p.min) + u * (std::log(p.max) - std::log(p.min)))
                     : p.min + u * (p.max - p.min);
}
double unit_of(const EffectParameter& p, double v) {
  return p.log_scale ? (std::log(v) - std::log(p.min)) / (std::log(p.max) - std::log(p.min))
                     : (v - p.min) / (p.max - p.min);
}

// The first-order step h toward the range's interior, in value.
double perturbed(const EffectParameter& p, double at, double step) {
  const double u = unit_of(p, at);
  return value_at(p, u + step <= 1.0 ? u + step : u - step);
}

// Lag-1 autocorrelation of a residual (for the effective sample count).
double lag1(const Eigen::VectorXd& r) {
  const double den = r.squaredNorm();
  if (den == 0.0 || r.size() < 4) return 0.0;
  return std::clamp(r.head(r.size() - 3).dot(r.tail(r.size() - 3)) / den, 0.0, 0.999);  // same component, next sample
}

Json gap_of_role(double rss, std::size_t samples) {
  return samples ? Json(std::sqrt(rss / static_cast<double>(samples))) : Json();
}

}  // namespace

namespace {

struct Inputs {
  RecordsFile file;
  std::string effects_path;
  EffectLibrary lib;
  std::vector<PreparedRecord> prepared;
};

// Every input (records file, effect library, map, CSVs, every record's scene, every
// effect's overrides at both ends of its range), read and checked.
void check_options(const DiagnoseOptions& o) {
  const auto need = [](bool ok, const char* name, const std::string& what) {
    if (!ok) throw InvalidStudyInput(name, what);
  };
  need(o.jobs >= 1, "jobs", "must be >= 1, got " + std::to_string(o.jobs));
  need(o.max_calibration_runs >= 1, "max_calibration_runs",
       "must be >= 1, got " + std::to_string(o.max_calibration_runs));
  need(o.fit_top >= 1, "fit_top", "must be >= 1, got " + std::to_string(o.fit_top));
  need(o.fit_runs >= 1, "fit_runs", "must be >= 1, got " + std::to_string(o.fit_runs));
  need(o.fit_pair_runs >= 0, "fit_pair_runs", "must be >= 0 (0: no pair fit), got " + std::to_string(o.fit_pair_runs));
  need(o.screen_step > 0.0 && o.screen_step < 1.0, "screen_step", "must lie in (0, 1)");
  need(o.collinear_cosine > 0.0 && o.collinear_cosine <= 1.0, "collinear_cosine", "must lie in (0, 1]");
  need(o.model_form_factor > 0.0, "model_form_factor", "must be > 0");
  need(o.model_form_noise_cap > 0.0, "model_form_noise_cap", "must be > 0");
  need(o.explained_shrinkage >= 0.0 && o.explained_shrinkage <= 1.0, "explained_shrinkage", "must lie in [0, 1]");
}

Inputs read_inputs(const DiagnoseOptions& o) {
  check_options(o);
  Inputs in;
  in.file = load_records_file(o.records);
  const RecordsFile& file = in.file;
  in.effects_path = !o.effects.empty() ? o.effects : file.effects;
  if (in.effects_path.empty())
    throw InvalidStudyInput("effects", "no effect library: give --effects or `effects:` in " + o.records);
  in.lib = load_effect_library(in.effects_path);
  const EffectLibrary& lib = in.lib;
  if (file.diagnose.empty()) throw InvalidStudyInput(o.records, "has no diagnose records");
  in.prepared = prepare_records(file, o.overrides);
  const std::vector<PreparedRecord>& prepared = in.prepared;
  for (const EffectParameter& p : lib.calibrate)
    if (std::isnan(p.baseline)) throw InvalidStudyInput("effects", p.where + ": calibrate." + p.name + ": give start");
  // Every override a candidate can carry, at both ends of its range, on the first record's scene.
  {
    std::vector<std::string> base = prepared.front().overrides;
    auto check = [&](const std::vector<std::string>& extra, const std::string& where) {
      std::vector<std::string> all = base;
      all.insert(all.end(), extra.begin(), extra.end());
      try {
        load_scene(file.scene, all);
      } catch (const Error& e) {
        throw Error(e.context(), e.message() + " (from " + where + ")");
      }
    };
    for (const EffectParameter& p : lib.calibrate)
      for (double v : {p.min, p.max}) check({p.override_for(v)}, p.where);
    for (const Effect& e : lib.effects)
      for (std::size_t i = 0; i < e.parameters.size(); ++i)
        for (double v : {e.parameters[i].min, e.parameters[i].max}) {
          std::vector<double> values;
          for (const EffectParameter& q : e.parameters) values.push_back(q.baseline);
          values[i] = v;
          check(e.overrides(values), e.parameters[i].where);
        }
  }
  return in;
}

}  // namespace

void check_diagnose_inputs(const DiagnoseOptions& options) { read_inputs(options); }

double model_form_error(double calibration_rms, double calibration_noise, double noise_cap) {
  if (!(std::isfinite(calibration_noise) && calibration_noise > 0.0)) return calibration_rms;
  return std::min(calibration_rms, noise_cap * calibration_noise);
}

Json diagnose(const DiagnoseOptions& o) {
  const auto wall_start = std::chrono::steady_clock::now();
  auto log = [&](const std::string& line) {
    if (o.log) o.log(line);
  };
  const Inputs in = read_inputs(o);
  const RecordsFile& file = in.file;
  const std::string& effects_path = in.effects_path;
  const EffectLibrary& lib = in.lib;
  const fs::path out(o.out);
  fs::create_directories(out / "runs");
  CandidateRunner runner(o, out / "runs");

  // ---- 1. calibrate -------------------------------------------------------------------
  std::vector<double> calibrated;
  for (const EffectParameter& p : lib.calibrate) calibrated.push_back(p.baseline);
  auto calibration_set = [&](const std::vector<double>& values) {
    std::vector<std::string> s;
    for (std::size_t i = 0; i < lib.calibrate.size(); ++i) s.push_back(lib.calibrate[i].override_for(values[i]));
    return s;
  };
  double calibration_rms = std::nan(""), calibration_noise = std::nan("");
  if (!file.calibrate.empty() && !lib.calibrate.empty()) {
    log("calibrating " + std::to_string(lib.calibrate.size()) + " parameters on " +
        std::to_string(file.calibrate.size()) + " records");
    const int before = runner.runs();
    auto values_of = [&](const std::vector<double>& u) {
      std::vector<double> v;
      for (std::size_t i = 0; i < u.size(); ++i) v.push_back(value_at(lib.calibrate[i], u[i]));
      return v;
    };
    std::vector<double> u0;
    for (const EffectParameter& p : lib.calibrate) u0.push_back(unit_of(p, p.baseline));
    const LeastSquaresResult fit = least_squares_in_unit_box(
        [&](const std::vector<std::vector<double>>& points) {
          std::vector<Candidate> batch;
          for (const std::vector<double>& u : points) batch.push_back({calibration_set(values_of(u)), {"calibrate"}});
          return residuals_of(runner.run(batch), {"calibrate"});
        },
        u0, least_squares_options(o.max_calibration_runs, o.jobs, 1));
    const std::vector<double>& best = fit.x;
    calibrated = values_of(best);
    const Outcome c = runner.run_one({calibration_set(calibrated), {"calibrate"}});
    if (!c.ok) throw StudyError("calibration: the calibrated baseline's run failed: " + c.failure);
    calibration_rms = std::sqrt(rss_of(c, "calibrate") / static_cast<double>(samples_of(c, "calibrate")));
    // The calibration records' own noise (the gap's estimate), averaged over them.
    if (const Json* records = c.report ? c.report->find("records") : nullptr; records && records->items()) {
      double sum = 0.0;
      int count = 0;
      for (const Json& rec : *records->items())
        if (const Json* gap = rec.find("gap"))
          if (const auto noise = gap->find("noise_m")->number()) {
            sum += *noise;
            ++count;
          }
      if (count > 0) calibration_noise = sum / count;
    }
    log("  calibrated in " + std::to_string(runner.runs() - before) + " runs: rms " +
        format_number(calibration_rms * 1e3, 4) + " mm");
  }
  const std::vector<std::string> calibrated_set = calibration_set(calibrated);

  // ---- 2. where -----------------------------------------------------------------------
  std::vector<std::string> eval_roles{"diagnose"};
  if (!file.heldout.empty()) eval_roles.push_back("heldout");
  const Outcome baseline = runner.run_one({calibrated_set, eval_roles});
  if (!baseline.ok) throw StudyError("the calibrated baseline's run failed: " + baseline.failure);
  const double rss_diag0 = rss_of(baseline, "diagnose"), rss_held0 = rss_of(baseline, "heldout");
  const std::size_t n_diag = samples_of(baseline, "diagnose"), n_held = samples_of(baseline, "heldout");

  // ---- 3. which: signatures -------------------------------------------------------------
  // On the calibration and the diagnosed records together: a direction the calibrated
  // parameters could take is absorbable only if the calibration records allow it too.
  std::vector<std::string> fit_roles{"diagnose"};
  if (!file.calibrate.empty()) fit_roles.insert(fit_roles.begin(), "calibrate");
  const Outcome base_fit = runner.run_one({calibrated_set, fit_roles});  // cached runs
  if (!base_fit.ok) throw StudyError("the calibrated baseline's run failed: " + base_fit.failure);
  const Eigen::VectorXd sim0 = stacked(base_fit, fit_roles, false), meas = stacked(base_fit, fit_roles, true);
  const Eigen::VectorXd residual = meas - sim0;
  std::vector<Candidate> screen;
  std::vector<double> steps, unit_steps;  // each candidate's step in value and in unit coordinates
  for (std::size_t i = 0; i < lib.calibrate.size(); ++i) {
    std::vector<double> v = calibrated;
    v[i] = perturbed(lib.calibrate[i], calibrated[i], o.screen_step);
    steps.push_back(v[i] - calibrated[i]);
    unit_steps.push_back(unit_of(lib.calibrate[i], v[i]) - unit_of(lib.calibrate[i], calibrated[i]));
    screen.push_back({calibration_set(v), fit_roles});
  }
  auto effect_set = [&](const Effect& e, const std::vector<double>& calibration, double v0) {
    std::vector<double> v;
    for (const EffectParameter& p : e.parameters) v.push_back(p.baseline);
    v[0] = v0;
    std::vector<std::string> set = calibration_set(calibration);
    for (const std::string& x : e.overrides(v)) set.push_back(x);
    return set;
  };
  for (const Effect& e : lib.effects) {
    const double v0 = perturbed(e.parameters[0], e.parameters[0].baseline, o.screen_step);
    steps.push_back(v0 - e.parameters[0].baseline);
    unit_steps.push_back(unit_of(e.parameters[0], v0) - unit_of(e.parameters[0], e.parameters[0].baseline));
    screen.push_back({effect_set(e, calibrated, v0), fit_roles});
  }
  log("screening " + std::to_string(lib.effects.size()) + " effects (" + std::to_string(screen.size()) +
      " candidates)");
  const std::vector<Outcome> screened = runner.run(screen);
  const std::size_t k = lib.calibrate.size();
  auto signature = [&](const Outcome& out, double step) -> std::optional<Eigen::VectorXd> {
    if (!out.ok) return std::nullopt;
    const Eigen::VectorXd sim = stacked(out, fit_roles, false);
    if (sim.size() != sim0.size()) return std::nullopt;
    return Eigen::VectorXd((sim - sim0) / step);
  };
  Eigen::MatrixXd Sc = Eigen::MatrixXd::Zero(residual.size(), static_cast<Eigen::Index>(k));
  for (std::size_t i = 0; i < k; ++i)
    if (const auto s_i = signature(screened[i], steps[i])) Sc.col(static_cast<Eigen::Index>(i)) = *s_i;
  // P x = x - Q Q^T x over the calibrated signatures' column space (rank-revealing QR).
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(Sc);
  const Eigen::Index rank = k ? qr.rank() : 0;
  const Eigen::MatrixXd Q = rank ? Eigen::MatrixXd(qr.householderQ() * Eigen::MatrixXd::Identity(residual.size(), rank))
                                 : Eigen::MatrixXd(residual.size(), 0);
  auto project = [&](const Eigen::VectorXd& x) -> Eigen::VectorXd {
    return rank ? Eigen::VectorXd(x - Q * (Q.transpose() * x)) : x;
  };
  const Eigen::VectorXd pr = project(residual);
  // The model's Jacobian in unit coordinates from the screening's signatures (no runs):
  // the columns of the screened candidates `first` (effects' indices into `screened`),
  // then the calibrated parameters'; none where a signature is missing.
  auto unit_jacobian = [&](const std::vector<std::size_t>& first) -> std::optional<Eigen::MatrixXd> {
    std::vector<std::size_t> columns = first;
    for (std::size_t i = 0; i < k; ++i) columns.push_back(i);
    Eigen::MatrixXd J(residual.size(), static_cast<Eigen::Index>(columns.size()));
    for (std::size_t c = 0; c < columns.size(); ++c) {
      const std::size_t j = columns[c];
      const auto s = signature(screened[j], steps[j]);
      if (!s || !(unit_steps[j] != 0.0)) return std::nullopt;
      J.col(static_cast<Eigen::Index>(c)) = *s * (steps[j] / unit_steps[j]);
    }
    if (!J.allFinite()) return std::nullopt;
    return J;
  };
  struct Screen {
    std::size_t effect = 0;
    double score = 0.0;
    Eigen::VectorXd signature;
    bool ok = false;
  };
  std::vector<Screen> scores;
  for (std::size_t e = 0; e < lib.effects.size(); ++e) {
    Screen sc;
    sc.effect = e;
    if (const auto s_e = signature(screened[k + e], steps[k + e])) {
      sc.signature = project(*s_e);
      const double norm2 = sc.signature.squaredNorm();
      sc.ok = norm2 > 0.0;
      if (sc.ok && residual.squaredNorm() > 0.0)
        sc.score = std::pow(sc.signature.dot(pr), 2) / (norm2 * residual.squaredNorm());
    }
    scores.push_back(sc);
  }
  std::vector<std::size_t> order(scores.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return scores[a].score > scores[b].score; });
  Json::Array collinear;
  for (std::size_t a = 0; a < scores.size(); ++a)
    for (std::size_t b = a + 1; b < scores.size(); ++b)
      if (scores[a].ok && scores[b].ok) {
        const double cosine =
            scores[a].signature.dot(scores[b].signature) / (scores[a].signature.norm() * scores[b].signature.norm());
        if (std::abs(cosine) > o.collinear_cosine) {
          Json j = Json::object();
          j.set("effects", Json::array_of(std::vector<std::string>{lib.effects[a].name, lib.effects[b].name}))
              .set("cosine", cosine);
          collinear.push_back(j);
        }
      }

  // ---- 4. fit the best-screened effects, the calibrated parameters re-fitted with them ---
  struct Fit {
    std::size_t effect = 0;
    double value = 0.0, rss = 0.0, rss_diagnose = 0.0, low = 0.0, high = 0.0;
    int runs = 0;
    std::vector<double> calibration;
    std::vector<std::string> set;
    double shrinkage = 0.0;
    std::optional<double> heldout_shrinkage;
  };
  std::vector<Fit> fits;
  const std::size_t top = std::min<std::size_t>(static_cast<std::size_t>(std::max(o.fit_top, 0)), order.size());
  const double n_eff = static_cast<double>(residual.size()) * (1.0 - lag1(residual)) / (1.0 + lag1(residual));
  for (std::size_t t = 0; t < top; ++t) {
    const Effect& e = lib.effects[order[t]];
    const EffectParameter& p = e.parameters[0];
    log("fitting " + e.name + " (" + p.name + ", with " + std::to_string(k) + " calibrated parameters re-fitted)");
    auto point = [&](const std::vector<double>& u, double& value, std::vector<double>& calibration) {
      value = value_at(p, u[0]);
      calibration.clear();
      for (std::size_t i = 0; i < k; ++i) calibration.push_back(value_at(lib.calibrate[i], u[i + 1]));
    };
    // Start from the Gauss-Newton step of the screening's signatures: the least-squares
    // [dc, dp] of r ~ S_c dc + s_e dp, clamped into the ranges (no extra runs).
    std::vector<double> u0{unit_of(p, perturbed(p, p.baseline, o.screen_step))};
    for (std::size_t i = 0; i < k; ++i) u0.push_back(unit_of(lib.calibrate[i], calibrated[i]));
    const std::optional<Eigen::VectorXd> s_e = signature(screened[k + order[t]], steps[k + order[t]]);
    if (s_e) {
      Eigen::MatrixXd A(residual.size(), static_cast<Eigen::Index>(k + 1));
      A.leftCols(static_cast<Eigen::Index>(k)) = Sc;
      A.col(static_cast<Eigen::Index>(k)) = *s_e;
      const Eigen::VectorXd step = A.colPivHouseholderQr().solve(residual);
      if (step.allFinite()) {
        u0[0] =
            std::clamp(unit_of(p, std::clamp(p.baseline + step[static_cast<Eigen::Index>(k)], p.min, p.max)), 0.0, 1.0);
        for (std::size_t i = 0; i < k; ++i) {
          const EffectParameter& c = lib.calibrate[i];
          u0[i + 1] = std::clamp(
              unit_of(c, std::clamp(calibrated[i] + step[static_cast<Eigen::Index>(i)], c.min, c.max)), 0.0, 1.0);
        }
      }
    }
    // Levenberg-Marquardt (src/studies/least_squares.hpp) from there, its model's
    // Jacobian the screening's signatures in unit coordinates (no extra runs), which the
    // fit's own steps then update.
    LeastSquaresOptions options = least_squares_options(o.fit_runs, o.jobs, fit_roles.size());
    options.initial_jacobian = unit_jacobian({k + order[t]});
    const LeastSquaresResult result = least_squares_in_unit_box(
        [&](const std::vector<std::vector<double>>& points) {
          std::vector<Candidate> batch;
          for (const std::vector<double>& u : points) {
            double value;
            std::vector<double> calibration;
            point(u, value, calibration);
            batch.push_back({effect_set(e, calibration, value), fit_roles});
          }
          return residuals_of(runner.run(batch), fit_roles);
        },
        u0, options);
    const std::vector<double>& best_u = result.x;
    Fit fit;
    fit.effect = order[t];
    point(best_u, fit.value, fit.calibration);
    fit.set = effect_set(e, fit.calibration, fit.value);
    const Outcome best = runner.run_one({fit.set, fit_roles});  // cached
    fit.rss = rss_of(best, fit_roles);
    fit.rss_diagnose = rss_of(best, "diagnose");
    fit.runs = result.evaluations;
    // Interval: the values whose RSS, the other parameters re-fitted, stays within the
    // likelihood-ratio threshold RSS_min (1 + chi2_1(0.95) / (n_eff - 1)), chi2_1(0.95) =
    // 3.841: on the fit's quadratic model RSS = RSS_min + du^2 / C_00, C = (J^T J)^-1
    // (the profile of a Gauss-Newton model), together with every evaluated value inside it.
    const double allowance = 3.841 / std::max(1.0, n_eff - 1.0);
    const double threshold = fit.rss * (1.0 + allowance);
    fit.low = fit.high = fit.value;
    if (result.jacobian.size() > 0) {
      const Eigen::MatrixXd A = result.jacobian.transpose() * result.jacobian;
      Eigen::FullPivLU<Eigen::MatrixXd> lu(A);
      if (lu.isInvertible()) {
        const double c00 = lu.inverse()(0, 0);
        if (c00 > 0.0 && std::isfinite(fit.rss)) {
          const double du = std::sqrt(allowance * fit.rss * c00);
          fit.low = std::min(fit.low, value_at(p, best_u[0] - du));
          fit.high = std::max(fit.high, value_at(p, best_u[0] + du));
        }
      }
    }
    for (const auto& [u, rss] : result.evaluated)
      if (rss <= threshold) {
        fit.low = std::min(fit.low, value_at(p, u[0]));
        fit.high = std::max(fit.high, value_at(p, u[0]));
      }
    fit.shrinkage =
        std::isfinite(fit.rss_diagnose) && rss_diag0 > 0.0 ? 1.0 - std::sqrt(fit.rss_diagnose / rss_diag0) : 0.0;
    log("  " + e.name + " = " + format_number(fit.value, 4) + ": diagnosed gap shrinks " +
        format_number(100.0 * fit.shrinkage, 3) + "% (" + std::to_string(fit.runs) + " candidates)");
    fits.push_back(fit);
  }
  // ---- 5. how much, on the held-out records ------------------------------------------------
  if (!file.heldout.empty() && !fits.empty()) {
    std::vector<Candidate> batch;
    for (const Fit& f : fits) batch.push_back({f.set, {"heldout"}});
    log("held-out records for " + std::to_string(fits.size()) + " fitted effects");
    const std::vector<Outcome> held = runner.run(batch);
    for (std::size_t i = 0; i < fits.size(); ++i)
      if (held[i].ok && rss_held0 > 0.0)
        fits[i].heldout_shrinkage = 1.0 - std::sqrt(rss_of(held[i], "heldout") / rss_held0);
  }
  std::stable_sort(fits.begin(), fits.end(), [](const Fit& a, const Fit& b) { return a.shrinkage > b.shrinkage; });

  // ---- 4b. the two best effects together ---------------------------------------------------
  // Both first parameters and the calibrated ones, started from the best single fit
  // (its value and calibration, the second effect at its baseline): whether the gap needs both, and how far they close
  // it together. The verdict and top-1 still rest on the single fits.
  struct PairFit {
    std::array<std::size_t, 2> effects{};
    std::array<double, 2> values{};
    double rss_diagnose = 0.0, shrinkage = 0.0;
    std::optional<double> heldout_shrinkage;
    std::vector<std::string> set;
    int runs = 0;
  };
  std::optional<PairFit> pair;
  if (fits.size() >= 2 && o.fit_pair_runs > 0) {
    const Effect& a = lib.effects[fits[0].effect];
    const Effect& b = lib.effects[fits[1].effect];
    log("fitting " + a.name + " and " + b.name + " together");
    auto pair_set = [&](const std::vector<double>& u) {
      std::vector<double> calibration;
      for (std::size_t i = 0; i < k; ++i) calibration.push_back(value_at(lib.calibrate[i], u[i + 2]));
      std::vector<std::string> set = effect_set(a, calibration, value_at(a.parameters[0], u[0]));
      std::vector<double> vb;
      for (const EffectParameter& q : b.parameters) vb.push_back(q.baseline);
      vb[0] = value_at(b.parameters[0], u[1]);
      for (const std::string& x : b.overrides(vb)) set.push_back(x);
      return set;
    };
    // From the best single fit with the second effect off: the pair can only improve on it.
    std::vector<double> u0{unit_of(a.parameters[0], fits[0].value), unit_of(b.parameters[0], b.parameters[0].baseline)};
    for (std::size_t i = 0; i < k; ++i) u0.push_back(unit_of(lib.calibrate[i], fits[0].calibration[i]));
    const int before = runner.runs();
    LeastSquaresOptions options = least_squares_options(o.fit_pair_runs, o.jobs, fit_roles.size());
    options.initial_jacobian = unit_jacobian({k + fits[0].effect, k + fits[1].effect});
    const std::vector<double> best_u = least_squares_in_unit_box(
                                           [&](const std::vector<std::vector<double>>& points) {
                                             std::vector<Candidate> batch;
                                             for (const auto& u : points) batch.push_back({pair_set(u), fit_roles});
                                             return residuals_of(runner.run(batch), fit_roles);
                                           },
                                           u0, options)
                                           .x;
    PairFit fit;
    fit.effects = {fits[0].effect, fits[1].effect};
    fit.values = {value_at(a.parameters[0], best_u[0]), value_at(b.parameters[0], best_u[1])};
    fit.set = pair_set(best_u);
    const Outcome best_pair = runner.run_one({fit.set, fit_roles});
    fit.rss_diagnose = rss_of(best_pair, "diagnose");
    fit.shrinkage =
        std::isfinite(fit.rss_diagnose) && rss_diag0 > 0.0 ? 1.0 - std::sqrt(fit.rss_diagnose / rss_diag0) : 0.0;
    if (!file.heldout.empty()) {
      const Outcome held = runner.run_one({fit.set, {"heldout"}});
      if (held.ok && rss_held0 > 0.0) fit.heldout_shrinkage = 1.0 - std::sqrt(rss_of(held, "heldout") / rss_held0);
    }
    fit.runs = runner.runs() - before;
    log("  together: diagnosed gap shrinks " + format_number(100.0 * fit.shrinkage, 3) + "%");
    pair = fit;
  }

  // ---- 6. decide ------------------------------------------------------------------------------
  // The model-form error the calibrated baseline already has: its RMS residual on the
  // calibration records, but at most `model_form_noise_cap` times their noise. A cause
  // present in every record (a fixture's resonance, a drifting sensor) leaves the
  // calibration records unfitted too, and must not hide under their residual.
  const double model_form_rms = model_form_error(calibration_rms, calibration_noise, o.model_form_noise_cap);
  const Json* base_records = baseline.report ? baseline.report->find("records") : nullptr;
  bool all_within = true;
  Json where = Json::object();
  std::string description;
  bool where_set = false;
  for (const Json& rec : base_records && base_records->items() ? *base_records->items() : Json::Array{}) {
    if (rec.find("role")->scalar_text() != "diagnose") continue;
    const Json* gap = rec.find("gap");
    const double rms = rec.find("rms_m")->number().value_or(0.0);
    const bool within = gap->find("within_noise")->scalar_text() == "true" ||
                        (std::isfinite(model_form_rms) && rms <= o.model_form_factor * model_form_rms);
    all_within = all_within && within;
    if (!where_set) {
      const Json* largest = gap->find("largest");
      where.set("window", *largest->find("window"))
          .set("feature", *largest->find("feature"))
          .set("band", *largest->find("band"))
          .set("onset_s", *gap->find("onset_s"))
          .set("peak_frequency_hz", *gap->find("peak_frequency_hz"));
      const auto onset = gap->find("onset_s")->number();
      description = "a " + format_number(gap->find("peak_frequency_hz")->number().value_or(0.0), 3) + " Hz component" +
                    (onset ? " from " + format_number(*onset, 3) + " s" : std::string()) + ", most in the " +
                    largest->find("window")->scalar_text().value_or("") + " window, " +
                    largest->find("band")->scalar_text().value_or("") +
                    " band; largest feature gap: " + largest->find("feature")->scalar_text().value_or("");
      where_set = true;
    }
  }
  std::string verdict = "unexplained";
  const Fit* best = fits.empty() ? nullptr : &fits.front();
  if (all_within) {
    verdict = "no_gap";
    best = nullptr;
  } else if (best) {
    const double held = best->heldout_shrinkage.value_or(best->shrinkage);
    if (held >= o.explained_shrinkage)
      verdict = "explained";
    else
      best = nullptr;
  }

  // ---- report -----------------------------------------------------------------------------------
  Json::Array ranking;
  for (const Fit& f : fits) {
    const Effect& e = lib.effects[f.effect];
    Json j = Json::object();
    j.set("effect", e.name)
        .set("doc", e.doc)
        .set("parameter", e.parameters[0].name)
        .set("screen_score", scores[f.effect].score)
        .set("value", f.value)
        .set("interval", Json::array_of(std::vector<double>{f.low, f.high}))
        // Within 2% of the range's ends: the fit pushed against the range, and the value
        // says more about the range than about the rig.
        .set("at_bound", std::min(unit_of(e.parameters[0], f.value), 1.0 - unit_of(e.parameters[0], f.value)) < 0.02)
        .set("shrinkage", f.shrinkage)
        .set("heldout_shrinkage", f.heldout_shrinkage ? Json(*f.heldout_shrinkage) : Json())
        .set("runs", f.runs)
        .set("set", Json::array_of(f.set));
    ranking.push_back(j);
  }
  Json::Array screening;
  for (std::size_t i : order) {
    Json j = Json::object();
    j.set("effect", lib.effects[i].name).set("score", scores[i].score).set("signature", scores[i].ok);
    screening.push_back(j);
  }
  Json calibrated_values = Json::object();
  for (std::size_t i = 0; i < k; ++i) calibrated_values.set(lib.calibrate[i].name, calibrated[i]);
  Json before = Json::object(), after = Json::object();
  before.set("diagnose_rms_m", gap_of_role(rss_diag0, n_diag)).set("heldout_rms_m", gap_of_role(rss_held0, n_held));
  const Fit* corrected = best ? best : (fits.empty() ? nullptr : &fits.front());
  if (corrected) {
    after.set("effect", lib.effects[corrected->effect].name)
        .set("diagnose_rms_m", gap_of_role(corrected->rss_diagnose, n_diag))
        .set("heldout_rms_m", corrected->heldout_shrinkage
                                  ? gap_of_role(rss_held0 * std::pow(1.0 - *corrected->heldout_shrinkage, 2), n_held)
                                  : Json());
  }
  Json pair_json;
  if (pair) {
    pair_json = Json::object();
    pair_json
        .set("effects", Json::array_of(std::vector<std::string>{lib.effects[pair->effects[0]].name,
                                                                lib.effects[pair->effects[1]].name}))
        .set("values", Json::array_of(std::vector<double>{pair->values[0], pair->values[1]}))
        .set("shrinkage", pair->shrinkage)
        .set("heldout_shrinkage", pair->heldout_shrinkage ? Json(*pair->heldout_shrinkage) : Json())
        .set("runs", pair->runs)
        .set("set", Json::array_of(pair->set));
  }
  Json report = Json::object();
  report.set("records", o.records)
      .set("effects", effects_path)
      .set("verdict", verdict)
      .set("best", best ? Json(lib.effects[best->effect].name) : Json())
      .set("where", where)
      .set("description", verdict == "unexplained" ? Json(description) : Json())
      .set("ranking", Json(std::move(ranking)))
      .set("screening", Json(std::move(screening)))
      .set("collinear", Json(std::move(collinear)))
      .set("pair", pair_json)
      .set("calibrated", calibrated_values)
      .set("calibration_rms_m", calibration_rms)
      .set("calibration_noise_m", std::isfinite(calibration_noise) ? Json(calibration_noise) : Json())
      .set("model_form_rms_m", std::isfinite(model_form_rms) ? Json(model_form_rms) : Json())
      .set("calibrated_set", Json::array_of(calibrated_set))
      .set("corrected_set", Json::array_of(best ? best->set : calibrated_set))
      .set("gap_before", before)
      .set("gap_after", after)
      .set("baseline_records", base_records ? *base_records : Json())
      .set("runs", runner.runs())
      .set("failed_runs", runner.failed())
      .set("wall_s", std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count());
  return report;
}

}  // namespace cosim::app::diagnosis
