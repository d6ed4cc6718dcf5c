// The HDF5 time-history writer (src/io/hdf5_output.cpp): a round trip read back with the
// HDF5 C API (time, probes, groups, column attributes, root attributes, extendible
// append over several chunks), crash safety (a flushed file of a killed process is
// readable), and the temporary-file rules (removed on failure unless keep_partial).
// If /usr/bin/python3 has h5py, the file is also read by h5py.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "src/io/hdf5_support.hpp"
#include "src/scene/parser.hpp"
#include "tests/support/run_command.hpp"

namespace fs = std::filesystem;
using namespace cosim::app;
using cosim::test::TempDir;

namespace {

// Sample i of the test series.
double t_of(int i) { return 1e-4 * i; }
double tip(int i, int c) { return 0.001 * i + c; }
double energy(int i, int c) { return std::sin(0.1 * i) + 10 * c; }

std::vector<hsize_t> max_dims(hid_t file, const std::string& path) {
  h5::Handle ds(H5Dopen2(file, path.c_str(), H5P_DEFAULT), H5Dclose);
  h5::Handle space(H5Dget_space(ds.get()), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space.get());
  std::vector<hsize_t> dims(rank), max(rank);
  H5Sget_simple_extent_dims(space.get(), dims.data(), max.data());
  return max;
}

std::vector<hsize_t> chunk_dims(hid_t file, const std::string& path) {
  h5::Handle ds(H5Dopen2(file, path.c_str(), H5P_DEFAULT), H5Dclose);
  h5::Handle dcpl(H5Dget_create_plist(ds.get()), H5Pclose);
  std::vector<hsize_t> chunk(2, 0);
  const int rank = H5Pget_chunk(dcpl.get(), 2, chunk.data());
  chunk.resize(rank > 0 ? rank : 0);
  return chunk;
}

bool python_has_h5py() {
  if (!fs::exists("/usr/bin/python3")) return false;
  return cosim::test::run_command({"/usr/bin/python3", "-c", "import h5py, numpy"}).exit_code == 0;
}

// Writes n samples with chunk_rows 8: series tip (3 columns, /probes), energies (2, /)
// and a contact pair (4, /contact).
void write_samples(TimeHistoryWriter& w, int n) {
  const auto tip_id = w.add_series("tip", {{"ux", "m"}, {"uy", "m"}, {"uz", "m"}});
  const auto energy_id = w.add_series("energies", {{"kinetic", "J"}, {"internal", "J"}}, "");
  const auto contact_id = w.add_series(
      "finger_A-football", {{"normal", "N"}, {"tangential", "N"}, {"stick", "-"}, {"slip", "-"}}, "contact");
  for (int i = 0; i < n; ++i) {
    if (i % 2 == 0) {
      // Staging API.
      const double u[3] = {tip(i, 0), tip(i, 1), tip(i, 2)};
      w.set(tip_id, u);
      w.row(energy_id)[0] = energy(i, 0);
      w.row(energy_id)[1] = energy(i, 1);
      double* c = w.row(contact_id);
      for (int k = 0; k < 4; ++k) c[k] = i * 4 + k;
      w.append(t_of(i));
    } else {
      // Flat-row API.
      const std::vector<double> row = {tip(i, 0), tip(i, 1),   tip(i, 2),   energy(i, 0), energy(i, 1),
                                       i * 4.0,   i * 4.0 + 1, i * 4.0 + 2, i * 4.0 + 3};
      w.append(t_of(i), row);
    }
  }
}

void expect_samples(hid_t file, int n) {
  EXPECT_EQ(h5::dataset_shape(file, "/time"), (std::vector<hsize_t>{hsize_t(n)}));
  EXPECT_EQ(h5::dataset_shape(file, "/probes/tip"), (std::vector<hsize_t>{hsize_t(n), 3}));
  EXPECT_EQ(h5::dataset_shape(file, "/energies"), (std::vector<hsize_t>{hsize_t(n), 2}));
  EXPECT_EQ(h5::dataset_shape(file, "/contact/finger_A-football"), (std::vector<hsize_t>{hsize_t(n), 4}));
  const auto time = h5::read_doubles(file, "/time");
  const auto tips = h5::read_doubles(file, "/probes/tip");
  const auto energies = h5::read_doubles(file, "/energies");
  const auto contact = h5::read_doubles(file, "/contact/finger_A-football");
  for (int i = 0; i < n; ++i) {
    ASSERT_DOUBLE_EQ(time[i], t_of(i)) << i;
    for (int c = 0; c < 3; ++c) ASSERT_DOUBLE_EQ(tips[3 * i + c], tip(i, c)) << i;
    for (int c = 0; c < 2; ++c) ASSERT_DOUBLE_EQ(energies[2 * i + c], energy(i, c)) << i;
    for (int c = 0; c < 4; ++c) ASSERT_DOUBLE_EQ(contact[4 * i + c], i * 4.0 + c) << i;
  }
}

}  // namespace

