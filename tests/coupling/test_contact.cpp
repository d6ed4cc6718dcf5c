// Narrow phase and penalty contact: closest points, LS-DYNA SOFT=0 stiffness, a block
// carrying its weight on a rigid plane, the contact work over an impact cycle (zero
// without damping, dissipative with it), and Hertz indentation by a rigid sphere.
#include "coupling/contact.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <numbers>
#include <random>

#include "coupling/cosimulation.hpp"
#include "tests/coupling/contact_fixtures.hpp"
#include "tests/coupling/simple_rigid.hpp"

using namespace cosim;
using namespace cosim::coupling;
using namespace cosim::coupling::testing;

// Ericson's closest point: no sampled point of the triangle is closer, and the
// weights are a convex combination.
TEST(Contact, ClosestPointOnTriangleBeatsDenseSampling) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const Vec3 a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng)), c(u(rng), u(rng), u(rng));
    const Vec3 p = 2.0 * Vec3(u(rng), u(rng), u(rng));
    const Vec3 w = closest_point_barycentric(p, a, b, c);
    ASSERT_NEAR(w.sum(), 1.0, 1e-12);
    ASSERT_GE(w.minCoeff(), -1e-12);
    const double d = (p - (w[0] * a + w[1] * b + w[2] * c)).norm();
    const int n = 60;
    double best = std::numeric_limits<double>::infinity();
    for (int i = 0; i <= n; ++i)
      for (int j = 0; i + j <= n; ++j) {
        const double s = double(i) / n, t = double(j) / n;
        best = std::min(best, (p - ((1 - s - t) * a + s * b + t * c)).norm());
      }
    ASSERT_LE(d, best + 1e-12) << "trial " << trial;
    ASSERT_GE(d, best - 0.05) << "trial " << trial;  // sampling resolution
  }
}

// k = f_s K A^2 / V per node on a flat face (LS-DYNA SOFT = 0): an interior node of the
// bottom face carries K h (cubes of side h, over f_s), an edge node half, a corner a
// quarter (its projected tributary area); faces facing away do not count.
TEST(Contact, NodeStiffnessIsTheSoft0SegmentStiffnessTimesTributaryShare) {
  const double h = 0.005;
  fe::Model model(block_mesh(3 * h, 3 * h, 2 * h, 3, 3, 2), {fe::BlockSettings{rubber(), {}, {}}});
  model.initialize();
  const ContactSurface surface(model);
  const double K = rubber().bulk_modulus();
  const Vec3 up = Vec3::UnitZ();  // a master below the block: its outward normal is +z
  auto node = [](int i, int j, int k) { return static_cast<fe::Index>(i + 4 * (j + 4 * k)); };
  const auto& x = model.positions();
  auto k_of = [&](fe::Index n) { return surface.node_area_and_stiffness(surface.local_node(n), up, x); };
  EXPECT_NEAR(k_of(node(1, 1, 0)).second / (K * h), 1.0, 1e-12);
  EXPECT_NEAR(k_of(node(1, 1, 0)).first / (h * h), 1.0, 1e-12);
  EXPECT_NEAR(k_of(node(0, 1, 0)).second / (K * h), 0.5, 1e-12);
  EXPECT_NEAR(k_of(node(0, 0, 0)).second / (K * h), 0.25, 1e-12);
  EXPECT_EQ(surface.local_node(node(1, 1, 1)), -1);  // interior node
  EXPECT_NEAR(surface.face_pressure_stiffness(0) * h / K, 1.0, 1e-12);
}

namespace {

// A rubber block (lx x ly x lz) resting on / thrown at a static rigid plane z = 0.
struct BlockOnPlane {
  double lx = 0.02, ly = 0.02, lz = 0.01;
  int nx = 4, ny = 4, nz = 2;
  double lift = 0.0;  // initial height of the block's bottom (m)
  fe::ModelOptions fe_options;
  ContactParameters contact;
  double max_dt = 1.0;
  ContactTimeStepLimit limit = ContactTimeStepLimit::Off;
  std::unique_ptr<fe::Model> model;
  SimpleRigidSystem rigid;
  std::unique_ptr<CoSimulation> sim;

