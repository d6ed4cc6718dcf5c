#pragma once
// The gap of a scene on every record of a records file (`cosim diagnose evaluate`):
// each record's scene is the records file's scene with the record's own overrides and
// then the caller's, run with the run guards (a run they stop is a failed record,
// never a gap); the simulated probe named by the channel map is aligned with the
// record by the map's frame and release and a time offset |t0| <= align.t0_max_s
// (src/studies/record_comparison.hpp), and no model parameter is fitted. The gap of
// each aligned pair is src/diagnosis/gap.hpp's.
//
// Every input (records file, map, CSVs, scenes with their overrides, the probe) is read
// and checked before the first run.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "src/diagnosis/gap.hpp"
#include "src/scene/records_file.hpp"
#include "src/scene/spec.hpp"
#include "src/studies/measured_record.hpp"
#include "src/studies/record_comparison.hpp"

namespace cosim::app::diagnosis {

struct EvaluateOptions {
  std::vector<std::string> overrides;  // "k=v", after each record's own
  std::vector<std::string> roles;      // the roles evaluated ("calibrate", ...); empty = all
  GapOptions gap;
  RingDownOptions ring_down;
};

struct RecordEvaluation {
  RecordEntry entry;
  std::vector<std::string> overrides;  // the record's, then the caller's
  MeasuredChannel record;
  std::string probe;
  ComparedRecord compared;  // empty when the run failed
  Gap gap;
  std::string failure;  // the run guard's message ("" = the run completed)
  std::int64_t steps = 0;
  double wall_s = 0.0;
};

struct EvaluationResult {
  std::vector<RecordEvaluation> records;
  int runs = 0, failed_runs = 0;
  double wall_s = 0.0;
};

// A record prepared for evaluation: the scene with its overrides, the measured channel
// and the probe. Throws the reading errors (app::Error with file:line).
struct PreparedRecord {
  RecordEntry entry;
  std::vector<std::string> overrides;
  SceneSpec spec;
  std::size_t probe = 0;
  MeasuredChannel record;
};
// `roles` empty = every record; a role that is not one of calibrate, diagnose, heldout
// is an InvalidStudyInput ("roles").
std::vector<PreparedRecord> prepare_records(const RecordsFile& file, const std::vector<std::string>& overrides,
                                            const std::vector<std::string>& roles = {});

// Runs and compares one prepared record.
RecordEvaluation evaluate_record(const PreparedRecord& prepared, double t0_max_s, double sample_every_s,
                                 const EvaluateOptions& options);

EvaluationResult evaluate_records(const RecordsFile& file, const EvaluateOptions& options,
                                  const std::function<void(const RecordEvaluation&)>& on_record = {});
// The same on records already prepared (prepare_records with options.overrides and roles).
EvaluationResult evaluate_records(const RecordsFile& file, const std::vector<PreparedRecord>& prepared,
                                  const EvaluateOptions& options,
                                  const std::function<void(const RecordEvaluation&)>& on_record = {});

}  // namespace cosim::app::diagnosis
