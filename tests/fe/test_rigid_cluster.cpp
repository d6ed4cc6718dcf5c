// Rigid clusters (fe/rigid_cluster.hpp): a node set and a concentrated mass with offset
// and rotary inertia moving as one rigid body.
//   - free rotation of a body that is all cluster: the angular momentum is conserved to
//     1e-10 (relative), the nodes keep their distances, the energy balance holds;
//   - a cantilever's tip face as a cluster with an offset mass: the offset's moment
//     m g e adds m g e L^2 / (2 E I) to the tip deflection (Euler-Bernoulli), so the
//     deflection from the mass grows by 1 + 3 e / (2 L) against the same mass at e = 0;
//   - a tip body of mass and rotary inertia lowers the first frequency by the ratio of
//     the Euler-Bernoulli frequency equation with tip mass and rotary inertia.
#include "fe/rigid_cluster.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>

#include "fe/mesh_generators.hpp"
#include "fe/model.hpp"
#include "tests/fe/beam_fixtures.hpp"

using namespace cosim::fe;
using cosim::fe::testing::Cantilever;
using cosim::fe::testing::nodes_at;

namespace {

std::vector<Index> all_nodes(const Mesh& mesh) {
  std::vector<Index> out(static_cast<std::size_t>(mesh.num_nodes()));
  for (Index i = 0; i < mesh.num_nodes(); ++i) out[static_cast<std::size_t>(i)] = i;
  return out;
}

// A 10 mm rubber cube (2 x 2 x 2 hexes), every node in one cluster with a 5 g mass
// 10 mm off its centre and an anisotropic own inertia, spinning at w0 about its centre,
// initialized.
std::unique_ptr<Model> spinning_cube_with_offset_mass(const Vec3& w0) {
  BoxMeshSpec spec;
  spec.lx = spec.ly = spec.lz = 0.01;
  spec.nx = spec.ny = spec.nz = 2;
  auto model = std::make_unique<Model>(make_box_mesh(spec), std::vector<BlockSettings>{BlockSettings{}});
  const Mesh& mesh = model->mesh();
  ClusterMass mass;
  mass.mass = 0.005;
  mass.offset = Vec3(0.01, 0.003, 0.0);
  mass.inertia = Vec3(1e-7, 3e-7, 5e-7).asDiagonal();
  model->add_rigid_cluster(all_nodes(mesh), mass);
  const Vec3 c(0.005, 0.005, 0.005);
  for (Index i = 0; i < mesh.num_nodes(); ++i)
    model->set_initial_velocity(i, w0.cross(Vec3(mesh.x[i], mesh.y[i], mesh.z[i]) - c));
  model->initialize();
  return model;
}

}  // namespace

// A 10 mm rubber cube, every node in one cluster with a 5 g mass 10 mm off its centre
// and an anisotropic own inertia, spun at (5, 20, -3) rad/s without gravity for 6000
// steps (over a radian): torque
// free, so L stays L_0 (the moments of the internal forces of a rigid motion vanish to
// rounding) while w precesses; node distances stay fixed to 1e-12 m.
TEST(RigidCluster, FreeRotationKeepsAngularMomentum) {
  const Vec3 w0(5.0, 20.0, -3.0);
  const std::unique_ptr<Model> spinning = spinning_cube_with_offset_mass(w0);
  Model& model = *spinning;
  const Mesh& mesh = model.mesh();
  const RigidCluster& cluster = model.rigid_clusters().front();
  const Vec3 L0 = cluster.angular_momentum();
  const double d0 = (model.position(0) - model.position(mesh.num_nodes() - 1)).norm();
  ASSERT_GT(L0.norm(), 0.0);
  double max_change = 0.0;
  for (int n = 0; n < 6000; ++n) {
    model.step(model.stable_time_step());
    max_change = std::max(max_change, (cluster.angular_momentum() - L0).norm() / L0.norm());
  }
  EXPECT_LT(max_change, 1e-10);
  EXPECT_GT((cluster.angular_velocity() - w0).norm(), 1.0) << "w precesses (the inertia is anisotropic)";
  EXPECT_NEAR((model.position(0) - model.position(mesh.num_nodes() - 1)).norm(), d0, 1e-12);
  EXPECT_GT(model.time() * w0.norm(), 1.0) << "turned by more than a radian";
  EXPECT_LT(model.energies().relative_balance_error(), 1e-3) << model.energies().balance_error();
  char change[32];
  std::snprintf(change, sizeof change, "%.3g", max_change);
  RecordProperty("angular_momentum_change", change);
}

