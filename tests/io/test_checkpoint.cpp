// Checkpoint files (src/io/checkpoint.cpp): the HDF5 state archive stores and restores
// a model's state bit for bit (compared entry by entry with the in-memory archive of
// tests/support), the header carries time, step, threads and the fingerprint, the time
// history so far comes back as it was written, and a state that does not fit the model
// is refused naming the entry and the file.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "src/io/checkpoint.hpp"
#include "src/scene/parser.hpp"
#include "tests/support/memory_state_archive.hpp"
#include "tests/support/run_command.hpp"

namespace fs = std::filesystem;
using namespace cosim::app;
using cosim::test::MemoryStateArchive;
using cosim::test::TempDir;

namespace {

const char* kCube = R"(simulation: {end_time_s: 1, gravity: [0.981, -9.81, 0]}
fe_bodies:
  - name: cube
    mesh: {box: {lengths_m: [0.01, 0.01, 0.01], divisions: [2, 2, 2], origin_m: [-0.005, 0, -0.005]}}
    damping: {alpha: 300}
rigid_bodies:
  - {name: ground, type: static, shape: {plane: {}}}
contacts:
  - {pair: [cube, ground], damping_ratio: 1.0}
)";

MemoryStateArchive state_of(SceneModel& model) {
  MemoryStateArchive a;
  a.start_writing();
  model.visit_state(a);
  return a;
}

}  // namespace

TEST(CheckpointFile, StateRoundTripsBitForBit) {
  TempDir dir("cosim-checkpoint");
  const SceneSpec spec = parse_scene(kCube, "cube.yaml");
  SceneModel a(spec);
  for (int i = 0; i < 300; ++i) a.advance(1.0);
  ASSERT_GT(a.simulation().pair_outputs()[0].active, 0);
  const fs::path path = dir.path() / "cube.checkpoint.h5";
  CheckpointFileWriter writer(path, spec, nullptr, structure_fingerprint(a, {}));
  writer.write(a, {});
  EXPECT_FALSE(fs::exists(path.string() + ".partial"));

  CheckpointFile file(path);
  EXPECT_EQ(file.time_s(), a.time());
  EXPECT_EQ(file.step(), 300);
  EXPECT_EQ(file.threads(), 1);
  EXPECT_EQ(file.structure(), structure_fingerprint(a, {}));
  SceneModel b(spec);
  file.restore(&b, {});
  EXPECT_EQ(MemoryStateArchive::first_difference(state_of(a), state_of(b)), "");
  EXPECT_GT(state_of(a).entries(), 50u);

  // Another mesh: refused by entry, naming the file.
  SceneModel finer(parse_scene(kCube, "cube.yaml", {"fe_bodies.0.mesh.box.divisions=[3,2,2]"}));
  try {
    file.restore(&finer, {});
    FAIL() << "a 36-node cube took the state of a 27-node one";
  } catch (const CheckpointError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path.string() + ": the stored state does not fit the model: /state/model/fe/cube/x_x: 27 "
                                        "values stored, the model has 36"),
              std::string::npos)
        << what;
  }
}

TEST(CheckpointFile, HistoryComesBackAsWritten) {
  TempDir dir("cosim-checkpoint");
  const SceneSpec spec = parse_scene(kCube, "cube.yaml");
  SceneModel model(spec);
  TimeHistoryWriter history(dir.path() / "cube.h5");
  const auto tip = history.add_series("tip", {{"ux", "m"}, {"uy", "m"}});
  const auto energy = history.add_series("total", {{"e", "J"}}, "energies");
  for (int i = 0; i < 2500; ++i) {  // more than two chunks
    const double row[2] = {1e-3 * i, -0.1 / (i + 1)};
    const double e[1] = {std::sqrt(static_cast<double>(i))};
    history.set(tip, row);
    history.set(energy, e);
    history.append(1e-5 * i);
  }
  const fs::path path = dir.path() / "cube.checkpoint.h5";
  CheckpointFileWriter(path, spec, &history, {}).write(model, {});
  const TimeHistoryWriter::Samples stored = CheckpointFile(path).history();
  const TimeHistoryWriter::Samples now = history.samples_so_far();
  EXPECT_EQ(stored.time, now.time);
  EXPECT_EQ(stored.paths, now.paths);
  EXPECT_EQ(stored.columns, now.columns);
  EXPECT_EQ(stored.values, now.values);

  TimeHistoryWriter resumed(dir.path() / "resumed.h5");
  resumed.add_series("tip", {{"ux", "m"}, {"uy", "m"}});
  resumed.add_series("total", {{"e", "J"}}, "energies");
  resumed.append_samples(stored);
  EXPECT_EQ(resumed.samples_so_far().values, now.values);
  TimeHistoryWriter other(dir.path() / "other.h5");
  other.add_series("tip", {{"ux", "m"}});
  EXPECT_THROW(other.append_samples(stored), OutputError);
}
