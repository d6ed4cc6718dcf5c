// Verification of the explicit model against analytic results: 1D wave speed,
// energy balance, Rayleigh damping ratio, static cantilever deflection, mass
// scaling, determinism across thread counts, and typed errors.
#include "fe/model.hpp"

#include <gtest/gtest.h>

#include <numbers>
#include <random>

#include "fe/error.hpp"
#include "fe/mesh_generators.hpp"
#include "tests/fe/beam_fixtures.hpp"

using namespace cosim::fe;
using cosim::fe::testing::Cantilever;
using cosim::fe::testing::local_maxima;
using cosim::fe::testing::nodes_at;

namespace {

MaterialParameters linear_material(double nu) {
  MaterialParameters m;
  m.model = MaterialModel::LinearElastic;
  m.poisson_ratio = nu;
  return m;
}

Mesh bar_mesh(double length, double side, int n) {
  BoxMeshSpec spec;
  spec.lx = length;
  spec.ly = side;
  spec.lz = side;
  spec.nx = n;
  return make_box_mesh(spec);
}

}  // namespace

// A velocity step at one end of a bar (nu = 0, so the bar and dilatational speeds
// coincide) reaches a station at distance d after d / c: the front's half-amplitude
// crossing is within 2% of sqrt(E / rho).
TEST(ExplicitModel, WaveSpeedInBarWithin2Percent) {
  const double length = 0.2, side = 0.005, station = 0.15, v0 = 0.01;
  Model model(bar_mesh(length, side, 200), {BlockSettings{linear_material(0.0), {}, {}}});
  const Mesh& mesh = model.mesh();
  model.prescribe_motion(nodes_at(mesh, 0, 0.0), [v0](double t) {
    RigidPose pose;
    pose.translation = Vec3(v0 * t, 0, 0);
    return pose;
  });
  model.initialize();
  const Index probe = nodes_at(mesh, 0, station, 1e-6).front();
  const double c = std::sqrt(6.1e6 / 1000.0);
  double crossing = -1, previous_v = 0, previous_t = 0;
  while (model.time() < 1.5 * station / c && crossing < 0) {
    model.step(model.stable_time_step());
    const double v = model.velocity(probe)[0];
    if (v >= 0.5 * v0) crossing = previous_t + (0.5 * v0 - previous_v) / (v - previous_v) * (model.time() - previous_t);
    previous_v = v;
    previous_t = model.time();  // velocity is the mid-step one; the half-step shift cancels to O(dt)
  }
  ASSERT_GT(crossing, 0.0);
  const double measured_speed = station / crossing;
  EXPECT_NEAR(measured_speed / c, 1.0, 0.02) << "measured " << measured_speed << " m/s, analytic " << c;
}

// Undamped free vibration of a rubber cantilever over 20 periods of its first mode:
// the energy balance error stays below 0.5% of the largest energy.
TEST(ExplicitModel, UndampedEnergyBalanceOver20Periods) {
  Cantilever beam;
  beam.n_section = 2;
  beam.n_length = 20;
  Model model(beam.mesh(), {BlockSettings{beam.material, {}, {}}});
  const Mesh& mesh = model.mesh();
  model.fix_nodes(nodes_at(mesh, 0, 0.0));
  const double omega = 2 * std::numbers::pi * beam.euler_bernoulli_frequency();
  const double tip_velocity = 0.002 * beam.length * omega;  // amplitude 0.2% of L
  for (Index i = 0; i < mesh.num_nodes(); ++i)
    model.set_initial_velocity(i, Vec3(0, 0.5 * tip_velocity * beam.mode_shape(mesh.x[i]), 0));
  model.initialize();
  const double end = 20.0 / beam.euler_bernoulli_frequency();
  double worst = 0.0, peak_kinetic = 0.0;
  while (model.time() < end) {
    model.step(model.stable_time_step());
    worst = std::max(worst, model.energies().relative_balance_error());
    peak_kinetic = std::max(peak_kinetic, model.energies().kinetic);
  }
  EXPECT_LT(worst, 0.005);
  EXPECT_GT(peak_kinetic, 0.9 * model.energies().initial_total);  // it really vibrated
  // Elastic and kinetic energy exchange: internal energy reached most of the total.
  EXPECT_NEAR(model.energies().kinetic + model.energies().internal + model.energies().hourglass,
              model.energies().initial_total, 0.005 * model.energies().initial_total);
}

