#include "src/io/checkpoint.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <system_error>

#include "src/io/hdf5_support.hpp"
#include "src/scene/parser.hpp"

namespace cosim::app {

namespace fs = std::filesystem;

namespace {

// ---- the state archive on HDF5: one group per begin_group, one dataset per entry ----

// Shared by the writer and the reader: the stack of open groups and their path.
class HdfArchiveBase : public state::StateArchive {
 protected:
  HdfArchiveBase(hid_t root, std::string file) : file_(std::move(file)) { stack_.push_back({root, "/"}); }
  hid_t current() const { return stack_.back().id; }
  std::string path_of(std::string_view name) const {
    const std::string& base = stack_.back().path;
    return base + (base.back() == '/' ? "" : "/") + std::string(name);
  }
  void push(h5::Handle group, std::string_view name) {
    const std::string path = path_of(name);
    owned_.push_back(std::move(group));
    stack_.push_back({owned_.back().get(), path});
  }

 public:
  void end_group() override {
    stack_.pop_back();
    owned_.pop_back();
  }

 protected:
  struct Level {
    hid_t id;
    std::string path;
  };
  std::string file_;
  std::vector<Level> stack_;
  std::vector<h5::Handle> owned_;
};

class HdfStateWriter final : public HdfArchiveBase {
 public:
  HdfStateWriter(hid_t root, std::string file) : HdfArchiveBase(root, std::move(file)) {}
  bool reading() const override { return false; }
  void begin_group(std::string_view name) override {
    const std::string n(name);
    push(h5::Handle(h5::check(H5Gcreate2(current(), n.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), file_,
                              "creating group " + path_of(name)),
                    H5Gclose),
         name);
  }
  std::size_t size(std::string_view name, std::size_t current_size) override {
    const std::int64_t n = static_cast<std::int64_t>(current_size);
    h5::write_dataset(current(), std::string(name) + "_size", {1}, &n, file_);
    return current_size;
  }
  void doubles(std::string_view name, std::span<double> v) override {
    h5::write_dataset(current(), std::string(name), {v.size()}, v.data(), file_);
  }
  void int64s(std::string_view name, std::span<std::int64_t> v) override {
    h5::write_dataset(current(), std::string(name), {v.size()}, v.data(), file_);
  }
  void bytes(std::string_view name, std::span<unsigned char> v) override {
    std::vector<std::int64_t> wide(v.begin(), v.end());
    h5::write_dataset(current(), std::string(name), {wide.size()}, wide.data(), file_);
  }
};

class HdfStateReader final : public HdfArchiveBase {
 public:
  HdfStateReader(hid_t root, std::string file) : HdfArchiveBase(root, std::move(file)) {}
  bool reading() const override { return true; }
  void begin_group(std::string_view name) override {
    const std::string n(name);
    if (H5Lexists(current(), n.c_str(), H5P_DEFAULT) <= 0) missing(name);
    push(
        h5::Handle(h5::check(H5Gopen2(current(), n.c_str(), H5P_DEFAULT), file_, "opening " + path_of(name)), H5Gclose),
        name);
  }
  std::size_t size(std::string_view name, std::size_t /*current*/) override {
    std::int64_t n = 0;
    read(std::string(name) + "_size", H5T_NATIVE_INT64, 1, &n);
    if (n < 0) throw state::StateArchiveError(path_of(name) + ": negative length " + std::to_string(n));
    return static_cast<std::size_t>(n);
  }
  void doubles(std::string_view name, std::span<double> v) override {
    read(std::string(name), H5T_NATIVE_DOUBLE, v.size(), v.data());
  }
  void int64s(std::string_view name, std::span<std::int64_t> v) override {
    read(std::string(name), H5T_NATIVE_INT64, v.size(), v.data());
  }
  void bytes(std::string_view name, std::span<unsigned char> v) override {
    std::vector<std::int64_t> wide(v.size());
    read(std::string(name), H5T_NATIVE_INT64, wide.size(), wide.data());
    for (std::size_t i = 0; i < v.size(); ++i) v[i] = static_cast<unsigned char>(wide[i]);
  }

