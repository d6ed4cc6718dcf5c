// The batched hex8 kernel (fe/hex8_batch.hpp) against the scalar reference kernel
// hex8_internal_force: lane by lane on random distorted, rotated, stretched and
// compressed elements, for every instruction-set variant this machine runs; and whole
// models stepped on the batched path against the reference path (batched_hex_kernel =
// false), with the thread count changing nothing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iostream>
#include <random>
#include <vector>

#include "fe/error.hpp"
#include "fe/hex8_batch.hpp"
#include "fe/mesh_generators.hpp"
#include "fe/model.hpp"
#include "fe/solid_elements.hpp"

using namespace cosim::fe;

namespace {

constexpr double kTolerance = 1e-12;

// The largest relative difference seen by the kernel comparisons (reported).
double largest_kernel_difference = 0.0;

// |got - want| <= tol max(|want|, scale): relative to the quantity, or to the
// element's own scale of that kind where the quantity itself is near zero.
::testing::AssertionResult close(double got, double want, double scale, const char* what, int lane) {
  const double reference = std::max(std::abs(want), scale);
  const double difference = std::abs(got - want) / reference;
  largest_kernel_difference = std::max(largest_kernel_difference, difference);
  if (difference <= kTolerance) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << what << " lane " << lane << ": got " << got << ", want " << want
                                       << " (relative difference " << difference << ")";
}

Eigen::Matrix3d random_rotation(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Quaterniond r(n(rng), n(rng), n(rng), n(rng));
  return r.normalized().toRotationMatrix();
}

// What a lane is asked to do.
enum class LaneCase { Expanding, Compressing, LargeStretch, Inverted };

struct TestElement {
  Hex8Reference ref;
  SolidElementConstants constants;
  double x[3][8], v[3][8];
  double size;            // edge length scale (m)
  double velocity_scale;  // (m/s)
};

// A distorted reference hex (random half-sizes, node jitter, orientation), moved by a
// random rotation and stretch plus hourglass-shaped nodal noise, with velocities of an
// expanding or compressing field (the bulk viscosity branch) plus noise.
TestElement random_element(std::mt19937& rng, LaneCase lane_case, MaterialModel model, HourglassForm form, double beta,
                           double hourglass_viscous) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  TestElement t;
  t.size = 0.01 * (1.0 + 0.5 * u(rng));
  const double half[3] = {t.size * (0.5 + 0.2 * u(rng)), t.size * (0.5 + 0.2 * u(rng)), t.size * (0.5 + 0.2 * u(rng))};
  const Eigen::Matrix3d orientation = random_rotation(rng);
  double X[8][3];
  for (int a = 0; a < 8; ++a) {
    Eigen::Vector3d p;
    for (int i = 0; i < 3; ++i) p[i] = kHexParent[a][i] * half[i] + 0.08 * t.size * u(rng);
    p = orientation * p;
    for (int i = 0; i < 3; ++i) X[a][i] = p[i];
  }
  t.ref = make_hex8_reference(X);

  Eigen::Matrix3d stretch = Eigen::Matrix3d::Identity();
  for (int i = 0; i < 3; ++i)
    for (int j = i; j < 3; ++j) stretch(i, j) = stretch(j, i) = (i == j ? 1.0 : 0.0) + 0.08 * u(rng);
  if (lane_case == LaneCase::LargeStretch) stretch.diagonal() << 1.6, 0.95, 1.1;  // |J - 1| > 0.2: cbrt
  Eigen::Matrix3d motion = random_rotation(rng) * stretch;
  if (lane_case == LaneCase::Inverted) motion.col(0) *= -1.0;
  const double rate = (lane_case == LaneCase::Compressing ? -1.0 : 1.0) * 200.0;  // tr D (1/s)
  t.velocity_scale = std::abs(rate) * t.size;
  for (int a = 0; a < 8; ++a) {
    const Eigen::Vector3d p = motion * Eigen::Vector3d(X[a][0], X[a][1], X[a][2]);
    for (int i = 0; i < 3; ++i) {
      t.x[i][a] = p[i] + 0.03 * t.size * u(rng);  // hourglass-shaped noise included
      t.v[i][a] = rate / 3.0 * p[i] + 0.3 * t.velocity_scale * u(rng);
    }
  }

