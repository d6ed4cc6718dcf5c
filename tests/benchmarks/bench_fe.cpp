// Throughput of the explicit FE core: the hex8 Neo-Hookean internal-force kernel
// alone (scalar, and batched four elements per SIMD vector), the whole force evaluation of a model, and one full
// explicit step of the 725-element SM-A finger (5 x 5 x 29 hexes), reported as element-updates per second.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <random>

#include "fe/hex8_batch.hpp"
#include "fe/mesh_generators.hpp"
#include "fe/model.hpp"

using namespace cosim::fe;

namespace {

Mesh sm_a_finger() {
  FingerMeshSpec spec;
  spec.length = 0.1143;  // 4.5 in
  spec.semi_axis_y = 0.0076;
  spec.semi_axis_z = 0.012;
  spec.divisions_section = 5;
  spec.divisions_length = 29;
  return make_finger_mesh(spec);
}

Model finger_model(int threads) {
  ModelOptions options;
  options.threads = threads;
  options.rayleigh.alpha = 180.0;
  options.gravity = Vec3(0, -9.81, 0);
  Model model(sm_a_finger(), {BlockSettings{}}, options);
  std::vector<Index> root = model.mesh().node_sets.at("root");
  model.fix_nodes(root);
  model.initialize();
  // Deform it a little so the kernel works on a realistic non-trivial state.
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  for (Index i = 0; i < model.num_nodes(); ++i) model.set_initial_velocity(i, Vec3(u(rng), u(rng), u(rng)));
  for (int s = 0; s < 20; ++s) model.step(model.stable_time_step());
  return model;
}

// The element constants of the kernel benchmarks: the default rubber, FB springs
// (k = 10 N/m) or the assumed-strain form, no damping.
SolidElementConstants kernel_constants(const MaterialParameters& m, bool fb) {
  const double nu = m.poisson_ratio;
  return {m.shear_modulus(),
          m.lame_lambda(),
          m.bulk_modulus(),
          dilatational_wave_speed(m.youngs_modulus, m.density, m.poisson_ratio),
          m.density,
          0.0,
          BulkViscosity{},
          fb ? 10.0 : 0.0,
          0.0,
          fb ? HourglassForm::FlanaganBelytschko : HourglassForm::AssumedStrain,
          m.youngs_modulus,
          m.youngs_modulus / (1.0 - nu * nu),
          nu,
          2.0 * m.shear_modulus(),
          0.0,
          0.0};
}

// The SM-A finger's elements, each jittered into a distorted, moving state: their
// reference data and, per element, component-major positions and velocities (as the
// scalar kernel takes them). Every kernel benchmark draws the same states.
struct JitteredElements {
  std::vector<Hex8Reference> refs;
  std::vector<std::array<double, 24>> x, v;
};
JitteredElements jittered_finger_elements() {
  const Mesh mesh = sm_a_finger();
  const ElementBlock& block = mesh.blocks[0];
  const Index ne = block.num_elements();
  JitteredElements out{std::vector<Hex8Reference>(ne), std::vector<std::array<double, 24>>(ne),
                       std::vector<std::array<double, 24>>(ne)};
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> jitter(-1e-4, 1e-4);
  for (Index e = 0; e < ne; ++e) {
    double X[8][3];
    for (int a = 0; a < 8; ++a) {
      const Index n = block.element_nodes(e)[a];
      X[a][0] = mesh.x[n];
      X[a][1] = mesh.y[n];
      X[a][2] = mesh.z[n];
      for (int c = 0; c < 3; ++c) {
        out.x[e][c * 8 + a] = X[a][c] + jitter(rng);
        out.v[e][c * 8 + a] = 1e3 * jitter(rng);
      }
    }
    out.refs[e] = make_hex8_reference(X);
  }
  return out;
}

}  // namespace

