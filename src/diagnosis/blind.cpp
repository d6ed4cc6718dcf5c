#include "src/diagnosis/blind.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <map>
#include <random>
#include <sstream>

#include "src/diagnosis/diagnose.hpp"
#include "src/diagnosis/evaluate.hpp"
#include "src/io/output_files.hpp"
#include "src/model/model_error.hpp"
#include "src/run/run_guards.hpp"
#include "src/scene/channel_map.hpp"
#include "src/scene/effect_library.hpp"
#include "src/scene/records_file.hpp"
#include "src/scene/sweep_grid.hpp"
#include "src/studies/damping.hpp"
#include "src/studies/study_input.hpp"

namespace cosim::app::diagnosis {

namespace fs = std::filesystem;

namespace {

constexpr int kDrawTries = 8;
constexpr const char* kLabelsFile = "sealed/labels.json";

// What a case holds: its cause and the truth it was made with.
struct CaseDraw {
  std::string kind;   // in_library, none, out_of_library
  std::string cause;  // the effect's name, or "none"
  const EffectTruth* truth = nullptr;
  double value = 0.0;
  std::vector<std::string> calibration;  // the true calibrated parameters, as k=v
  Json calibrated = Json::object();
  std::vector<double> offsets_s;  // per record: the true release's offset from the template's
  double signature_m = 0.0, noise_m = 0.0;
  int tries = 0;
};

// One template record: its CSV, where its channel's columns are, its rest, noise and
// frame.
struct TemplateRecord {
  PreparedRecord prepared;
  CsvTable table;
  std::size_t time_column = 0;
  std::vector<double> rest;   // per column: the mean over the map's baseline (its first row at 0)
  std::vector<double> noise;  // per column: sigma from second differences before the release
  std::size_t frames_before_release = 0;
  // channel component c (scene frame) -> capture-frame columns and their weights:
  // column value = rest + sum_c R(c, axis) u_c, for the channel's columns.
  std::array<std::ptrdiff_t, 3> channel_columns{-1, -1, -1};  // per capture axis
};

// A generator seeded with the words of (seed, ...): std::seed_seq takes 32-bit words,
// so the 64-bit seed goes in as two.
std::mt19937_64 seeded(unsigned long long seed, std::initializer_list<std::uint32_t> more) {
  std::vector<std::uint32_t> words{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32)};
  words.insert(words.end(), more.begin(), more.end());
  std::seed_seq seq(words.begin(), words.end());
  return std::mt19937_64(seq);
}

double quiet_noise(const std::vector<double>& x, std::size_t rows_before_release) {
  // Second differences of white noise have variance 6 sigma^2; a smooth signal adds
  // next to nothing at the rig's sampling (the same estimator as src/diagnosis/gap.hpp).
  if (rows_before_release < 8) return std::nan("");
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 1; i + 1 < rows_before_release; ++i) {
    const double d2 = x[i + 1] - 2.0 * x[i] + x[i - 1];
    sum += d2 * d2;
    ++n;
  }
  return std::sqrt(sum / (6.0 * static_cast<double>(n)));
}

TemplateRecord read_template(PreparedRecord prepared, const ChannelMap& map, double noise_m) {
  TemplateRecord t;
  t.prepared = std::move(prepared);
  t.table = read_csv_table(t.prepared.entry.file);
  t.time_column = t.table.column(map.time_column, map.time_where);
  const std::vector<double>& time = t.table.values[t.time_column];
  const double release = t.prepared.record.release_time_s;
  std::size_t before = 0, baseline = 0;
  while (before < time.size() && time[before] < release) ++before;
  while (baseline < time.size() && time[baseline] - time.front() <= map.baseline_s) ++baseline;
  baseline = std::max<std::size_t>(baseline, 1);
  t.frames_before_release = before;
  for (std::size_t c = 0; c < t.table.columns.size(); ++c) {
    const std::vector<double>& x = t.table.values[c];
    double mean = 0.0;
    for (std::size_t i = 0; i < baseline; ++i) mean += x[i];
    t.rest.push_back(mean / static_cast<double>(baseline));
    double sigma = noise_m > 0.0 ? noise_m : quiet_noise(x, before);
    if (c != t.time_column && std::isnan(sigma))
      throw StudyError(t.prepared.entry.file + ": fewer than 8 frames before the release, so the noise of column " +
                       t.table.columns[c] + " cannot be estimated: give blind.noise_m in the effect library");
    t.noise.push_back(c == t.time_column ? 0.0 : sigma);
  }
  const MarkerColumns* channel =
      map.channel_is_displacement ? map.find_displacement(map.channel_marker) : map.find_marker(map.channel_marker);
  for (int axis = 0; axis < 3; ++axis)
    if (!channel->columns[axis].empty())
      t.channel_columns[axis] = static_cast<std::ptrdiff_t>(t.table.column(channel->columns[axis], channel->where));
  return t;
}

