// The Prony series on the isochoric stress (fe/viscoelastic.hpp) against the closed
// forms of linear viscoelasticity: the relaxation modulus
//   G(t) / G0 = 1 - sum g_i (1 - exp(-t / tau_i)),
// and, for one term under harmonic strain at frequency w, the complex modulus
//   G' / G0 = 1 - g + g (w tau)^2 / (1 + (w tau)^2),  G'' / G0 = g w tau / (1 + (w tau)^2)
// (Ferry, Viscoelastic Properties of Polymers, 1980, ch. 3), with the dissipated energy
// per cycle pi G'' gamma0^2 per unit volume; then through the explicit solver (a bar
// held at 10% stretch, the energy balance of a ringing cantilever).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "beam_fixtures.hpp"
#include "fe/error.hpp"
#include "fe/mesh_generators.hpp"
#include "fe/model.hpp"
#include "fe/viscoelastic.hpp"

using namespace cosim::fe;
using cosim::fe::testing::Cantilever;
using cosim::fe::testing::local_maxima;
using cosim::fe::testing::nodes_at;

namespace {

constexpr double kPi = std::numbers::pi;

// A material point: the Neo-Hookean stress at F plus the series, advanced by `dt`.
struct MaterialPoint {
  MaterialParameters material;
  ViscoelasticStep step;
  std::vector<double> state;
  explicit MaterialPoint(MaterialParameters m)
      : material(std::move(m)),
        state(static_cast<std::size_t>(viscoelastic_state_size(static_cast<int>(material.prony.size()))), 0.0) {}
  // Kirchhoff stress at F (rate Fdot) at the end of a step of dt; returns the
  // dissipation power density through `power`.
  PointStress evaluate(const Mat3& F, const Mat3& Fdot, double dt, double* power = nullptr) {
    step.set(material.prony, material.shear_modulus(), material.bulk_modulus(), dt, true);
    const double J = F.determinant();
    PointStress s = neo_hookean_stress(F, J, material.shear_modulus(), material.bulk_modulus());
    const double iso = s.energy_density - neo_hookean_volumetric_energy(J, material.bulk_modulus());
    const double p = apply_prony_series(F, Fdot, iso, ViscoelasticPoint{&step, state.data()}, s);
    if (power) *power = p;
    return s;
  }
};

double relaxation_modulus(const std::vector<PronyTerm>& terms, double t) {
  double g = 1.0;
  for (const PronyTerm& term : terms) g -= term.g * (1.0 - std::exp(-t / term.tau));
  return g;
}

MaterialParameters two_term_rubber() {
  MaterialParameters m;  // E 6.1 MPa, nu 0.49, rho 1000
  m.prony = {{0.2, 0.01}, {0.3, 0.1}};
  return m;
}

}  // namespace

// Held at 10% isochoric stretch from t = 0: the stress deviator relaxes exactly as the
// relaxation modulus (the update is exact for a constant S0).
TEST(Viscoelastic, HeldStretchRelaxesAsThePronySeries) {
  MaterialPoint point(two_term_rubber());
  const double lambda = 1.1;
  Mat3 F = Mat3::Zero();
  F.diagonal() << lambda, 1.0 / std::sqrt(lambda), 1.0 / std::sqrt(lambda);
  const double mu = point.material.shear_modulus();
  const PointStress elastic = neo_hookean_stress(F, 1.0, mu, point.material.bulk_modulus());
  const double instantaneous = elastic.kirchhoff(0, 0) - elastic.kirchhoff(1, 1);
  const PointStress first = point.evaluate(F, Mat3::Zero(), 0.0);  // the sudden stretch
  EXPECT_NEAR((first.kirchhoff(0, 0) - first.kirchhoff(1, 1)) / instantaneous, 1.0, 1e-12);
  const double dt = 1e-4;
  for (int n = 1; n <= 5000; ++n) {
    const PointStress s = point.evaluate(F, Mat3::Zero(), dt);
    if (n % 500 == 0) {
      const double ratio = (s.kirchhoff(0, 0) - s.kirchhoff(1, 1)) / instantaneous;
      EXPECT_NEAR(ratio, relaxation_modulus(point.material.prony, n * dt), 1e-9) << "t = " << n * dt;
    }
  }
  // Long-term: (1 - sum g) of the instantaneous deviator; the energy too.
  const PointStress late = point.evaluate(F, Mat3::Zero(), 10.0);
  EXPECT_NEAR((late.kirchhoff(0, 0) - late.kirchhoff(1, 1)) / instantaneous, 0.5, 1e-9);
  EXPECT_NEAR(late.energy_density / elastic.energy_density, 0.5, 1e-6);
}