TEST(Hdf5Output, RoundTripBeyondOneChunk) {
  TempDir dir("hdf5-output");
  const fs::path path = dir.path() / "run.h5";
  const Attributes attrs = {{"scene_text", std::string("simulation:\n  end_time_s: 1\n")},
                            {"overrides", std::vector<std::string>{"simulation.dt_scale=0.5", "a.b=1"}},
                            {"alpha", 160.0},
                            {"fingers", std::int64_t{5}},
                            {"lengths_m", std::vector<double>{0.114, 0.076}},
                            {"empty_list", std::vector<std::string>{}}};
  TimeHistoryOptions options;
  options.chunk_rows = 8;
  {
    TimeHistoryWriter w(path, attrs, options);
    EXPECT_TRUE(fs::exists(w.partial_path()));
    EXPECT_EQ(w.partial_path(), fs::path(path.string() + ".partial"));
    EXPECT_FALSE(fs::exists(path));
    write_samples(w, 21);  // two full chunks and 5 buffered samples
    EXPECT_EQ(w.samples(), 21u);
    EXPECT_EQ(w.total_columns(), 9u);
    w.close({{"steps", std::int64_t{123456}}, {"dt_s", 1.5e-6}, {"wall_s", 2.5}});
    EXPECT_FALSE(w.is_open());
    EXPECT_THROW(w.append(1.0), OutputError);
  }
  EXPECT_TRUE(fs::exists(path));
  EXPECT_FALSE(fs::exists(path.string() + ".partial"));

  h5::Handle file = h5::open_file_read(path);
  expect_samples(file.get(), 21);
  // Extendible, chunked datasets.
  EXPECT_EQ(max_dims(file.get(), "/time")[0], H5S_UNLIMITED);
  EXPECT_EQ(max_dims(file.get(), "/probes/tip"), (std::vector<hsize_t>{H5S_UNLIMITED, 3}));
  EXPECT_EQ(chunk_dims(file.get(), "/probes/tip"), (std::vector<hsize_t>{8, 3}));
  EXPECT_EQ(chunk_dims(file.get(), "/time"), (std::vector<hsize_t>{8}));
  // Column names and units.
  {
    h5::Handle ds(H5Dopen2(file.get(), "/probes/tip", H5P_DEFAULT), H5Dclose);
    EXPECT_EQ(h5::read_string_list_attribute(ds.get(), "columns"), (std::vector<std::string>{"ux", "uy", "uz"}));
    EXPECT_EQ(h5::read_string_list_attribute(ds.get(), "units"), (std::vector<std::string>{"m", "m", "m"}));
    h5::Handle c(H5Dopen2(file.get(), "/contact/finger_A-football", H5P_DEFAULT), H5Dclose);
    EXPECT_EQ(h5::read_string_list_attribute(c.get(), "columns"),
              (std::vector<std::string>{"normal", "tangential", "stick", "slip"}));
    h5::Handle t(H5Dopen2(file.get(), "/time", H5P_DEFAULT), H5Dclose);
    EXPECT_EQ(h5::read_string_attribute(t.get(), "units"), "s");
  }
  // Root attributes: given, automatic, final.
  h5::Handle root(H5Gopen2(file.get(), "/", H5P_DEFAULT), H5Gclose);
  EXPECT_EQ(h5::read_string_attribute(root.get(), "scene_text"), "simulation:\n  end_time_s: 1\n");
  EXPECT_EQ(h5::read_string_list_attribute(root.get(), "overrides"),
            (std::vector<std::string>{"simulation.dt_scale=0.5", "a.b=1"}));
  EXPECT_TRUE(h5::read_string_list_attribute(root.get(), "empty_list").empty());
  EXPECT_DOUBLE_EQ(h5::read_number_attribute(root.get(), "alpha"), 160.0);
  EXPECT_DOUBLE_EQ(h5::read_number_attribute(root.get(), "fingers"), 5.0);
  EXPECT_EQ(h5::read_string_attribute(root.get(), "cosim_version"), COSIM_VERSION);
  EXPECT_EQ(h5::read_string_attribute(root.get(), "created").size(), 20u);  // 2024-01-01T00:00:00Z
  EXPECT_DOUBLE_EQ(h5::read_number_attribute(root.get(), "samples"), 21.0);
  EXPECT_DOUBLE_EQ(h5::read_number_attribute(root.get(), "steps"), 123456.0);
  EXPECT_DOUBLE_EQ(h5::read_number_attribute(root.get(), "dt_s"), 1.5e-6);
}

