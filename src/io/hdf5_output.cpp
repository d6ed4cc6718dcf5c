#include "src/io/hdf5_output.hpp"
#include "src/io/hdf5_support.hpp"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>
#include <system_error>

#include <sys/wait.h>
#include <unistd.h>

#include "src/scene/spec.hpp"

namespace cosim::app {

namespace fs = std::filesystem;

// ---- helpers -------------------------------------------------------------------------------
namespace h5 {

namespace {
// HDF5 closes what is still open at exit (an atexit handler). A file whose H5Fclose
// failed (a full disk: its metadata could not be written) stays half closed in the
// library, and that handler then crashes in H5F__close_cb (exit 139 after the error
// line). Every writer closes its files itself, and a file whose close failed is
// removed, so the library is told not to clean up at exit; it must be told before its
// first call, hence a static initialiser of the io layer.
const bool kNoCleanupAtExit = [] { return H5dont_atexit() >= 0; }();
}  // namespace

void silence_errors() {
  (void)kNoCleanupAtExit;
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

namespace {
herr_t collect_message(unsigned /*n*/, const H5E_error2_t* err, void* data) {
  if (err && err->desc && *err->desc) *static_cast<std::string*>(data) = err->desc;
  return 0;
}
}  // namespace

std::string error_message() {
  std::string msg;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, collect_message, &msg);
  H5Eclear2(H5E_DEFAULT);
  // A failed system call's message is a multi-line dump (time, file, descriptor, errno,
  // buffer...): keep its system error text, so that the error stays one line.
  const std::string marker = "error message = '";
  const std::size_t at = msg.find(marker);
  if (at != std::string::npos) {
    const std::size_t end = msg.find('\'', at + marker.size());
    msg = msg.substr(0, msg.find(':')) + ": " + msg.substr(at + marker.size(), end - at - marker.size());
  }
  std::replace(msg.begin(), msg.end(), '\n', ' ');
  return msg;
}

hid_t check(hid_t id, const std::string& file, const std::string& what) {
  if (id < 0) {
    const std::string msg = error_message();
    throw OutputError(file + ": " + what + " failed" + (msg.empty() ? "" : ": " + msg));
  }
  return id;
}

namespace {
void check_status(herr_t status, const std::string& file, const std::string& what) {
  check(static_cast<hid_t>(status), file, what);
}

Handle string_type() {
  Handle t(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(t.get(), H5T_VARIABLE);
  H5Tset_cset(t.get(), H5T_CSET_UTF8);
  return t;
}

Handle simple_space(const std::vector<hsize_t>& dims, const std::vector<hsize_t>* max_dims = nullptr) {
  return Handle(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), max_dims ? max_dims->data() : nullptr),
                H5Sclose);
}

template <typename T>
void write_dataset_impl(hid_t parent, const std::string& name, const std::vector<hsize_t>& dims, const T* data,
                        hid_t type, const std::string& file) {
  Handle space = simple_space(dims);
  check(space.get(), file, "creating the dataspace of " + name);
  Handle lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  H5Pset_create_intermediate_group(lcpl.get(), 1);
  Handle ds(check(H5Dcreate2(parent, name.c_str(), type, space.get(), lcpl.get(), H5P_DEFAULT, H5P_DEFAULT), file,
                  "creating dataset " + name),
            H5Dclose);
  hsize_t count = 1;
  for (hsize_t d : dims) count *= d;
  if (count > 0) check_status(H5Dwrite(ds.get(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), file, "writing " + name);
}
}  // namespace

void write_root_attributes(hid_t file, const Attributes& attributes, const std::string& name) {
  Handle root(H5Gopen2(file, "/", H5P_DEFAULT), H5Gclose);
  write_attributes(root.get(), attributes, name);
  write_attribute(root.get(), "cosim_version", std::string(COSIM_VERSION), name);
}

void close_and_publish(Handle& file, const fs::path& partial, const fs::path& path, bool keep_partial,
                       const std::string& name) {
  if (!file.reset()) {
    const std::string message = error_message();
    std::error_code ignored;
    if (!keep_partial) fs::remove(partial, ignored);
    const std::string kept = !keep_partial               ? ""
                             : keep_if_readable(partial) ? " (kept " + partial.string() + ", up to its last flush)"
                                                         : " (removed " + partial.string() + ": it was not readable)";
    throw OutputError(name + ": closing the HDF5 file failed: " + message + kept);
  }
  std::error_code ec;
  fs::rename(partial, path, ec);
  if (ec) {
    std::error_code ignored;
    if (!keep_partial) fs::remove(partial, ignored);
    throw OutputError(name + ": renaming " + partial.string() + " failed: " + ec.message());
  }
}

// The file may be damaged (its close or write just failed, or its run was killed), and HDF5's failure path for a
// damaged file is not clean: the 1.10 library leaks the object-header block it read when its root group cannot be built
// (LeakSanitizer finds 56 bytes from H5G_mkroot under H5Fopen, of the kind upstream fixed for the accumulator in
// HDFGroup/hdf5 #4882), and the same failure paths have crashed (CVE-2020-10812). The child opens the file and leaves
// by _exit, so nothing it allocates or breaks reaches this process's library state; its exit status is the answer.
// Without a child (fork failed) the open is done here.
bool can_open(const fs::path& file) {
  const auto open_here = [&file] {
    silence_errors();
    const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    const bool opened = f >= 0 && H5Fclose(f) >= 0;
    error_message();  // clears the stack
    return opened;
  };
  const pid_t child = ::fork();
  if (child < 0) return open_here();
  if (child == 0) ::_exit(open_here() ? 0 : 1);
  int status = 0;
  while (::waitpid(child, &status, 0) < 0) {
    if (errno != EINTR) return false;
  }
  return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

bool keep_if_readable(const fs::path& partial) {
  std::error_code ec;
  if (!fs::exists(partial, ec)) return false;
  if (can_open(partial)) return true;
  fs::remove(partial, ec);
  return false;
}

Handle create_file(const fs::path& path) {
  silence_errors();
  return Handle(
      check(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), path.string(), "creating the HDF5 file"),
      H5Fclose);
}

Handle open_file_read(const fs::path& path) {
  silence_errors();
  return Handle(check(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), path.string(), "opening the HDF5 file"),
                H5Fclose);
}

Handle require_group(hid_t parent, const std::string& path, const std::string& file) {
  if (path.empty() || path == "/")
    return Handle(check(H5Gopen2(parent, "/", H5P_DEFAULT), file, "opening /"), H5Gclose);
  // Walk the components so that existing groups are reused.
  std::string sofar;
  Handle group;
  std::size_t start = 0;
  while (start <= path.size()) {
    std::size_t slash = path.find('/', start);
    if (slash == std::string::npos) slash = path.size();
    const std::string part = path.substr(start, slash - start);
    start = slash + 1;
    if (part.empty()) continue;
    sofar += (sofar.empty() ? "" : "/") + part;
    const htri_t exists = H5Lexists(parent, sofar.c_str(), H5P_DEFAULT);
    if (exists > 0) {
      group = Handle(check(H5Gopen2(parent, sofar.c_str(), H5P_DEFAULT), file, "opening group " + sofar), H5Gclose);
    } else {
      H5Eclear2(H5E_DEFAULT);
      group = Handle(check(H5Gcreate2(parent, sofar.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), file,
                           "creating group " + sofar),
                     H5Gclose);
    }
  }
  return group;
}

void write_dataset(hid_t parent, const std::string& name, const std::vector<hsize_t>& dims, const double* data,
                   const std::string& file) {
  write_dataset_impl(parent, name, dims, data, H5T_NATIVE_DOUBLE, file);
}
void write_dataset(hid_t parent, const std::string& name, const std::vector<hsize_t>& dims, const std::int64_t* data,
                   const std::string& file) {
  write_dataset_impl(parent, name, dims, data, H5T_NATIVE_INT64, file);
}

void write_attribute(hid_t object, const std::string& name, const AttributeValue& value, const std::string& file) {
  if (H5Aexists(object, name.c_str()) > 0)
    check_status(H5Adelete(object, name.c_str()), file, "replacing attribute " + name);
  H5Eclear2(H5E_DEFAULT);
  const std::string what = "writing attribute " + name;
  auto create = [&](hid_t type, hid_t space) {
    return Handle(check(H5Acreate2(object, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), file, what), H5Aclose);
  };
  if (const auto* s = std::get_if<std::string>(&value)) {
    Handle type = string_type();
    Handle space(H5Screate(H5S_SCALAR), H5Sclose);
    Handle attr = create(type.get(), space.get());
    const char* p = s->c_str();
    check_status(H5Awrite(attr.get(), type.get(), &p), file, what);
  } else if (const auto* list = std::get_if<std::vector<std::string>>(&value)) {
    Handle type = string_type();
    Handle space = simple_space({static_cast<hsize_t>(list->size())});
    Handle attr = create(type.get(), space.get());
    std::vector<const char*> ptrs;
    for (const auto& item : *list) ptrs.push_back(item.c_str());
    if (!ptrs.empty()) check_status(H5Awrite(attr.get(), type.get(), ptrs.data()), file, what);
  } else if (const auto* d = std::get_if<double>(&value)) {
    Handle space(H5Screate(H5S_SCALAR), H5Sclose);
    Handle attr = create(H5T_NATIVE_DOUBLE, space.get());
    check_status(H5Awrite(attr.get(), H5T_NATIVE_DOUBLE, d), file, what);
  } else if (const auto* i = std::get_if<std::int64_t>(&value)) {
    Handle space(H5Screate(H5S_SCALAR), H5Sclose);
    Handle attr = create(H5T_NATIVE_INT64, space.get());
    check_status(H5Awrite(attr.get(), H5T_NATIVE_INT64, i), file, what);
  } else if (const auto* v = std::get_if<std::vector<double>>(&value)) {
    Handle space = simple_space({static_cast<hsize_t>(v->size())});
    Handle attr = create(H5T_NATIVE_DOUBLE, space.get());
    if (!v->empty()) check_status(H5Awrite(attr.get(), H5T_NATIVE_DOUBLE, v->data()), file, what);
  }
}

void write_attributes(hid_t object, const Attributes& attributes, const std::string& file) {
  for (const auto& [name, value] : attributes) write_attribute(object, name, value, file);
}

namespace {
Handle open_attribute(hid_t object, const std::string& name) {
  silence_errors();
  return Handle(check(H5Aopen(object, name.c_str(), H5P_DEFAULT), "HDF5", "opening attribute " + name), H5Aclose);
}

// Reads all strings of a (scalar or 1-D) string attribute, variable or fixed length.
std::vector<std::string> read_strings(hid_t object, const std::string& name) {
  Handle attr = open_attribute(object, name);
  Handle file_type(H5Aget_type(attr.get()), H5Tclose);
  if (H5Tget_class(file_type.get()) != H5T_STRING) throw OutputError("attribute " + name + " is not a string");
  Handle space(H5Aget_space(attr.get()), H5Sclose);
  const hssize_t n = H5Sget_simple_extent_npoints(space.get());
  std::vector<std::string> out;
  if (n <= 0) return out;
  if (H5Tis_variable_str(file_type.get()) > 0) {
    Handle type = string_type();
    std::vector<char*> ptrs(static_cast<std::size_t>(n), nullptr);
    check(H5Aread(attr.get(), type.get(), ptrs.data()), "HDF5", "reading attribute " + name);
    for (char* p : ptrs) out.emplace_back(p ? p : "");
    H5Dvlen_reclaim(type.get(), space.get(), H5P_DEFAULT, ptrs.data());
  } else {
    const std::size_t size = H5Tget_size(file_type.get());
    std::vector<char> buffer(size * static_cast<std::size_t>(n));
    Handle type(H5Tcopy(file_type.get()), H5Tclose);
    check(H5Aread(attr.get(), type.get(), buffer.data()), "HDF5", "reading attribute " + name);
    for (hssize_t i = 0; i < n; ++i) {
      const char* p = buffer.data() + static_cast<std::size_t>(i) * size;
      out.emplace_back(p, strnlen(p, size));
    }
  }
  return out;
}
}  // namespace

std::string read_string_attribute(hid_t object, const std::string& name) {
  const auto v = read_strings(object, name);
  return v.empty() ? std::string() : v.front();
}

std::vector<std::string> read_string_list_attribute(hid_t object, const std::string& name) {
  return read_strings(object, name);
}

double read_number_attribute(hid_t object, const std::string& name) {
  Handle attr = open_attribute(object, name);
  double v = 0.0;
  check(H5Aread(attr.get(), H5T_NATIVE_DOUBLE, &v), "HDF5", "reading attribute " + name);
  return v;
}

std::vector<hsize_t> dataset_shape(hid_t file, const std::string& path) {
  silence_errors();
  Handle ds(check(H5Dopen2(file, path.c_str(), H5P_DEFAULT), "HDF5", "opening dataset " + path), H5Dclose);
  Handle space(H5Dget_space(ds.get()), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space.get());
  std::vector<hsize_t> dims(static_cast<std::size_t>(std::max(rank, 0)));
  if (rank > 0) H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
  return dims;
}

std::vector<double> read_doubles(hid_t file, const std::string& path) {
  const std::vector<hsize_t> dims = dataset_shape(file, path);
  hsize_t count = 1;
  for (hsize_t d : dims) count *= d;
  std::vector<double> out(count);
  Handle ds(check(H5Dopen2(file, path.c_str(), H5P_DEFAULT), "HDF5", "opening dataset " + path), H5Dclose);
  if (count > 0)
    check(H5Dread(ds.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()), "HDF5",
          "reading dataset " + path);
  return out;
}

}  // namespace h5