namespace {

// Damping ratio and natural frequency of the first axial mode of a clamped-free
// bar (nu = 0: an exact 1D lumped chain), started in its exact discrete mode shape
// u_j = sin(j pi / (2N)). Log decrement over `periods` peaks of the tip displacement.
std::pair<double, double> measured_axial_damping(double alpha, double beta) {
  const int n = 20;
  const double length = 0.1;
  ModelOptions options;
  options.rayleigh = {alpha, beta};
  options.bulk_viscosity = {0.0, 0.0};  // isolate the Rayleigh terms
  Model model(bar_mesh(length, 0.01, n), {BlockSettings{linear_material(0.0), {}, {}}}, options);
  const Mesh& mesh = model.mesh();
  model.fix_nodes(nodes_at(mesh, 0, 0.0));
  const double c = std::sqrt(6.1e6 / 1000.0), Le = length / n;
  const double omega = 2 * c / Le * std::sin(std::numbers::pi / (4 * n));
  for (Index i = 0; i < mesh.num_nodes(); ++i)
    model.set_initial_velocity(i, Vec3(1e-3 * std::sin(mesh.x[i] / Le * std::numbers::pi / (2 * n)), 0, 0));
  model.initialize();
  const Index tip = nodes_at(mesh, 0, length).front();
  std::vector<double> t, u;
  while (model.time() < 6 * 2 * std::numbers::pi / omega) {
    model.step(model.stable_time_step());
    t.push_back(model.time());
    u.push_back(model.displacement(tip)[0]);
  }
  const auto peaks = local_maxima(t, u);
  EXPECT_GE(peaks.size(), 5u);
  const std::size_t m = peaks.size() - 1;
  const double delta = std::log(peaks.front().second / peaks.back().second) / m;
  const double zeta = delta / std::sqrt(4 * std::numbers::pi * std::numbers::pi + delta * delta);
  const double omega_d = 2 * std::numbers::pi * m / (peaks.back().first - peaks.front().first);
  return {zeta, omega_d / std::sqrt(1 - zeta * zeta)};
}

}  // namespace

// SDOF check of Rayleigh damping (paper eq. 6b): zeta = (alpha / w + beta w) / 2,
// measured within 2%, for alpha alone, beta alone and both.
TEST(ExplicitModel, RayleighDampingRatioMatchesSdofFormula) {
  for (auto [alpha, beta] : {std::pair{70.0, 0.0}, std::pair{0.0, 5e-5}, std::pair{40.0, 3e-5}}) {
    const auto [zeta, omega] = measured_axial_damping(alpha, beta);
    const double expected = 0.5 * (alpha / omega + beta * omega);
    EXPECT_NEAR(zeta / expected, 1.0, 0.02)
        << "alpha " << alpha << " beta " << beta << ": zeta " << zeta << " expected " << expected;
  }
}

