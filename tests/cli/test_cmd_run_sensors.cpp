// Probe sensors end to end (`cosim run`, src/run/probe_sensor.hpp, src/run/probe_recorder.cpp):
// a small block fully attached to a kinematic drum turning at 20 rad/s about z (no
// gravity), so that its motion is a rigid rotation R(t) known from any of its nodes.
//   - every sensor key at its default: every dataset equal to the run without sensors;
//   - a stand-off marker follows R(t) d; a capture frame maps positions exactly;
//   - an own rate writes /probes/NAME on /probe_times/NAME = k / rate;
//   - a run restarted from its checkpoint writes the sensors' records bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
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

// The corner node (0.03, 0.005, 0.005) of the block is probed three ways: plain, with
// a sensor given as `marker_sensor`, and with `framed_sensor`.
std::string scene(const std::string& marker_sensor, const std::string& framed_sensor, const std::string& output = "") {
  return R"(simulation: {end_time_s: 0.02, gravity: [0, 0, 0]}
fe_bodies:
  - name: block
    mesh: {box: {lengths_m: [0.01, 0.01, 0.01], divisions: [2, 2, 2], origin_m: [0.02, -0.005, -0.005]}}
    material: {model: neo-hookean, E: 6.1e6, nu: 0.49, rho: 1000}
    attach_to: {body: drum, node_set: "x>=0.02 || x<0.02"}
rigid_bodies:
  - name: drum
    type: kinematic
    shape: {cylinder: {radius_m: 0.01, half_height_m: 0.01}}
    motion: {rotation: {axis: [0, 0, 1], profile: {levels_rad_s: [[0, 20]]}}}
probes:
  - {name: plain, kind: point, body: block, nearest_to_m: [0.03, 0.005, 0.005]}
  - {name: marker, kind: point, body: block, nearest_to_m: [0.03, 0.005, 0.005])" +
         marker_sensor + R"(}
  - {name: framed, kind: point, body: block, nearest_to_m: [0.03, 0.005, 0.005])" +
         framed_sensor + R"(}
  - {name: centre, kind: body_center, body: block}
output: {every_s: 1.0e-3, plots: false)" +
         output + "}\n";
}

fs::path write(const TempDir& dir, const std::string& name, const std::string& text) {
  const fs::path path = dir.path() / name;
  std::ofstream(path) << text;
  return path;
}

CommandResult run(const fs::path& scene_file, const fs::path& out, std::vector<std::string> extra = {}) {
  std::vector<std::string> args{"run", scene_file.string(), "--out", out.string(), "--quiet"};
  args.insert(args.end(), extra.begin(), extra.end());
  return run_cosim(args);
}

std::vector<double> read(const fs::path& file, const std::string& path) {
  const h5::Handle f = h5::open_file_read(file);
  return h5::read_doubles(f.get(), path);
}

void expect_same(const fs::path& a, const fs::path& b, const std::vector<std::string>& paths) {
  for (const std::string& p : paths) EXPECT_TRUE(read(a, p) == read(b, p)) << p << " differs";
}

const std::vector<std::string> kDatasets{"/time",          "/energies",      "/probes/plain",
                                         "/probes/marker", "/probes/framed", "/probes/centre"};

}  // namespace

// Every sensor key written out at its default value records what no sensor records.
TEST(CmdRunSensors, DefaultsEqualNoSensorBitForBit) {
  TempDir dir("cosim-sensors");
  const fs::path none = write(dir, "s.yaml", scene("", ""));
  const std::string defaults =
      ", sensor: {rate_hz: 0, latency_s: 0, low_pass_hz: 0, noise_m: 0, stand_off_m: [0, 0, 0]}";
  const fs::path with = write(dir, "d.yaml", scene(defaults, ", sensor: {}"));
  ASSERT_EQ(run(none, dir.path() / "a").exit_code, 0);
  const CommandResult r = run(with, dir.path() / "b");
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  const fs::path a = dir.path() / "a" / "s.h5", b = dir.path() / "b" / "d.h5";
  expect_same(a, b, kDatasets);
  EXPECT_EQ(read(a, "/probes/plain"), read(a, "/probes/marker"));
}