  MaterialParameters m;
  m.model = model;
  const double E = m.youngs_modulus, nu = m.poisson_ratio;
  SolidElementConstants& k = t.constants;
  k.shear_modulus = m.shear_modulus();
  k.lame_lambda = m.lame_lambda();
  k.bulk_modulus = m.bulk_modulus();
  k.density = m.density * (1.0 + 0.5 * u(rng) * u(rng));  // as if mass-scaled
  k.wave_speed = dilatational_wave_speed(E, k.density, nu);
  k.beta = beta;
  k.bulk = BulkViscosity{};
  k.hourglass_form = form;
  const bool fb = form == HourglassForm::FlanaganBelytschko;
  k.hourglass_stiffness = fb ? E * t.ref.volume * t.ref.sum_grad_sq / 72.0 : 0.0;
  k.hourglass_youngs = fb ? 0.0 : E;
  k.hourglass_plane = fb ? 0.0 : E / (1.0 - nu * nu);
  k.hourglass_poisson = nu;
  k.hourglass_two_mu = fb ? 0.0 : 2.0 * m.shear_modulus();
  k.hourglass_damping = hourglass_viscous * k.density * k.wave_speed * std::cbrt(t.ref.volume * t.ref.volume) / 32.0;
  k.mooney_c10 = k.mooney_c01 = 0.0;
  return t;
}

bool scalar_kernel(MaterialModel model, const TestElement& t, SolidElementResult& out) {
  if (model == MaterialModel::LinearElastic)
    return hex8_internal_force<MaterialModel::LinearElastic>(t.ref, t.x, t.v, t.constants, out);
  return hex8_internal_force<MaterialModel::NeoHookean>(t.ref, t.x, t.v, t.constants, out);
}

// Runs `count` elements (1..4) through the batch kernel and checks every output of
// every real lane against the scalar kernel.
void expect_batch_matches_scalar(Hex8BatchKernel kernel, MaterialModel model,
                                 const std::vector<TestElement>& elements) {
  const int count = static_cast<int>(elements.size());
  const Hex8Reference* refs[4];
  const SolidElementConstants* constants[4];
  for (int l = 0; l < count; ++l) {
    refs[l] = &elements[l].ref;
    constants[l] = &elements[l].constants;
  }
  // The elements' nodes, structure-of-arrays as the model holds them: element l has
  // nodes 8 l .. 8 l + 7.
  std::vector<double> x[3], v[3];
  Index node_ids[4][8];
  const Index* nodes[4];
  for (int c = 0; c < 3; ++c) {
    x[c].resize(8 * count);
    v[c].resize(8 * count);
  }
  for (int l = 0; l < count; ++l) {
    for (int a = 0; a < 8; ++a) {
      node_ids[l][a] = 8 * l + a;
      for (int c = 0; c < 3; ++c) {
        x[c][8 * l + a] = elements[l].x[c][a];
        v[c][8 * l + a] = elements[l].v[c][a];
      }
    }
    nodes[l] = node_ids[l];
  }
  Hex8Batch batch;
  pack_hex8_batch(refs, constants, nodes, count, batch);
  const Hex8BatchNodes nodal{{x[0].data(), x[1].data(), x[2].data()}, {v[0].data(), v[1].data(), v[2].data()}};
  Hex8BatchResult batched;
  kernel(batch, nodal, batched);
  for (int l = 0; l < count; ++l) {
    const TestElement& t = elements[l];
    SolidElementResult want;
    const bool ok = scalar_kernel(model, t, want);
    EXPECT_TRUE(close(batched.jacobian[l], want.jacobian, 1.0, "jacobian", l));
    EXPECT_EQ(batched.jacobian[l] > 0.0, ok) << "lane " << l;
    if (!ok) continue;
    double force_scale = 0.0;
    for (int c = 0; c < 3; ++c)
      for (int a = 0; a < 8; ++a) force_scale = std::max(force_scale, std::abs(want.force[c][a]));
    ASSERT_GT(force_scale, 0.0);
    for (int c = 0; c < 3; ++c)
      for (int a = 0; a < 8; ++a) EXPECT_TRUE(close(batched.force[c][a][l], want.force[c][a], force_scale, "force", l));
    const double energy_scale = force_scale * t.size, power_scale = force_scale * t.velocity_scale;
    const double stress_scale = force_scale / (t.size * t.size);
    EXPECT_TRUE(close(batched.elastic_energy[l], want.elastic_energy, energy_scale, "elastic energy", l));
    EXPECT_TRUE(close(batched.hourglass_energy[l], want.hourglass_energy, energy_scale, "hourglass energy", l));
    EXPECT_TRUE(close(batched.viscous_power[l], want.viscous_power, power_scale, "viscous power", l));
    EXPECT_TRUE(close(batched.hourglass_power[l], want.hourglass_power, power_scale, "hourglass power", l));
    EXPECT_TRUE(close(batched.stable_step[l], want.stable_step, 0.0, "stable step", l));
    EXPECT_TRUE(
        close(batched.von_mises_squared[l], want.von_mises_squared, stress_scale * stress_scale, "von Mises^2", l));
    EXPECT_TRUE(close(batched.pressure[l], want.pressure, stress_scale, "pressure", l));
  }
}