// ---- scene attributes ----------------------------------------------------------------------

Attributes scene_attributes(const SceneSpec& spec) {
  Attributes a{{"scene_file", spec.source_name},
               {"scene_text", spec.source_text},
               {"scene_description", spec.description},
               {"overrides", spec.overrides}};
  std::vector<std::string> parameters;
  for (const auto& [name, value] : spec.parameters) parameters.push_back(name + "=" + value);
  if (!parameters.empty()) a.emplace_back("parameters", parameters);
  if (spec.analysis.lift) a.emplace_back("analysis_lift_body", spec.analysis.lift->body);
  return a;
}

// ---- the writer ----------------------------------------------------------------------------

std::string h5::utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

struct TimeHistoryWriter::Impl {
  struct Series {
    std::string path;  // "/probes/tip"
    std::size_t columns = 0;
    h5::Handle dataset;
    std::vector<double> buffer;   // chunk_rows x columns
    std::vector<double> staging;  // columns
  };

  fs::path path, partial;
  std::string name;  // for messages
  TimeHistoryOptions options;
  h5::Handle file, time_dataset;
  std::vector<double> time_buffer;
  std::vector<Series> series;
  std::size_t total_columns = 0;
  std::size_t buffered = 0, written = 0;
  bool open = false;
  std::chrono::steady_clock::time_point last_flush;

