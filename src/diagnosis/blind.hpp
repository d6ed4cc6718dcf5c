#pragma once
// The blind check of the diagnosis (`cosim blind make` and `cosim blind score`):
// synthetic records of a rig, each case with one drawn cause that the diagnosis is
// never told, and the score of the diagnosis on them.
//
// make: the template is a records file (its scene, map, roles, each record's `set`,
// and its CSVs for the time axis, the release, the rest position, the noise and the
// capture frame) and an effect library with a `blind:` section and `truth:` forms
// (src/scene/effect_library.hpp). Case k draws, from a generator seeded with (seed, k):
//   - its cause: an in-library effect, "none", or an out-of-library effect, in the
//     proportions of `blind.shares`, balanced over the set (a shuffled list, so that a
//     set of N has round(N share) of each kind and the effects cycle);
//   - the true calibrated parameters: each `calibrate` start times exp(u spread), u
//     uniform in [-1, 1] (the diagnosis must find them);
//   - the effect's true value, uniform (or log-uniform) in its truth range; a value
//     whose signature on the diagnosed records (the RMS of the records with it minus
//     the records without it, over the compared components) stays below 3 times the
//     noise is drawn again, at most 8 times, then the range's top is taken.
// The truth model is the records file's scene with `blind.set` (a finer mesh: never
// the model the diagnosis fits), the true calibration and the effect's truth form
// (other overrides than the library's, or a record transform). Each record is written
// in its template's CSV layout and time axis: the channel's simulated displacement
// added to the template's rest position (brought back into the capture frame by the
// template's frame fit), every other column at its rest value, and Gaussian noise of
// each column's own level (from second differences before the release) or
// `blind.noise_m`.
//
//   DIR/cases.json                the cases (directory names) and how they were made,
//                                 without labels
//   DIR/case_NNN/records.yaml     the case's records file (absolute scene and map)
//   DIR/case_NNN/<role>_<i>.csv   its records
//   DIR/sealed/labels.json        the labels: cause, kind, true values (read only by
//                                 score, after each diagnosis)
//
// score: runs the diagnosis on each case (DIR/case_NNN/diagnosis/; a case whose
// diagnosis.json exists is read back, so an interrupted score resumes), then opens
// the labels and reports: top-1 and top-2 accuracy on in-library cases (top-1: the
// verdict is `explained` and the best effect is the cause; top-2: the cause is among
// the first two of the ranking), the confusion matrix (cause x answer, the answer
// being the best effect when explained, else the verdict), out-of-library cases
// flagged `unexplained`, "none" cases `no_gap`, the median held-out shrinkage of the
// in-library cases' best effect, and the parameter recovery error |fit - truth| /
// |truth| of the correctly named ones (the truth form differs from the fitted one, so
// this is the error of the library's form as a description of the true one).
#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "src/common/json.hpp"
#include "src/diagnosis/diagnose.hpp"

namespace cosim::app::diagnosis {

struct BlindMakeOptions {
  std::string records;  // the template records file
  std::string effects;  // the effect library ("" = the records file's `effects`)
  std::string out;      // the set's directory (must not exist or be empty)
  int cases = 0;        // >= 1
  unsigned long long seed = 1;
  double signature_factor = 3.0;  // the drawn effect's signature >= this x noise
  const std::atomic<int>* stop = nullptr;
  std::function<void(const std::string&)> log;
};

// Writes the set; returns the manifest (cases.json's content). Every input is read
// and checked before the directory is made; on an error the directory is removed.
Json make_blind_set(const BlindMakeOptions& options);
// Reads and checks every input make_blind_set would (no run, nothing written).
void check_blind_make_inputs(const BlindMakeOptions& options);

struct BlindScoreOptions {
  std::string dir;      // a set made by make_blind_set
  std::string effects;  // "" = the library the set was made with
  // Each case's diagnosis: jobs, budgets, thresholds, binary (records, effects, out,
  // stop and log are set per case).
  DiagnoseOptions diagnosis;
  const std::atomic<int>* stop = nullptr;
  std::function<void(const std::string&)> log;
};

// The score (README: `cosim blind score`): cases [{case, cause, kind, verdict, best,
// top2, value, truth, heldout_shrinkage}], in_library {n, top1, top2}, none {n,
// no_gap}, out_of_library {n, unexplained}, confusion {cause: {answer: count}},
// median_heldout_shrinkage, parameter_error {median, max}, acceptance {...}, runs,
// wall_s. Also written to DIR/score.json.
Json score_blind_set(const BlindScoreOptions& options);

}  // namespace cosim::app::diagnosis