// A record transform (EffectTruth::post) applied to the scene-frame displacement
// samples u at times t (from the release), on the compared components.
void apply_transform(const EffectTruth& truth, double value, const std::vector<double>& t,
                     std::vector<std::array<double, 3>>& u, const std::array<bool, 3>& components) {
  if (truth.post == "lowpass2") {
    // Two first-order sections, each y' = (x - y) / (value / 2), exact for a signal
    // held over each sample step (zero-order hold).
    const double tau = 0.5 * value;
    if (tau <= 0.0) return;
    for (int pass = 0; pass < 2; ++pass) {
      std::array<double, 3> y = u.front();
      for (std::size_t i = 1; i < u.size(); ++i) {
        const double a = std::exp(-(t[i] - t[i - 1]) / tau);
        for (int c = 0; c < 3; ++c) y[c] = a * y[c] + (1.0 - a) * u[i][c];
        u[i] = y;
      }
    }
  } else if (truth.post == "resonance") {
    const double w = 2.0 * M_PI * truth.f_hz, wd = w * std::sqrt(1.0 - truth.zeta * truth.zeta);
    for (std::size_t i = 0; i < u.size(); ++i) {
      const double s = t[i] - truth.onset_s;
      if (s < 0.0) continue;
      const double add = value * std::exp(-truth.zeta * w * s) * std::sin(wd * s);
      for (int c = 0; c < 3; ++c)
        if (components[c]) u[i][c] += add;
    }
  } else if (truth.post == "drift") {
    const double end = t.back() > 0.0 ? t.back() : 1.0;
    for (std::size_t i = 0; i < u.size(); ++i)
      for (int c = 0; c < 3; ++c)
        if (components[c] && t[i] > 0.0) u[i][c] += value * t[i] / end;
  }
}

// The channel's scene-frame displacement at the template's times (from the true
// release, offset by offset_s from the template's), rest before it.
std::vector<std::array<double, 3>> sample_channel(const ProbeHistory& h, const std::vector<double>& t,
                                                  double offset_s) {
  std::vector<std::array<double, 3>> u(t.size(), std::array<double, 3>{0.0, 0.0, 0.0});
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] - offset_s > 0.0) u[i] = displacement_at(h, t[i] - offset_s);
  return u;
}

std::vector<double> times_from_release(const TemplateRecord& r) {
  std::vector<double> t = r.table.values[r.time_column];
  for (double& x : t) x -= r.prepared.record.release_time_s;
  return t;
}

double draw_in(const EffectParameter& p, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double u = unit(rng);
  return p.log_scale ? p.min * std::pow(p.max / p.min, u) : p.min + u * (p.max - p.min);
}

std::string format_value(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.9g", v);
  return buffer;
}

// Runs the truth model of every template record; a run a guard stops returns nullopt.
std::optional<std::vector<ProbeHistory>> run_truth(const RecordsFile& file, const std::vector<TemplateRecord>& records,
                                                   const std::vector<std::string>& overrides,
                                                   const std::vector<std::size_t>& which, double offset_margin_s) {
  std::vector<ProbeHistory> out(records.size());
  const std::vector<PreparedRecord> truth = prepare_records(file, overrides);
  for (std::size_t i : which) {
    const std::vector<double>& time = records[i].table.values[records[i].time_column];
    const double end = time.back() - records[i].prepared.record.release_time_s + offset_margin_s + file.sample_every_s;
    try {
      out[i] = simulate_probe(truth[i].spec, truth[i].probe, std::max(end, file.sample_every_s), file.sample_every_s);
    } catch (const RunGuardError&) {
      return std::nullopt;
    } catch (const FeStateError&) {
      return std::nullopt;
    }
  }
  return out;
}

// The compared-component RMS of a - b over the samples after the release.
double signature_rms(const std::vector<std::array<double, 3>>& a, const std::vector<std::array<double, 3>>& b,
                     const std::vector<double>& t, const std::array<bool, 3>& components) {
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] <= 0.0) continue;
    for (int c = 0; c < 3; ++c)
      if (components[c]) {
        sum += (a[i][c] - b[i][c]) * (a[i][c] - b[i][c]);
        ++n;
      }
  }
  return n ? std::sqrt(sum / static_cast<double>(n)) : 0.0;
}

