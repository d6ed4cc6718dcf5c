// `cosim run` when a run does not end normally (README "Failure modes"): a run guard
// (exit 3, the time history kept and marked complete = 0), SIGINT (exit 130, the
// partial output removed or, with output.keep_partial, completed and marked), a stale
// .partial of a killed run, a sampling interval below the step (1e-20 s: one sample
// per step) and the sample limit, and a full disk (a 200 kB tmpfs, root only).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "src/io/hdf5_support.hpp"
#include "tests/support/run_command.hpp"

namespace fs = std::filesystem;
using namespace cosim::app;
using cosim::test::CommandResult;
using cosim::test::describe;
using cosim::test::run_cosim;
using cosim::test::TempDir;

namespace {

// A 1 cm rubber cube (8 hexes) dropped 1 mm onto a static plane.
const char* kCube = R"(simulation: {end_time_s: 0.01, gravity: [0, -9.81, 0]}
fe_bodies:
  - name: box
    mesh: {box: {lengths_m: [0.01, 0.01, 0.01], divisions: [2, 2, 2], origin_m: [-0.005, 0, -0.005]}}
    material: {model: neo-hookean, E: 6.1e6, nu: 0.49, rho: 1000}
    hourglass: {stiffness: 1.0}
    damping: {alpha: 300}
    placement: {translation_m: [0, 0.001, 0]}
rigid_bodies:
  - {name: ground, type: static, shape: {plane: {}}}
contacts:
  - {pair: [box, ground], penalty_scale: 0.1, damping_ratio: 0.5}
probes:
  - {name: center, kind: body_center, body: box}
output: {every_s: 1.0e-3, plots: false}
)";

fs::path write_scene(const TempDir& dir) {
  const fs::path path = dir.path() / "cube.yaml";
  std::ofstream(path) << kCube;
  return path;
}

std::int64_t int_attribute(const fs::path& file, const char* name) {
  const h5::Handle f = h5::open_file_read(file);
  const h5::Handle root(H5Gopen2(f.get(), "/", H5P_DEFAULT), H5Gclose);
  return static_cast<std::int64_t>(h5::read_number_attribute(root.get(), name));
}

std::string string_attribute(const fs::path& file, const char* name) {
  const h5::Handle f = h5::open_file_read(file);
  const h5::Handle root(H5Gopen2(f.get(), "/", H5P_DEFAULT), H5Gclose);
  return h5::read_string_attribute(root.get(), name);
}

std::size_t samples_in(const fs::path& file) {
  const h5::Handle f = h5::open_file_read(file);
  return static_cast<std::size_t>(h5::dataset_shape(f.get(), "/time").at(0));
}

std::string slurp(const fs::path& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Starts cosim with stdout / stderr into files; returns its pid.
pid_t spawn_cosim(const std::vector<std::string>& args, const fs::path& out, const fs::path& err) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::freopen("/dev/null", "r", stdin);
    std::freopen(out.c_str(), "w", stdout);
    std::freopen(err.c_str(), "w", stderr);
    std::vector<char*> argv{const_cast<char*>(COSIM_BINARY)};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(COSIM_BINARY, argv.data());
    ::_exit(127);
  }
  return pid;
}

