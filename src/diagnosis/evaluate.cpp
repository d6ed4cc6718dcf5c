#include "src/diagnosis/evaluate.hpp"

#include <algorithm>
#include <chrono>

#include "src/model/model_error.hpp"
#include "src/run/run_guards.hpp"
#include "src/scene/channel_map.hpp"
#include "src/scene/parser.hpp"
#include "src/studies/damping.hpp"
#include "src/studies/study_input.hpp"

namespace cosim::app::diagnosis {

std::vector<PreparedRecord> prepare_records(const RecordsFile& file, const std::vector<std::string>& overrides,
                                            const std::vector<std::string>& roles) {
  for (const std::string& role : roles)
    if (role != "calibrate" && role != "diagnose" && role != "heldout")
      throw InvalidStudyInput("roles", "\"" + role + "\" is not one of: calibrate, diagnose, heldout");
  const ChannelMap map = load_channel_map(file.map);
  std::vector<PreparedRecord> out;
  for (const RecordEntry* e : file.all()) {
    if (!roles.empty() && std::find(roles.begin(), roles.end(), e->role) == roles.end()) continue;
    PreparedRecord p;
    p.entry = *e;
    p.overrides = e->overrides;
    p.overrides.insert(p.overrides.end(), overrides.begin(), overrides.end());
    try {
      p.spec = load_scene(file.scene, p.overrides);
    } catch (const Error& error) {
      // The scene's own message, and which record's overrides it ran with.
      throw Error(error.context(), error.message() + " (scene of the " + e->role + " record at " + e->where + ")");
    }
    p.probe = choose_probe(p.spec, "", map.channel_probe, map.channel_probe_where).probe;
    p.record = read_measured_channel(e->file, map);
    out.push_back(std::move(p));
  }
  return out;
}

RecordEvaluation evaluate_record(const PreparedRecord& p, double t0_max_s, double sample_every_s,
                                 const EvaluateOptions& o) {
  RecordEvaluation r;
  r.entry = p.entry;
  r.overrides = p.overrides;
  r.record = p.record;
  r.probe = p.spec.probes[p.probe].name;
  // Compared from the release on, and the samples before it that the time offset can
  // bring in (their residual shows a misaligned release).
  const RecordComparison comparison(p.record, t0_max_s);
  const double end_time = comparison.end_time() + t0_max_s + sample_every_s;
  const auto start = std::chrono::steady_clock::now();
  try {
    const ProbeHistory h = simulate_probe(p.spec, p.probe, end_time, sample_every_s);
    r.steps = h.steps;
    const auto offset = comparison.best_offset(h, t0_max_s, sample_every_s);
    r.compared = comparison.compare(h, offset.first, o.ring_down);
    r.gap = analyse_gap(r.compared, p.record, o.gap);
  } catch (const RunGuardError& e) {
    r.failure = e.what();
  } catch (const FeStateError& e) {  // an inverted element, a non-finite state
    r.failure = e.what();
  }
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

EvaluationResult evaluate_records(const RecordsFile& file, const EvaluateOptions& o,
                                  const std::function<void(const RecordEvaluation&)>& on_record) {
  return evaluate_records(file, prepare_records(file, o.overrides, o.roles), o, on_record);
}

EvaluationResult evaluate_records(const RecordsFile& file, const std::vector<PreparedRecord>& prepared,
                                  const EvaluateOptions& o,
                                  const std::function<void(const RecordEvaluation&)>& on_record) {
  const auto start = std::chrono::steady_clock::now();
  EvaluationResult result;
  for (const PreparedRecord& p : prepared) {
    result.records.push_back(evaluate_record(p, file.t0_max_s, file.sample_every_s, o));
    ++result.runs;
    if (!result.records.back().failure.empty()) ++result.failed_runs;
    if (on_record) on_record(result.records.back());
  }
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace cosim::app::diagnosis