// The CSV of one synthetic record in its template's layout.
std::string record_csv(const TemplateRecord& r, const std::vector<std::array<double, 3>>& u_scene,
                       std::mt19937_64& rng) {
  const Eigen::Matrix3d to_capture = r.prepared.record.rotation.transpose();  // scene -> capture
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::ostringstream csv;
  for (std::size_t c = 0; c < r.table.columns.size(); ++c) csv << (c ? "," : "") << r.table.columns[c];
  csv << "\n";
  const std::size_t rows = r.table.rows();
  for (std::size_t i = 0; i < rows; ++i) {
    const Eigen::Vector3d u_capture = to_capture * Eigen::Vector3d(u_scene[i][0], u_scene[i][1], u_scene[i][2]);
    for (std::size_t c = 0; c < r.table.columns.size(); ++c) {
      double v = 0.0;
      if (c == r.time_column) {
        v = r.table.values[c][i];
      } else {
        v = r.rest[c] + r.noise[c] * gauss(rng);
        for (int axis = 0; axis < 3; ++axis)
          if (r.channel_columns[axis] == static_cast<std::ptrdiff_t>(c)) v += u_capture[axis];
      }
      csv << (c ? "," : "") << format_value(v);
    }
    csv << "\n";
  }
  return csv.str();
}

std::string case_name(int k) {
  char buffer[16];
  std::snprintf(buffer, sizeof buffer, "case_%03d", k);
  return buffer;
}

// The kinds of the N cases: round(N share) none and out-of-library, the rest
// in-library, shuffled; in-library cases cycle over the drawable effects in a shuffled
// order, out-of-library ones over their list.
std::vector<std::pair<std::string, std::size_t>> case_kinds(int n, const BlindSpec& blind, std::size_t in_library,
                                                            std::mt19937_64& rng) {
  const int n_none = static_cast<int>(std::lround(n * blind.none_share));
  const int n_out = blind.out_of_library.empty() ? 0 : static_cast<int>(std::lround(n * blind.out_of_library_share));
  const int n_in = std::max(0, n - n_none - n_out);
  std::vector<std::size_t> effect_order(in_library);
  for (std::size_t i = 0; i < in_library; ++i) effect_order[i] = i;
  std::shuffle(effect_order.begin(), effect_order.end(), rng);
  std::vector<std::pair<std::string, std::size_t>> kinds;
  for (int i = 0; i < n_in; ++i)
    kinds.emplace_back("in_library", in_library ? effect_order[static_cast<std::size_t>(i) % in_library] : 0);
  for (int i = 0; i < n_none && static_cast<int>(kinds.size()) < n; ++i) kinds.emplace_back("none", 0);
  for (int i = 0; i < n_out && static_cast<int>(kinds.size()) < n; ++i)
    kinds.emplace_back("out_of_library", static_cast<std::size_t>(i) % blind.out_of_library.size());
  std::shuffle(kinds.begin(), kinds.end(), rng);
  return kinds;
}

std::string records_yaml(const RecordsFile& file, const std::vector<TemplateRecord>& records) {
  // Keys and values quoted as YAML double-quoted scalars (the records file reader takes
  // a quoted flow list's text as --set does).
  const auto quoted = [](const std::string& s) {
    std::string q = "\"";
    for (char ch : s) {
      if (ch == '"' || ch == '\\') q += '\\';
      q += ch;
    }
    return q + "\"";
  };
  std::ostringstream y;
  y << "# Synthetic records made by `cosim blind make`; the cause is not in this directory.\n";
  y << "scene: " << quoted(fs::absolute(file.scene).lexically_normal().string()) << "\n";
  y << "map: " << quoted(fs::absolute(file.map).lexically_normal().string()) << "\n";
  y << "align: {t0_max_s: " << format_value(file.t0_max_s) << "}\n";
  y << "sample_every_s: " << format_value(file.sample_every_s) << "\n";
  std::map<std::string, int> index;
  std::string role;
  for (const TemplateRecord& r : records) {
    if (r.prepared.entry.role != role) {
      role = r.prepared.entry.role;
      y << role << ":\n";
    }
    const int i = index[role]++;
    y << "  - file: " << role << "_" << i << ".csv\n";
    y << "    set: {";
    for (std::size_t k = 0; k < r.prepared.entry.overrides.size(); ++k) {
      const std::string& kv = r.prepared.entry.overrides[k];
      const std::size_t eq = kv.find('=');
      y << (k ? ", " : "") << quoted(kv.substr(0, eq)) << ": " << quoted(kv.substr(eq + 1));
    }
    y << "}\n";
  }
  return y.str();
}

