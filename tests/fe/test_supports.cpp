// Rig boundary conditions of fe::Model (fe/supports.hpp, fe/model_step.cpp) against
// closed forms:
//  - gravity under a ramp / half-cosine history on a fixed-free axial bar: the tip's
//    modal Duhamel sum (Clough & Penzien, Dynamics of Structures, 1993, sec. 6-2;
//    the bar's modes, Rao, Vibration of Continuous Systems, 2007, sec. 9.3);
//  - a released support equals the load it held applied with the history 1 - s(t),
//    and a release of duration 0 the fixed-then-free run bit for bit;
//  - a cantilever on an elastic root: tip deflection P L^3 / 3EI + P L^2 / k_rot + P / k
//    and the first frequency of the Euler-Bernoulli beam with a rotational spring root;
//  - a very stiff support stays stable (its frequency is in the stable step), and the
//    energy balance closes with springs and dashpots.
#include "fe/supports.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>

#include "fe/error.hpp"
#include "fe/model.hpp"
#include "fe/time_history.hpp"
#include "tests/fe/beam_fixtures.hpp"
#include "tests/support/memory_state_archive.hpp"

namespace cosim::fe {
namespace {

using testing::nodes_at;
constexpr double kPi = std::numbers::pi;

// A fixed-free bar along x, nu = 0 (uniaxial: the 1-D bar exactly), 40 hexes long,
// gravity along +x. Its modes: w_n = (2n - 1) pi c / (2 L), c = sqrt(E / rho); the
// static tip displacement under its weight u_st = rho g L^2 / (2 E), of which mode n
// carries a_n = (-1)^(n+1) 32 / (pi^3 (2n - 1)^3) (the static shape's modal series).
struct AxialBar {
  double length = 0.1, side = 0.01, gravity = 9.81;
  MaterialParameters material = [] {
    MaterialParameters m;
    m.model = MaterialModel::LinearElastic;
    m.poisson_ratio = 0.0;
    return m;
  }();
  Mesh mesh() const {
    BoxMeshSpec spec;
    spec.lx = length;
    spec.ly = side;
    spec.lz = side;
    spec.nx = 40;
    spec.ny = 1;
    spec.nz = 1;
    return make_box_mesh(spec);
  }
  double wave_speed() const { return std::sqrt(material.youngs_modulus / material.density); }
  double omega(int n) const { return (2 * n - 1) * kPi * wave_speed() / (2 * length); }
  double static_tip() const { return material.density * gravity * length * length / (2 * material.youngs_modulus); }
  double modal_share(int n) const { return (n % 2 ? 1.0 : -1.0) * 32.0 / (std::pow(kPi, 3) * std::pow(2 * n - 1, 3)); }
  // Tip displacement for the SDOF response ratio `response(w, t)` of each mode.
  double tip(const std::function<double(double, double)>& response, double t) const {
    double u = 0.0;
    for (int n = 1; n <= 20; ++n) u += modal_share(n) * response(omega(n), t);
    return u * static_tip();
  }
  Model model(bool fix_root = true) const {
    ModelOptions options;
    options.gravity = Vec3(gravity, 0.0, 0.0);
    Model m(mesh(), {BlockSettings{material, {}, {}}}, options);
    if (fix_root) m.fix_nodes(nodes_at(m.mesh(), 0, 0.0));
    return m;
  }
};

double mean_x_displacement(const Model& m, const std::vector<Index>& nodes) {
  double u = 0.0;
  for (Index i : nodes) u += m.displacement(i)[0];
  return u / static_cast<double>(nodes.size());
}

// u / u_st of an undamped SDOF (frequency w) from rest under the load history g:
// Duhamel's integral w int_0^t g(tau) sin(w (t - tau)) dtau, by composite Simpson.
double duhamel(const std::function<double(double)>& g, double w, double t) {
  const int n = 4000;
  const double h = t / n;
  double sum = 0.0;
  for (int k = 0; k <= n; ++k) {
    const double tau = k * h;
    const double weight = (k == 0 || k == n) ? 1.0 : (k % 2 ? 4.0 : 2.0);
    sum += weight * g(tau) * std::sin(w * (t - tau));
  }
  return w * sum * h / 3.0;
}

// Linear ramp of duration T (Duhamel, closed form): t/T - sin(wt)/(wT) during it,
// 1 - (sin(wt) - sin(w(t - T)))/(wT) after it (residual amplitude |sin(wT/2)|/(wT/2)).
double ramp_response(double w, double T, double t) {
  if (t <= T) return t / T - std::sin(w * t) / (w * T);
  return 1.0 - (std::sin(w * t) - std::sin(w * (t - T))) / (w * T);
}

TEST(GravityHistory, RampMatchesTheModalDuhamelSumOfTheBar) {
  AxialBar bar;
  Model model = bar.model();
  const auto tip = nodes_at(model.mesh(), 0, bar.length);
  model.initialize();
  const double period = 2 * kPi / bar.omega(1);
  const double T = 1.3 * period;  // residual |sin(1.3 pi)| / (1.3 pi) = 0.198 of mode 1
  const TimeHistory ramp{HistoryShape::Ramp, 0.0, T, {}};
  double worst = 0.0, residual_fe = 0.0, residual_cf = 0.0;
  while (model.time() < T + 3 * period) {
    model.set_gravity_scale(ramp.at(model.time()));
    model.step(model.stable_time_step());
    const double t = model.time();
    const double expected = bar.tip([&](double w, double s) { return ramp_response(w, T, s); }, t);
    const double u = mean_x_displacement(model, tip);
    worst = std::max(worst, std::abs(u - expected));
    if (t > T) {
      residual_fe = std::max(residual_fe, std::abs(u - bar.static_tip()));
      residual_cf = std::max(residual_cf, std::abs(expected - bar.static_tip()));
    }
  }
  // The closed form's residual: mode 1's |sin(wT/2)|/(wT/2) carries it.
  const double w1T = bar.omega(1) * T;
  EXPECT_NEAR(residual_cf / bar.static_tip(), bar.modal_share(1) * std::abs(std::sin(w1T / 2)) / (w1T / 2), 0.01);
  std::printf("ramp: worst |u - u_Duhamel| / u_st %.3g, residual FE / closed form %.4f (closed form %.4f u_st)\n",
              worst / bar.static_tip(), residual_fe / residual_cf, residual_cf / bar.static_tip());
  EXPECT_LT(worst / bar.static_tip(), 0.01) << "largest |u - u_Duhamel| over u_st";
  EXPECT_NEAR(residual_fe / residual_cf, 1.0, 0.03) << "residual amplitude after the ramp";
  EXPECT_LT(model.energies().relative_balance_error(), 1e-3);
}

TEST(GravityHistory, ASlowRampDoesNotOvershoot) {
  AxialBar bar;
  Model model = bar.model();
  const auto tip = nodes_at(model.mesh(), 0, bar.length);
  model.initialize();
  const double period = 2 * kPi / bar.omega(1);
  const double T = 20.5 * period;  // closed-form residual 1 / (20.5 pi) = 1.6% at most
  const TimeHistory ramp{HistoryShape::Ramp, 0.0, T, {}};
  double largest = 0.0;
  while (model.time() < T + 2 * period) {
    model.set_gravity_scale(ramp.at(model.time()));
    model.step(model.stable_time_step());
    largest = std::max(largest, mean_x_displacement(model, tip));
  }
  std::printf("slow ramp overshoot %.4f\n", largest / bar.static_tip() - 1.0);
  EXPECT_LT(largest / bar.static_tip() - 1.0, 0.02) << "overshoot over the static tip displacement";
}

// Every node but the root's held, then released over T: the body feels its weight
// with the history 1 - s(t) = the half-cosine rise; against the Duhamel sum, against
// the gravity history itself, and the reaction at the start is the held weight.
TEST(SupportRelease, HalfCosineReleaseIsTheCosineLoadOnTheFreedBar) {
  AxialBar bar;
  const double period = 2 * kPi / bar.omega(1), start = 0.2 * period, T = 1.5 * period;
  Model released = bar.model();
  std::vector<Index> held;
  for (Index i = 0; i < released.num_nodes(); ++i)
    if (released.mesh().x[i] > 1e-9) held.push_back(i);
  released.release_nodes(held, start, T);
  released.initialize();
  Model loaded = bar.model();
  loaded.initialize();
  const TimeHistory rise{HistoryShape::Cosine, start, T, {}};
  const auto tip = nodes_at(released.mesh(), 0, bar.length);
  const double dt = std::min(released.stable_time_step(), loaded.stable_time_step());
  double worst = 0.0, worst_pair = 0.0;
  int compared = 0;
  while (released.time() < start + T + 2 * period) {
    loaded.set_gravity_scale(rise.at(loaded.time()));
    released.step(dt);
    loaded.step(dt);
    const double t = released.time(), u = mean_x_displacement(released, tip);
    worst_pair = std::max(worst_pair, std::abs(u - mean_x_displacement(loaded, tip)));
    if (++compared % 20 == 0) {  // the quadrature is the costly part: every 20th step
      const double expected =
          bar.tip([&](double w, double s) { return duhamel([&](double tau) { return rise.at(tau); }, w, s); }, t);
      worst = std::max(worst, std::abs(u - expected));
    }
  }
  std::printf("release: worst |u - u_Duhamel| / u_st %.3g, vs gravity history %.3g, balance %.3g\n",
              worst / bar.static_tip(), worst_pair / bar.static_tip(), released.energies().relative_balance_error());
  EXPECT_LT(worst / bar.static_tip(), 0.01) << "largest |u - u_Duhamel| over u_st";
  EXPECT_LT(worst_pair / bar.static_tip(), 1e-9) << "released vs gravity history";
  double weight = 0.0;
  for (Index i : held) weight += released.nodal_mass()[i] * bar.gravity;
  EXPECT_NEAR(released.release_reaction_at_start(0)[0] / -weight, 1.0, 1e-9);
  EXPECT_EQ(released.release_reaction(0)[0], 0.0);  // after the fade
  EXPECT_LT(released.energies().relative_balance_error(), 1e-3);
}

// T = 0: held (as fixed) until start, then free: bit for bit the fixed run whose state
// moves into a model without the tip constraint at start.
TEST(SupportRelease, InstantReleaseIsFixedThenFreeBitForBit) {
  AxialBar bar;
  Model released = bar.model(), fixed = bar.model(), free = bar.model();
  const auto tip = nodes_at(released.mesh(), 0, bar.length);
  const double start = 1.234e-3;
  released.release_nodes(tip, start, 0.0);
  fixed.fix_nodes(tip);
  released.initialize();
  fixed.initialize();
  free.initialize();
  const double dt = 0.5 * released.stable_time_step();
  while (fixed.time() < start) {
    released.step(dt);
    fixed.step(dt);
  }
  cosim::test::MemoryStateArchive state;
  state.start_writing();
  fixed.visit_state(state);
  state.start_reading();
  free.visit_state(state);
  for (int k = 0; k < 500; ++k) {
    released.step(dt);
    free.step(dt);
  }
  for (int c = 0; c < 3; ++c) {
    EXPECT_EQ(released.positions()[c], free.positions()[c]);
    EXPECT_EQ(released.velocities()[c], free.velocities()[c]);
  }
  EXPECT_GT(mean_x_displacement(released, tip), 0.5 * bar.static_tip());  // it did move
}

TEST(SupportRelease, FixedOrTwiceReleasedNodesAreRefused) {
  AxialBar bar;
  Model model = bar.model();
  const auto root = nodes_at(model.mesh(), 0, 0.0);
  model.release_nodes(root, 0.1, 0.0, "fe_bodies.bar.constraints.release.0");
  try {
    model.initialize();
    FAIL() << "a fixed node was released";
  } catch (const InvalidParameter& e) {
    EXPECT_EQ(e.parameter(), "fe_bodies.bar.constraints.release.0");
  }
  Model twice = bar.model();
  const auto tip = nodes_at(twice.mesh(), 0, bar.length);
  twice.release_nodes(tip, 0.1, 0.0, "a");
  EXPECT_THROW(twice.release_nodes(tip, 0.2, 0.0, "b"), InvalidParameter);
  EXPECT_THROW(twice.release_nodes({}, 0.2, 0.0, "c"), InvalidParameter);
  EXPECT_THROW(twice.release_nodes(tip, -1.0, 0.0, "d"), InvalidParameter);
  EXPECT_THROW(twice.release_nodes(tip, 0.0, std::nan(""), "e"), InvalidParameter);
}

// ---- elastic supports --------------------------------------------------------------

// A slender linear-elastic cantilever (nu = 0.3: the step is 3.5 times rubber's) of
// 2 x 2 x 20 hexes, 100 x 10 x 10 mm: the assumed-strain hexes bend as Euler-Bernoulli.
testing::Cantilever slender_beam() {
  testing::Cantilever beam;
  beam.n_section = 2;
  beam.n_length = 20;
  beam.material.model = MaterialModel::LinearElastic;
  beam.material.poisson_ratio = 0.3;
  return beam;
}

enum class Root { Clamped, Elastic };

Model cantilever(const testing::Cantilever& beam, Root root, ElasticSupportParameters p, double alpha = 0.0) {
  ModelOptions options;
  options.rayleigh.alpha = alpha;
  Model model(beam.mesh(), {BlockSettings{beam.material, {}, {}}}, options);
  const auto face = nodes_at(model.mesh(), 0, 0.0);
  if (root == Root::Clamped)
    model.fix_nodes(face);
  else
    model.add_elastic_support(ElasticSupport(model.mesh(), face, support_weights(model.mesh(), face), p, "root"));
  return model;
}

// Static tip deflection under an end load P (consistent tip-face loads), by dynamic
// relaxation (alpha damping) over 12 periods of the slowest mode `omega`.
double static_tip_deflection(Model& model, const testing::Cantilever& beam, double load, double omega) {
  const auto tip = nodes_at(model.mesh(), 0, beam.length);
  double weight_sum = 0.0;
  std::vector<double> weights;
  for (Index i : tip) {
    const bool edge_y = std::abs(std::abs(model.mesh().y[i]) - beam.side / 2) < 1e-9;
    const bool edge_z = std::abs(std::abs(model.mesh().z[i]) - beam.side / 2) < 1e-9;
    weights.push_back((edge_y ? 0.5 : 1.0) * (edge_z ? 0.5 : 1.0));
    weight_sum += weights.back();
  }
  for (std::size_t k = 0; k < tip.size(); ++k) model.applied_forces()[1][tip[k]] = load * weights[k] / weight_sum;
  model.initialize();
  model.run_until(12.0 * 2 * kPi / omega);
  double deflection = 0.0;
  for (Index i : tip) deflection += model.displacement(i)[1] / static_cast<double>(tip.size());
  return deflection;
}

TEST(ElasticSupport, RootSpringsAddPL2OverKrotAndPOverKToTheTipDeflection) {
  const testing::Cantilever beam = slender_beam();
  const double EI = beam.material.youngs_modulus * beam.second_moment(), L = beam.length;
  const double load = 0.2 * 3 * EI * 0.005 / std::pow(L, 3);  // 1 mm tip deflection when clamped
  // Root springs that each add a share of the clamped bending deflection P L^3 / 3EI:
  // the rotation as much again, the translation a fifth.
  ElasticSupportParameters sprung{5.0 * 3 * EI / std::pow(L, 3), 3 * EI / L, 0.0, 0.0};
  ElasticSupportParameters stiff{100 * sprung.stiffness, 100 * sprung.rotational_stiffness, 0.0, 0.0};
  const double w_clamped = 2 * kPi * beam.euler_bernoulli_frequency();
  Model clamped = cantilever(beam, Root::Clamped, {}, 2.0 * w_clamped);
  Model rigid_coupling = cantilever(beam, Root::Elastic, stiff, 2.0 * w_clamped);
  // The sprung beam's first mode is about 0.55 of the clamped one (its frequency
  // equation): damp near it critically.
  Model elastic = cantilever(beam, Root::Elastic, sprung, 2.0 * 0.55 * w_clamped);
  const double d_clamped = static_tip_deflection(clamped, beam, load, w_clamped);
  const double d_stiff = static_tip_deflection(rigid_coupling, beam, load, w_clamped);
  const double d_elastic = static_tip_deflection(elastic, beam, load, 0.55 * w_clamped);
  const double expected = load * L * L / sprung.rotational_stiffness + load / sprung.stiffness;
  // Against the stiff coupling (the same root face, free to warp): the springs add a
  // rigid motion only, exactly the closed form's terms.
  // (The stiff coupling's own springs add a hundredth of the sprung ones' share.)
  std::printf("tip: clamped %.6g, stiff coupling %.6g, sprung %.6g m; closed-form addition %.6g m\n", d_clamped,
              d_stiff, d_elastic, expected);
  EXPECT_NEAR((d_elastic - d_stiff) / (0.99 * expected), 1.0, 0.01)
      << "sprung " << d_elastic << " m, stiff coupling " << d_stiff << " m, closed form +" << expected << " m";
  // Against the clamp: the coupling also lets the root face warp (a few % of the bending
  // deflection, here about 3% of the springs' addition).
  EXPECT_NEAR((d_elastic - d_clamped) / expected, 1.0, 0.05) << "clamped " << d_clamped << " m";
  EXPECT_NEAR(d_clamped / beam.euler_bernoulli_tip_deflection(load), 1.0, 0.05);
  EXPECT_GT(rigid_coupling.support_frequency(), 0.0);
}

// Euler-Bernoulli cantilever with a rotational spring k_r at the root (w = 0,
// EI w'' = k_r w' at x = 0; free at L): with w = A ch + B sh + C c + D s (beta x),
// C = -A and the three remaining conditions give det = 0 for lambda = beta L:
//   | -2 lambda / R   1    1 |
//   | ch + c         sh   -s |    R = k_r L / EI   (R -> infinity: 2 (1 + cos cosh) = 0)
//   | sh - s         ch   -c |
double rotational_spring_root_lambda(double R) {
  const auto det = [R](double l) {
    const double ch = std::cosh(l), sh = std::sinh(l), c = std::cos(l), s = std::sin(l);
    const double a = -2 * l / R;
    return a * (sh * -c - -s * ch) - 1.0 * ((ch + c) * -c - -s * (sh - s)) + 1.0 * ((ch + c) * ch - sh * (sh - s));
  };
  double lo = 1e-6, hi = 1.8751040687;  // below the clamped root; det changes sign once
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (std::signbit(det(mid)) == std::signbit(det(lo)) ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// Period of the first bending mode from an initial velocity in (about) its shape,
// undamped: the mean spacing of the tip's downward zero crossings.
double first_period(Model& model, const testing::Cantilever& beam, double expected_period) {
  for (Index i = 0; i < model.num_nodes(); ++i) {
    const double s = model.mesh().x[i] / beam.length;
    if (model.fixed_mask()[i] == 0) model.set_initial_velocity(i, Vec3(0.0, 0.01 * s * s, 0.0));
  }
  model.initialize();
  const auto tip = nodes_at(model.mesh(), 0, beam.length);
  std::vector<double> t, y;
  while (model.time() < 4.3 * expected_period) {
    model.step(model.stable_time_step());
    double u = 0.0;
    for (Index i : tip) u += model.displacement(i)[1];
    t.push_back(model.time());
    y.push_back(u);
  }
  // Downward zero crossings of the first mode, with hysteresis (the next one counts
  // only after the tip has been above half the amplitude again): the higher modes'
  // ripples cannot add crossings.
  const double amplitude = *std::max_element(y.begin(), y.end());
  std::vector<double> crossings;
  bool armed = false;
  for (std::size_t k = 1; k < y.size(); ++k) {
    if (y[k] > 0.5 * amplitude) armed = true;
    if (armed && y[k - 1] > 0.0 && y[k] <= 0.0) {
      crossings.push_back(t[k - 1] + (t[k] - t[k - 1]) * y[k - 1] / (y[k - 1] - y[k]));
      armed = false;
    }
  }
  EXPECT_GE(crossings.size(), 3u);
  if (crossings.size() < 2) return 0.0;
  return (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
}

TEST(ElasticSupport, FirstFrequencyFollowsTheRotationalSpringRootEquation) {
  const testing::Cantilever beam = slender_beam();
  const double EI = beam.material.youngs_modulus * beam.second_moment(), L = beam.length;
  const double R = 3.0;  // k_rot = 3 EI / L: the root rotation doubles the static deflection
  // Translation held by a spring far stiffer than the beam (P / k = 1e-4 P L^3 / 3EI).
  const ElasticSupportParameters p{1e4 * 3 * EI / std::pow(L, 3), R * EI / L, 0.0, 0.0};
  const double f_clamped_eb = beam.euler_bernoulli_frequency();
  Model clamped = cantilever(beam, Root::Clamped, {});
  Model elastic = cantilever(beam, Root::Elastic, p);
  const double lambda = rotational_spring_root_lambda(R);
  const double ratio = std::pow(lambda / 1.8751040687, 2);
  const double T_clamped = first_period(clamped, beam, 1.0 / f_clamped_eb);
  const double T_elastic = first_period(elastic, beam, 1.0 / (ratio * f_clamped_eb));
  std::printf("f1: clamped %.5g Hz (Euler-Bernoulli %.5g), sprung %.5g Hz; ratio %.5f, closed form %.5f\n",
              1 / T_clamped, f_clamped_eb, 1 / T_elastic, T_clamped / T_elastic, ratio);
  EXPECT_NEAR((T_clamped / T_elastic) / ratio, 1.0, 0.02)
      << "lambda " << lambda << ", f ratio closed form " << ratio << ", FE " << T_clamped / T_elastic;
}

TEST(ElasticSupport, VeryStiffSupportStaysStableAndTheBalanceCloses) {
  const testing::Cantilever beam = slender_beam();
  // Springs and dashpots far stiffer than the beam's own root (a clamp that hardly
  // gives): without their frequency in the step, the step would be ~7 times too long.
  const ElasticSupportParameters p{1e8, 1e4, 50.0, 0.005};
  Model model = cantilever(beam, Root::Elastic, p);
  for (Index i = 0; i < model.num_nodes(); ++i) {
    const double s = model.mesh().x[i] / beam.length;
    model.set_initial_velocity(i, Vec3(0.0, 0.05 * s * s, 0.02 * s));
  }
  model.initialize();
  EXPECT_GT(model.support_frequency() * model.stable_time_step() / model.options().time_step_scale, 1.0);
  for (int k = 0; k < 20000; ++k) model.step(model.stable_time_step());
  const EnergyReport& E = model.energies();
  EXPECT_TRUE(std::isfinite(E.kinetic));
  EXPECT_GT(E.damping, 0.0) << "the dashpots dissipate";
  std::printf("stiff support: w_s dt / a = %.3g, balance %.3g, damping %.3g J of %.3g J\n",
              model.support_frequency() * model.stable_time_step() / model.options().time_step_scale,
              E.relative_balance_error(), E.damping, E.initial_total);
  EXPECT_LT(E.relative_balance_error(), 2e-3) << "balance error " << E.balance_error() << " J, peak " << E.peak;
}

TEST(ElasticSupport, SpringEnergyIsCountedInTheBalance) {
  const testing::Cantilever beam = slender_beam();
  const double EI = beam.material.youngs_modulus * beam.second_moment(), L = beam.length;
  const ElasticSupportParameters p{5.0 * 3 * EI / std::pow(L, 3), 3 * EI / L, 0.02, 2e-5};
  Model model = cantilever(beam, Root::Elastic, p);
  for (Index i = 0; i < model.num_nodes(); ++i) model.set_initial_velocity(i, Vec3(0.0, 0.05, 0.0));
  model.initialize();
  double largest_internal = 0.0;
  while (model.time() < 0.3) {
    model.step(model.stable_time_step());
    largest_internal = std::max(largest_internal, model.energies().internal);
  }
  const EnergyReport& E = model.energies();
  // The body moves nearly rigidly on its springs: their energy is most of "internal".
  EXPECT_GT(largest_internal, 0.3 * E.initial_total);
  EXPECT_GT(E.damping, 0.1 * E.initial_total);
  std::printf("springs: largest internal %.3g J, damping %.3g J, initial %.3g J, balance %.3g\n", largest_internal,
              E.damping, E.initial_total, E.relative_balance_error());
  EXPECT_LT(E.relative_balance_error(), 2e-3) << "balance error " << E.balance_error() << " J";
}

TEST(ElasticSupport, BadParametersAndEmptySetsAreRefused) {
  const testing::Cantilever beam = slender_beam();
  const Mesh mesh = beam.mesh();
  const auto face = nodes_at(mesh, 0, 0.0);
  EXPECT_THROW(ElasticSupport(mesh, {}, {}, {}, "s"), InvalidParameter);
  try {
    ElasticSupport(mesh, face, support_weights(mesh, face), {-1.0, 0.0, 0.0, 0.0},
                   "fe_bodies.beam.constraints.elastic.0");
    FAIL();
  } catch (const InvalidParameter& e) {
    EXPECT_EQ(e.parameter(), "fe_bodies.beam.constraints.elastic.0.k_N_m");
  }
  // The root face's tributary areas sum to its area; corners carry a quarter of a
  // middle node's share.
  const std::vector<double> w = support_weights(mesh, face);
  double sum = 0.0;
  for (double wi : w) sum += wi;
  EXPECT_NEAR(sum, beam.side * beam.side, 1e-15);
}

}  // namespace
}  // namespace cosim::fe