 private:
  [[noreturn]] void missing(std::string_view name) const {
    throw state::StateArchiveError(path_of(name) + " is missing");
  }
  void read(const std::string& name, hid_t type, std::size_t count, void* data) {
    if (H5Lexists(current(), name.c_str(), H5P_DEFAULT) <= 0) missing(name);
    h5::Handle ds(h5::check(H5Dopen2(current(), name.c_str(), H5P_DEFAULT), file_, "opening " + path_of(name)),
                  H5Dclose);
    h5::Handle space(H5Dget_space(ds.get()), H5Sclose);
    const hssize_t stored = H5Sget_simple_extent_npoints(space.get());
    if (stored != static_cast<hssize_t>(count))
      throw state::StateArchiveError(path_of(name) + ": " + std::to_string(stored) + " values stored, the model has " +
                                     std::to_string(count));
    if (count > 0)
      h5::check(H5Dread(ds.get(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), file_, "reading " + path_of(name));
  }
};

// fsync of a file or directory: the rename that publishes a checkpoint must not reach
// the disk before its contents.
void sync_path(const fs::path& path, const std::string& name) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) throw OutputError(name + ": cannot open " + path.string() + " to sync it: " + std::strerror(errno));
  const int rc = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  if (rc != 0) throw OutputError(name + ": fsync of " + path.string() + " failed: " + std::strerror(err));
}

void write_history(hid_t file, const TimeHistoryWriter::Samples& s, const std::string& name) {
  h5::Handle group = h5::require_group(file, "history", name);
  h5::write_dataset(group.get(), "time", {s.time.size()}, s.time.data(), name);
  std::vector<std::string> paths;
  std::vector<double> columns;
  for (std::size_t i = 0; i < s.paths.size(); ++i) {
    const std::string relative = s.paths[i].substr(1);  // "/probes/tip" -> "probes/tip"
    h5::write_dataset(group.get(), relative, {s.time.size(), s.columns[i]}, s.values[i].data(), name);
    paths.push_back(s.paths[i]);
    columns.push_back(static_cast<double>(s.columns[i]));
  }
  h5::write_attribute(group.get(), "series", paths, name);
  h5::write_attribute(group.get(), "columns", columns, name);
}

}  // namespace

fs::path checkpoint_path_for(const fs::path& history_file) {
  fs::path p = history_file;
  p.replace_extension(".checkpoint.h5");
  return p;
}

// ---- writing --------------------------------------------------------------------------

CheckpointFileWriter::CheckpointFileWriter(fs::path path, const SceneSpec& spec, TimeHistoryWriter* history,
                                           std::vector<StructureEntry> structure)
    : path_(std::move(path)), attributes_(scene_attributes(spec)), history_(history) {
  std::vector<std::string> what, value;
  for (const StructureEntry& e : structure) {
    what.push_back(e.what);
    value.push_back(e.value);
  }
  attributes_.emplace_back("format", std::string("cosim checkpoint"));
  attributes_.emplace_back("checkpoint_version", kCheckpointVersion);
  attributes_.emplace_back("scene_json", scene_to_json(spec).dump());
  attributes_.emplace_back("threads", static_cast<std::int64_t>(spec.simulation.threads));
  attributes_.emplace_back("structure_what", what);
  attributes_.emplace_back("structure_value", value);
  if (history_) attributes_.emplace_back("history_file", history_->path().string());
}

void CheckpointFileWriter::write(SceneModel& model, std::span<const StatefulObserver> observers) {
  const std::string name = path_.string();
  fs::path partial = path_;
  partial += ".partial";
  try {
    {
      h5::Handle file = h5::create_file(partial);
      h5::write_root_attributes(file.get(), attributes_, name);
      {
        h5::Handle root(H5Gopen2(file.get(), "/", H5P_DEFAULT), H5Gclose);
        h5::write_attribute(root.get(), "created", h5::utc_now(), name);
        h5::write_attribute(root.get(), "time_s", model.time(), name);
        h5::write_attribute(root.get(), "step", static_cast<std::int64_t>(model.simulation().step_count()), name);
      }
      {
        h5::Handle state_group = h5::require_group(file.get(), "state", name);
        HdfStateWriter archive(state_group.get(), name);
        visit_run_state(archive, &model, observers);
      }
      if (history_) write_history(file.get(), history_->samples_so_far(), name);
      if (!file.reset()) throw OutputError(name + ": closing the HDF5 file failed: " + h5::error_message());
    }
    sync_path(partial, name);
    std::error_code ec;
    fs::rename(partial, path_, ec);
    if (ec) throw OutputError(name + ": renaming " + partial.string() + " failed: " + ec.message());
    const fs::path dir = path_.parent_path().empty() ? fs::path(".") : path_.parent_path();
    sync_path(dir, name);
  } catch (...) {
    std::error_code ignored;
    fs::remove(partial, ignored);
    throw;
  }
}

// ---- reading --------------------------------------------------------------------------

struct CheckpointFile::Impl {
  h5::Handle file;
};

