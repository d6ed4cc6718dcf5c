// Cost of contact for a grasp-sized problem (tests/coupling/grasp_sized_scene.hpp:
// 5 FE bodies, 3412 hexes, 4 rigid bodies): broad + narrow phase, contact forces and
// the rigid step per co-simulation step, each as a fraction of the FE step time.
#include <benchmark/benchmark.h>

#include "tests/coupling/grasp_sized_scene.hpp"

using namespace cosim::coupling;

static void BM_GraspSizedCoSimulationStep(benchmark::State& state) {
  testing::GraspSizedScene scene;
  for (int s = 0; s < 20; ++s) scene.sim.step();  // settle the first contacts
  const StepTimings before = scene.sim.timings();
  std::int64_t steps = 0;
  for (auto _ : state) {
    scene.sim.step();
    ++steps;
  }
  const StepTimings& after = scene.sim.timings();
  const double fe = after.fe - before.fe;
  int active = 0;
  for (const auto& o : scene.sim.pair_outputs()) active += o.active;
  state.counters["hexes"] = scene.hexes();
  state.counters["active_contacts"] = active;
  state.counters["candidate_pairs"] = static_cast<double>(scene.sim.contact().candidate_pairs());
  state.counters["fe_ms_per_step"] = 1e3 * fe / static_cast<double>(steps);
  state.counters["detection_over_fe"] = (after.contact_detection - before.contact_detection) / fe;
  state.counters["forces_over_fe"] = (after.contact_forces - before.contact_forces) / fe;
  state.counters["rigid_over_fe"] = (after.rigid - before.rigid) / fe;
}
// A fixed 300 steps from the same start: the fingers press the ball and stay in
// contact over this window (later the ball is pushed out of the grip).
BENCHMARK(BM_GraspSizedCoSimulationStep)->Unit(benchmark::kMillisecond)->Iterations(300)->Repetitions(3);

BENCHMARK_MAIN();