// Harmonic simple shear of amplitude 1e-4 at w tau = 0.5, 1, 2: the stress's in-phase
// and quadrature parts give G' and G'', and the dissipation over a cycle pi G'' gamma0^2.
TEST(Viscoelastic, HarmonicShearGivesTheLossFactorOfTheClosedForm) {
  for (double w_tau : {0.5, 1.0, 2.0}) {
    MaterialParameters m;
    const double g = 0.4, tau = 0.01;
    m.prony = {{g, tau}};
    MaterialPoint point(m);
    const double G0 = m.shear_modulus(), w = w_tau / tau, gamma0 = 1e-4;
    const double period = 2 * kPi / w;
    const int per_cycle = 4000;
    const double dt = period / per_cycle;
    point.evaluate(Mat3::Identity(), Mat3::Zero(), 0.0);
    double in_phase = 0.0, quadrature = 0.0, dissipated = 0.0;
    const int cycles = 8;  // the transient decays as exp(-t / tau): 8 cycles >> tau
    for (int n = 1; n <= cycles * per_cycle; ++n) {
      const double t = n * dt, t_mid = t - 0.5 * dt;
      Mat3 F = Mat3::Identity(), Fdot = Mat3::Zero();
      F(0, 1) = gamma0 * std::sin(w * t);
      Fdot(0, 1) = gamma0 * w * std::cos(w * t_mid);  // the solver's half-step rate
      double power = 0.0;
      const PointStress s = point.evaluate(F, Fdot, dt, &power);
      if (n > (cycles - 1) * per_cycle) {  // the last cycle: Fourier coefficients and the dissipation
        in_phase += s.kirchhoff(0, 1) * std::sin(w * t) * 2.0 / per_cycle;
        quadrature += s.kirchhoff(0, 1) * std::cos(w * t) * 2.0 / per_cycle;
        dissipated += power * dt;
      }
    }
    const double storage = G0 * (1 - g + g * w_tau * w_tau / (1 + w_tau * w_tau));
    const double loss = G0 * g * w_tau / (1 + w_tau * w_tau);
    EXPECT_NEAR(in_phase / gamma0 / storage, 1.0, 0.01) << "w tau " << w_tau;
    EXPECT_NEAR(quadrature / gamma0 / loss, 1.0, 0.01) << "w tau " << w_tau;
    EXPECT_NEAR(dissipated / (kPi * loss * gamma0 * gamma0), 1.0, 0.02) << "w tau " << w_tau;
  }
}

// A 10 x 2 x 2 mm bar of rubber pulled to 10% stretch (its ends fixed axially, free
// laterally) in 1 ms and held: the axial reaction relaxes as the relaxation modulus
// (within 1%: the volumetric part, kappa = 50 mu, does not relax), and the energy
// balance holds with the dissipation booked.
TEST(Viscoelastic, BarHeldAtTenPercentStretchRelaxesInTheSolver) {
  BoxMeshSpec spec;
  spec.lx = 0.01, spec.ly = 0.002, spec.lz = 0.002;
  spec.nx = 10, spec.ny = 2, spec.nz = 2;
  MaterialParameters m = two_term_rubber();
  ModelOptions options;
  options.rayleigh.alpha = 2000.0;  // settles the axial waves (period ~0.2 ms) in a few ms
  Model model(make_box_mesh(spec), {BlockSettings{m, {}, {}}}, options);
  const std::vector<Index> left = nodes_at(model.mesh(), 0, 0.0), right = nodes_at(model.mesh(), 0, 0.01);
  model.fix_nodes(left, 1u);
  model.fix_nodes(nodes_at(model.mesh(), 1, 0.0), 2u);  // symmetry planes y = 0, z = 0: no rigid motion
  model.fix_nodes(nodes_at(model.mesh(), 2, 0.0), 4u);
  const double ramp = 1e-3, stretch = 0.1;
  model.prescribe_motion(right, [&](double t) {
    RigidPose pose;
    pose.translation = Vec3(0.01 * stretch * std::min(1.0, t / ramp), 0.0, 0.0);
    return pose;
  });
  model.initialize();
  auto reaction = [&] {
    double f = 0.0;
    for (Index i : left) f += model.internal_forces()[0][i];
    return -f;
  };
  // Reaction at the end of the ramp (plus the settling), then at times after it
  // against the ramp's closed form R(t) = (1/t_r) int_0^t_r G(t - s) ds.
  auto ramp_response = [&](double t) {
    double r = 1.0;
    for (const PronyTerm& term : m.prony)
      r -= term.g * (1.0 - term.tau / ramp * (std::exp(-(t - ramp) / term.tau) - std::exp(-t / term.tau)));
    return r;
  };
  // The elastic (instantaneous) reaction at the same stretch, from an identical bar
  // without the series.
  MaterialParameters elastic_material;
  Model elastic(make_box_mesh(spec), {BlockSettings{elastic_material, {}, {}}}, options);
  elastic.fix_nodes(left, 1u);
  elastic.fix_nodes(nodes_at(elastic.mesh(), 1, 0.0), 2u);
  elastic.fix_nodes(nodes_at(elastic.mesh(), 2, 0.0), 4u);
  elastic.prescribe_motion(right, [&](double t) {
    RigidPose pose;
    pose.translation = Vec3(0.01 * stretch * std::min(1.0, t / ramp), 0.0, 0.0);
    return pose;
  });
  elastic.initialize();
  elastic.run_until(0.02);
  double elastic_force = 0.0;
  for (Index i : left) elastic_force -= elastic.internal_forces()[0][i];
  ASSERT_GT(elastic_force, 0.0);
  for (double t : {0.01, 0.03, 0.1, 0.3}) {
    model.run_until(t);
    EXPECT_NEAR(reaction() / elastic_force, ramp_response(t), 0.01) << "t = " << t;
  }
  const EnergyReport& e = model.energies();
  EXPECT_LT(e.relative_balance_error(), 1e-3);
  EXPECT_GT(e.damping, 0.0);
}

