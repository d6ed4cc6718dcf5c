#pragma once
// Checkpoint files (HDF5): the run state of src/run/checkpoint.hpp written through the
// state archive (state/state_archive.hpp), one HDF5 group per object, and read back.
//
// Layout of <stem>.checkpoint.h5:
//   root attributes  format = "cosim checkpoint", checkpoint_version (1), cosim_version,
//                    created (UTC), scene_file, scene_text, overrides, scene_json (the
//                    effective scene), threads, time_s, step, structure_what /
//                    structure_value (the structure fingerprint), history_file,
//                    fields_file (with output.fields)
//   /state/model/...      fe/<body>, rigid, coupling/contact, rng (SceneModel::visit_state)
//   /state/observers/...  statistics, history, fields (with output.fields), guards
//   /history/time, /history/probes/<name>, /history/energies: the time history so far
// Written atomically: <path>.partial, fsync, rename over <path> (the latest checkpoint
// replaces the one before), fsync of the directory.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "src/common/error.hpp"
#include "src/io/hdf5_output.hpp"
#include "src/run/checkpoint.hpp"

namespace cosim::app {

// The version of the layout above; a checkpoint of another version is refused.
// 2: the run statistics carry analysis.rest's state.
inline constexpr std::int64_t kCheckpointVersion = 2;

// A checkpoint that cannot be used: not one, unreadable, another version, or one whose
// state does not fit the model. what() starts with the file.
class CheckpointError : public Error {
 public:
  CheckpointError(const std::filesystem::path& file, const std::string& message) : Error(file_context(file), message) {}

 private:
  static ErrorContext file_context(const std::filesystem::path& file) {
    ErrorContext c;
    c.file = file.string();
    return c;
  }
};

// <dir>/<stem>.checkpoint.h5 beside the time history <dir>/<stem>.h5.
std::filesystem::path checkpoint_path_for(const std::filesystem::path& history_file);

class CheckpointFileWriter : public CheckpointSink {
 public:
  // `history` (may be null) is the run's time history, stored with each checkpoint.
  CheckpointFileWriter(std::filesystem::path path, const SceneSpec& spec, TimeHistoryWriter* history,
                       std::vector<StructureEntry> structure);
  void write(SceneModel& model, std::span<const StatefulObserver> observers) override;
  const std::filesystem::path& path() const { return path_; }
  // Names the run's field snapshots (attribute fields_file), for a restart to copy the
  // snapshots before the checkpoint from. Before the first write.
  void name_fields_file(const std::filesystem::path& fields) {
    attributes_.emplace_back("fields_file", fields.string());
  }

 private:
  std::filesystem::path path_;
  Attributes attributes_;
  TimeHistoryWriter* history_;
};

class CheckpointFile {
 public:
  // Opens and checks the header (format, version). Throws CheckpointError.
  explicit CheckpointFile(std::filesystem::path path);
  ~CheckpointFile();
  CheckpointFile(const CheckpointFile&) = delete;
  CheckpointFile& operator=(const CheckpointFile&) = delete;

  const std::filesystem::path& path() const { return path_; }
  double time_s() const { return time_s_; }
  std::int64_t step() const { return step_; }
  int threads() const { return threads_; }
  const std::string& scene_file() const { return scene_file_; }
  const std::vector<StructureEntry>& structure() const { return structure_; }
  // The fields output of the run that wrote it ("" when it had none).
  const std::string& fields_file() const { return fields_file_; }

  // Restores the model (unless null) and the observers given (visit_run_state with a
  // reading archive). Throws CheckpointError naming the entry that does not fit.
  void restore(SceneModel* model, std::span<const StatefulObserver> observers);
  // The stored time history. Throws CheckpointError.
  TimeHistoryWriter::Samples history() const;

 private:
  struct Impl;
  std::filesystem::path path_;
  std::unique_ptr<Impl> impl_;
  double time_s_ = 0.0;
  std::int64_t step_ = 0;
  int threads_ = 1;
  std::string scene_file_;
  std::string fields_file_;
  std::vector<StructureEntry> structure_;
};

}  // namespace cosim::app