// Every input of `make`, read and checked: the template records, the truth model's
// overrides, and every truth form at both ends of its range on every record.
struct MakeInputs {
  RecordsFile file;
  std::string effects_path;
  EffectLibrary lib;
  std::vector<std::size_t> drawable;  // effects with a truth form
  std::vector<TemplateRecord> records;
};

MakeInputs read_make_inputs(const BlindMakeOptions& o) {
  if (o.cases < 1) throw InvalidStudyInput("--n", "must be >= 1");
  if (o.cases > 10000) throw InvalidStudyInput("--n", "at most 10000 cases");
  if (!(o.signature_factor > 0.0)) throw InvalidStudyInput("signature_factor", "must be > 0");
  MakeInputs in;
  in.file = load_records_file(o.records);
  const RecordsFile& file = in.file;
  in.effects_path = !o.effects.empty() ? o.effects : file.effects;
  if (in.effects_path.empty())
    throw InvalidStudyInput("--effects", "no effect library: give --effects or name one in " + o.records);
  in.lib = load_effect_library(in.effects_path);
  const EffectLibrary& lib = in.lib;
  if (!lib.blind)
    throw InvalidStudyInput("--effects", in.effects_path + " has no blind: section (how the truth model differs)");
  const BlindSpec& blind = *lib.blind;
  for (std::size_t i = 0; i < lib.effects.size(); ++i)
    if (lib.effects[i].truth) in.drawable.push_back(i);
  if (in.drawable.empty() && blind.none_share + blind.out_of_library_share < 1.0)
    throw InvalidStudyInput("--effects", in.effects_path + ": no effect has a truth: form, so none can be drawn");
  const ChannelMap map = load_channel_map(file.map);
  for (PreparedRecord& p : prepare_records(file, blind.set))
    in.records.push_back(read_template(std::move(p), map, blind.noise_m));
  const auto check_overrides = [&](const std::vector<std::string>& extra, const std::string& where) {
    std::vector<std::string> all = blind.set;
    all.insert(all.end(), extra.begin(), extra.end());
    try {
      (void)prepare_records(file, all, {});
    } catch (const Error& e) {
      throw Error(e.context(), e.message() + " (the truth form at " + where + ")");
    }
  };
  for (std::size_t i : in.drawable) {
    const EffectTruth& t = *lib.effects[i].truth;
    check_overrides(t.overrides(t.value.min), t.where);
    check_overrides(t.overrides(t.value.max), t.where);
  }
  return in;
}

}  // namespace

void check_blind_make_inputs(const BlindMakeOptions& options) { (void)read_make_inputs(options); }

