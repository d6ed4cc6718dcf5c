// The chosen stable step is stable: energy balance over 1e4 steps with stiffness
// damping (beta > 0) on the real-beam rig's mesh and on a distorted mesh. These
// replace checks that compared the solver's step with a re-implementation of its
// own formula: an unstable step grows the balance error exponentially (the review
// measured 1.0, i.e. blow-up, by 0.1 s on scenes/realbeam.yaml with beta = 1e-5 s),
// a stable one keeps it at the quadrature level.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "fe/mesh_generators.hpp"
#include "fe/model.hpp"
#include "tests/fe/beam_fixtures.hpp"

using namespace cosim::fe;
using cosim::fe::testing::nodes_at;

namespace {

// scenes/realbeam.yaml: 30 x 30 x 100 mm Dragon Skin beam, 10 x 3 x 3 hexes, one end
// clamped, released under gravity; E = 263824 Pa, nu = 0.499, rho = 1070.
Mesh realbeam_mesh(double jitter) {
  BoxMeshSpec spec;
  spec.lx = 0.1;
  spec.ly = spec.lz = 0.03;
  spec.nx = 10;
  spec.ny = spec.nz = 3;
  spec.origin = {-0.1, 0.0, 0.0};
  Mesh mesh = make_box_mesh(spec);
  if (jitter > 0.0) {
    // Distorted mesh: interior and free-surface nodes moved by up to `jitter` times
    // the element size (the clamp face x = -0.1 stays planar).
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> d(-jitter * 0.01, jitter * 0.01);
    for (Index i = 0; i < mesh.num_nodes(); ++i) {
      if (mesh.x[i] <= -0.1 + 1e-9) continue;
      mesh.x[i] += d(rng);
      mesh.y[i] += d(rng);
      mesh.z[i] += d(rng);
    }
  }
  return mesh;
}

struct StabilityRun {
  double worst_relative_error = 0.0;  // max over the run of |balance|, over the final peak energy
  double damping_share = 0.0;         // damping work / peak energy at the end
  double dt = 0.0;                    // the model's stable step at t = 0
};

MaterialParameters realbeam_rubber() {
  MaterialParameters m;
  m.model = MaterialModel::NeoHookean;
  m.youngs_modulus = 263824;
  m.poisson_ratio = 0.499;
  m.density = 1070;
  return m;
}

// fixed_dt > 0: every step of that length (two laws compared on one step sequence).
StabilityRun run_realbeam(double beta, double jitter, int steps, const MaterialParameters& m = realbeam_rubber(),
                          std::vector<double>* tip_y = nullptr, double fixed_dt = 0.0) {
  ModelOptions options;
  options.gravity = Vec3(0, 0, -9.81);
  options.rayleigh.beta = beta;
  Model model(realbeam_mesh(jitter), {BlockSettings{m, {}, {}}}, options);
  model.fix_nodes(nodes_at(model.mesh(), 0, -0.1, 1e-6));
  model.initialize();
  StabilityRun r;
  r.dt = model.stable_time_step();
  for (int n = 0; n < steps; ++n) {
    model.step(fixed_dt > 0.0 ? fixed_dt : model.stable_time_step());
    r.worst_relative_error = std::max(r.worst_relative_error, std::abs(model.energies().balance_error()));
  }
  if (tip_y)
    for (Index i = 0; i < model.mesh().num_nodes(); ++i) tip_y->push_back(model.positions()[2][i]);
  r.worst_relative_error /= model.energies().peak;
  r.damping_share = model.energies().damping / model.energies().peak;
  return r;
}

}  // namespace

// realbeam with beta = 1e-5 s (xi = beta w_max / 2 about 0.3 at the top of the
// spectrum): 1e4 steps (0.26 s, two bending periods) keep the energy balance within
// 0.1% of the peak energy (measured 1e-5: quadrature level), and beta dissipated
// (zeta = beta w_1 / 2 = 2e-4 at the 7.4 Hz bending mode: a small, positive share).
// Before the fix the global estimate cancelled the beta reduction: error 1.0 (blow-up).
TEST(StepStability, RealbeamWithStiffnessDampingKeepsEnergyBalance) {
  const StabilityRun r = run_realbeam(1e-5, 0.0, 10000);
  RecordProperty("worst_relative_error", std::to_string(r.worst_relative_error));
  RecordProperty("dt_us", std::to_string(r.dt * 1e6));
  EXPECT_LT(r.worst_relative_error, 1e-3);
  EXPECT_GT(r.damping_share, 0.0);
  EXPECT_LT(r.damping_share, 0.01);
}

// The same on a distorted mesh (nodes moved by up to 20% of the element size) with
// a larger beta = 3e-5 s (xi about 0.7 at w_max): stable, balance within 0.1%.
TEST(StepStability, DistortedMeshWithStiffnessDampingKeepsEnergyBalance) {
  const StabilityRun r = run_realbeam(3e-5, 0.2, 10000);
  RecordProperty("worst_relative_error", std::to_string(r.worst_relative_error));
  EXPECT_LT(r.worst_relative_error, 1e-3);
}

// Re-estimating the global factor as the mesh deforms changes nothing for beta = 0
// on the undeformed mesh and keeps the step a deterministic function of the state:
// two identical runs give bitwise the same step sequence.
TEST(StepStability, GlobalReestimateIsDeterministic) {
  const StabilityRun a = run_realbeam(1e-5, 0.1, 2500), b = run_realbeam(1e-5, 0.1, 2500);
  EXPECT_EQ(a.worst_relative_error, b.worst_relative_error);
  EXPECT_EQ(a.dt, b.dt);
}

// A Mooney-Rivlin beam (C01 = C10 / 3, same small-strain mu and kappa as the real
// beam's rubber) under gravity with beta: the step chosen from its small-strain moduli
// is stable (balance within 0.1% over 1e4 steps). With C01 = 0 it is the Neo-Hookean
// beam: on the same step sequence (the Neo-Hookean beam's stable step) every node's
// position after 2000 steps agrees to 1e-9 m (round-off of the two kernels' different
// operation order). Each law choosing its own step would add the power iteration's
// round-off in w_max to the comparison.
TEST(StepStability, MooneyRivlinBeamIsStableAndReducesToNeoHookean) {
  const MaterialParameters nh = realbeam_rubber();
  MaterialParameters mr = nh;
  mr.model = MaterialModel::MooneyRivlin;
  mr.mooney_kappa = nh.bulk_modulus();
  mr.mooney_c10 = 0.75 * nh.shear_modulus() / 2;
  mr.mooney_c01 = 0.25 * nh.shear_modulus() / 2;
  const StabilityRun r = run_realbeam(1e-5, 0.1, 10000, mr);
  EXPECT_LT(r.worst_relative_error, 1e-3);
  mr.mooney_c10 = nh.shear_modulus() / 2;
  mr.mooney_c01 = 0.0;
  std::vector<double> a, b;
  const double dt = run_realbeam(0.0, 0.1, 1, nh).dt;
  run_realbeam(0.0, 0.1, 2000, mr, &a, dt);
  run_realbeam(0.0, 0.1, 2000, nh, &b, dt);
  ASSERT_EQ(a.size(), b.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) worst = std::max(worst, std::abs(a[i] - b[i]));
  EXPECT_LT(worst, 1e-9);
}
