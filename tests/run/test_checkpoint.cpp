// Checkpoint state (src/run/checkpoint.cpp and every visit_state below it): a model
// saved after k steps and restored into a freshly built one steps on bit for bit like
// the one that never stopped (every state array and the run statistics, compared bit
// for bit), and leaving out one piece of state (the friction springs) breaks that,
// which shows the comparison can fail. The scene has friction that sticks at the
// checkpoint (a rubber cube carried by a kinematic pallet moving at 2 mm/s, under
// gravity tilted by atan 0.1 < mu_s 0.4), a dynamic rigid ball resting on the cube
// (on its top centre node), and probes. Also the structure fingerprint and its difference.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "src/run/checkpoint.hpp"
#include "src/run/run_loop.hpp"
#include "src/run/statistics.hpp"
#include "src/scene/parser.hpp"
#include "tests/support/carried_cube_scene.hpp"
#include "tests/support/memory_state_archive.hpp"

using namespace cosim::app;
using cosim::test::MemoryStateArchive;

namespace {

const std::string kScene = cosim::test::carried_cube_scene(R"(
simulation: {end_time_s: 1.0, gravity: [0.981, -9.81, 0]}
)",
                                                           R"(output: {every_s: 1.0e-4, plots: false}
)");

SceneSpec scene() { return parse_scene(kScene, "checkpoint.yaml"); }

// A model with the run statistics watching it, stepped by hand.
struct SteppedRun {
  explicit SteppedRun(const SceneSpec& spec) : model(spec), statistics(model) {}
  void start() { statistics.on_start(model, stop); }
  void steps(int n) {
    for (int i = 0; i < n; ++i) {
      model.advance(1.0);
      statistics.on_step(model, stop);
    }
  }
  std::vector<StatefulObserver> observers() { return {{"statistics", &statistics}}; }
  // Every state array, for a bitwise comparison.
  MemoryStateArchive state() {
    MemoryStateArchive a;
    a.start_writing();
    visit_run_state(a, &model, observers());
    return a;
  }
  SceneModel model;
  RunStatisticsObserver statistics;
  StopToken stop;
};

constexpr int kStepsBefore = 400, kStepsAfter = 300;

// Restores `saved` (written after kStepsBefore steps) into a fresh model, skipping
// the entries `skip` names, and steps both kStepsAfter steps.
std::string difference_after_restart(const std::vector<std::string>& skip) {
  SteppedRun original(scene());
  original.start();
  original.steps(kStepsBefore);
  MemoryStateArchive saved = original.state();
  saved.skip = skip;

  SteppedRun restarted(scene());
  saved.start_reading();
  visit_run_state(saved, &restarted.model, restarted.observers());
  original.steps(kStepsAfter);
  restarted.steps(kStepsAfter);
  return MemoryStateArchive::first_difference(original.state(), restarted.state());
}

}  // namespace

// The scene does what the test needs at the checkpoint (t = 4.3 ms): the pallet contact
// sticks at every node and carries a tangential force (the friction springs are
// loaded), the ball is in contact.
TEST(Checkpoint, SceneSticksAtTheCheckpoint) {
  SteppedRun run(scene());
  run.start();
  run.steps(kStepsBefore);
  const auto& outputs = run.model.simulation().pair_outputs();
  EXPECT_GT(outputs[0].sticking, 0);
  EXPECT_EQ(outputs[0].slipping, 0);
  EXPECT_GT(outputs[0].tangential_force, 0.1 * 0.981 * 1e-3 * 0.5);  // about m g sin(theta): 0.98 mN
  EXPECT_GT(outputs[1].active, 0);
}