std::vector<Hex8BatchIsa> available_isas() {
  std::vector<Hex8BatchIsa> out{Hex8BatchIsa::Portable};
  if (hex8_batch_isa_available(Hex8BatchIsa::Avx2)) out.push_back(Hex8BatchIsa::Avx2);
  return out;
}

struct KernelCase {
  MaterialModel model;
  HourglassForm form;
  double beta;
  double hourglass_viscous;
};

std::vector<KernelCase> kernel_cases() {
  std::vector<KernelCase> out;
  for (MaterialModel model : {MaterialModel::NeoHookean, MaterialModel::LinearElastic})
    for (HourglassForm form : {HourglassForm::AssumedStrain, HourglassForm::FlanaganBelytschko})
      for (double beta : {0.0, 2e-5})
        for (double viscous : {0.0, 0.1}) out.push_back({model, form, beta, viscous});
  return out;
}

}  // namespace

TEST(Hex8Batch, CoversNeoHookeanAndLinearElasticWithoutPronySeries) {
  EXPECT_TRUE(hex8_batch_covers(MaterialModel::NeoHookean, false));
  EXPECT_TRUE(hex8_batch_covers(MaterialModel::LinearElastic, false));
  EXPECT_FALSE(hex8_batch_covers(MaterialModel::NeoHookean, true));
  EXPECT_FALSE(hex8_batch_covers(MaterialModel::MooneyRivlin, false));
  EXPECT_EQ(hex8_batch_kernel(MaterialModel::MooneyRivlin, HourglassForm::AssumedStrain), nullptr);
  for (Hex8BatchIsa isa : available_isas())
    EXPECT_NE(hex8_batch_kernel(MaterialModel::NeoHookean, HourglassForm::AssumedStrain, isa), nullptr);
  std::cout << "best hex8 batch variant on this CPU: " << to_string(best_hex8_batch_isa()) << "\n";
}

// Every lane of every variant against the scalar kernel; lanes mix expanding and
// compressing elements (the bulk viscosity branch per lane) and large stretches
// (the cbrt branch of J^(-2/3)).
TEST(Hex8Batch, MatchesScalarKernelOnRandomElements) {
  for (Hex8BatchIsa isa : available_isas())
    for (const KernelCase& kc : kernel_cases()) {
      SCOPED_TRACE(std::string(to_string(isa)) + " " + to_string(kc.model) + " " + to_string(kc.form) +
                   " beta=" + std::to_string(kc.beta) + " viscous=" + std::to_string(kc.hourglass_viscous));
      const Hex8BatchKernel kernel = hex8_batch_kernel(kc.model, kc.form, isa);
      ASSERT_NE(kernel, nullptr);
      std::mt19937 rng(11);
      for (int batch = 0; batch < 40; ++batch) {
        std::vector<TestElement> elements;
        for (int l = 0; l < 4; ++l) {
          LaneCase lane_case = (l + batch) % 2 == 0 ? LaneCase::Compressing : LaneCase::Expanding;
          if (batch % 5 == 0 && l == 3) lane_case = LaneCase::LargeStretch;
          if (batch % 7 == 1) lane_case = LaneCase::Compressing;  // the whole batch compressing
          elements.push_back(random_element(rng, lane_case, kc.model, kc.form, kc.beta, kc.hourglass_viscous));
        }
        expect_batch_matches_scalar(kernel, kc.model, elements);
        if (::testing::Test::HasFailure()) return;
      }
    }
  std::cout << "largest relative difference batch vs scalar kernel: " << largest_kernel_difference << "\n";
}