// The kernel alone on gathered element data (no mesh access): upper bound of speed.
static void BM_Hex8NeoHookeanKernel(benchmark::State& state) {
  const JitteredElements elements = jittered_finger_elements();
  const std::vector<Hex8Reference>& refs = elements.refs;
  const std::vector<std::array<double, 24>>&xs = elements.x, &vs = elements.v;
  const Index ne = static_cast<Index>(refs.size());
  MaterialParameters m;
  // state.range(0): 0 = FB springs (k = 10 N/m), 1 = the assumed-strain form (default).
  const bool fb = state.range(0) == 0;
  const SolidElementConstants k = kernel_constants(m, fb);
  std::vector<SolidElementResult> results(ne);  // every output kept: nothing is dead code
  for (auto _ : state) {
    for (Index e = 0; e < ne; ++e)
      hex8_internal_force<MaterialModel::NeoHookean>(refs[e], reinterpret_cast<const double(*)[8]>(xs[e].data()),
                                                     reinterpret_cast<const double(*)[8]>(vs[e].data()), k, results[e]);
    benchmark::DoNotOptimize(results.data());
    benchmark::ClobberMemory();
  }
  state.counters["element_updates_per_s"] =
      benchmark::Counter(static_cast<double>(ne) * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Hex8NeoHookeanKernel)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// The batched kernel (fe/hex8_batch.hpp) on the same elements, four per call, with
// the data already in its lane-major layout (the model gathers x[c][a][lane] per
// step): the upper bound of the batched path. Same Arg as above.
static void BM_Hex8NeoHookeanBatchKernel(benchmark::State& state) {
  const JitteredElements elements = jittered_finger_elements();
  const std::vector<Hex8Reference>& refs = elements.refs;
  const Index ne = static_cast<Index>(refs.size());
  const bool fb = state.range(0) == 0;
  MaterialParameters m;
  const SolidElementConstants k = kernel_constants(m, fb);
  const Index num_batches = (ne + kHex8BatchLanes - 1) / kHex8BatchLanes;
  std::vector<Hex8Batch> batches(num_batches);
  // Each element its own eight nodes (8 e .. 8 e + 7), structure-of-arrays, with the
  // same jittered positions and velocities as the scalar benchmark's.
  std::vector<double> x[3], v[3];
  std::vector<std::array<Index, 8>> own_nodes(ne);
  for (int c = 0; c < 3; ++c) {
    x[c].resize(8 * ne);
    v[c].resize(8 * ne);
  }
  for (Index e = 0; e < ne; ++e)
    for (int a = 0; a < 8; ++a) {
      own_nodes[e][a] = 8 * e + a;
      for (int c = 0; c < 3; ++c) {
        x[c][8 * e + a] = elements.x[e][c * 8 + a];
        v[c][8 * e + a] = elements.v[e][c * 8 + a];
      }
    }
  for (Index b = 0; b < num_batches; ++b) {
    const int count = static_cast<int>(std::min<Index>(kHex8BatchLanes, ne - b * kHex8BatchLanes));
    const Hex8Reference* r[kHex8BatchLanes];
    const SolidElementConstants* c[kHex8BatchLanes];
    const Index* n[kHex8BatchLanes];
    for (int l = 0; l < count; ++l) {
      r[l] = &refs[b * kHex8BatchLanes + l];
      c[l] = &k;
      n[l] = own_nodes[b * kHex8BatchLanes + l].data();
    }
    pack_hex8_batch(r, c, n, count, batches[b]);
  }
  const Hex8BatchNodes nodal{{x[0].data(), x[1].data(), x[2].data()}, {v[0].data(), v[1].data(), v[2].data()}};
  const Hex8BatchKernel kernel = hex8_batch_kernel(
      MaterialModel::NeoHookean, fb ? HourglassForm::FlanaganBelytschko : HourglassForm::AssumedStrain);
  std::vector<Hex8BatchResult> results(num_batches);
  for (auto _ : state) {
    for (Index b = 0; b < num_batches; ++b) kernel(batches[b], nodal, results[b]);
    benchmark::DoNotOptimize(results.data());
    benchmark::ClobberMemory();
  }
  state.SetLabel(to_string(best_hex8_batch_isa()));
  state.counters["element_updates_per_s"] =
      benchmark::Counter(static_cast<double>(ne) * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Hex8NeoHookeanBatchKernel)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// Gather -> kernel -> scatter over the whole finger (internal forces only).
static void BM_FingerInternalForces(benchmark::State& state) {
  Model model = finger_model(static_cast<int>(state.range(0)));
  for (auto _ : state) model.compute_internal_forces();
  state.counters["element_updates_per_s"] =
      benchmark::Counter(static_cast<double>(model.num_elements()) * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_FingerInternalForces)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

// One full explicit step: forces, Rayleigh damping, gravity, constraints, energies,
// stable step, NaN check. The model's defaults: the finger's Neo-Hookean block runs
// the batched hex8 kernel (ModelOptions::batched_hex_kernel).
static void BM_FingerExplicitStep(benchmark::State& state) {
  Model model = finger_model(static_cast<int>(state.range(0)));
  const double dt = model.stable_time_step();
  for (auto _ : state) model.step(dt);
  state.counters["element_updates_per_s"] =
      benchmark::Counter(static_cast<double>(model.num_elements()) * state.iterations(), benchmark::Counter::kIsRate);
  state.counters["ns_per_element_step"] =
      benchmark::Counter(static_cast<double>(model.num_elements()) * state.iterations(),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_FingerExplicitStep)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