// The step estimate's and any other evaluation between steps read the state without
// advancing it: evaluating twice gives the same forces.
TEST(Viscoelastic, EvaluationsBetweenStepsDoNotAdvanceTheState) {
  Cantilever beam;
  beam.n_length = 10, beam.n_section = 2;
  beam.material.prony = {{0.3, 1e-4}};
  Model model(beam.mesh(), {BlockSettings{beam.material, {}, {}}});
  model.fix_nodes(nodes_at(model.mesh(), 0, 0.0));
  for (Index i : nodes_at(model.mesh(), 0, beam.length)) model.set_initial_velocity(i, Vec3(0, 0.5, 0));
  model.initialize();
  model.run_until(2e-3);
  const std::array<std::vector<double>, 3> before = model.internal_forces();
  model.compute_internal_forces();
  model.compute_internal_forces();
  EXPECT_EQ(model.internal_forces(), before);
}

// A cantilever ringing with a Prony term dissipates (the amplitude decays) and keeps
// the energy balance: kinetic + internal (branches included) + dissipated = initial.
TEST(Viscoelastic, RingingCantileverDecaysAndKeepsTheEnergyBalance) {
  Cantilever beam;
  beam.n_length = 20, beam.n_section = 2;
  beam.material.prony = {{0.2, 0.005}};
  Model model(beam.mesh(), {BlockSettings{beam.material, {}, {}}});
  model.fix_nodes(nodes_at(model.mesh(), 0, 0.0));
  for (Index i = 0; i < model.num_nodes(); ++i)
    model.set_initial_velocity(i, Vec3(0, 0.2 * beam.mode_shape(model.mesh().x[i]) / 2.0, 0));
  model.initialize();
  const double initial = model.energies().kinetic;
  model.run_until(0.2);  // about 2.5 periods of mode 1
  const EnergyReport& e = model.energies();
  EXPECT_LT(e.relative_balance_error(), 1e-3);
  EXPECT_GT(e.damping, 0.05 * initial);  // zeta ~ g w tau / 2 / (1 + (w tau)^2) ~ 0.03 at 12 Hz
  EXPECT_LT(e.kinetic + e.internal, initial);
}

TEST(Viscoelastic, SeriesIsValidated) {
  MaterialParameters m;
  m.prony = {{0.6, 0.1}, {0.5, 0.01}};
  EXPECT_THROW(m.validate(), InvalidParameter);  // sum g >= 1
  m.prony = {{0.2, 0.0}};
  EXPECT_THROW(m.validate(), InvalidParameter);  // tau = 0
  m.prony = {{0.2, 0.1}};
  EXPECT_NO_THROW(m.validate());
  m.model = MaterialModel::LinearElastic;
  EXPECT_THROW(m.validate(), InvalidParameter);  // needs a hyperelastic law
  try {
    MaterialParameters bad;
    bad.prony = {{0.2, 0.1}, {-0.1, 0.1}};
    bad.validate("fe_bodies[beam].material");
    FAIL();
  } catch (const InvalidParameter& e) {
    EXPECT_NE(std::string(e.what()).find("fe_bodies[beam].material.prony[1].g"), std::string::npos) << e.what();
  }
}