// Saved after 400 steps, restored into a new model, 300 more steps: every state array
// of the model and the statistics equal to the last bit (EXPECT_EQ on the bits).
TEST(Checkpoint, RestoredModelStepsOnBitForBit) {
  EXPECT_EQ(difference_after_restart({}), "");
  // And directly, a few of the arrays the output is made of.
  SteppedRun original(scene());
  original.start();
  original.steps(kStepsBefore);
  MemoryStateArchive saved = original.state();
  SteppedRun restarted(scene());
  saved.start_reading();
  visit_run_state(saved, &restarted.model, restarted.observers());
  original.steps(kStepsAfter);
  restarted.steps(kStepsAfter);
  const cosim::fe::Model& a = original.model.fe_model(0);
  const cosim::fe::Model& b = restarted.model.fe_model(0);
  for (int c = 0; c < 3; ++c) {
    EXPECT_EQ(a.positions()[c], b.positions()[c]);
    EXPECT_EQ(a.velocities()[c], b.velocities()[c]);
    EXPECT_EQ(a.internal_forces()[c], b.internal_forces()[c]);
  }
  EXPECT_EQ(a.stable_time_step(), b.stable_time_step());
  EXPECT_EQ(original.model.simulation().energies().balance_error(),
            restarted.model.simulation().energies().balance_error());
  const cosim::rigid::BodyId ball{1};
  EXPECT_EQ(original.model.world().pose(ball).rotation, restarted.model.world().pose(ball).rotation);
  EXPECT_EQ(original.model.world().pose(ball).translation, restarted.model.world().pose(ball).translation);
  EXPECT_EQ(original.model.world().angular_momentum(ball), restarted.model.world().angular_momentum(ball));
  EXPECT_EQ(original.statistics.statistics().max_abs_balance_error_J,
            restarted.statistics.statistics().max_abs_balance_error_J);
  EXPECT_EQ(original.statistics.statistics().contact_impulse_Ns, restarted.statistics.statistics().contact_impulse_Ns);
}

// The comparison can fail: without the friction springs (the restored model starts
// them from zero) the runs part; likewise without the rigid ball's state or the FE
// velocities.
TEST(Checkpoint, LeavingOutStateBreaksEquality) {
  EXPECT_NE(difference_after_restart({"tangential_force"}), "");
  EXPECT_NE(difference_after_restart({"/rigid/1/"}), "");
  EXPECT_NE(difference_after_restart({"/fe/cube/v_"}), "");
}

// A reading archive of another model's state is refused by entry (a 3x2x2 cube has
// more nodes), and the fingerprint names the difference.
// A release mid-fade at the checkpoint (held 2 ms, faded over 4 ms: the restored model
// needs the held reactions) and an elastic support on the bottom face: bit for bit on,
// and both are structure.
TEST(Checkpoint, RigSupportsRestoreBitForBitAndAreStructure) {
  std::string rig(kScene);
  rig.insert(rig.find("    damping: {alpha: 300}\n") + 26,
             "    constraints:\n"
             "      release: [{node_set: \"y>=0.01\", start_s: 0.002, duration_s: 0.004}]\n"
             "      elastic: [{node_set: \"y<=0\", k_N_m: 50, k_rot_N_m_rad: 0.001, c_N_s_m: 0.01}]\n");
  const SceneSpec spec = parse_scene(rig, "checkpoint.yaml");
  SteppedRun original(spec);
  original.start();
  original.steps(kStepsBefore);
  ASSERT_GT(original.model.fe_model(0).time(), 0.002);
  ASSERT_LT(original.model.fe_model(0).time(), 0.006);
  MemoryStateArchive saved = original.state();
  SteppedRun restarted(spec);
  saved.start_reading();
  visit_run_state(saved, &restarted.model, restarted.observers());
  original.steps(kStepsAfter);
  restarted.steps(kStepsAfter);
  EXPECT_EQ(MemoryStateArchive::first_difference(original.state(), restarted.state()), "");
  // Without the held reactions the fade starts from zero: the runs part.
  SteppedRun forgetful(spec);
  saved.skip = {"release_node_reaction"};
  visit_run_state(saved, &forgetful.model, forgetful.observers());
  forgetful.steps(kStepsAfter);
  EXPECT_NE(MemoryStateArchive::first_difference(original.state(), forgetful.state()), "");
  const std::vector<StatefulObserver> names{{"statistics", nullptr}};
  SceneModel plain(scene());
  EXPECT_NE(fingerprint_difference(structure_fingerprint(plain, names), structure_fingerprint(original.model, names))
                .find("9 nodes in 1 releases, elastic support on 9 nodes"),
            std::string::npos);
}