CheckpointFile::CheckpointFile(fs::path path) : path_(std::move(path)), impl_(std::make_unique<Impl>()) {
  std::error_code ec;
  if (!fs::is_regular_file(path_, ec)) throw CheckpointError(path_, "no such checkpoint file");
  h5::silence_errors();
  if (H5Fis_hdf5(path_.c_str()) <= 0) {
    H5Eclear2(H5E_DEFAULT);
    throw CheckpointError(path_, "not a cosim checkpoint (not an HDF5 file, or a truncated one)");
  }
  try {
    impl_->file = h5::open_file_read(path_);
    h5::Handle root(H5Gopen2(impl_->file.get(), "/", H5P_DEFAULT), H5Gclose);
    if (H5Aexists(root.get(), "format") <= 0 || h5::read_string_attribute(root.get(), "format") != "cosim checkpoint")
      throw CheckpointError(path_, "not a cosim checkpoint (an HDF5 file without format = \"cosim checkpoint\")");
    const double version = h5::read_number_attribute(root.get(), "checkpoint_version");
    if (version != static_cast<double>(kCheckpointVersion))
      throw CheckpointError(path_, "checkpoint version " + std::to_string(static_cast<long long>(version)) +
                                       ", this cosim reads version " + std::to_string(kCheckpointVersion));
    time_s_ = h5::read_number_attribute(root.get(), "time_s");
    step_ = static_cast<std::int64_t>(h5::read_number_attribute(root.get(), "step"));
    threads_ = static_cast<int>(h5::read_number_attribute(root.get(), "threads"));
    scene_file_ = h5::read_string_attribute(root.get(), "scene_file");
    if (H5Aexists(root.get(), "fields_file") > 0) fields_file_ = h5::read_string_attribute(root.get(), "fields_file");
    const std::vector<std::string> what = h5::read_string_list_attribute(root.get(), "structure_what");
    const std::vector<std::string> value = h5::read_string_list_attribute(root.get(), "structure_value");
    if (what.size() != value.size()) throw CheckpointError(path_, "damaged structure fingerprint");
    for (std::size_t i = 0; i < what.size(); ++i) structure_.push_back({what[i], value[i]});
    if (H5Lexists(impl_->file.get(), "state", H5P_DEFAULT) <= 0)
      throw CheckpointError(path_, "damaged checkpoint: no /state");
  } catch (const CheckpointError&) {
    throw;
  } catch (const std::exception& e) {
    throw CheckpointError(path_, std::string("unreadable checkpoint: ") + e.what());
  }
}

CheckpointFile::~CheckpointFile() = default;

void CheckpointFile::restore(SceneModel* model, std::span<const StatefulObserver> observers) {
  try {
    h5::Handle state_group(
        h5::check(H5Gopen2(impl_->file.get(), "state", H5P_DEFAULT), path_.string(), "opening /state"), H5Gclose);
    HdfStateReader archive(state_group.get(), path_.string());
    visit_run_state(archive, model, observers);
  } catch (const state::StateArchiveError& e) {
    throw CheckpointError(path_, std::string("the stored state does not fit the model: /state") + e.what());
  } catch (const CheckpointError&) {
    throw;
  } catch (const std::exception& e) {
    throw CheckpointError(path_, std::string("unreadable checkpoint: ") + e.what());
  }
}

TimeHistoryWriter::Samples CheckpointFile::history() const {
  TimeHistoryWriter::Samples s;
  try {
    const hid_t file = impl_->file.get();
    if (H5Lexists(file, "history", H5P_DEFAULT) <= 0) return s;
    h5::Handle group(h5::check(H5Gopen2(file, "history", H5P_DEFAULT), path_.string(), "opening /history"), H5Gclose);
    s.time = h5::read_doubles(group.get(), "time");
    s.paths = h5::read_string_list_attribute(group.get(), "series");
    for (const std::string& p : s.paths) {
      const std::vector<hsize_t> shape = h5::dataset_shape(group.get(), p.substr(1));
      if (shape.size() != 2 || shape[0] != s.time.size())
        throw CheckpointError(path_, "damaged history: /history" + p + " does not match /history/time");
      s.columns.push_back(static_cast<std::size_t>(shape[1]));
      s.values.push_back(h5::read_doubles(group.get(), p.substr(1)));
    }
  } catch (const CheckpointError&) {
    throw;
  } catch (const std::exception& e) {
    throw CheckpointError(path_, std::string("unreadable checkpoint history: ") + e.what());
  }
  return s;
}

}  // namespace cosim::app