  void require_open(const char* what) const {
    if (!open) throw OutputError(name + ": " + what + " on a closed time-history writer");
  }

  h5::Handle create_extendible(const std::string& dataset_path, std::size_t columns) {
    const bool one_d = columns == 0;
    std::vector<hsize_t> dims = one_d ? std::vector<hsize_t>{0} : std::vector<hsize_t>{0, columns};
    std::vector<hsize_t> max_dims = dims;
    max_dims[0] = H5S_UNLIMITED;
    std::vector<hsize_t> chunk = dims;
    chunk[0] = options.chunk_rows;
    h5::Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), max_dims.data()), H5Sclose);
    h5::check(space.get(), name, "creating the dataspace of " + dataset_path);
    h5::Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
    h5::check(H5Pset_chunk(dcpl.get(), static_cast<int>(chunk.size()), chunk.data()), name, "chunking " + dataset_path);
    h5::Handle lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
    H5Pset_create_intermediate_group(lcpl.get(), 1);
    return h5::Handle(h5::check(H5Dcreate2(file.get(), dataset_path.c_str(), H5T_NATIVE_DOUBLE, space.get(), lcpl.get(),
                                           dcpl.get(), H5P_DEFAULT),
                                name, "creating dataset " + dataset_path),
                      H5Dclose);
  }

  void append_rows(hid_t dataset, std::size_t columns, const double* data, const std::string& what) {
    const bool one_d = columns == 0;
    const std::size_t k = one_d ? 1 : columns;
    std::vector<hsize_t> new_dims =
        one_d ? std::vector<hsize_t>{written + buffered} : std::vector<hsize_t>{written + buffered, k};
    h5::check(H5Dset_extent(dataset, new_dims.data()), name, "extending " + what);
    h5::Handle file_space(H5Dget_space(dataset), H5Sclose);
    std::vector<hsize_t> start = one_d ? std::vector<hsize_t>{written} : std::vector<hsize_t>{written, 0};
    std::vector<hsize_t> count = one_d ? std::vector<hsize_t>{buffered} : std::vector<hsize_t>{buffered, k};
    h5::check(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr), name,
              "selecting rows of " + what);
    h5::Handle mem_space(H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr), H5Sclose);
    h5::check(H5Dwrite(dataset, H5T_NATIVE_DOUBLE, mem_space.get(), file_space.get(), H5P_DEFAULT, data), name,
              "writing " + what);
  }

  void write_buffered() {
    if (buffered == 0) return;
    append_rows(time_dataset.get(), 0, time_buffer.data(), "/time");
    for (Series& s : series) append_rows(s.dataset.get(), s.columns, s.buffer.data(), s.path);
    written += buffered;
    buffered = 0;
  }

  void flush() {
    write_buffered();
    h5::check(H5Fflush(file.get(), H5F_SCOPE_GLOBAL), name, "flushing");
    last_flush = std::chrono::steady_clock::now();
  }

  void close_handles() {
    for (Series& s : series) s.dataset.reset();
    time_dataset.reset();
    file.reset();
  }
};