// Waits (at most 60 s) until `path` exists; false if it never did.
bool wait_for(const fs::path& path) {
  for (int k = 0; k < 6000; ++k) {
    if (fs::exists(path)) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

int wait_exit(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

}  // namespace

// A guard (the cube started 8 mm inside the ground is refused: no files) and a guard
// during the run (penalty_scale 1e6: energy), exit 3, summary completed false, the
// history kept up to the stop with complete = 0 and the stop reason.
TEST(CmdRunStops, GuardExitsThreeAndMarksTheFile) {
  TempDir dir("cosim-stops");
  const fs::path scene = write_scene(dir);
  const CommandResult overlap = run_cosim({"run", scene.string(), "--out", (dir.path() / "a").string(), "--quiet",
                                           "--set", "fe_bodies.0.placement.translation_m=[0,-0.008,0]"});
  EXPECT_EQ(overlap.exit_code, 3) << describe(overlap);
  EXPECT_NE(overlap.err.find("box and ground overlap by 8 mm at t = 0"), std::string::npos) << overlap.err;
  EXPECT_FALSE(fs::exists(dir.path() / "a" / "cube.h5"));
  EXPECT_FALSE(fs::exists(dir.path() / "a" / "cube.h5.partial"));

  const CommandResult energy =
      run_cosim({"run", scene.string(), "--out", (dir.path() / "b").string(), "--quiet", "--json", "--set",
                 "contacts.0.penalty_scale=1e6", "--set", "fe_bodies.0.placement.translation_m=[0,0,0]"});
  EXPECT_EQ(energy.exit_code, 3) << describe(energy);
  EXPECT_NE(energy.err.find("simulation.guards.energy_error_limit"), std::string::npos) << energy.err;
  EXPECT_EQ(std::count(energy.err.begin(), energy.err.end(), '\n'), 1) << energy.err;
  EXPECT_NE(energy.out.find("\"completed\": false"), std::string::npos) << energy.out;
  const fs::path h5 = dir.path() / "b" / "cube.h5";
  ASSERT_TRUE(fs::exists(h5));
  EXPECT_EQ(int_attribute(h5, "complete"), 0);
  EXPECT_EQ(string_attribute(h5, "stop_reason").rfind("guard energy_error:", 0), 0u);
  EXPECT_GE(samples_in(h5), 1u);
}

// output.every_s = 1e-20 s finishes and writes one sample per step (plus the initial
// state); a sample count over output.max_samples is refused before any file exists.
TEST(CmdRunStops, TinySamplingIntervalSamplesEveryStep) {
  TempDir dir("cosim-stops");
  const fs::path scene = write_scene(dir);
  const CommandResult r = run_cosim({"run", scene.string(), "--out", dir.path().string(), "--quiet", "--json", "--set",
                                     "output.every_s=1e-20", "--set", "simulation.end_time_s=2e-4"});
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  EXPECT_NE(r.err.find("below the step"), std::string::npos) << r.err;
  const std::size_t steps = std::stoul(r.out.substr(r.out.find("\"steps\":") + 8));
  EXPECT_EQ(samples_in(dir.path() / "cube.h5"), steps + 1);
  EXPECT_EQ(int_attribute(dir.path() / "cube.h5", "complete"), 1);

  const CommandResult refused = run_cosim({"run", scene.string(), "--out", (dir.path() / "c").string(), "--quiet",
                                           "--set", "output.every_s=1e-6", "--set", "output.max_samples=100"});
  EXPECT_EQ(refused.exit_code, 1) << describe(refused);
  EXPECT_NE(refused.err.find("output.max_samples"), std::string::npos) << refused.err;
  EXPECT_FALSE(fs::exists(dir.path() / "c" / "cube.h5"));
}

// SIGINT during the run: exit 130, one line saying what became of the files; without
// keep_partial nothing is left, with it the history is complete and marked.
TEST(CmdRunStops, SigintStopsTheRun) {
  TempDir dir("cosim-stops");
  const fs::path scene = write_scene(dir);
  for (const bool keep : {false, true}) {
    const fs::path out = dir.path() / (keep ? "keep" : "drop");
    const pid_t pid =
        spawn_cosim({"run", scene.string(), "--out", out.string(), "--quiet", "--set", "simulation.end_time_s=50",
                     "--set", "output.fields.every_s=1e-2", "--set", "output.fields.format=vtu", "--set",
                     std::string("output.keep_partial=") + (keep ? "true" : "false")},
                    dir.path() / "out.txt", dir.path() / "err.txt");
    ASSERT_TRUE(wait_for(out / "cube_fields")) << slurp(dir.path() / "err.txt");
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    ::kill(pid, SIGINT);
    EXPECT_EQ(wait_exit(pid), 130) << slurp(dir.path() / "err.txt");
    const std::string err = slurp(dir.path() / "err.txt");
    EXPECT_NE(err.find("stopped by SIGINT"), std::string::npos) << err;
    EXPECT_FALSE(fs::exists(out / "cube.h5.partial"));
    if (keep) {
      ASSERT_TRUE(fs::exists(out / "cube.h5")) << err;
      EXPECT_EQ(int_attribute(out / "cube.h5", "complete"), 0);
      EXPECT_EQ(string_attribute(out / "cube.h5", "stop_reason"), "signal SIGINT");
      EXPECT_TRUE(fs::exists(out / "cube_box.pvd"));
    } else {
      EXPECT_NE(err.find("removed the partial output"), std::string::npos) << err;
      EXPECT_FALSE(fs::exists(out / "cube.h5"));
      EXPECT_FALSE(fs::exists(out / "cube_fields"));
    }
  }
}

// SIGKILL cannot be caught: the .partial stays, readable up to its last flush, and the
// next run with the same output removes it and says so.
TEST(CmdRunStops, StalePartialIsRemovedByTheNextRun) {
  TempDir dir("cosim-stops");
  const fs::path scene = write_scene(dir);
  const fs::path partial = dir.path() / "cube.h5.partial";
  std::ofstream(partial) << "left by a killed run";
  const CommandResult r = run_cosim(
      {"run", scene.string(), "--out", dir.path().string(), "--quiet", "--set", "simulation.end_time_s=1e-4"});
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  EXPECT_NE(r.err.find("removed " + partial.string()), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(partial));
}

// A killed run's VTU series (cube_fields/ without cube_box.pvd) is removed by the next
// run with the same output, which says so; the new series holds only its own snapshots.
TEST(CmdRunStops, StaleVtuSeriesIsRemovedByTheNextRun) {
  TempDir dir("cosim-stops");
  const fs::path scene = write_scene(dir);
  const fs::path series = dir.path() / "cube_fields";
  fs::create_directories(series);
  std::ofstream(series / "box_09999.vtu") << "left by a killed run";
  const std::vector<std::string> run{"run",
                                     scene.string(),
                                     "--out",
                                     dir.path().string(),
                                     "--quiet",
                                     "--set",
                                     "simulation.end_time_s=1e-4",
                                     "--set",
                                     "output.fields.every_s=1e-4",
                                     "--set",
                                     "output.fields.format=vtu"};
  const CommandResult r = run_cosim(run);
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  EXPECT_NE(r.err.find("removed " + series.string() + ", left by an earlier run"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(series / "box_09999.vtu"));
  EXPECT_TRUE(fs::exists(series / "box_00000.vtu"));
  ASSERT_TRUE(fs::exists(dir.path() / "cube_box.pvd"));
  // A completed series is replaced without a word.
  const CommandResult again = run_cosim(run);
  ASSERT_EQ(again.exit_code, 0) << describe(again);
  EXPECT_EQ(again.err.find("removed"), std::string::npos) << again.err;
  EXPECT_TRUE(fs::exists(dir.path() / "cube_box.pvd"));
}

// The XDMF fields' HDF5 file says what the time history says: complete = 1 for a run
// that ended (fields every 1e-20 s: one snapshot per step, said on stderr), 0 and the
// stop reason for one a guard stopped.
TEST(CmdRunStops, FieldsFileIsMarkedLikeTheHistory) {
  TempDir dir("cosim-stops");
  const fs::path scene = write_scene(dir);
  const CommandResult done = run_cosim({"run", scene.string(), "--out", (dir.path() / "a").string(), "--quiet", "--set",
                                        "simulation.end_time_s=2e-4", "--set", "output.fields.every_s=1e-20"});
  ASSERT_EQ(done.exit_code, 0) << describe(done);
  EXPECT_NE(done.err.find("output.fields.every_s = 1e-20 s is below the step"), std::string::npos) << done.err;
  EXPECT_EQ(int_attribute(dir.path() / "a" / "cube_fields.h5", "complete"), 1);
  EXPECT_EQ(string_attribute(dir.path() / "a" / "cube_fields.h5", "stop_reason"), "");
  const CommandResult stopped = run_cosim(
      {"run", scene.string(), "--out", (dir.path() / "b").string(), "--quiet", "--set", "contacts.0.penalty_scale=1e6",
       "--set", "fe_bodies.0.placement.translation_m=[0,0,0]", "--set", "output.fields.every_s=1e-5"});
  ASSERT_EQ(stopped.exit_code, 3) << describe(stopped);
  const fs::path fields = dir.path() / "b" / "cube_fields.h5";
  ASSERT_TRUE(fs::exists(fields));
  EXPECT_EQ(int_attribute(fields, "complete"), 0);
  EXPECT_EQ(string_attribute(fields, "stop_reason").rfind("guard energy_error:", 0), 0u);
}

// A full disk (a 200 kB tmpfs): one error line, exit 1 (no crash in HDF5's shutdown),
// no .partial left; with keep_partial the .partial is kept only if HDF5 can open it. Needs root for the mount; skipped
// otherwise.
TEST(CmdRunStops, FullDiskFailsCleanly) {
  TempDir dir("cosim-stops");
  const fs::path scene = write_scene(dir);
  const fs::path tiny = dir.path() / "tiny";
  fs::create_directories(tiny);
  if (::geteuid() != 0 || ::mount("tmpfs", tiny.c_str(), "tmpfs", 0, "size=200k") != 0)
    GTEST_SKIP() << "needs root to mount a small tmpfs";
  const CommandResult r = run_cosim({"run", scene.string(), "--out", tiny.string(), "--quiet", "--set",
                                     "output.every_s=1.2e-5", "--set", "simulation.end_time_s=0.05"});
  std::vector<std::string> left;
  for (const auto& e : fs::directory_iterator(tiny)) left.push_back(e.path().filename().string());
  ::umount(tiny.c_str());
  EXPECT_EQ(r.exit_code, 1) << describe(r);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_TRUE(left.empty()) << left.front();

  ASSERT_EQ(::mount("tmpfs", tiny.c_str(), "tmpfs", 0, "size=200k"), 0);
  const CommandResult kept =
      run_cosim({"run", scene.string(), "--out", tiny.string(), "--quiet", "--set", "output.every_s=1.2e-5", "--set",
                 "simulation.end_time_s=0.05", "--set", "output.keep_partial=true"});
  const fs::path partial = tiny / "cube.h5.partial";
  bool readable = false;
  if (fs::exists(partial)) {
    try {
      h5::open_file_read(partial);
      readable = true;
    } catch (const std::exception&) {
    }
  }
  const bool existed = fs::exists(partial);
  ::umount(tiny.c_str());
  EXPECT_EQ(kept.exit_code, 1) << describe(kept);
  EXPECT_EQ(std::count(kept.err.begin(), kept.err.end(), '\n'), 1) << kept.err;
  EXPECT_EQ(existed, readable) << "a kept .partial must be readable: " << kept.err;
}