// A new start after a relaxation (Model::restart_clock, the equilibrium stage's end):
// the same cube and mass, spun for 500 steps, then restarted with a pure translation
// v0 = (0.2, -0.1, 0.3) m/s. The cluster takes the new motion from its current pose
// (no spin left, centre velocity v0 to rounding), every node moves with it, the
// report's kinetic energy counts the point mass (1/2 (m_nodes + m_p) |v0|^2, its own
// spin zero), and 500 free steps later the centre has moved by v0 t and L stays 0.
TEST(RigidCluster, RestartTakesTheNewVelocitiesFromTheCurrentPose) {
  const std::unique_ptr<Model> spinning = spinning_cube_with_offset_mass(Vec3(5.0, 20.0, -3.0));
  Model& model = *spinning;
  const Mesh& mesh = model.mesh();
  for (int n = 0; n < 500; ++n) model.step(model.stable_time_step());
  const RigidCluster& cluster = model.rigid_clusters().front();
  ASSERT_GT(cluster.angular_velocity().norm(), 1.0);
  const Vec3 v0(0.2, -0.1, 0.3);
  std::array<std::vector<double>, 3> v;
  for (int k = 0; k < 3; ++k) v[k].assign(static_cast<std::size_t>(mesh.num_nodes()), v0[k]);
  const Eigen::Matrix3d pose = cluster.rotation();
  const Vec3 centre = cluster.centre();
  model.restart_clock(v);
  EXPECT_LT((cluster.velocity() - v0).norm(), 1e-12 * v0.norm());
  EXPECT_LT(cluster.angular_velocity().norm(), 1e-9) << "no spin left";
  EXPECT_LT(cluster.angular_momentum().norm(), 1e-15);
  EXPECT_EQ((cluster.rotation() - pose).norm(), 0.0) << "the pose is kept";
  for (Index i = 0; i < mesh.num_nodes(); ++i)
    EXPECT_LT((model.velocity(i) - v0).norm(), 1e-12 * v0.norm()) << "node " << i;
  const double expected_kinetic = 0.5 * cluster.total_mass() * v0.squaredNorm();
  EXPECT_NEAR(model.energies().kinetic, expected_kinetic, 1e-12 * expected_kinetic);
  EXPECT_EQ(model.time(), 0.0);
  for (int n = 0; n < 500; ++n) model.step(model.stable_time_step());
  EXPECT_LT((cluster.centre() - centre - v0 * model.time()).norm(), 1e-12);
  EXPECT_LT(model.energies().relative_balance_error(), 1e-9) << model.energies().balance_error();
}

// Static tip deflection by dynamic relaxation (critically damped first mode): a 2 g
// mass on the tip face (a cluster) at offset e = 20 mm along the beam against e = 0,
// the beam's own weight subtracted: (d_e - d_self) / (d_0 - d_self) = 1 + 3 e / (2 L)
// = 1.3 (Euler-Bernoulli: P L^3 / 3EI + P e L^2 / 2EI) within 2% (shear and the mesh
// change the force's part and the moment's part a little differently). The energy
// balance of the cluster run, its kinetic energy and alpha's work on it included,
// holds within 1e-3 of the peak energy.
TEST(RigidCluster, OffsetMassMomentAddsTipDeflection) {
  Cantilever beam;
  beam.n_section = 2;
  beam.n_length = 20;
  beam.material.model = MaterialModel::LinearElastic;
  beam.material.poisson_ratio = 0.3;
  const double L = beam.length, m = 0.002, g = 9.81;
  auto tip_deflection = [&](bool with_mass, double e, double* balance) {
    ModelOptions options;
    options.rayleigh.alpha = 160.0;  // ~2 w_1 with the tip mass
    options.gravity = Vec3(0.0, -g, 0.0);
    Model model(beam.mesh(), {BlockSettings{beam.material, {}, {}}}, options);
    const Mesh& mesh = model.mesh();
    model.fix_nodes(nodes_at(mesh, 0, 0.0));
    const std::vector<Index> tip = nodes_at(mesh, 0, L);
    if (with_mass) {
      ClusterMass cm;
      cm.mass = m;
      cm.offset = Vec3(e, 0.0, 0.0);
      cm.inertia = Eigen::Matrix3d::Identity() * 1e-15;  // a cluster also at e = 0
      model.add_rigid_cluster(tip, cm);
    }
    model.initialize();
    model.run_until(0.4);
    if (balance) *balance = model.energies().relative_balance_error();
    double d = 0.0;
    for (Index i : tip) d += model.displacement(i)[1] / static_cast<double>(tip.size());
    return d;
  };
  double balance = 1.0;
  const double self = tip_deflection(false, 0.0, nullptr), centred = tip_deflection(true, 0.0, nullptr),
               offset = tip_deflection(true, 0.02, &balance);
  const double ratio = (offset - self) / (centred - self), expected = 1.0 + 3.0 * 0.02 / (2.0 * L);
  EXPECT_NEAR(ratio / expected, 1.0, 0.02) << "ratio " << ratio << ", expected " << expected;
  const double EI = beam.material.youngs_modulus * beam.second_moment();
  // The centred mass alone against P L^3 / 3EI: 6.5% over on this 2 x 2 section mesh
  // (shear, the coarse section); the offset's ratio above cancels that.
  EXPECT_NEAR((centred - self) / (-m * g * L * L * L / (3.0 * EI)), 1.0, 0.08);
  EXPECT_LT(balance, 1e-3);
  RecordProperty("deflection_ratio", std::to_string(ratio));
}