TimeHistoryWriter::TimeHistoryWriter(fs::path path, const Attributes& attributes, TimeHistoryOptions options)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  if (options.chunk_rows == 0) throw OutputError(path.string() + ": chunk_rows must be >= 1");
  m.path = std::move(path);
  m.partial = m.path;
  m.partial += ".partial";
  m.name = m.path.string();
  m.options = options;
  const fs::path dir = m.path.parent_path().empty() ? fs::path(".") : m.path.parent_path();
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw OutputError(m.name + ": the directory " + dir.string() + " does not exist");
  m.file = h5::create_file(m.partial);
  m.open = true;
  try {
    h5::write_root_attributes(m.file.get(), attributes, m.name);
    h5::Handle root(H5Gopen2(m.file.get(), "/", H5P_DEFAULT), H5Gclose);
    h5::write_attribute(root.get(), "created", h5::utc_now(), m.name);
    m.time_dataset = m.create_extendible("/time", 0);
    h5::write_attribute(m.time_dataset.get(), "units", std::string("s"), m.name);
    m.time_buffer.assign(options.chunk_rows, 0.0);
  } catch (...) {
    m.close_handles();
    std::error_code ignored;
    fs::remove(m.partial, ignored);
    throw;
  }
  m.last_flush = std::chrono::steady_clock::now();
}