Json make_blind_set(const BlindMakeOptions& o) {
  const auto wall_start = std::chrono::steady_clock::now();
  const auto log = [&o](const std::string& line) {
    if (o.log) o.log(line);
  };
  // Every input is read and checked before the directory is made.
  const MakeInputs in = read_make_inputs(o);
  const RecordsFile& file = in.file;
  const std::string& effects_path = in.effects_path;
  const EffectLibrary& lib = in.lib;
  const BlindSpec& blind = *lib.blind;
  const std::vector<std::size_t>& drawable = in.drawable;
  const std::vector<TemplateRecord>& records = in.records;
  std::vector<std::size_t> diagnosed;
  for (std::size_t i = 0; i < records.size(); ++i)
    if (records[i].prepared.entry.role == "diagnose") diagnosed.push_back(i);
  if (diagnosed.empty())
    for (std::size_t i = 0; i < records.size(); ++i) diagnosed.push_back(i);
  std::vector<std::size_t> every(records.size());
  for (std::size_t i = 0; i < records.size(); ++i) every[i] = i;

  const fs::path out = o.out;
  std::error_code ec;
  if (fs::exists(out, ec) && !(fs::is_directory(out, ec) && fs::is_empty(out, ec)))
    throw InvalidStudyInput("--out", o.out + " exists and is not an empty directory");
  const fs::path staging = out.string() + ".partial";
  fs::remove_all(staging, ec);
  fs::create_directories(staging / "sealed");
  struct RemoveOnError {
    fs::path dir;
    bool keep = false;
    ~RemoveOnError() {
      std::error_code ignored;
      if (!keep) fs::remove_all(dir, ignored);
    }
  } guard{staging};

  std::mt19937_64 set_rng = seeded(o.seed, {0x5eedu});
  const std::vector<std::pair<std::string, std::size_t>> kinds = case_kinds(o.cases, blind, drawable.size(), set_rng);
  Json::Array case_list, label_list;
  int runs = 0;
  const double margin = file.t0_max_s;
  std::vector<std::vector<double>> since_release;  // each record's time axis from its release
  for (const TemplateRecord& r : records) since_release.push_back(times_from_release(r));
  for (int k = 0; k < o.cases; ++k) {
    if (o.stop && o.stop->load()) throw StudyError("stopped by a signal: nothing was written");
    std::mt19937_64 rng = seeded(o.seed, {static_cast<std::uint32_t>(k) + 1});
    CaseDraw d;
    d.kind = kinds[static_cast<std::size_t>(k)].first;
    const std::size_t which = kinds[static_cast<std::size_t>(k)].second;
    if (d.kind == "in_library") {
      d.cause = lib.effects[drawable[which]].name;
      d.truth = &*lib.effects[drawable[which]].truth;
    } else if (d.kind == "out_of_library") {
      d.cause = blind.out_of_library[which].first;
      d.truth = &blind.out_of_library[which].second;
    } else {
      d.cause = "none";
    }
    std::uniform_real_distribution<double> sym(-1.0, 1.0);
    for (const EffectParameter& p : lib.calibrate) {
      if (std::isnan(p.baseline)) continue;  // the scene's own value is the truth
      const double v = std::clamp(p.baseline * std::exp(blind.calibrate_spread * sym(rng)), p.min, p.max);
      d.calibration.push_back(p.override_for(v));
      d.calibrated.set(p.name, v);
    }
    // A record that starts at its release (no frame before it, its rest the first
    // frame) can only start early, never miss the release.
    for (std::size_t i = 0; i < records.size(); ++i) {
      const double offset = 0.25 * file.t0_max_s * sym(rng);
      d.offsets_s.push_back(records[i].frames_before_release > 0 ? offset : std::abs(offset));
    }
    std::vector<std::string> base = blind.set;
    base.insert(base.end(), d.calibration.begin(), d.calibration.end());

    // The records without the effect: the "none" case's records, and the reference of
    // the signature check.
    const std::optional<std::vector<ProbeHistory>> without = run_truth(file, records, base, every, margin);
    runs += static_cast<int>(records.size());
    if (!without) throw StudyError(case_name(k) + ": the truth model without an effect failed its run guards");
    std::vector<std::vector<std::array<double, 3>>> u0(records.size()), u(records.size());
    for (std::size_t i = 0; i < records.size(); ++i) {
      u0[i] = sample_channel((*without)[i], since_release[i], d.offsets_s[i]);
      u[i] = u0[i];
    }
    double noise = 0.0;
    for (std::size_t i : diagnosed)
      for (int axis = 0; axis < 3; ++axis)
        if (records[i].channel_columns[axis] >= 0)
          noise = std::max(noise, records[i].noise[static_cast<std::size_t>(records[i].channel_columns[axis])]);
    d.noise_m = noise;
    if (d.truth) {
      const EffectTruth& t = *d.truth;
      for (int attempt = 1; attempt <= kDrawTries + 1; ++attempt) {
        const bool last = attempt == kDrawTries + 1;  // the range's top
        d.value = last ? t.value.max : draw_in(t.value, rng);
        d.tries = attempt;
        std::vector<std::vector<std::array<double, 3>>> candidate(records.size());
        if (!t.post.empty()) {
          for (std::size_t i = 0; i < records.size(); ++i) {
            candidate[i] = u0[i];
            apply_transform(t, d.value, since_release[i], candidate[i],
                            records[i].prepared.record.components);
          }
        } else {
          std::vector<std::string> with = base;
          const std::vector<std::string> on = t.overrides(d.value);
          with.insert(with.end(), on.begin(), on.end());
          const std::optional<std::vector<ProbeHistory>> h = run_truth(file, records, with, every, margin);
          runs += static_cast<int>(records.size());
          if (!h) {  // a truth the guards stop is drawn again
            if (last)
              throw StudyError(case_name(k) + ": " + d.cause + " at the top of its truth range (" +
                               format_value(t.value.max) + ") fails its run guards (" + t.where + ")");
            continue;
          }
          for (std::size_t i = 0; i < records.size(); ++i)
            candidate[i] = sample_channel((*h)[i], since_release[i], d.offsets_s[i]);
        }
        double signature = 0.0;
        for (std::size_t i : diagnosed)
          signature = std::max(signature, signature_rms(candidate[i], u0[i], since_release[i],
                                                        records[i].prepared.record.components));
        if (signature >= o.signature_factor * noise || last) {
          d.signature_m = signature;
          u = std::move(candidate);
          break;
        }
      }
      if (d.signature_m < o.signature_factor * noise)
        log(case_name(k) + ": " + d.cause + " at its range's top leaves " + format_value(d.signature_m) +
            " m on the diagnosed records, below " + format_value(o.signature_factor) + " x the noise " +
            format_value(noise) + " m (kept, and marked weak in the labels)");
    }

    const fs::path dir = staging / case_name(k);
    fs::create_directories(dir);
    std::map<std::string, int> index;
    for (std::size_t i = 0; i < records.size(); ++i) {
      const std::string& role = records[i].prepared.entry.role;
      std::mt19937_64 noise_rng =
          seeded(o.seed, {static_cast<std::uint32_t>(k) + 1, static_cast<std::uint32_t>(i) + 1});
      write_file_atomically(dir / (role + "_" + std::to_string(index[role]++) + ".csv"),
                            record_csv(records[i], u[i], noise_rng));
    }
    write_file_atomically(dir / "records.yaml", records_yaml(file, records));
    Json label = Json::object();
    label.set("case", case_name(k))
        .set("kind", d.kind)
        .set("cause", d.cause)
        .set("value", d.truth ? Json(d.value) : Json())
        .set("truth_form",
             d.truth ? Json(d.truth->post.empty() ? "scene overrides" : "record transform " + d.truth->post) : Json())
        .set("truth_doc", d.truth ? Json(d.truth->doc) : Json())
        .set("calibrated", d.calibrated)
        .set("release_offsets_s", Json::array_of(d.offsets_s))
        .set("signature_m", d.signature_m)
        .set("noise_m", d.noise_m)
        .set("weak", d.truth ? Json(d.signature_m < o.signature_factor * d.noise_m) : Json(false))
        .set("draws", d.tries);
    label_list.push_back(std::move(label));
    case_list.push_back(Json(case_name(k)));
    log(case_name(k) + " written (" + std::to_string(k + 1) + " of " + std::to_string(o.cases) + ")");
  }
  Json manifest = Json::object();
  manifest.set("records", fs::absolute(o.records).lexically_normal().string())
      .set("effects", fs::absolute(effects_path).lexically_normal().string())
      .set("seed", static_cast<long long>(o.seed))
      .set("n", o.cases)
      .set("truth_set", Json::array_of(blind.set))
      .set("signature_factor", o.signature_factor)
      .set("cases", Json(std::move(case_list)))
      .set("labels", kLabelsFile)
      .set("runs", runs)
      .set("wall_s", std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count());
  Json sealed = Json::object();
  sealed.set("cases", Json(std::move(label_list)));
  write_file_atomically(staging / kLabelsFile, sealed.dump() + "\n");
  write_file_atomically(staging / "cases.json", manifest.dump() + "\n");
  fs::remove(out, ec);  // an empty directory given as --out
  fs::rename(staging, out, ec);
  if (ec) throw StudyError("renaming " + staging.string() + " to " + o.out + " failed: " + ec.message());
  guard.keep = true;
  return manifest;
}