namespace {

// Euler-Bernoulli clamped-free beam with a tip body of mass M and rotary inertia J
// about the tip (mu = M / (rho A L), j = J / (rho A L^3)): w = a cos(b s) + b2 sin(b s)
// + c cosh(b s) + d sinh(b s), s = x / L, with w(0) = w'(0) = 0 and at s = 1
// w''' = -mu b^4 w (the tip mass's inertia) and w'' = j b^4 w' (its rotary inertia).
// The first root b_1 of the 4 x 4 determinant gives w_1 = b_1^2 sqrt(EI / (rho A L^4)).
double tip_body_root(double mu, double j) {
  auto determinant = [&](double b) {
    const double c = std::cos(b), s = std::sin(b), ch = std::cosh(b), sh = std::sinh(b), b4 = std::pow(b, 4);
    // Columns: cos, sin, cosh, sinh; rows: w(0), w'(0)/b, shear, moment at s = 1.
    Eigen::Matrix4d m;
    m << 1, 0, 1, 0,  //
        0, 1, 0, 1,   //
        b * b * b * s + mu * b4 * c, -b * b * b * c + mu * b4 * s, b * b * b * sh + mu * b4 * ch,
        b * b * b * ch + mu * b4 * sh,  //
        -b * b * c + j * b4 * b * s, -b * b * s - j * b4 * b * c, b * b * ch - j * b4 * b * sh,
        b * b * sh - j * b4 * b * ch;
    return m.determinant();
  };
  double lo = 0.3, hi = lo;
  while (std::signbit(determinant(hi + 0.01)) == std::signbit(determinant(lo))) hi += 0.01;
  hi += 0.01;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (std::signbit(determinant(mid)) == std::signbit(determinant(lo)) ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

// The first frequency of a cantilever whose tip face carries a body of mass mu = 1 times
// the beam's and rotary inertia j = 0.05 rho A L^3 (a cluster centred on the face),
// over the same mesh's frequency without it, against Euler-Bernoulli's ratio
// (b_1(mu, j) / 1.8751)^2 within 3% (the mesh's error mostly cancels in the ratio).
// Frequencies from the up-crossings of the tip's y displacement about its mean in a
// release under a small gravity (1 m/s^2: 0.7 mm sag, linear).
TEST(RigidCluster, TipMassAndRotaryInertiaLowerTheFrequencyAsEulerBernoulli) {
  Cantilever beam;
  beam.n_section = 2;
  beam.n_length = 20;
  beam.material.model = MaterialModel::LinearElastic;
  beam.material.poisson_ratio = 0.3;
  const double L = beam.length, rhoAL = beam.material.density * beam.area() * L;
  const double mu = 1.0, j = 0.05;
  auto frequency = [&](bool with_body, double duration) {
    ModelOptions options;
    options.gravity = Vec3(0.0, -1.0, 0.0);
    Model model(beam.mesh(), {BlockSettings{beam.material, {}, {}}}, options);
    const Mesh& mesh = model.mesh();
    model.fix_nodes(nodes_at(mesh, 0, 0.0));
    const std::vector<Index> tip = nodes_at(mesh, 0, L);
    if (with_body) {
      ClusterMass cm;
      cm.mass = mu * rhoAL;
      cm.inertia = Eigen::Matrix3d::Identity() * (j * rhoAL * L * L);
      model.add_rigid_cluster(tip, cm);
    }
    model.initialize();
    std::vector<double> t, y;
    while (model.time() < duration) {
      model.step(model.stable_time_step());
      double d = 0.0;
      for (Index i : tip) d += model.displacement(i)[1];
      t.push_back(model.time());
      y.push_back(d / static_cast<double>(tip.size()));
    }
    double mean = 0.0;
    for (double v : y) mean += v / static_cast<double>(y.size());
    std::vector<double> up;
    for (std::size_t k = 1; k < y.size(); ++k)
      if (y[k - 1] < mean && y[k] >= mean)
        up.push_back(t[k - 1] + (mean - y[k - 1]) / (y[k] - y[k - 1]) * (t[k] - t[k - 1]));
    EXPECT_GE(up.size(), 4u);
    return (static_cast<double>(up.size()) - 1.0) / (up.back() - up.front());
  };
  const double free = frequency(false, 0.4), loaded = frequency(true, 0.9);
  const double b = tip_body_root(mu, j), expected = (b / 1.87510407) * (b / 1.87510407);
  EXPECT_NEAR(tip_body_root(0.0, 0.0), 1.87510407, 1e-6);  // the plain cantilever's root
  EXPECT_NEAR((loaded / free) / expected, 1.0, 0.03)
      << "f " << loaded << " / " << free << " Hz = " << loaded / free << ", Euler-Bernoulli " << expected;
  RecordProperty("frequency_ratio", std::to_string(loaded / free));
}