  void build(const fe::MaterialParameters& m, const Vec3& velocity = Vec3::Zero()) {
    model = std::make_unique<fe::Model>(block_mesh(lx, ly, lz, nx, ny, nz, {-lx / 2, -ly / 2, lift}),
                                        std::vector<fe::BlockSettings>{fe::BlockSettings{m, {}, {}}}, fe_options);
    for (fe::Index i = 0; i < model->num_nodes(); ++i) model->set_initial_velocity(i, velocity);
    rigid.add_static("ground", PlaneShape{0.2, 0.05}, Pose{});
    CoSimulationOptions so;
    so.max_time_step = max_dt;
    so.contact_time_step_limit = limit;
    sim = std::make_unique<CoSimulation>(so);
    sim->set_rigid_system(rigid);
    const int body = sim->add_fe_body(*model, {"block"});
    ContactPairDefinition d;
    d.name = "block-ground";
    d.a = BodyRef::fe(body);
    d.b = BodyRef::rigid(0);
    d.parameters = contact;
    sim->add_contact(d);
    sim->initialize();
  }
  double mass() const { return model->total_mass(); }
};

}  // namespace

// Under gravity, with contact damping zeta_c = 0.5 and mild mass damping, the block
// settles: the contact carries m g within 0.2%, the penetration is m g h / (f_s K A)
// within 3% (the penalty layer's pressure stiffness f_s K / h). (That the contact step
// is stable is checked by the energy balance of StepStability tests, not by
// re-deriving its formula.) Linear elastic, nu = 0.3, so that the block is stiffer than
// the penalty layer and presses evenly (a rubber block, nu = 0.49, sags: its centre
// penetrates 15% more than the mean).
TEST(Contact, BlockOnRigidPlaneCarriesItsWeight) {
  BlockOnPlane s;
  s.fe_options.gravity = Vec3(0, 0, -9.81);
  s.fe_options.rayleigh.alpha = 300.0;
  s.contact.damping_ratio = 0.5;
  s.contact.friction = {0.0, 0.0, 0.0};
  const fe::MaterialParameters m = material(fe::MaterialModel::LinearElastic, 6.1e6, 0.3, 1000.0);
  s.build(m);
  s.sim->run_until(0.03);
  const ContactPairOutput& out = s.sim->pair_outputs()[0];
  const double weight = s.mass() * 9.81;
  EXPECT_EQ(out.active, 25);  // 5 x 5 bottom nodes
  EXPECT_NEAR(out.normal_force / weight, 1.0, 2e-3);
  EXPECT_NEAR(out.force_on_a.z() / weight, 1.0, 2e-3);
  const double h = s.lz / s.nz, area = s.lx * s.ly, K = m.bulk_modulus();
  const double expected_gap = weight * h / (s.contact.penalty_scale * K * area);
  EXPECT_NEAR(out.max_penetration / expected_gap, 1.0, 0.03)
      << "penetration " << out.max_penetration << " m, uniform-pressure value " << expected_gap;
  RecordProperty("normal_over_weight", std::to_string(out.normal_force / weight));
  RecordProperty("penetration_over_uniform", std::to_string(out.max_penetration / expected_gap));
}

// The contact step limit includes the dashpot (contact_critical_step): a rubber block
// set down on the rigid plane under gravity, penalty scale 10 (the contact stiffer
// than the elements, so the contact limit binds), damping ratio 0.5, the scenes'
// Combined limit, 1e4 steps. It settles and stays down (all 25 bottom nodes in
// contact), its energies stay at the m g delta level (peak 2.5e-9 J) and the balance
// error stays within 5% of that peak (measured 2.6%, from the first-contact
// transient; it does not grow). With the undamped limit 2 / w (before the fix) the
// step was 1/0.618 times too long for the dashpot: the block was thrown off, the
// peak energy grew to 0.9 J and the balance error to 68%.
TEST(Contact, DampedStiffContactStepKeepsEnergyBalance) {
  BlockOnPlane s;
  s.limit = ContactTimeStepLimit::Combined;
  s.fe_options.gravity = Vec3(0, 0, -9.81);
  s.contact.penalty_scale = 10.0;
  s.contact.damping_ratio = 0.5;
  s.contact.friction = {0.4, 0.3, 0.0};
  s.build(rubber());
  double worst = 0.0;
  int contact_steps = 0;
  for (int n = 0; n < 10000; ++n) {
    s.sim->step();
    worst = std::max(worst, std::abs(s.sim->energies().balance_error()));
    contact_steps += s.sim->pair_outputs()[0].active > 0;
  }
  const double relative = worst / s.sim->energies().peak;
  RecordProperty("worst_balance_over_peak", std::to_string(relative));
  EXPECT_GT(contact_steps, 9900);  // a few steps of the first-contact transient open
  EXPECT_EQ(s.sim->pair_outputs()[0].active, 25);
  EXPECT_LT(s.sim->energies().peak, 1e-8);
  EXPECT_LT(relative, 0.05);
}