// Static tip deflection of a slender cantilever under an end load, by dynamic
// relaxation (first mode critically damped), within 3% of P L^3 / (3 E I).
TEST(ExplicitModel, StaticCantileverTipDeflectionWithin3Percent) {
  Cantilever beam;  // 100 x 10 x 10 mm, 4 x 4 x 40 hexes, rubber
  const double omega = 2 * std::numbers::pi * beam.euler_bernoulli_frequency();
  ModelOptions options;
  options.rayleigh.alpha = 2.0 * omega;
  Model model(beam.mesh(), {BlockSettings{beam.material, {}, {}}}, options);
  const Mesh& mesh = model.mesh();
  model.fix_nodes(nodes_at(mesh, 0, 0.0));
  const auto tip = nodes_at(mesh, 0, beam.length);
  const double load = 0.2 * 3 * beam.material.youngs_modulus * beam.second_moment() * 0.005 / std::pow(beam.length, 3);
  // Consistent nodal loads of a uniform end traction on the bilinear tip face.
  double weight_sum = 0.0;
  std::vector<double> weights;
  for (Index i : tip) {
    const bool edge_y = std::abs(std::abs(mesh.y[i]) - beam.side / 2) < 1e-9;
    const bool edge_z = std::abs(std::abs(mesh.z[i]) - beam.side / 2) < 1e-9;
    weights.push_back((edge_y ? 0.5 : 1.0) * (edge_z ? 0.5 : 1.0));
    weight_sum += weights.back();
  }
  for (std::size_t k = 0; k < tip.size(); ++k) model.applied_forces()[1][tip[k]] = load * weights[k] / weight_sum;
  model.initialize();
  model.run_until(10.0 / omega);
  double deflection = 0.0;
  for (Index i : tip) deflection += model.displacement(i)[1] / tip.size();
  const double expected = beam.euler_bernoulli_tip_deflection(load);
  EXPECT_NEAR(deflection / expected, 1.0, 0.03) << "tip " << deflection << " m, PL^3/3EI " << expected;
}

// With mass scaling, the thin element's density rises so that a dt_e = target, and
// the added mass fraction equals the analytic one.
TEST(ExplicitModel, MassScalingReachesTargetStepAndReportsAddedMass) {
  Mesh mesh = bar_mesh(0.04, 0.01, 4);  // 10 mm cubes along x
  for (Index i = 0; i < mesh.num_nodes(); ++i)
    if (std::abs(mesh.x[i] - 0.01) < 1e-9) mesh.x[i] = 0.002;  // first element 2 mm thick
  MaterialParameters m;
  const double c = dilatational_wave_speed(m.youngs_modulus, m.density, m.poisson_ratio);
  ModelOptions plain;
  plain.global_step_estimate = false;  // compare with Table 1 exactly
  Model unscaled(mesh, {BlockSettings{m, {}, {}}}, plain);
  unscaled.initialize();
  EXPECT_NEAR(unscaled.stable_time_step(), 0.9 * 0.002 / c, 1e-12);
  EXPECT_EQ(unscaled.added_mass_fraction(), 0.0);

  ModelOptions scaled = plain;
  scaled.mass_scaling_target_step = 0.9 * 0.004 / c;  // needs the thin element at 4 mm's step
  scaled.bulk_viscosity = {0.0, 0.0};
  Model model(mesh, {BlockSettings{m, {}, {}}}, scaled);
  model.initialize();
  EXPECT_NEAR(model.stable_time_step() / scaled.mass_scaling_target_step, 1.0, 1e-9);
  // Elements of 2, 18, 10, 10 mm: only the 2 mm one is below the target; its density
  // is raised by (4 / 2)^2 = 4, i.e. 3 times its own mass is added.
  const double volume_total = 0.04 * 0.01 * 0.01;
  const double thin = 0.002 * 0.01 * 0.01;
  EXPECT_NEAR(model.added_mass_fraction(), 3.0 * thin / volume_total, 1e-9);
  EXPECT_NEAR(model.total_mass(), m.density * (volume_total + 3.0 * thin), 1e-12);
}