TEST(Hdf5Output, ExactlyFullChunksAndNoSamples) {
  TempDir dir("hdf5-output");
  TimeHistoryOptions options;
  options.chunk_rows = 4;
  {
    TimeHistoryWriter w(dir.path() / "full.h5", {}, options);
    write_samples(w, 8);
    w.close();
  }
  {
    TimeHistoryWriter w(dir.path() / "empty.h5", {}, options);
    w.add_series("tip", {{"ux", "m"}});
    w.close();
  }
  h5::Handle full = h5::open_file_read(dir.path() / "full.h5");
  expect_samples(full.get(), 8);
  h5::Handle empty = h5::open_file_read(dir.path() / "empty.h5");
  EXPECT_EQ(h5::dataset_shape(empty.get(), "/time"), (std::vector<hsize_t>{0}));
  EXPECT_EQ(h5::dataset_shape(empty.get(), "/probes/tip"), (std::vector<hsize_t>{0, 1}));
}

TEST(Hdf5Output, SceneAttributes) {
  TempDir dir("hdf5-output");
  const std::string text = "simulation:\n  end_time_s: 1\ndescription: grasp\n";
  const SceneSpec spec = parse_scene(text, "grasp.yaml", {"simulation.threads=2"});
  {
    TimeHistoryWriter w(dir.path() / "s.h5", scene_attributes(spec));
    w.close();
  }
  h5::Handle file = h5::open_file_read(dir.path() / "s.h5");
  h5::Handle root(H5Gopen2(file.get(), "/", H5P_DEFAULT), H5Gclose);
  EXPECT_EQ(h5::read_string_attribute(root.get(), "scene_text"), text);
  EXPECT_EQ(h5::read_string_attribute(root.get(), "scene_file"), "grasp.yaml");
  EXPECT_EQ(h5::read_string_attribute(root.get(), "scene_description"), "grasp");
  EXPECT_EQ(h5::read_string_list_attribute(root.get(), "overrides"), std::vector<std::string>{"simulation.threads=2"});
}

TEST(Hdf5Output, ThrowingRunRemovesTemporaryFile) {
  TempDir dir("hdf5-output");
  const fs::path path = dir.path() / "run.h5";
  try {
    TimeHistoryWriter w(path);
    write_samples(w, 30);
    w.flush();
    throw std::runtime_error("inverted element");
  } catch (const std::runtime_error&) {
  }
  EXPECT_FALSE(fs::exists(path));
  EXPECT_FALSE(fs::exists(path.string() + ".partial"));
  EXPECT_TRUE(fs::is_empty(dir.path()));
}

TEST(Hdf5Output, KeepPartialLeavesReadableFile) {
  TempDir dir("hdf5-output");
  const fs::path path = dir.path() / "run.h5";
  TimeHistoryOptions options;
  options.chunk_rows = 8;
  options.keep_partial = true;
  {
    TimeHistoryWriter w(path, {}, options);
    write_samples(w, 13);  // the destructor writes the 5 buffered samples too
  }
  EXPECT_FALSE(fs::exists(path));
  ASSERT_TRUE(fs::exists(path.string() + ".partial"));
  h5::Handle file = h5::open_file_read(path.string() + ".partial");
  expect_samples(file.get(), 13);
}