namespace {

struct BounceResult {
  double kinetic0, final_kinetic, final_total, work_on_fe, damping_work, balance, rebound_velocity;
  double initial_dt;  // the FE stable step at t = 0
};

// The block hits the plane at v0 and flies off; no gravity. `max_dt` caps the step.
BounceResult bounce(double damping_ratio, double max_dt = 1.0) {
  BlockOnPlane s;
  s.max_dt = max_dt;
  s.lx = s.ly = s.lz = 0.01;
  s.nx = s.ny = s.nz = 2;
  s.lift = 1e-4;
  s.fe_options.bulk_viscosity = {0.0, 0.0};  // no numerical dissipation: contact only
  s.contact.damping_ratio = damping_ratio;
  s.contact.friction = {0.0, 0.0, 0.0};
  const double v0 = 1.0;
  s.build(material(fe::MaterialModel::NeoHookean, 6.1e6, 0.45, 1000.0), Vec3(0, 0, -v0));
  const double initial_dt = s.model->stable_time_step();
  s.sim->run_until(2e-3);
  const CoSimEnergy& E = s.sim->energies();
  EXPECT_EQ(s.sim->pair_outputs()[0].active, 0) << "the block should have left the plane";
  BounceResult r;
  r.kinetic0 = 0.5 * s.mass() * v0 * v0;
  r.final_kinetic = E.fe_kinetic;
  r.final_total = E.fe_kinetic + E.fe_internal + E.fe_hourglass;
  r.work_on_fe = E.contact.work_on_fe;
  r.damping_work = E.contact.damping_work;
  r.balance = E.balance_error();
  r.rebound_velocity = centroid_velocity(*s.model).z();
  r.initial_dt = initial_dt;
  return r;
}

}  // namespace

// Frictionless, undamped impact: the contact forces give back the work they took up
// to the time discretisation error: within 0.1% of the impact energy at the stable
// step (measured 4.5e-4 with the assumed-strain hourglass form; 3e-3 with the former
// FB default, which then fell at second order, 4.7x and 3.4x per halving). Now the
// error falls 2.9x to the half step (asserted > 2x) and then changes sign (-8.7e-5 at
// the quarter step: another O(1e-4) term, the block's ringing at separation, is of
// the same size), so it is bounded at the finer steps instead of a ratio; the
// global balance closes to the same level and the block rebounds. With damping
// zeta_c = 0.3 the net work is negative, equals minus the damping dissipation, and
// the block leaves with less energy.
TEST(Contact, ImpactCycleWorkReturnsToZeroWithoutDampingAndIsDissipativeWithIt) {
  const BounceResult elastic = bounce(0.0);
  EXPECT_LT(std::abs(elastic.work_on_fe), 1e-3 * elastic.kinetic0) << "net contact work " << elastic.work_on_fe;
  EXPECT_NEAR(elastic.final_total / elastic.kinetic0, 1.0, 5e-3);
  EXPECT_LT(std::abs(elastic.balance), 5e-3 * elastic.kinetic0);
  EXPECT_GT(elastic.rebound_velocity, 0.5);
  // Halve and quarter the step the stable-step rule chose.
  const BounceResult half = bounce(0.0, 0.5 * elastic.initial_dt), quarter = bounce(0.0, 0.25 * elastic.initial_dt);
  EXPECT_GT(std::abs(elastic.work_on_fe) / std::abs(half.work_on_fe), 2.0);
  EXPECT_LT(std::abs(half.work_on_fe), 2.5e-4 * half.kinetic0);
  EXPECT_LT(std::abs(quarter.work_on_fe), 2.5e-4 * quarter.kinetic0);
  RecordProperty("net_work_over_ke", std::to_string(elastic.work_on_fe / elastic.kinetic0) + " " +
                                         std::to_string(half.work_on_fe / half.kinetic0) + " " +
                                         std::to_string(quarter.work_on_fe / quarter.kinetic0));

  const BounceResult damped = bounce(0.3);
  EXPECT_LT(damped.work_on_fe, -0.05 * damped.kinetic0) << "damping should take a clear share";
  EXPECT_GT(damped.damping_work, 0.0);
  EXPECT_NEAR(damped.work_on_fe, -damped.damping_work, 5e-3 * damped.kinetic0);
  EXPECT_LT(damped.final_total, damped.kinetic0);
  EXPECT_LT(std::abs(damped.balance), 5e-3 * damped.kinetic0);
  RecordProperty("damped_work_over_ke", std::to_string(damped.work_on_fe / damped.kinetic0));
}