// Multi-threaded element loops give bitwise the same state as the serial one, with
// the start-up estimate on one thread (the default for a body this small) or threaded
// (serial_estimate_below_elements = 0).
TEST(ExplicitModel, ResultsAreIdenticalForOneAndTwoThreads) {
  auto run = [](int threads, Index serial_estimate_below = ModelOptions{}.serial_estimate_below_elements) {
    BoxMeshSpec spec;
    spec.lx = spec.ly = spec.lz = 0.02;
    spec.nx = spec.ny = spec.nz = 4;
    ModelOptions options;
    options.threads = threads;
    options.serial_estimate_below_elements = serial_estimate_below;
    options.gravity = Vec3(0, -9.81, 0);
    options.global_step_interval = 50;  // warm re-estimates inside the 200 steps
    Model model(make_box_mesh(spec), {BlockSettings{}}, options);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-0.5, 0.5);
    for (Index i = 0; i < model.num_nodes(); ++i) model.set_initial_velocity(i, Vec3(u(rng), u(rng), u(rng)));
    model.initialize();
    for (int s = 0; s < 200; ++s) model.step(model.stable_time_step());
    return model.positions();
  };
  const auto serial = run(1), parallel = run(2), parallel_estimate = run(2, 0);
  for (int c = 0; c < 3; ++c)
    for (std::size_t i = 0; i < serial[c].size(); ++i) {
      ASSERT_EQ(serial[c][i], parallel[c][i]) << "node " << i;
      ASSERT_EQ(serial[c][i], parallel_estimate[c][i]) << "node " << i;
    }
}

TEST(ExplicitModel, InvalidMaterialNamesTheParameter) {
  MaterialParameters m;
  m.poisson_ratio = 0.5;
  try {
    Model model(bar_mesh(0.1, 0.01, 2), {BlockSettings{m, {}, {}}});
    FAIL() << "expected InvalidParameter";
  } catch (const InvalidParameter& e) {
    EXPECT_EQ(e.parameter(), "blocks.box.material.nu");
    EXPECT_NE(std::string(e.what()).find("-1 < nu < 0.5"), std::string::npos);
  }
  m = MaterialParameters{};
  m.youngs_modulus = -1;
  EXPECT_THROW(Model(bar_mesh(0.1, 0.01, 2), {BlockSettings{m, {}, {}}}), InvalidParameter);
  m = MaterialParameters{};
  m.density = 0;
  EXPECT_THROW(Model(bar_mesh(0.1, 0.01, 2), {BlockSettings{m, {}, {}}}), InvalidParameter);
  // In range but outside double precision together: lambda = E nu / ((1 + nu)(1 - 2 nu))
  // overflows for E = 1e308 at nu = 0.49 (the run's first step was not finite).
  m = MaterialParameters{};
  m.youngs_modulus = 1e308;
  m.poisson_ratio = 0.49;
  try {
    Model model(bar_mesh(0.1, 0.01, 2), {BlockSettings{m, {}, {}}});
    FAIL() << "expected InvalidParameter";
  } catch (const InvalidParameter& e) {
    EXPECT_EQ(e.parameter(), "blocks.box.material.E");
    EXPECT_NE(std::string(e.what()).find("outside double precision"), std::string::npos) << e.what();
  }
}

// Crushing an element raises InvertedElementError with element id, step and time.
TEST(ExplicitModel, InvertedElementRaisesTypedErrorWithContext) {
  Model model(bar_mesh(0.03, 0.01, 3), {BlockSettings{}});
  const Mesh& mesh = model.mesh();
  model.fix_nodes(nodes_at(mesh, 0, 0.0));
  for (Index i : nodes_at(mesh, 0, 0.01)) model.set_initial_velocity(i, Vec3(-500.0, 0, 0));
  model.initialize();
  try {
    for (int s = 0; s < 100000; ++s) model.step(model.stable_time_step());
    FAIL() << "expected InvertedElementError";
  } catch (const InvertedElementError& e) {
    EXPECT_GE(e.element(), 0);
    EXPECT_LT(e.element(), 3);
    EXPECT_NE(std::string(e.what()).find("element " + std::to_string(e.element()) + " inverted"), std::string::npos);
    EXPECT_GT(e.step(), 0);
    EXPECT_GT(e.time(), 0.0);
    EXPECT_LE(e.jacobian(), 0.0);
  }
}