// Stand-off d = (0.01, 0, 0) m: the marker's displacement minus the node's is
// (R(theta) - I) d, theta the block's rotation read from the node itself (so the check
// does not depend on when the drum's pose is taken within a step); 1e-12 m (the
// attached nodes move rigidly up to rounding, the Kabsch fit recovers R to ~1e-14).
// A capture frame (90 deg about z, then (1, 2, 3) m): q = R_f (X + u) + t_f exactly.
TEST(CmdRunSensors, StandOffFollowsTheRotationAndTheFrameMapsPositions) {
  TempDir dir("cosim-sensors");
  const fs::path file =
      write(dir, "r.yaml",
            scene(", sensor: {stand_off_m: [0.01, 0, 0]}",
                  ", sensor: {frame: {rotation: {axis: [0, 0, 1], angle_deg: 90}, translation_m: [1, 2, 3]}}"));
  const CommandResult r = run(file, dir.path() / "o");
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  const fs::path h5 = dir.path() / "o" / "r.h5";
  const std::vector<double> t = read(h5, "/time"), plain = read(h5, "/probes/plain"),
                            marker = read(h5, "/probes/marker"), framed = read(h5, "/probes/framed");
  ASSERT_EQ(plain.size(), 3 * t.size());
  const double X[3] = {0.03, 0.005, 0.005}, d = 0.01;
  double max_theta = 0.0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    const double x = X[0] + plain[3 * k], y = X[1] + plain[3 * k + 1], z = X[2] + plain[3 * k + 2];
    const double theta = std::atan2(y, x) - std::atan2(X[1], X[0]);
    max_theta = std::max(max_theta, theta);
    EXPECT_NEAR(marker[3 * k] - plain[3 * k], (std::cos(theta) - 1.0) * d, 1e-12) << "t = " << t[k];
    EXPECT_NEAR(marker[3 * k + 1] - plain[3 * k + 1], std::sin(theta) * d, 1e-12) << "t = " << t[k];
    EXPECT_NEAR(marker[3 * k + 2] - plain[3 * k + 2], 0.0, 1e-12);
    // R_f = Rz(90 deg): (x, y, z) -> (-y, x, z).
    EXPECT_NEAR(framed[3 * k], -y + 1.0, 1e-15);
    EXPECT_NEAR(framed[3 * k + 1], x + 2.0, 1e-15);
    EXPECT_NEAR(framed[3 * k + 2], z + 3.0, 1e-15);
  }
  EXPECT_NEAR(max_theta, 0.4, 0.01);  // 20 rad/s for 0.02 s
}

// rate_hz = 300: /probes/marker on its own axis /probe_times/marker = k / 300 (k = 0..6),
// named by the dataset's `time` attribute; the other probes stay on /time. Low-pass,
// latency and noise on top still give that layout, and the value at t_0 is the initial
// one plus noise.
TEST(CmdRunSensors, OwnRateWritesItsOwnTimeAxis) {
  TempDir dir("cosim-sensors");
  const fs::path file =
      write(dir, "q.yaml",
            scene(", sensor: {rate_hz: 300, low_pass_hz: 50, latency_s: 0.002, noise_m: 1.0e-5}", ", sensor: {}"));
  const CommandResult r = run(file, dir.path() / "o");
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  const fs::path h5 = dir.path() / "o" / "q.h5";
  const std::vector<double> own = read(h5, "/probe_times/marker"), values = read(h5, "/probes/marker");
  ASSERT_EQ(own.size(), 7u);
  for (std::size_t k = 0; k < own.size(); ++k) EXPECT_EQ(own[k], static_cast<double>(k) / 300.0);
  EXPECT_EQ(values.size(), 3 * own.size());
  const h5::Handle f = h5::open_file_read(h5);
  const h5::Handle ds(H5Dopen2(f.get(), "/probes/marker", H5P_DEFAULT), H5Dclose);
  EXPECT_EQ(h5::read_string_attribute(ds.get(), "time"), "/probe_times/marker");
  EXPECT_EQ(read(h5, "/probes/plain").size(), 3 * read(h5, "/time").size());
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(values[c], 0.0, 6e-5);  // the initial displacement 0 + noise
}