TEST(Checkpoint, FingerprintNamesStructuralDifferences) {
  SceneModel a(scene());
  SceneModel b(parse_scene(kScene, "checkpoint.yaml", {"fe_bodies.0.mesh.box.divisions=[3,2,2]"}));
  const std::vector<StatefulObserver> names{{"statistics", nullptr}};
  const auto fa = structure_fingerprint(a, names), fb = structure_fingerprint(b, names);
  EXPECT_EQ(fingerprint_difference(fa, fa), "");
  EXPECT_EQ(fingerprint_difference(fa, fb),
            "fe body cube: 27 nodes, 8 elements in the checkpoint, 36 nodes, 12 elements now");
  SceneModel c(parse_scene(kScene, "checkpoint.yaml", {"contacts.0.mu_static=0.5", "simulation.end_time_s=2"}));
  EXPECT_EQ(fingerprint_difference(fa, structure_fingerprint(c, names)), "") << "values are not structure";

  // Constraint node sets and the nodes a probe reads are structure too.
  SceneModel fixed(parse_scene(kScene, "checkpoint.yaml", {"fe_bodies.0.constraints.fixed=[ymin]"}));
  EXPECT_EQ(fingerprint_difference(fa, structure_fingerprint(fixed, names)),
            "constraints of fe body cube: 0 fixed nodes, 0 prescribed or attached nodes in the checkpoint, 9 fixed "
            "nodes, 0 prescribed or attached nodes now");
  std::string with_point(kScene);
  with_point.insert(with_point.find("probes:\n") + 8,
                    "  - {name: corner, kind: point, body: cube, nearest_to_m: [0, 0, 0]}\n");
  SceneModel p0(parse_scene(with_point, "checkpoint.yaml"));
  SceneModel p1(parse_scene(with_point, "checkpoint.yaml", {"probes.0.nearest_to_m=[0.005, 0.01, 0.005]"}));
  const std::string moved = fingerprint_difference(structure_fingerprint(p0, names), structure_fingerprint(p1, names));
  EXPECT_EQ(moved.rfind("probe corner: point, 3 columns, 1 nodes (ids hash ", 0), 0u) << moved;

  MemoryStateArchive saved;
  saved.start_writing();
  a.visit_state(saved);
  saved.start_reading();
  EXPECT_THROW(b.visit_state(saved), cosim::state::StateArchiveError);
}

namespace {

class RecordingSink : public CheckpointSink {
 public:
  void write(SceneModel& model, std::span<const StatefulObserver>) override { times.push_back(model.time()); }
  std::vector<double> times;
};

class StopAfter : public RunObserver {
 public:
  explicit StopAfter(int steps) : steps_(steps) {}
  void on_step(const SceneModel&, StopToken& stop) override {
    if (--steps_ == 0) stop.request();
  }

 private:
  int steps_;
};

}  // namespace

// Checkpoints at the first step end at or after each k * every (1 and 2 ms, steps of
// about 10 us), not at the step that reaches the end (3 ms, cut short), and at a stop.
TEST(Checkpoint, ObserverWritesPeriodicallyAndAtAStopButNotAtTheEnd) {
  SceneModel model(scene());
  RecordingSink sink;
  CheckpointObserver checkpoints(model, 1e-3, 3e-3, sink, {});
  RunObserver* observers[] = {&checkpoints};
  StopToken stop;
  run_loop(model, 3e-3, observers, stop);
  ASSERT_EQ(sink.times.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_GE(sink.times[k], 1e-3 * static_cast<double>(k + 1) * (1 - 1e-9));
    EXPECT_LT(sink.times[k], 1e-3 * static_cast<double>(k + 1) + 2e-5);
  }

  SceneModel stopped(scene());
  RecordingSink at_stop;
  StopAfter stop_after(50);
  CheckpointObserver on_stop(stopped, 1.0, 1.0, at_stop, {});
  RunObserver* both[] = {&stop_after, &on_stop};
  StopToken token;
  run_loop(stopped, 1.0, both, token);
  ASSERT_EQ(at_stop.times.size(), 1u);
  EXPECT_EQ(at_stop.times[0], stopped.time());
  EXPECT_EQ(stopped.simulation().step_count(), 50);
}