namespace {

Json read_json_file(const fs::path& path, const std::string& what) {
  std::ifstream in(path);
  if (!in) throw InvalidStudyInput(what, path.string() + " cannot be read");
  std::ostringstream text;
  text << in.rdbuf();
  std::optional<Json> j = json_from_text(text.str());
  if (!j || !j->members()) throw InvalidStudyInput(what, path.string() + " is not a JSON object");
  return *j;
}

std::string text_of(const Json& j, const std::string& key) {
  const Json* v = j.find(key);
  return v && v->scalar_text() ? *v->scalar_text() : "";
}

double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

Json share(int hits, int n) { return n ? Json(static_cast<double>(hits) / n) : Json(); }

std::string percent(const Json* v) {
  if (!v || !v->number()) return "-";
  char buffer[16];
  std::snprintf(buffer, sizeof buffer, "%.0f%%", 100.0 * *v->number());
  return buffer;
}

std::string score_markdown(const Json& s) {
  std::ostringstream md;
  md << "# Blind score\n\n";
  const Json& in = *s.find("in_library");
  const Json& none = *s.find("none");
  const Json& out = *s.find("out_of_library");
  md << "| measure | cases | value | target |\n|---|---|---|---|\n";
  md << "| in-library top-1 | " << text_of(in, "n") << " | " << percent(in.find("top1")) << " | >= 90% |\n";
  md << "| in-library top-2 | " << text_of(in, "n") << " | " << percent(in.find("top2")) << " | |\n";
  md << "| out-of-library `unexplained` | " << text_of(out, "n") << " | " << percent(out.find("unexplained"))
     << " | >= 80% |\n";
  md << "| none `no_gap` | " << text_of(none, "n") << " | " << percent(none.find("no_gap")) << " | >= 80% |\n";
  md << "| median held-out shrinkage | " << text_of(in, "n") << " | " << percent(s.find("median_heldout_shrinkage"))
     << " | >= 70% |\n\n";
  md << "| case | cause | verdict | best | value | truth |\n|---|---|---|---|---|---|\n";
  for (const Json& c : *s.find("cases")->items())
    md << "| " << text_of(c, "case") << " | " << text_of(c, "cause") << " | " << text_of(c, "verdict") << " | "
       << text_of(c, "best") << " | " << text_of(c, "value") << " | " << text_of(c, "truth") << " |\n";
  return md.str();
}

}  // namespace