// An inverted lane reports its J (as the scalar kernel) and leaves the other lanes
// exact; a partial (tail) batch pads without touching the real lanes.
TEST(Hex8Batch, InvertedLaneAndPartialBatch) {
  for (Hex8BatchIsa isa : available_isas()) {
    SCOPED_TRACE(to_string(isa));
    const Hex8BatchKernel kernel = hex8_batch_kernel(MaterialModel::NeoHookean, HourglassForm::AssumedStrain, isa);
    std::mt19937 rng(5);
    std::vector<TestElement> elements;
    for (LaneCase c : {LaneCase::Compressing, LaneCase::Expanding, LaneCase::Inverted, LaneCase::Compressing})
      elements.push_back(random_element(rng, c, MaterialModel::NeoHookean, HourglassForm::AssumedStrain, 0.0, 0.0));
    expect_batch_matches_scalar(kernel, MaterialModel::NeoHookean, elements);
    for (int count = 1; count <= 3; ++count) {
      std::vector<TestElement> partial;
      for (int l = 0; l < count; ++l)
        partial.push_back(random_element(rng, LaneCase::Compressing, MaterialModel::NeoHookean,
                                         HourglassForm::AssumedStrain, 0.0, 0.0));
      expect_batch_matches_scalar(kernel, MaterialModel::NeoHookean, partial);
    }
  }
}

namespace {

Mesh sm_a_finger() {
  FingerMeshSpec spec;
  spec.length = 0.1143;
  spec.semi_axis_y = 0.0076;
  spec.semi_axis_z = 0.012;
  spec.divisions_section = 5;
  spec.divisions_length = 29;
  return make_finger_mesh(spec);  // 725 hexes: 181 batches and a tail of one
}

struct FingerRun {
  std::array<std::vector<double>, 3> positions;
  double elastic_energy;
  bool batched;
};

// The SM-A finger of bench_fe, root fixed, random initial velocities, gravity, stepped
// `steps` times.
FingerRun run_finger(bool batched, int threads, int steps, double beta = 0.0,
                     HourglassControl hourglass = HourglassControl{}, MaterialModel model = MaterialModel::NeoHookean) {
  ModelOptions options;
  options.threads = threads;
  options.rayleigh.alpha = 180.0;
  options.rayleigh.beta = beta;
  options.gravity = Vec3(0, -9.81, 0);
  options.global_step_interval = 100;
  options.batched_hex_kernel = batched;
  BlockSettings settings;
  settings.hourglass = hourglass;
  settings.material.model = model;
  Model m(sm_a_finger(), {settings}, options);
  m.fix_nodes(m.mesh().node_sets.at("root"));
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (Index i = 0; i < m.num_nodes(); ++i) m.set_initial_velocity(i, Vec3(u(rng), u(rng), u(rng)));
  m.initialize();
  for (int s = 0; s < steps; ++s) m.step(m.stable_time_step());
  return {m.positions(), m.energies().internal, m.uses_batched_hex_kernel(0)};
}

// max |x_a - x_b| over the model's extent, and over its largest displacement.
void expect_positions_agree(const FingerRun& a, const FingerRun& b, const Mesh& mesh) {
  double difference = 0.0, displacement = 0.0;
  double lo[3], hi[3];
  for (int c = 0; c < 3; ++c) {
    lo[c] = *std::min_element(a.positions[c].begin(), a.positions[c].end());
    hi[c] = *std::max_element(a.positions[c].begin(), a.positions[c].end());
  }
  const double extent = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
  const std::vector<double>* reference[3] = {&mesh.x, &mesh.y, &mesh.z};
  for (int c = 0; c < 3; ++c)
    for (std::size_t i = 0; i < a.positions[c].size(); ++i) {
      difference = std::max(difference, std::abs(a.positions[c][i] - b.positions[c][i]));
      displacement = std::max(displacement, std::abs(b.positions[c][i] - (*reference[c])[i]));
    }
  std::cout << "positions batched vs reference: max difference " << difference << " m = " << difference / extent
            << " of the extent, " << difference / displacement << " of the largest displacement " << displacement
            << " m\n";
  EXPECT_GT(displacement, 1e-5);  // it did move
  EXPECT_LE(difference, kTolerance * extent);
  EXPECT_LE(difference, 1e-9 * displacement);
  EXPECT_NEAR(a.elastic_energy, b.elastic_energy, 1e-10 * std::abs(b.elastic_energy));
}

}  // namespace

TEST(Hex8BatchModel, FingerMatchesReferencePath) {
  const Mesh mesh = sm_a_finger();
  const FingerRun fast = run_finger(true, 1, 300), reference = run_finger(false, 1, 300);
  EXPECT_TRUE(fast.batched);
  EXPECT_FALSE(reference.batched);
  expect_positions_agree(fast, reference, mesh);
}