// A NaN load is caught in the very step that uses it, naming the node.
TEST(ExplicitModel, NonFiniteStateIsCaughtWithinOneStep) {
  Model model(bar_mesh(0.03, 0.01, 3), {BlockSettings{}});
  model.initialize();
  model.step(model.stable_time_step());
  model.applied_forces()[2][5] = std::numeric_limits<double>::quiet_NaN();
  try {
    model.step(model.stable_time_step());
    FAIL() << "expected NonFiniteStateError";
  } catch (const NonFiniteStateError& e) {
    EXPECT_EQ(e.node(), 5);
    EXPECT_EQ(e.step(), 1);
  }
}

// Cost of tets against hexes at equal average edge length: the global stable step of
// a hex box and of the same box split into tets (Kuhn split: edges h, h sqrt 2,
// h sqrt 3), each equal to the single-element Table 1 value, and their ratio.
TEST(ExplicitModel, TetsNeedMoreStepsThanHexesAtEqualEdgeLength) {
  const double h_tet = 0.004;
  const double mean_tet_edge = h_tet * (3 + 2 * std::sqrt(2.0) + std::sqrt(3.0)) / 6;  // 6 edges per Kuhn tet
  auto box = [](double h, int n) {
    BoxMeshSpec spec;
    spec.lx = spec.ly = spec.lz = h * n;
    spec.nx = spec.ny = spec.nz = n;
    return make_box_mesh(spec);
  };
  ModelOptions table1;
  table1.global_step_estimate = false;  // compare the Table 1 element estimates
  Model hex(box(mean_tet_edge, 4), {BlockSettings{}}, table1);
  Model tet(split_hex_to_tets(box(h_tet, 4)), {BlockSettings{}}, table1);
  hex.initialize();
  tet.initialize();
  const MaterialParameters m;
  const double c = dilatational_wave_speed(m.youngs_modulus, m.density, m.poisson_ratio);
  EXPECT_NEAR(hex.stable_time_step(), 0.9 * mean_tet_edge / c, 1e-12);
  // Smallest altitude of the Kuhn tets of a cube of side h is h / sqrt(3)... use the
  // Table 1 formula on the mesh's own elements as the reference.
  double min_altitude = 1e9;
  const Mesh& tm = tet.mesh();
  for (Index e = 0; e < tm.blocks[0].num_elements(); ++e) {
    double p[4][3];
    for (int a = 0; a < 4; ++a) {
      const Index n = tm.blocks[0].element_nodes(e)[a];
      p[a][0] = tm.x[n];
      p[a][1] = tm.y[n];
      p[a][2] = tm.z[n];
    }
    min_altitude = std::min(min_altitude, tet_characteristic_length(p));
  }
  EXPECT_NEAR(tet.stable_time_step(), 0.9 * min_altitude / c, 1e-12);
  const double ratio = hex.stable_time_step() / tet.stable_time_step();
  // With the global estimate the hex step shrinks more than the tet step (the
  // one-point hex's Table 1 estimate is the less conservative one at nu = 0.49).
  Model hex_global(box(mean_tet_edge, 4), {BlockSettings{}});
  Model tet_global(split_hex_to_tets(box(h_tet, 4)), {BlockSettings{}});
  hex_global.initialize();
  tet_global.initialize();
  const double ratio_global = hex_global.stable_time_step() / tet_global.stable_time_step();
  std::printf(
      "[ steps tet/hex at equal mean edge %.2f mm: %.2f by Table 1, %.2f with the global "
      "estimate (paper, free tet mesh: 3.21) ]\n",
      mean_tet_edge * 1e3, ratio, ratio_global);
  // Kuhn tets of side h: smallest altitude h / sqrt(2) against the hex's mean-edge
  // length 1.26 h, so the Table 1 ratio is 1.26 sqrt(2) = 1.78. The paper's 3.21
  // comes from a free tet mesh, whose worst tets are flatter than Kuhn's.
  EXPECT_NEAR(ratio, mean_tet_edge / h_tet * std::sqrt(2.0), 1e-9);
  // The global estimate only scales each model's Table 1 minimum by its factor.
  EXPECT_NEAR(hex_global.stable_time_step(), hex.stable_time_step() * hex_global.stability_factor(), 1e-15);
  EXPECT_NEAR(tet_global.stable_time_step(), tet.stable_time_step() * tet_global.stability_factor(), 1e-15);
  EXPECT_GT(ratio_global, 1.0);
}