Json score_blind_set(const BlindScoreOptions& o) {
  const auto wall_start = std::chrono::steady_clock::now();
  const auto log = [&o](const std::string& line) {
    if (o.log) o.log(line);
  };
  const fs::path dir = o.dir;
  const Json manifest = read_json_file(dir / "cases.json", "DIR");
  const std::string effects = !o.effects.empty() ? o.effects : text_of(manifest, "effects");
  const Json* case_list = manifest.find("cases");
  if (!case_list || !case_list->items() || case_list->items()->empty())
    throw InvalidStudyInput("DIR", (dir / "cases.json").string() + " lists no cases");
  std::vector<std::string> names;
  for (const Json& c : *case_list->items()) names.push_back(c.scalar_text().value_or(""));
  for (const std::string& name : names)
    if (name.empty() || !fs::exists(dir / name / "records.yaml"))
      throw InvalidStudyInput("DIR", (dir / name / "records.yaml").string() + " is missing");

  // Every diagnosis runs before the labels are opened.
  std::vector<Json> reports;
  int runs = 0, reused = 0;
  for (std::size_t k = 0; k < names.size(); ++k) {
    if (o.stop && o.stop->load()) throw StudyError("stopped by a signal after " + std::to_string(k) + " cases");
    const fs::path out = dir / names[k] / "diagnosis";
    const fs::path report = out / "diagnosis.json";
    if (fs::exists(report)) {
      reports.push_back(read_json_file(report, "DIR"));
      ++reused;
      log(names[k] + ": diagnosis read back");
      continue;
    }
    std::error_code ec;
    fs::remove_all(out, ec);  // what an interrupted score left
    fs::create_directories(out);
    DiagnoseOptions d = o.diagnosis;
    d.records = (dir / names[k] / "records.yaml").string();
    d.effects = effects;
    d.out = out.string();
    d.stop = o.stop;
    d.log = {};
    Json r = diagnose(d);
    write_file_atomically(report, r.dump() + "\n");
    runs += static_cast<int>(r.find("runs")->number().value_or(0.0));
    log(names[k] + ": " + text_of(r, "verdict") + (text_of(r, "best").empty() ? "" : " (" + text_of(r, "best") + ")") +
        ", " + text_of(r, "runs") + " runs");
    reports.push_back(std::move(r));
  }

  const Json sealed = read_json_file(dir / kLabelsFile, "DIR");
  std::map<std::string, Json> labels;
  for (const Json& l : *sealed.find("cases")->items()) labels[text_of(l, "case")] = l;
  int in_n = 0, top1 = 0, top2 = 0, none_n = 0, no_gap = 0, out_n = 0, unexplained = 0, weak = 0;
  std::vector<double> shrinkages, parameter_errors;
  std::map<std::string, std::map<std::string, int>> confusion;
  Json::Array rows;
  for (std::size_t k = 0; k < names.size(); ++k) {
    const Json& r = reports[k];
    const auto label = labels.find(names[k]);
    if (label == labels.end()) throw InvalidStudyInput("DIR", std::string(kLabelsFile) + " has no " + names[k]);
    const std::string kind = text_of(label->second, "kind"), cause = text_of(label->second, "cause");
    const std::string verdict = text_of(r, "verdict"), best = text_of(r, "best");
    const std::string answer = verdict == "explained" ? best : verdict;
    const Json::Array* ranking = r.find("ranking") ? r.find("ranking")->items() : nullptr;
    std::vector<std::string> ranked;
    if (ranking)
      for (const Json& e : *ranking) ranked.push_back(text_of(e, "effect"));
    const Json* best_entry = nullptr;
    if (ranking)
      for (const Json& e : *ranking)
        if (text_of(e, "effect") == best) best_entry = &e;
    ++confusion[kind == "out_of_library" ? "out_of_library" : cause][answer];
    if (label->second.find("weak") && text_of(label->second, "weak") == "true") ++weak;
    Json row = Json::object();
    row.set("case", names[k])
        .set("kind", kind)
        .set("cause", cause)
        .set("verdict", verdict)
        .set("best", best.empty() ? Json() : Json(best));
    if (kind == "in_library") {
      ++in_n;
      const bool first = answer == cause;
      const bool second = std::find(ranked.begin(), ranked.begin() + std::min<std::size_t>(2, ranked.size()), cause) !=
                          ranked.begin() + std::min<std::size_t>(2, ranked.size());
      top1 += first;
      top2 += second;
      const double shrink =
          best_entry && best_entry->find("heldout_shrinkage") && best_entry->find("heldout_shrinkage")->number()
              ? *best_entry->find("heldout_shrinkage")->number()
              : 0.0;
      shrinkages.push_back(verdict == "explained" ? shrink : 0.0);
      const double truth = label->second.find("value")->number().value_or(std::nan(""));
      const double value = best_entry ? best_entry->find("value")->number().value_or(std::nan("")) : std::nan("");
      if (first && std::isfinite(truth) && truth != 0.0 && std::isfinite(value))
        parameter_errors.push_back(std::abs(value - truth) / std::abs(truth));
      row.set("top2", second).set("value", std::isfinite(value) ? Json(value) : Json()).set("truth", truth);
      row.set("heldout_shrinkage", verdict == "explained" ? Json(shrink) : Json());
    } else if (kind == "none") {
      ++none_n;
      no_gap += verdict == "no_gap";
    } else {
      ++out_n;
      unexplained += verdict == "unexplained";
      row.set("truth", *label->second.find("value"));
    }
    rows.push_back(std::move(row));
  }
  Json confusion_json = Json::object();
  for (const auto& [cause, answers] : confusion) {
    Json a = Json::object();
    for (const auto& [answer, count] : answers) a.set(answer.empty() ? "(none)" : answer, count);
    confusion_json.set(cause, a);
  }
  const double med = median(shrinkages);
  Json in_json = Json::object(), none_json = Json::object(), out_json = Json::object(), errors = Json::object();
  in_json.set("n", in_n).set("top1", share(top1, in_n)).set("top2", share(top2, in_n));
  none_json.set("n", none_n).set("no_gap", share(no_gap, none_n));
  out_json.set("n", out_n).set("unexplained", share(unexplained, out_n));
  errors.set("n", static_cast<int>(parameter_errors.size()))
      .set("median", parameter_errors.empty() ? Json() : Json(median(parameter_errors)))
      .set("max", parameter_errors.empty() ? Json()
                                           : Json(*std::max_element(parameter_errors.begin(), parameter_errors.end())));
  Json acceptance = Json::object();
  acceptance.set("top1_at_least_0.9", in_n ? Json(top1 >= 0.9 * in_n) : Json())
      .set("out_of_library_unexplained_at_least_0.8", out_n ? Json(unexplained >= 0.8 * out_n) : Json())
      .set("none_no_gap_at_least_0.8", none_n ? Json(no_gap >= 0.8 * none_n) : Json())
      .set("median_heldout_shrinkage_at_least_0.7", in_n ? Json(med >= 0.7) : Json());
  Json score = Json::object();
  score.set("dir", dir.string())
      .set("effects", effects)
      .set("cases", Json(std::move(rows)))
      .set("in_library", in_json)
      .set("none", none_json)
      .set("out_of_library", out_json)
      .set("confusion", confusion_json)
      .set("median_heldout_shrinkage", std::isfinite(med) ? Json(med) : Json())
      .set("parameter_error", errors)
      .set("weak_cases", weak)
      .set("acceptance", acceptance)
      .set("runs", runs)
      .set("reused_diagnoses", reused)
      .set("wall_s", std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count());
  write_file_atomically(dir / "score.json", score.dump() + "\n");
  write_file_atomically(dir / "score.md", score_markdown(score));
  return score;
}

}  // namespace cosim::app::diagnosis