TEST(Hex8BatchModel, FingerWithBetaAndViscousFlanaganBelytschkoMatchesReferencePath) {
  const Mesh mesh = sm_a_finger();
  const HourglassControl fb{0.05, 0.1, HourglassForm::FlanaganBelytschko};
  const HourglassControl viscous_assumed_strain{1.0, 0.1, HourglassForm::AssumedStrain};
  for (const HourglassControl& hourglass : {fb, viscous_assumed_strain}) {
    SCOPED_TRACE(to_string(hourglass.form));
    const FingerRun fast = run_finger(true, 1, 200, 2e-6, hourglass);
    const FingerRun reference = run_finger(false, 1, 200, 2e-6, hourglass);
    EXPECT_TRUE(fast.batched);
    expect_positions_agree(fast, reference, mesh);
  }
  const FingerRun fast = run_finger(true, 1, 200, 0.0, HourglassControl{}, MaterialModel::LinearElastic);
  const FingerRun reference = run_finger(false, 1, 200, 0.0, HourglassControl{}, MaterialModel::LinearElastic);
  EXPECT_TRUE(fast.batched);
  expect_positions_agree(fast, reference, mesh);
}

TEST(Hex8BatchModel, ResultsAreBitwiseIdenticalForOneAndTwoThreads) {
  const FingerRun one = run_finger(true, 1, 100), two = run_finger(true, 2, 100);
  ASSERT_TRUE(one.batched && two.batched);
  for (int c = 0; c < 3; ++c)
    ASSERT_EQ(std::memcmp(one.positions[c].data(), two.positions[c].data(), one.positions[c].size() * sizeof(double)),
              0);
  EXPECT_EQ(one.elastic_energy, two.elastic_energy);
}

// Blocks the batched kernel does not cover keep the scalar path.
TEST(Hex8BatchModel, UncoveredBlocksKeepTheScalarKernel) {
  BoxMeshSpec spec;
  spec.nx = 3;
  auto uses_batched = [&](MaterialParameters material, bool option) {
    ModelOptions options;
    options.batched_hex_kernel = option;
    BlockSettings settings;
    settings.material = material;
    Model m(make_box_mesh(spec), {settings}, options);
    m.initialize();
    return m.uses_batched_hex_kernel(0);
  };
  MaterialParameters neo_hookean;
  EXPECT_TRUE(uses_batched(neo_hookean, true));
  EXPECT_FALSE(uses_batched(neo_hookean, false));
  MaterialParameters prony = neo_hookean;
  prony.prony = {{0.2, 0.01}};
  EXPECT_FALSE(uses_batched(prony, true));
  MaterialParameters mooney;
  mooney.model = MaterialModel::MooneyRivlin;
  mooney.mooney_c10 = 0.3e6;
  mooney.mooney_kappa = 1e8;
  EXPECT_FALSE(uses_batched(mooney, true));
}

// An element inverted by moving one node: both paths, with one and two threads, name
// the same first failing element with the same J.
TEST(Hex8BatchModel, InvertedElementNamesTheSameElementAsTheReferencePath) {
  BoxMeshSpec spec;
  spec.lx = spec.ly = spec.lz = 0.03;
  spec.nx = spec.ny = 3;  // 9 elements: two batches and a tail of one
  for (const Index inverted : {Index{5}, Index{8}}) {
    std::vector<std::int64_t> elements;
    std::vector<double> jacobians;
    for (bool batched : {false, true})
      for (int threads : {1, 2}) {
        ModelOptions options;
        options.batched_hex_kernel = batched;
        options.threads = threads;
        options.global_step_estimate = false;  // not needed here: one force evaluation
        Model m(make_box_mesh(spec), {BlockSettings{}}, options);
        m.initialize();
        // Push node 6 of the element (its +x +y +z corner) through node 0.
        const Index* nodes = m.mesh().blocks[0].element_nodes(inverted);
        const Mesh& mesh = m.mesh();
        m.set_position(nodes[6], Vec3(2 * mesh.x[nodes[0]] - mesh.x[nodes[6]], 2 * mesh.y[nodes[0]] - mesh.y[nodes[6]],
                                      2 * mesh.z[nodes[0]] - mesh.z[nodes[6]]));
        try {
          m.compute_internal_forces();
          ADD_FAILURE() << "expected InvertedElementError";
        } catch (const InvertedElementError& e) {
          elements.push_back(e.element());
          jacobians.push_back(e.jacobian());
        }
      }
    ASSERT_EQ(elements.size(), 4u);
    for (std::size_t i = 1; i < elements.size(); ++i) {
      EXPECT_EQ(elements[i], elements[0]);
      EXPECT_NEAR(jacobians[i], jacobians[0], 1e-12 * std::abs(jacobians[0]));
    }
    EXPECT_LE(elements[0], inverted);
    EXPECT_LE(jacobians[0], 0.0);
  }
}
