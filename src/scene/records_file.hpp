#pragma once
// The records file of a sim-to-real diagnosis (`cosim diagnose`), as plain data: which
// scene and channel map (src/scene/channel_map.hpp) the records belong to, and the
// measured records by role, each with the `--set` overrides that describe its known
// configuration. Read here because YAML is the scene layer's format.
//
//   scene: ../scenes/realbeam.yaml       # relative paths: to this file's directory
//   map: realbeam/map.yaml
//   calibrate: [{file: realbeam/gravity_a.csv, set: {load.mass_kg: 0}}]
//   diagnose:  [{file: realbeam/load52_a.csv,  set: {load.mass_kg: 0.052}}]
//   heldout:   [{file: realbeam/load52_b.csv,  set: {load.mass_kg: 0.052}}]
//   effects: ../../scenes/effects/beam.yaml  # optional: the rig's effect library
//   align: {t0_max_s: 0.05}              # optional: the time-offset search (s)
//   sample_every_s: 1.0e-3               # optional: the simulated probe's sampling (s)
//
// Roles: `calibrate` records fit the baseline's free parameters, `diagnose` records
// are where the gap is looked for, `heldout` records are seen by neither. At least one
// record in all; a role may be left out or empty. A `set` value is a scalar or a flow
// list of scalars, passed on as `key=value` exactly as `--set` takes it.
//
// Errors are app::Error with FILE:LINE:COLUMN of the records file, the key and what is
// wrong (a missing or unknown key, a file that does not exist, a non-number).
#include <string>
#include <vector>

namespace cosim::app {

struct RecordEntry {
  std::string file;                    // resolved path of the CSV record
  std::vector<std::string> overrides;  // "key=value", in the order written
  std::string where;                   // records.yaml:LINE:COL of the entry
  std::string role;                    // "calibrate", "diagnose" or "heldout"
};

struct RecordsFile {
  std::string file;
  std::string scene, scene_where;  // resolved path, and where the records file names it
  std::string map, map_where;
  std::string effects;  // resolved path of the effect library ("" = not named)
  std::vector<RecordEntry> calibrate, diagnose, heldout;
  double t0_max_s = 0.05;        // |t0| bound of the alignment's time offset (s), >= 0
  double sample_every_s = 1e-3;  // simulated probe sampling (s), > 0

  // calibrate, then diagnose, then heldout.
  std::vector<const RecordEntry*> all() const;
};

// Reads and checks a records file; every named file must exist (it is not read here).
RecordsFile load_records_file(const std::string& path);

}  // namespace cosim::app
