// The run layer's loop and sampling (src/run/run_loop.cpp, sample_clock.hpp,
// probe_sampler.cpp): samples land at the first step end at or after k * every, a stop
// request ends the run after the current step with every observer finished, and the
// probe sampler records the regular grid only.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <string>
#include <vector>

#include "src/run/probe_sampler.hpp"
#include "src/run/run_loop.hpp"
#include "src/run/sample_clock.hpp"
#include "src/run/statistics.hpp"
#include "src/scene/parser.hpp"

using namespace cosim::app;

namespace {

// A 1 cm rubber cube falling freely for 2 ms, one displacement probe.
SceneSpec falling_cube(double end_time_s) {
  return parse_scene(R"(
simulation: {end_time_s: )" +
                         std::to_string(end_time_s) + R"(}
fe_bodies:
  - name: cube
    mesh: {box: {lengths_m: [0.01, 0.01, 0.01], divisions: [2, 2, 2]}}
probes:
  - {name: corner, kind: point, body: cube, nearest_to_m: [0, 0, 0]}
output: {every_s: 2.0e-4, plots: false}
)",
                     "cube.yaml");
}

class CountingObserver : public RunObserver {
 public:
  explicit CountingObserver(int stop_after_steps = -1) : stop_after_(stop_after_steps) {}
  void on_start(const SceneModel&, StopToken&) override { ++starts; }
  void on_step(const SceneModel&, StopToken& stop) override {
    if (++steps == stop_after_) stop.request();
  }
  void on_finish(const SceneModel&) override { ++finishes; }
  int starts = 0, steps = 0, finishes = 0;

 private:
  int stop_after_;
};

}  // namespace

// Steps of 0.03 against every = 0.1: samples at t = 0, then the first step ends at or
// after 0.1, 0.2, 0.3 (0.12, 0.21, 0.30), a step landing on a sample time up to
// rounding counts as on it.
TEST(SampleClock, FirstStepEndAtOrAfterEachSampleTime) {
  SampleClock clock(0.1);
  std::vector<double> taken;
  for (int k = 0; k <= 11; ++k) {
    const double t = 0.03 * k;
    if (clock.due(t)) {
      taken.push_back(t);
      clock.taken(t);
    }
  }
  ASSERT_EQ(taken.size(), 4u);
  EXPECT_DOUBLE_EQ(taken[0], 0.0);
  EXPECT_NEAR(taken[1], 0.12, 1e-15);
  EXPECT_NEAR(taken[2], 0.21, 1e-15);
  EXPECT_NEAR(taken[3], 0.30, 1e-15);  // 0.03 * 10 = 0.30000000000000004 is on 0.3
  EXPECT_NEAR(clock.last(), 0.30, 1e-15);
}

// Steps longer than `every` give one sample per step, never a backlog.
TEST(SampleClock, LongStepsSampleOncePerStep) {
  SampleClock clock(0.01);
  int samples = 0;
  for (int k = 0; k <= 10; ++k)
    if (clock.due(0.05 * k)) {
      ++samples;
      clock.taken(0.05 * k);
    }
  EXPECT_EQ(samples, 11);
}

// An interval far below the step and below the rounding of t (1e-20 s against 1e-6 s
// steps at t ~ 1e-2: t + every == t) still advances: one sample per step, O(1) each.
TEST(SampleClock, IntervalBelowRoundingSamplesEveryStep) {
  SampleClock clock(1e-20);
  int samples = 0;
  const int steps = 10000;
  for (int k = 0; k <= steps; ++k) {
    const double t = 1e-6 * k + 1e-2;
    ASSERT_TRUE(clock.due(t)) << "step " << k;
    clock.taken(t);
    ++samples;
    EXPECT_FALSE(clock.due(t));  // not twice at one step end
  }
  EXPECT_EQ(samples, steps + 1);
}

// A token watching a signal flag stops once the flag is set and says which signal.
TEST(StopToken, WatchesASignalFlag) {
  std::atomic<int> flag{0};
  StopToken stop(&flag);
  EXPECT_FALSE(stop.stop_requested());
  flag = 2;
  EXPECT_TRUE(stop.stop_requested());
  EXPECT_EQ(stop.reason(), StopReason::Signal);
  EXPECT_EQ(stop.signal(), 2);
}

TEST(RunLoop, StopRequestEndsAfterTheCurrentStepAndFinishesObservers) {
  SceneModel model(falling_cube(0.002));
  CountingObserver a(5), b;
  RunObserver* observers[] = {&a, &b};
  StopToken stop;
  const RunOutcome outcome = run_loop(model, 0.002, observers, stop);
  EXPECT_FALSE(outcome.completed);
  EXPECT_EQ(outcome.stop_reason, StopReason::Requested);
  EXPECT_EQ(model.simulation().step_count(), 5);
  EXPECT_EQ(b.steps, 5);  // the observer after the one that asked still saw that step
  EXPECT_EQ(a.starts, 1);
  EXPECT_EQ(a.finishes, 1);
  EXPECT_EQ(b.finishes, 1);
}

// A complete run lands on end_time exactly and the cube falls g t^2 / 2.
TEST(RunLoop, CompleteRunLandsOnEndTime) {
  SceneModel model(falling_cube(0.002));
  CountingObserver counter;
  RunObserver* observers[] = {&counter};
  StopToken stop;
  const RunOutcome outcome = run_loop(model, 0.002, observers, stop);
  EXPECT_TRUE(outcome.completed);
  EXPECT_EQ(outcome.stop_reason, StopReason::None);
  EXPECT_NEAR(model.time(), 0.002, 1e-15);
  EXPECT_EQ(counter.steps, model.simulation().step_count());
  const ProbeValues u = model.probe_values(0);
  EXPECT_NEAR(u[1], -0.5 * 9.81 * 0.002 * 0.002, 1e-9);  // uniform motion: no deformation
}

// The sampler keeps the grid 0, 2e-4, ..., 2e-3 (11 samples, each at most one step
// late) and stops the run when its predicate says so.
TEST(ProbeSampler, RecordsTheGridAndStopsOnRequest) {
  {
    SceneModel model(falling_cube(0.002));
    ProbeSampler sampler(0, 2.0e-4, 0.002);
    RunStatisticsObserver statistics(model);
    RunObserver* observers[] = {&statistics, &sampler};
    StopToken stop;
    run_loop(model, 0.002, observers, stop);
    const ProbeRecord& r = sampler.record();
    const double dt = statistics.statistics().max_dt_s;
    ASSERT_GE(r.time_s.size(), 10u);
    ASSERT_LE(r.time_s.size(), 11u);
    for (std::size_t k = 0; k < r.time_s.size(); ++k) {
      EXPECT_GE(r.time_s[k], 2.0e-4 * static_cast<double>(k) * (1 - 1e-9) - 1e-15);
      EXPECT_LT(r.time_s[k], 2.0e-4 * static_cast<double>(k) + 1.01 * dt);
    }
  }
  {
    SceneModel model(falling_cube(0.002));
    ProbeSampler sampler(0, 2.0e-4, 0.002, [](double t, const std::array<double, 3>&) { return t < 1.0e-3; });
    RunObserver* observers[] = {&sampler};
    StopToken stop;
    const RunOutcome outcome = run_loop(model, 0.002, observers, stop);
    EXPECT_FALSE(outcome.completed);
    EXPECT_GE(sampler.record().time_s.back(), 1.0e-3);
    EXPECT_LT(model.time(), 1.0e-3 + 2.0e-4 + model.simulation().last_time_step());
  }
}