TimeHistoryWriter::~TimeHistoryWriter() {
  if (!impl_ || !impl_->open) return;
  Impl& m = *impl_;
  try {
    if (m.options.keep_partial) m.flush();
  } catch (...) {
    // Best effort: what was flushed before stays readable.
  }
  m.close_handles();
  if (!m.options.keep_partial) {
    std::error_code ignored;
    fs::remove(m.partial, ignored);
  } else {
    h5::keep_if_readable(m.partial);
  }
}

TimeHistoryWriter::SeriesId TimeHistoryWriter::add_series(const std::string& name, const std::vector<Column>& columns,
                                                          const std::string& group) {
  Impl& m = *impl_;
  m.require_open("add_series");
  if (m.written + m.buffered > 0) throw OutputError(m.name + ": add_series(" + name + ") after the first sample");
  if (name.empty() || name.find('/') != std::string::npos || name == "." || name == "..")
    throw OutputError(m.name + ": bad series name '" + name + "' (non-empty, no '/')");
  if (columns.empty()) throw OutputError(m.name + ": series " + name + " has no columns");
  std::string g = group;
  while (!g.empty() && g.front() == '/') g.erase(0, 1);
  while (!g.empty() && g.back() == '/') g.pop_back();
  const std::string path = "/" + (g.empty() ? name : g + "/" + name);
  for (const auto& s : m.series)
    if (s.path == path) throw OutputError(m.name + ": series " + path + " added twice");
  if (path == "/time") throw OutputError(m.name + ": /time is reserved");
  Impl::Series s;
  s.path = path;
  s.columns = columns.size();
  s.dataset = m.create_extendible(path, columns.size());
  std::vector<std::string> names, units;
  for (const auto& c : columns) {
    names.push_back(c.name);
    units.push_back(c.unit);
  }
  h5::write_attribute(s.dataset.get(), "columns", names, m.name);
  h5::write_attribute(s.dataset.get(), "units", units, m.name);
  s.buffer.assign(m.options.chunk_rows * s.columns, 0.0);
  s.staging.assign(s.columns, 0.0);
  m.total_columns += s.columns;
  m.series.push_back(std::move(s));
  return static_cast<SeriesId>(m.series.size() - 1);
}