// Patch test on a mesh of distorted elements (interior nodes moved randomly): a
// linear displacement field gives every element the same F = A to 1e-10, and the
// interior nodes, loaded by neighbouring elements only, are in equilibrium.
namespace {

// A 30 mm box of 3 x 3 x 3 hexes; its 8 interior nodes moved randomly by up to 2 mm.
bool interior_of_box(const Mesh& m, Index i) {
  auto inside = [](double c) { return c > 1e-9 && c < 0.03 - 1e-9; };
  return inside(m.x[i]) && inside(m.y[i]) && inside(m.z[i]);
}
Mesh jittered_box(unsigned seed) {
  BoxMeshSpec spec;
  spec.lx = spec.ly = spec.lz = 0.03;
  spec.nx = spec.ny = spec.nz = 3;
  Mesh hexes = make_box_mesh(spec);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.002, 0.002);
  for (Index i = 0; i < hexes.num_nodes(); ++i)
    if (interior_of_box(hexes, i)) {
      hexes.x[i] += jitter(rng);
      hexes.y[i] += jitter(rng);
      hexes.z[i] += jitter(rng);
    }
  return hexes;
}

}  // namespace

TEST(ExplicitModel, PatchTestOnDistortedMeshes) {
  const Mesh hexes = jittered_box(5);
  auto interior = [&](Index i) { return interior_of_box(hexes, i); };
  Mat3 A;
  A << 1.003, 0.002, -0.001, 0.001, 0.998, 0.002, -0.002, 0.001, 1.004;
  for (const Mesh& mesh : {hexes, split_hex_to_tets(hexes)}) {
    MaterialParameters m = linear_material(0.3);
    BlockSettings settings{m, TetFormulation::ConstantStrain, {}};
    Model model(mesh, {settings});
    model.initialize();
    for (Index i = 0; i < mesh.num_nodes(); ++i)
      model.set_position(i, A * Vec3(mesh.x[i], mesh.y[i], mesh.z[i]) + Vec3(0.01, -0.02, 0.005));
    model.compute_internal_forces();
    const auto& block = model.block_data()[0];
    const ElementBlock& mb = mesh.blocks[0];
    const int npe = nodes_per_element(mb.type);
    double worst = 0.0;
    for (Index e = 0; e < mb.num_elements(); ++e) {
      Mat3 F = Mat3::Zero();
      for (int a = 0; a < npe; ++a) {
        const Vec3 x = model.position(mb.element_nodes(e)[a]);
        const double* g = mb.type == ElementType::Hex8 ? block.hex[e].grad[a] : block.tet[e].grad[a];
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) F(i, j) += x[i] * g[j];
      }
      worst = std::max(worst, (F - A).cwiseAbs().maxCoeff());
    }
    EXPECT_LT(worst, 1e-10) << to_string(mb.type);
    // Interior node forces vanish relative to the element force scale E eps h^2.
    const double scale = m.youngs_modulus * 0.004 * 1e-4;
    for (Index i = 0; i < mesh.num_nodes(); ++i) {
      if (!interior(i)) continue;
      for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(model.internal_forces()[c][i], 0.0, 1e-9 * scale) << to_string(mb.type) << " node " << i;
    }
  }
}