namespace {

struct HertzResult {
  double fitted_over_hertz;  // C / ((4/3) E* sqrt(R)) of the fit F = C d^(3/2)
  double max_penetration_over_d;
  std::int64_t steps;
  double seconds;
};

// A rigid sphere (R = 10 mm) pressed slowly to d_max = 0.1 mm into a linear-elastic
// block (E 6.1 MPa, nu 0.3): a quarter model of L x L x L with symmetry planes x = 0,
// y = 0 (fix_nodes component masks), bottom clamped, n^3 hexes graded geometrically
// from h0 at the contact to the far faces. Penalty scale f_s = 10 keeps the penalty
// layer under 2% of d (at f_s = 1 it is 8%, softening F by 12%), with the Combined
// contact step limit; approach damping zeta_c = 0.3 and mass damping quiet the
// nodes that enter contact. F = 4 x the reaction on the sphere.
HertzResult hertz_indentation(int n, double h0, double L, double ramp_time) {
  const auto start = std::chrono::steady_clock::now();
  const double R = 0.01, d_max = 1e-4;
  fe::Mesh mesh = block_mesh(1.0, 1.0, 1.0, n, n, n, {0.0, 0.0, -1.0});
  // Geometric grading s -> L (r^(s n) - 1) / (r^n - 1), first element h0.
  double lo = 1.0 + 1e-9, hi = 2.0;
  for (int it = 0; it < 200; ++it) {
    const double r = 0.5 * (lo + hi);
    (h0 * (std::pow(r, n) - 1) / (r - 1) > L ? hi : lo) = r;
  }
  const double r = 0.5 * (lo + hi);
  auto grade = [&](double s) { return L * (std::pow(r, s * n) - 1) / (std::pow(r, n) - 1); };
  for (fe::Index i = 0; i < mesh.num_nodes(); ++i) {
    mesh.x[i] = grade(mesh.x[i]);
    mesh.y[i] = grade(mesh.y[i]);
    mesh.z[i] = -grade(-mesh.z[i]);
  }
  const fe::MaterialParameters m = material(fe::MaterialModel::LinearElastic, 6.1e6, 0.3, 1000.0);
  fe::ModelOptions options;
  options.rayleigh.alpha = 3000.0;
  fe::Model model(mesh, {fe::BlockSettings{m, {}, {}}}, options);
  std::vector<fe::Index> x0, y0, bottom;
  for (fe::Index i = 0; i < mesh.num_nodes(); ++i) {
    if (mesh.x[i] == 0.0) x0.push_back(i);
    if (mesh.y[i] == 0.0) y0.push_back(i);
    if (std::abs(mesh.z[i] + L) < 1e-12) bottom.push_back(i);
  }
  model.fix_nodes(x0, 1u);
  model.fix_nodes(y0, 2u);
  model.fix_nodes(bottom, 7u);
  SimpleRigidSystem rigid;
  Pose p0;
  p0.translation = Vec3(0, 0, R);  // touching the block's top at the origin
  rigid.add_kinematic("sphere", SphereShape{R},
                      translating_motion(
                          p0, [=](double t) { return Vec3(0, 0, -d_max * std::min(t / ramp_time, 1.0)); },
                          [=](double t) { return Vec3(0, 0, t < ramp_time ? -d_max / ramp_time : 0.0); }));
  CoSimulationOptions so;
  so.contact_time_step_limit = ContactTimeStepLimit::Combined;
  CoSimulation sim(so);
  sim.set_rigid_system(rigid);
  const int body = sim.add_fe_body(model);
  ContactPairDefinition d;
  d.a = BodyRef::fe(body);
  d.b = BodyRef::rigid(0);
  d.parameters.penalty_scale = 10.0;
  d.parameters.damping_ratio = 0.3;
  d.parameters.friction = {0.0, 0.0, 0.0};
  sim.add_contact(d);
  sim.initialize();
  // Least-squares F = C d^(3/2) over 0.3 d_max <= d <= d_max (averages the small
  // dynamic ripple of nodes entering contact).
  double sxy = 0.0, sxx = 0.0, worst_penetration = 0.0;
  while (sim.time() < ramp_time) {
    sim.step();
    const double depth = d_max * std::min(sim.time() / ramp_time, 1.0);
    if (depth < 0.3 * d_max) continue;
    const ContactPairOutput& out = sim.pair_outputs()[0];
    const double F = -4.0 * out.force_on_a.z(), x = std::pow(depth, 1.5);
    sxy += x * F;
    sxx += x * x;
    worst_penetration = std::max(worst_penetration, out.max_penetration / depth);
  }
  const double e_star = m.youngs_modulus / (1 - m.poisson_ratio * m.poisson_ratio);
  HertzResult out;
  out.fitted_over_hertz = sxy / sxx / (4.0 / 3.0 * e_star * std::sqrt(R));
  out.max_penetration_over_d = worst_penetration;
  out.steps = sim.step_count();
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace

// Hertz: F = (4/3) E* sqrt(R) d^(3/2), E* = E / (1 - nu^2), within 10% (16^3 hexes,
// h0 = 0.1 mm, contact radius sqrt(R d) = 0.55-1 mm, L = 25 mm; measured +8%: the
// mesh and the finite clamped depth both stiffen, the depth alone by about
// 1 + 0.88 a / L = 3.5% at a = 1 mm (Dimitriadis et al., Biophys. J. 82, 2002,
// bonded layer)).
TEST(Contact, RigidSphereIndentationFollowsHertz) {
  const HertzResult r = hertz_indentation(16, 1e-4, 0.025, 1.5e-3);
  RecordProperty("fit_over_hertz", std::to_string(r.fitted_over_hertz));
  RecordProperty("seconds", std::to_string(r.seconds));
  EXPECT_NEAR(r.fitted_over_hertz, 1.0, 0.10) << r.steps << " steps, " << r.seconds << " s";
  EXPECT_LT(r.max_penetration_over_d, 0.02);
}

// Finer (24^3 hexes, h0 = 0.07 mm): within 7% (measured about +5%, of which about
// 3.5% is the finite depth).
TEST(Contact, RigidSphereIndentationFollowsHertzFineMeshLong) {
  const HertzResult r = hertz_indentation(24, 7e-5, 0.025, 2e-3);
  RecordProperty("fit_over_hertz", std::to_string(r.fitted_over_hertz));
  RecordProperty("seconds", std::to_string(r.seconds));
  EXPECT_NEAR(r.fitted_over_hertz, 1.0, 0.07) << r.steps << " steps, " << r.seconds << " s";
  EXPECT_LT(r.max_penetration_over_d, 0.02);
}

TEST(Contact, InvalidParametersAreNamed) {
  ContactParameters p;
  p.penalty_scale = 0.0;
  try {
    p.validate("contact[x]");
    FAIL();
  } catch (const InvalidContactParameter& e) {
    EXPECT_EQ(e.parameter(), "contact[x].penalty_scale");
  }
  p = ContactParameters{};
  p.friction.dynamic_coefficient = 0.5;  // above mu_s = 0.4
  EXPECT_THROW(p.validate("c"), InvalidContactParameter);
}