namespace {

// Runs `body` in a forked child and returns the child's exit code; `body` ends with
// _exit(0) while its writer is alive, as if killed (no destructor, no close), and
// the child exits 3 if it throws.
template <typename Body>
int run_in_crashing_child(const Body& body) {
  const pid_t child = fork();
  if (child < 0) return -1;
  if (child == 0) {
    try {
      body();
      _exit(4);  // body returned: the writer's destructor ran, not a crash
    } catch (...) {
      _exit(3);
    }
  }
  int status = 0;
  waitpid(child, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

// A killed process (no destructor, no close) leaves a readable file with everything
// up to the last flush.
TEST(Hdf5Output, CrashedRunLeavesFlushedData) {
  TempDir dir("hdf5-output");
  const fs::path path = dir.path() / "run.h5";
  ASSERT_EQ(run_in_crashing_child([&] {
              TimeHistoryOptions options;
              options.chunk_rows = 8;
              TimeHistoryWriter w(path, {}, options);
              write_samples(w, 19);
              w.flush();
              w.append(1.0);  // buffered, never written: lost in the crash
              _exit(0);
            }),
            0);
  EXPECT_FALSE(fs::exists(path));
  ASSERT_TRUE(fs::exists(path.string() + ".partial"));
  h5::Handle file = h5::open_file_read(path.string() + ".partial");
  expect_samples(file.get(), 19);
}

TEST(Hdf5Output, PeriodicFlushWithoutExplicitCall) {
  TempDir dir("hdf5-output");
  const fs::path path = dir.path() / "run.h5";
  ASSERT_EQ(run_in_crashing_child([&] {
              TimeHistoryOptions options;
              options.chunk_rows = 1000;
              options.flush_interval_s = 1e-9;  // every append is past the interval
              TimeHistoryWriter w(path, {}, options);
              write_samples(w, 5);
              _exit(0);
            }),
            0);
  h5::Handle file = h5::open_file_read(path.string() + ".partial");
  expect_samples(file.get(), 5);
}

TEST(Hdf5Output, Errors) {
  TempDir dir("hdf5-output");
  EXPECT_THROW(TimeHistoryWriter(dir.path() / "missing" / "run.h5"), OutputError);
  EXPECT_FALSE(fs::exists(dir.path() / "missing"));
  TimeHistoryOptions zero;
  zero.chunk_rows = 0;
  EXPECT_THROW(TimeHistoryWriter(dir.path() / "z.h5", {}, zero), OutputError);

  TimeHistoryWriter w(dir.path() / "run.h5");
  const auto id = w.add_series("tip", {{"ux", "m"}, {"uy", "m"}});
  EXPECT_THROW(w.add_series("tip", {{"ux", "m"}}), OutputError);
  EXPECT_THROW(w.add_series("a/b", {{"ux", "m"}}), OutputError);
  EXPECT_THROW(w.add_series("none", {}), OutputError);
  EXPECT_THROW(w.add_series("time", {{"t", "s"}}, ""), OutputError);
  const double three[3] = {1, 2, 3};
  EXPECT_THROW(w.set(id, three), OutputError);
  EXPECT_THROW(w.append(0.0, std::vector<double>{1.0}), OutputError);
  w.append(0.0, std::vector<double>{1.0, 2.0});
  EXPECT_THROW(w.add_series("late", {{"x", "m"}}), OutputError);
  try {
    w.add_series("late", {{"x", "m"}});
  } catch (const OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("run.h5"), std::string::npos) << e.what();
  }
}

// A quick cost check of the per-sample append: buffer copies only.
TEST(Hdf5Output, AppendIsCheap) {
  TempDir dir("hdf5-output");
  TimeHistoryWriter w(dir.path() / "run.h5");
  const auto a = w.add_series("a", {{"x", "m"}, {"y", "m"}, {"z", "m"}});
  w.add_series("b", {{"x", "m"}, {"y", "m"}, {"z", "m"}});
  const int n = 200000;
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < n; ++i) {
    w.row(a)[0] = i;
    w.append(i * 1e-6);
  }
  const double per_sample = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() / n;
  w.close();
  EXPECT_LT(per_sample, 5e-6) << "append costs " << per_sample * 1e9 << " ns";
  h5::Handle file = h5::open_file_read(dir.path() / "run.h5");
  EXPECT_EQ(h5::dataset_shape(file.get(), "/probes/a"), (std::vector<hsize_t>{hsize_t(n), 3}));
}

TEST(Hdf5Output, ReadableByH5py) {
  if (!python_has_h5py()) GTEST_SKIP() << "/usr/bin/python3 has no h5py";
  TempDir dir("hdf5-output");
  const fs::path path = dir.path() / "run.h5";
  TimeHistoryOptions options;
  options.chunk_rows = 8;
  {
    TimeHistoryWriter w(path,
                        {{"scene_text", std::string("simulation: {end_time_s: 1}\n")},
                         {"overrides", std::vector<std::string>{"simulation.threads=2"}}},
                        options);
    write_samples(w, 21);
    w.close({{"steps", std::int64_t{42}}});
  }
  const std::string script = R"(
import sys, h5py, numpy as np
f = h5py.File(sys.argv[1], "r")
t = f["time"][...]
assert t.shape == (21,), t.shape
assert np.allclose(t, 1e-4 * np.arange(21))
tip = f["probes/tip"]
assert tip.shape == (21, 3)
assert list(tip.attrs["columns"]) == ["ux", "uy", "uz"], tip.attrs["columns"]
assert list(tip.attrs["units"]) == ["m", "m", "m"]
assert np.allclose(tip[:, 1], 0.001 * np.arange(21) + 1)
assert tip.maxshape == (None, 3)
assert f["contact/finger_A-football"].shape == (21, 4)
assert f["energies"].shape == (21, 2)
assert f.attrs["scene_text"] == "simulation: {end_time_s: 1}\n", repr(f.attrs["scene_text"])
assert list(f.attrs["overrides"]) == ["simulation.threads=2"]
assert int(f.attrs["samples"]) == 21 and int(f.attrs["steps"]) == 42
print("ok")
)";
  const auto r = cosim::test::run_command({"/usr/bin/python3", "-c", script, path.string()});
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_EQ(r.out, "ok\n") << r.err;
}