// Mass damping relative to a rigid motion (LS-DYNA *DAMPING_RELATIVE): a block that
// translates and spins rigidly with the reference keeps its motion, while the same
// block under absolute damping slows down as exp(-alpha t); the energy balance
// closes in both cases.
TEST(ExplicitModel, RelativeDampingLeavesTheReferenceMotionUndamped) {
  BoxMeshSpec spec;
  spec.lx = spec.ly = spec.lz = 0.02;
  spec.nx = spec.ny = spec.nz = 2;
  spec.origin = {-0.01, -0.01, -0.01};
  const Vec3 v0(0.3, 0.0, 0.0), omega(0.0, 0.0, 2.0);
  const double alpha = 50.0, end = 0.05;
  auto run = [&](bool relative) {
    ModelOptions options;
    options.rayleigh.alpha = alpha;
    Model model(make_box_mesh(spec), {BlockSettings{}}, options);
    for (Index i = 0; i < model.num_nodes(); ++i) {
      const Vec3 X(model.mesh().x[i], model.mesh().y[i], model.mesh().z[i]);
      model.set_initial_velocity(i, v0 + omega.cross(X));
    }
    if (relative)
      model.set_damping_reference([&](double t) {
        RigidVelocity r;
        r.linear = v0;
        r.angular = omega;
        r.centre = v0 * t;  // the block's centre moves with it
        return r;
      });
    model.initialize();
    model.run_until(end);
    Vec3 momentum = Vec3::Zero();
    for (Index i = 0; i < model.num_nodes(); ++i) momentum += model.nodal_mass()[i] * model.velocity(i);
    const Vec3 mean_velocity = momentum / model.total_mass();  // evaluated: no Eigen expression escapes
    return std::pair<Vec3, double>{mean_velocity, model.energies().relative_balance_error()};
  };
  const auto [v_relative, error_relative] = run(true);
  const auto [v_absolute, error_absolute] = run(false);
  EXPECT_NEAR(v_relative.x(), v0.x(), 1e-3 * v0.x());
  EXPECT_NEAR(v_absolute.x() / v0.x(), std::exp(-alpha * end), 0.01);
  EXPECT_LT(error_relative, 1e-3);
  EXPECT_LT(error_absolute, 1e-3);
}

// Patch test of the nodal-pressure tet (Bonet & Burton) on a multi-element mesh with
// interior nodes (the single-element version cannot fail: one element is its own
// nodal patch): a 3 x 3 x 3 hex box with jittered interior nodes, Kuhn-split into 162
// tets, under a finite affine deformation x = A X + c (J = 1.02). Every element then
// has F = A, every nodal volume ratio J_n = det A, so the pressure is uniform and the
// interior nodes, loaded by their neighbouring elements only, are in equilibrium to
// 1e-9 of the element force scale; the stored energy is V (W_dev(A) + U(det A)).
TEST(ExplicitModel, NodalPressureTetPatchTestWithInteriorNodes) {
  const Mesh hexes = jittered_box(9);
  auto interior = [](const Mesh& m, Index i) { return interior_of_box(m, i); };
  const Mesh mesh = split_hex_to_tets(hexes);
  MaterialParameters m;  // Neo-Hookean rubber, nu = 0.49
  Model model(mesh, {BlockSettings{m, TetFormulation::NodalPressure, {}}});
  model.initialize();
  Mat3 A;
  A << 1.03, 0.02, -0.01, 0.01, 0.995, 0.02, -0.02, 0.01, 0.995;
  const double J = A.determinant();
  ASSERT_GT(std::abs(J - 1.0), 0.01);
  for (Index i = 0; i < mesh.num_nodes(); ++i)
    model.set_position(i, A * Vec3(mesh.x[i], mesh.y[i], mesh.z[i]) + Vec3(0.01, -0.02, 0.005));
  model.compute_internal_forces();
  int checked = 0;
  const double scale = m.youngs_modulus * 0.03 * 1e-4;  // E strain h^2
  for (Index i = 0; i < mesh.num_nodes(); ++i) {
    if (!interior(mesh, i)) continue;
    ++checked;
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(model.internal_forces()[c][i], 0.0, 1e-9 * scale) << "node " << i;
  }
  EXPECT_EQ(checked, 8);  // the 2 x 2 x 2 interior grid nodes
  // Stored energy: the whole volume at F = A.
  const PointStress dev = neo_hookean_deviatoric_stress(A, J, m.shear_modulus());
  const double volume = 0.03 * 0.03 * 0.03;
  const double expected = volume * (dev.energy_density + neo_hookean_volumetric_energy(J, m.bulk_modulus()));
  model.step(1e-12);  // the report's stored energies are those of this state
  EXPECT_NEAR(model.energies().internal / expected, 1.0, 1e-9);
}