std::size_t TimeHistoryWriter::num_series() const { return impl_->series.size(); }
std::size_t TimeHistoryWriter::num_columns(SeriesId id) const {
  return impl_->series.at(static_cast<std::size_t>(id)).columns;
}
std::size_t TimeHistoryWriter::total_columns() const { return impl_->total_columns; }

void TimeHistoryWriter::set(SeriesId id, std::span<const double> values) {
  Impl::Series& s = impl_->series.at(static_cast<std::size_t>(id));
  if (values.size() != s.columns)
    throw OutputError(impl_->name + ": " + s.path + " takes " + std::to_string(s.columns) + " values, got " +
                      std::to_string(values.size()));
  std::copy(values.begin(), values.end(), s.staging.begin());
}

double* TimeHistoryWriter::row(SeriesId id) { return impl_->series.at(static_cast<std::size_t>(id)).staging.data(); }

void TimeHistoryWriter::append(double time) {
  Impl& m = *impl_;
  m.require_open("append");
  const std::size_t r = m.buffered;
  m.time_buffer[r] = time;
  for (Impl::Series& s : m.series) std::copy(s.staging.begin(), s.staging.end(), s.buffer.begin() + r * s.columns);
  ++m.buffered;
  if (m.buffered == m.options.chunk_rows) {
    m.write_buffered();
    if (m.options.flush_interval_s <= 0.0) m.flush();
  }
  if (m.options.flush_interval_s > 0.0 &&
      std::chrono::steady_clock::now() - m.last_flush > std::chrono::duration<double>(m.options.flush_interval_s))
    m.flush();
}

void TimeHistoryWriter::append(double time, std::span<const double> row) {
  Impl& m = *impl_;
  if (row.size() != m.total_columns)
    throw OutputError(m.name + ": a row has " + std::to_string(m.total_columns) + " values, got " +
                      std::to_string(row.size()));
  std::size_t offset = 0;
  for (Impl::Series& s : m.series) {
    std::copy(row.begin() + static_cast<std::ptrdiff_t>(offset),
              row.begin() + static_cast<std::ptrdiff_t>(offset + s.columns), s.staging.begin());
    offset += s.columns;
  }
  append(time);
}