// Checkpointed at 10 ms and restarted: the sensors' records (filter, latency buffer,
// generator, own clock) equal the uninterrupted run's bit for bit.
TEST(CmdRunSensors, RestartedRunRecordsTheSameSensors) {
  TempDir dir("cosim-sensors");
  const fs::path file =
      write(dir, "c.yaml",
            scene(", sensor: {rate_hz: 700, low_pass_hz: 80, latency_s: 0.0015, noise_m: 1.0e-5}",
                  ", sensor: {low_pass_hz: 120, latency_s: 0.003, noise_m: 2.0e-5, stand_off_m: [0, 0.004, 0]}",
                  ", checkpoint_every_s: 0.01"));
  ASSERT_EQ(run(file, dir.path() / "a", {"--set", "output.checkpoint_every_s=0"}).exit_code, 0);
  ASSERT_EQ(run(file, dir.path() / "b").exit_code, 0);
  const fs::path checkpoint = dir.path() / "b" / "c.checkpoint.h5";
  ASSERT_TRUE(fs::exists(checkpoint));
  const CommandResult r = run(file, dir.path() / "c", {"--restart", checkpoint.string()});
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  std::vector<std::string> paths = kDatasets;
  paths.push_back("/probe_times/marker");
  expect_same(dir.path() / "a" / "c.h5", dir.path() / "c" / "c.h5", paths);
  // Switching the own rate off across the restart changes the layout: refused.
  const CommandResult changed =
      run(file, dir.path() / "d", {"--restart", checkpoint.string(), "--set", "probes.1.sensor.rate_hz=0"});
  EXPECT_EQ(changed.exit_code, 1) << describe(changed);
  EXPECT_NE(changed.err.find("probe marker"), std::string::npos) << changed.err;
}

// A sensor on a probe kind that has no position, a stand-off on a body centre and a
// negative rate are refused with the key.
TEST(CmdRunSensors, BadSensorsAreRefused) {
  TempDir dir("cosim-sensors");
  const std::string base = scene("", "");
  auto refused = [&](const std::string& text, const std::string& expected) {
    const fs::path file = write(dir, "bad.yaml", text);
    const CommandResult r = run_cosim({"check-scene", file.string()});
    EXPECT_NE(r.exit_code, 0) << text;
    EXPECT_NE(r.err.find(expected), std::string::npos) << r.err;
  };
  refused(scene(", sensor: {rate_hz: -1}", ""), "rate_hz");
  std::string centre = base;
  centre.replace(centre.find("body: block}\noutput"), 12, "body: block, sensor: {stand_off_m: [0, 0, 0.01]}}");
  refused(centre, "stand_off_m");
  std::string energies = base;
  energies.replace(energies.find("output:"), 0, "  - {name: e, kind: energies, sensor: {}}\n");
  refused(energies, "sensor");
}

// Combined node selectors in a scene: a node set with a predicate selects their
// intersection (the fixture's attach selector "x>=0.02 || x<0.02" takes every node);
// an empty combination is refused naming the key and the body, nothing written.
TEST(CmdRunSensors, CombinedSelectorsAndEmptySelections) {
  TempDir dir("cosim-sensors");
  std::string text = scene("", "");
  text.replace(text.find("nearest_to_m: [0.03, 0.005, 0.005]}"), 35, "node_set: \"xmax && y>=0.005 && z>=0.005\"}");
  const fs::path ok = write(dir, "ok.yaml", text);
  const CommandResult r = run(ok, dir.path() / "ok");
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  // The one node at the corner: the same record as nearest_to_m's.
  const fs::path h5 = dir.path() / "ok" / "ok.h5";
  EXPECT_EQ(read(h5, "/probes/plain"), read(h5, "/probes/marker"));
  std::string empty = scene("", "");
  empty.replace(empty.find("\"x>=0.02 || x<0.02\""), 19, "\"x>=0.02 && x<0.02\"");
  const fs::path bad = write(dir, "bad.yaml", empty);
  const CommandResult refused = run(bad, dir.path() / "bad");
  EXPECT_EQ(refused.exit_code, 1) << describe(refused);
  EXPECT_NE(refused.err.find("fe_bodies.0.attach_to.node_set"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("selects no node of FE body block"), std::string::npos) << refused.err;
  EXPECT_FALSE(fs::exists(dir.path() / "bad" / "bad.h5"));
}