// fe::mean_rigid_velocity recovers a rigid velocity field exactly, and alpha damping
// relative to it (damping.alpha_relative_to: self) damps the deformation of a free body
// but neither its linear momentum (exactly: the damping forces sum to zero, see
// Model::step's update) nor its spin, where alpha against the ground would stop both.
TEST(ExplicitModel, AlphaRelativeToOwnRigidMotionDampsOnlyTheDeformation) {
  const Vec3 linear(0.3, -0.2, 0.1), angular(5.0, -3.0, 8.0);
  struct Outcome {
    Vec3 momentum, angular_momentum;
    double deformation_kinetic;
  };
  // `relative`: 0 = no damping, 1 = alpha relative to the ground, 2 = to its own motion.
  auto run = [&](int relative, bool check_fit) {
    BoxMeshSpec spec;
    spec.lx = spec.ly = spec.lz = 0.02;
    spec.nx = spec.ny = spec.nz = 4;
    ModelOptions options;
    options.rayleigh.alpha = relative == 0 ? 0.0 : 500.0;
    Model model(make_box_mesh(spec), {BlockSettings{}}, options);
    const Vec3 centre(0.01, 0.01, 0.01);  // of the uniform box
    for (Index i = 0; i < model.num_nodes(); ++i)
      model.set_initial_velocity(i, linear + angular.cross(model.position(i) - centre));
    if (relative == 2) model.set_damping_reference([&model](double) { return mean_rigid_velocity(model); });
    model.initialize();
    if (check_fit) {
      const RigidVelocity fit = mean_rigid_velocity(model);
      EXPECT_LT((fit.linear - linear).norm(), 1e-12 * linear.norm());
      EXPECT_LT((fit.angular - angular).norm(), 1e-12 * angular.norm());
      EXPECT_LT((fit.centre - centre).norm(), 1e-15);
    }
    // Add a deformation: the top layer moves up, the bottom down (no net momentum).
    std::array<std::vector<double>, 3> v = model.velocities();
    for (Index i = 0; i < model.num_nodes(); ++i)
      v[1][i] += model.position(i).y() > 0.015 ? 0.05 : model.position(i).y() < 0.005 ? -0.05 : 0.0;
    model.restart_clock(v);
    for (int s = 0; s < 400; ++s) model.step(model.stable_time_step());
    const RigidVelocity rigid = mean_rigid_velocity(model);
    Outcome out{Vec3::Zero(), Vec3::Zero(), 0.0};
    for (Index i = 0; i < model.num_nodes(); ++i) {
      const double m = model.nodal_mass()[i];
      const Vec3 vi = model.velocity(i), r = model.position(i) - rigid.centre;
      out.momentum += m * vi;
      out.angular_momentum += m * r.cross(vi);
      out.deformation_kinetic += 0.5 * m * (vi - rigid.at(model.position(i))).squaredNorm();
    }
    return out;
  };
  const Outcome free = run(0, true), ground = run(1, false), self = run(2, false);
  EXPECT_LT((self.momentum - free.momentum).norm(), 1e-12 * free.momentum.norm());
  EXPECT_LT((self.angular_momentum - free.angular_momentum).norm(), 1e-3 * free.angular_momentum.norm());
  EXPECT_LT(self.deformation_kinetic, 0.5 * free.deformation_kinetic);
  EXPECT_LT(ground.momentum.norm(), 0.9 * free.momentum.norm());  // the ground drags the free body
  EXPECT_LT(ground.angular_momentum.norm(), 0.9 * free.angular_momentum.norm());
}