void TimeHistoryWriter::write_series_with_time(const std::string& name, const std::vector<Column>& columns,
                                               const std::string& group, const std::string& time_path,
                                               std::span<const double> time, std::span<const double> values) {
  Impl& m = *impl_;
  m.require_open("write_series_with_time");
  const std::string path = "/" + (group.empty() ? name : group + "/" + name);
  for (const auto& s : m.series)
    if (s.path == path || s.path == time_path) throw OutputError(m.name + ": series " + s.path + " written twice");
  if (columns.empty() || values.size() != time.size() * columns.size())
    throw OutputError(m.name + ": " + path + " has " + std::to_string(values.size()) + " values for " +
                      std::to_string(time.size()) + " samples of " + std::to_string(columns.size()) + " columns");
  h5::write_dataset(m.file.get(), time_path, {time.size()}, time.data(), m.name);
  h5::write_dataset(m.file.get(), path, {time.size(), columns.size()}, values.data(), m.name);
  std::vector<std::string> names, units;
  for (const auto& c : columns) {
    names.push_back(c.name);
    units.push_back(c.unit);
  }
  h5::Handle time_dataset(H5Dopen2(m.file.get(), time_path.c_str(), H5P_DEFAULT), H5Dclose);
  h5::write_attribute(time_dataset.get(), "units", std::string("s"), m.name);
  h5::Handle dataset(H5Dopen2(m.file.get(), path.c_str(), H5P_DEFAULT), H5Dclose);
  h5::write_attribute(dataset.get(), "columns", names, m.name);
  h5::write_attribute(dataset.get(), "units", units, m.name);
  h5::write_attribute(dataset.get(), "time", time_path, m.name);
}

void TimeHistoryWriter::flush() {
  impl_->require_open("flush");
  impl_->flush();
}

TimeHistoryWriter::Samples TimeHistoryWriter::samples_so_far() {
  Impl& m = *impl_;
  m.require_open("samples_so_far");
  m.flush();
  Samples out;
  out.time = h5::read_doubles(m.file.get(), "/time");
  for (const Impl::Series& s : m.series) {
    out.paths.push_back(s.path);
    out.columns.push_back(s.columns);
    out.values.push_back(h5::read_doubles(m.file.get(), s.path));
  }
  return out;
}

void TimeHistoryWriter::append_samples(const Samples& samples) {
  Impl& m = *impl_;
  m.require_open("append_samples");
  const std::size_t n = samples.time.size();
  std::vector<const double*> sources(m.series.size(), nullptr);
  for (std::size_t i = 0; i < m.series.size(); ++i) {
    const Impl::Series& s = m.series[i];
    for (std::size_t j = 0; j < samples.paths.size(); ++j)
      if (samples.paths[j] == s.path) {
        if (samples.columns[j] != s.columns || samples.values[j].size() != n * s.columns)
          throw OutputError(m.name + ": the stored history's " + s.path + " has " + std::to_string(samples.columns[j]) +
                            " columns, the run " + std::to_string(s.columns));
        sources[i] = samples.values[j].data();
      }
    if (!sources[i]) throw OutputError(m.name + ": the stored history has no " + s.path);
  }
  for (std::size_t r = 0; r < n; ++r) {
    for (std::size_t i = 0; i < m.series.size(); ++i) {
      Impl::Series& s = m.series[i];
      std::copy(sources[i] + r * s.columns, sources[i] + (r + 1) * s.columns, s.staging.begin());
    }
    append(samples.time[r]);
  }
}

void TimeHistoryWriter::close(const Attributes& final_attributes) {
  Impl& m = *impl_;
  m.require_open("close");
  m.write_buffered();
  {
    h5::Handle root(H5Gopen2(m.file.get(), "/", H5P_DEFAULT), H5Gclose);
    h5::write_attribute(root.get(), "samples", static_cast<std::int64_t>(m.written), m.name);
    h5::write_attributes(root.get(), final_attributes, m.name);
  }
  for (auto& s : m.series) s.dataset.reset();
  m.time_dataset.reset();
  m.open = false;
  h5::close_and_publish(m.file, m.partial, m.path, m.options.keep_partial, m.name);
}

std::size_t TimeHistoryWriter::samples() const { return impl_->written + impl_->buffered; }
bool TimeHistoryWriter::is_open() const { return impl_->open; }
const fs::path& TimeHistoryWriter::path() const { return impl_->path; }
const fs::path& TimeHistoryWriter::partial_path() const { return impl_->partial; }

}  // namespace cosim::app
