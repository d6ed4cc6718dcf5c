// Coulomb friction with static and dynamic coefficients: the stick/slip law on its
// own, then FE blocks on a rigid incline (stays for tan(theta) < mu_s, slides with
// a = g (sin(theta) - mu_d cos(theta)) above it), on a conveyor belt (follows a
// belt acceleration below mu_s g, slips at mu_d g above it), and a rubber pad put on
// a slope under sudden gravity (holds for mu_d < tan(theta) < mu_s, slides above).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "coupling/contact.hpp"
#include "tests/coupling/contact_fixtures.hpp"

using namespace cosim;
using namespace cosim::coupling;
using namespace cosim::coupling::testing;

namespace {
const FrictionLaw kPaperLaw{0.4, 0.3, 0.0};  // rubber on rubber, paper Sec. IV
}

// Below mu_s N the elastic stick spring carries the load; past it the contact slips
// at mu_d N along the trial direction. The breakaway step dissipates what the spring
// releases: D = (|F_old|^2 - |F|^2) / (2 k_t) - (F_old + F) / 2 . v dt (friction.hpp),
// here (16 - 9) / (2 k_t) + 3.5 N x 0.05 mm = 5.25e-4 J, more than mu_d N times the
// slip increment (4.5e-4 J, all that was booked before: the released spring energy
// was missing from the balance).
TEST(Friction, StickUpToStaticLimitThenSlipAtDynamicForce) {
  const double N = 10.0, kt = 1e4, dt = 1e-4;
  const Vec3 v(0.3, 0.4, 0.0);  // |v| = 0.5 m/s: one step loads the spring by 0.5 N
  TangentialState state;
  FrictionResult r = coulomb_friction_update(kPaperLaw, state, N, v, kt, dt);
  EXPECT_FALSE(r.state.slipping);
  EXPECT_TRUE(r.state.force.isApprox(-kt * dt * v, 1e-15));
  EXPECT_EQ(r.dissipated, 0.0);
  // Load until the trial force exceeds mu_s N = 4 N: 8 steps reach exactly 4 N (stick),
  // the 9th gives 4.5 N > 4 N: slip at mu_d N = 3 N.
  for (int i = 1; i < 8; ++i) r = coulomb_friction_update(kPaperLaw, r.state, N, v, kt, dt);
  EXPECT_FALSE(r.state.slipping);
  EXPECT_NEAR(r.state.force.norm(), 4.0, 1e-12);
  r = coulomb_friction_update(kPaperLaw, r.state, N, v, kt, dt);
  EXPECT_TRUE(r.state.slipping);
  EXPECT_NEAR(r.state.force.norm(), 3.0, 1e-12);
  EXPECT_TRUE(r.state.force.normalized().isApprox(-v.normalized(), 1e-12));
  EXPECT_NEAR(r.dissipated, (16.0 - 9.0) / (2 * kt) + 0.5 * (4.0 + 3.0) * 0.5 * dt, 1e-15);
  EXPECT_GT(r.dissipated, 3.0 * (4.5 - 3.0) / kt);  // more than the slip work alone
}

// A slipping contact faster than the stick spring resolves (k_t |v| dt = 1.5 N per
// step > (mu_s - mu_d) N = 1 N) stays at mu_d N and dissipates mu_d N |v| dt per
// step; it sticks again when the sliding reverses.
TEST(Friction, SlidingStaysAtDynamicForceAndResticksOnReversal) {
  const double N = 10.0, kt = 1e4, dt = 1e-4;
  const Vec3 v(1.5, 0.0, 0.0);
  TangentialState slipping{Vec3(-3.0, 0.0, 0.0), true};
  for (int i = 0; i < 20; ++i) {
    const FrictionResult r = coulomb_friction_update(kPaperLaw, slipping, N, v, kt, dt);
    ASSERT_TRUE(r.state.slipping);
    ASSERT_NEAR(r.state.force.x(), -3.0, 1e-12);
    ASSERT_NEAR(r.dissipated, 3.0 * 1.5 * dt, 1e-15);  // mu_d N |v| dt
    slipping = r.state;
  }
  const FrictionResult back = coulomb_friction_update(kPaperLaw, slipping, N, -0.1 * v, kt, dt);
  EXPECT_FALSE(back.state.slipping);
  EXPECT_NEAR(back.state.force.x(), -2.85, 1e-12);
  EXPECT_EQ(back.dissipated, 0.0);
}

// Return to sticking at rest (friction.hpp): a slipping contact that slides by less
// than the spring's range between the limits per step (0.5 N < 1 N) sticks and is
// held to mu_s N again: the load it then carries rises to 4 N before it slips. Under
// the old rule it stayed at mu_d N = 3 N forever (mu_s never recovered).
TEST(Friction, SlowSlipRecoversTheStaticLimit) {
  const double N = 10.0, kt = 1e4, dt = 1e-4;
  const Vec3 v(0.5, 0.0, 0.0);
  FrictionResult r{{Vec3(-3.0, 0.0, 0.0), true}, 0.0};
  r = coulomb_friction_update(kPaperLaw, r.state, N, v, kt, dt);
  EXPECT_FALSE(r.state.slipping);
  EXPECT_NEAR(r.state.force.x(), -3.5, 1e-12);
  r = coulomb_friction_update(kPaperLaw, r.state, N, v, kt, dt);
  EXPECT_FALSE(r.state.slipping);
  EXPECT_NEAR(r.state.force.x(), -4.0, 1e-12);
  r = coulomb_friction_update(kPaperLaw, r.state, N, v, kt, dt);
  EXPECT_TRUE(r.state.slipping);
  EXPECT_NEAR(r.state.force.x(), -3.0, 1e-12);
}

// Karnopp's stick band (friction.hpp): a contact slipping at 1 mm/s (< stick_speed
// 3 mm/s) is at rest: held to mu_s N and, when dragged past it, sliding at mu_s N
// (4 N), not mu_d N; at 5 mm/s it slides at mu_d N; with the band off (0) the slow
// slip falls back to the per-step rule and slides at mu_d N.
TEST(Friction, SlowSlipInsideTheStickBandFeelsTheStaticLimit) {
  const double N = 10.0, kt = 1e8, dt = 1e-4;  // k_t |v| dt = 10 N per step at 1 mm/s
  const TangentialState slipping{Vec3(-3.0, 0.0, 0.0), true};
  const FrictionResult slow = coulomb_friction_update(kPaperLaw, slipping, N, Vec3(1e-3, 0, 0), kt, dt);
  EXPECT_TRUE(slow.state.slipping);
  EXPECT_NEAR(slow.state.force.x(), -4.0, 1e-12);
  EXPECT_GT(slow.dissipated, 0.0);
  const FrictionResult fast = coulomb_friction_update(kPaperLaw, slipping, N, Vec3(5e-3, 0, 0), kt, dt);
  EXPECT_NEAR(fast.state.force.x(), -3.0, 1e-12);
  FrictionLaw no_band = kPaperLaw;
  no_band.stick_speed = 0.0;
  const FrictionResult off = coulomb_friction_update(no_band, slipping, N, Vec3(1e-3, 0, 0), kt, dt);
  EXPECT_NEAR(off.state.force.x(), -3.0, 1e-12);
  // A slow pull that the spring carries below mu_s N sticks.
  const FrictionResult held = coulomb_friction_update(kPaperLaw, slipping, N, Vec3(1e-6, 0, 0), kt, dt);
  EXPECT_FALSE(held.state.slipping);
  EXPECT_NEAR(held.state.force.x(), -3.01, 1e-12);
  no_band.stick_speed = -1.0;
  EXPECT_THROW(no_band.validate("f"), InvalidContactParameter);
}

// The two conventions for decay = 0 (friction.hpp): stick_slip slides at mu_d,
// lsdyna at mu = FS throughout (LS-DYNA: mu = FD + (FS - FD) exp(-DC |v|)).
TEST(Friction, DecayZeroMeansDynamicForStickSlipAndStaticForLsDyna) {
  FrictionLaw lsdyna = kPaperLaw;
  lsdyna.convention = FrictionConvention::LsDyna;
  EXPECT_DOUBLE_EQ(kPaperLaw.slip_coefficient(1.0), 0.3);
  EXPECT_DOUBLE_EQ(lsdyna.slip_coefficient(1.0), 0.4);
  const double N = 10.0, kt = 1e6, dt = 1e-3;
  const Vec3 v(1.0, 0.0, 0.0);
  const FrictionResult a = coulomb_friction_update(kPaperLaw, {}, N, v, kt, dt);
  const FrictionResult b = coulomb_friction_update(lsdyna, {}, N, v, kt, dt);
  EXPECT_TRUE(a.state.slipping && b.state.slipping);
  EXPECT_NEAR(a.state.force.norm(), 3.0, 1e-12);
  EXPECT_NEAR(b.state.force.norm(), 4.0, 1e-12);
  lsdyna.decay = 2.0;  // at |v| = 1 m/s: 0.3 + 0.1 exp(-2)
  const FrictionResult c = coulomb_friction_update(lsdyna, {}, N, v, kt, dt);
  EXPECT_NEAR(c.state.force.norm(), N * (0.3 + 0.1 * std::exp(-2.0)), 1e-12);
  EXPECT_EQ(parse_friction_convention("lsdyna", "p"), FrictionConvention::LsDyna);
  EXPECT_EQ(parse_friction_convention("stick_slip", "p"), FrictionConvention::StickSlip);
  EXPECT_THROW(parse_friction_convention("coulomb", "p"), InvalidContactParameter);
}

// The stored force turns with the spin about the normal (Rodrigues): a quarter turn
// about z takes x to y with the magnitude kept.
TEST(Friction, StoredForceTurnsWithTheSpinAboutTheNormal) {
  const Vec3 r = rotate_about_normal(Vec3(2.0, 0.0, 0.0), Vec3::UnitZ(), std::numbers::pi / 2);
  EXPECT_TRUE(r.isApprox(Vec3(0.0, 2.0, 0.0), 1e-14)) << r.transpose();
  EXPECT_EQ(rotate_about_normal(Vec3(1.0, 2.0, 0.0), Vec3::UnitZ(), 0.0), Vec3(1.0, 2.0, 0.0));
}

// LS-DYNA's decay: mu(v) = FD + (FS - FD) exp(-DC v) while slipping.
TEST(Friction, ExponentialDecayBetweenStaticAndDynamic) {
  const FrictionLaw law{0.4, 0.3, 5.0};
  EXPECT_DOUBLE_EQ(law.slip_coefficient(0.0), 0.4);
  EXPECT_NEAR(law.slip_coefficient(0.2), 0.3 + 0.1 * std::exp(-1.0), 1e-15);
  EXPECT_NEAR(law.slip_coefficient(100.0), 0.3, 1e-15);
  EXPECT_DOUBLE_EQ(kPaperLaw.slip_coefficient(0.7), 0.3);  // DC = 0: plain mu_d
  // A fast slip (trial far above the limit) uses mu(|v_t|).
  const FrictionResult r = coulomb_friction_update(law, {}, 10.0, Vec3(0.2, 0, 0), 1e6, 1e-3);
  EXPECT_TRUE(r.state.slipping);
  EXPECT_NEAR(r.state.force.norm(), 10.0 * law.slip_coefficient(0.2), 1e-12);
}

// The stored tangential force follows the tangent plane with its magnitude kept.
TEST(Friction, HistoryIsRotatedIntoTheCurrentTangentPlane) {
  const Vec3 f(1.0, 2.0, 0.0);
  const Vec3 n = Vec3(0.1, 0.0, 1.0).normalized();
  const Vec3 r = rotate_into_plane(f, n);
  EXPECT_NEAR(r.dot(n), 0.0, 1e-14);
  EXPECT_NEAR(r.norm(), f.norm(), 1e-14);
  EXPECT_EQ(rotate_into_plane(Vec3::Zero(), n), Vec3::Zero());
}

namespace {

// Blocks on a plane. For sliding, the paper's rubber block 20 x 20 x 4 mm (4 x 4 x 2
// hexes). For sticking, a stiff flat block 40 x 20 x 2 mm (8 x 4 x 1 hexes, E 1 GPa,
// nu = 0, rho 8000): a rubber block's contact edge slips on its own under load
// (Poisson expansion against the stick springs, nu = 0.49), and with mu_d < mu_s one
// slipped row can unzip the whole interface; a rigid-like block carries uniform
// traction, and with its tipping moment the local ratio peaks at
// tan(theta) / (1 - 3 tan(theta) H / W) = 0.369 < mu_s at tan(theta) = 0.35 (measured:
// tan(theta) = 0.38, where it is 0.403, slides).
struct BlockSpec {
  fe::MaterialParameters material = rubber();
  double lx = 0.02, ly = 0.02, lz = 0.004;
  int nx = 4, ny = 4, nz = 2;
  fe::Mesh mesh() const { return block_mesh(lx, ly, lz, nx, ny, nz, {-lx / 2, -ly / 2, 0.0}); }
  int bottom_nodes() const { return (nx + 1) * (ny + 1); }
};
BlockSpec stiff_flat_block() {
  BlockSpec b;
  b.material = material(fe::MaterialModel::LinearElastic, 1e9, 0.0, 8000.0);
  b.lx = 0.04;
  b.ly = 0.02;
  b.lz = 0.002;
  b.nx = 8;
  b.ny = 4;
  b.nz = 1;
  return b;
}

// Gravity of magnitude g is applied as nodal loads m_i g(t), tilted by theta(t) about
// y (the plane stays still, gravity rotates: equivalent to a plane inclined by
// theta), so the block slides along +x.
struct Incline {
  double g = 9.81;
  double rayleigh_alpha = 0.0;
  FrictionLaw law = kPaperLaw;
  BlockSpec block;
  std::unique_ptr<fe::Model> model;
  SimpleRigidSystem rigid;
  std::unique_ptr<CoSimulation> sim;

  void build() {
    fe::ModelOptions options;
    options.rayleigh.alpha = rayleigh_alpha;
    model = std::make_unique<fe::Model>(
        block.mesh(), std::vector<fe::BlockSettings>{fe::BlockSettings{block.material, {}, {}}}, options);
    rigid.add_static("incline", PlaneShape{0.5, 0.05}, Pose{});
    sim = std::make_unique<CoSimulation>();
    sim->set_rigid_system(rigid);
    const int body = sim->add_fe_body(*model, {"block"});
    ContactPairDefinition d;
    d.name = "block-incline";
    d.a = BodyRef::fe(body);
    d.b = BodyRef::rigid(0);
    d.parameters.damping_ratio = 0.5;
    d.parameters.friction = law;
    sim->add_contact(d);
    sim->initialize();
  }
  void set_gravity(double theta) {
    auto& f = model->applied_forces();
    for (fe::Index i = 0; i < model->num_nodes(); ++i) {
      const double m = model->nodal_mass()[i];
      f[0][i] = m * g * std::sin(theta);
      f[2][i] = -m * g * std::cos(theta);
    }
  }
};

}  // namespace

// tan(theta) = 0.35 < mu_s = 0.4: the (stiff, flat) block is settled flat (10 ms),
// the incline is raised to theta over 20 ms, then held 20 ms. The centroid moves
// less than 1 um along the slope while held (sliding at g (sin - mu_d cos) would
// cover 90 um), every contact sticks, and friction carries m g sin(theta).
TEST(Friction, BlockStaysOnInclineBelowStaticFriction) {
  Incline s;
  s.rayleigh_alpha = 100.0;  // damps vibrations; no effect on a block at rest
  s.block = stiff_flat_block();
  s.build();
  const double theta = std::atan(0.35);
  auto angle = [&](double t) { return t < 0.01 ? 0.0 : t < 0.03 ? theta * (t - 0.01) / 0.02 : theta; };
  double x_hold = 0.0;
  while (s.sim->time() < 0.05) {
    s.set_gravity(angle(s.sim->time()));
    s.sim->step();
    if (x_hold == 0.0 && s.sim->time() >= 0.03) x_hold = centroid(*s.model).x();
  }
  const double creep = centroid(*s.model).x() - x_hold;
  EXPECT_LT(std::abs(creep), 1e-6) << "centroid moved " << creep << " m while held";
  RecordProperty("creep_m", sci(creep));
  const ContactPairOutput& out = s.sim->pair_outputs()[0];
  EXPECT_EQ(out.active, s.block.bottom_nodes());
  EXPECT_EQ(out.slipping, 0);
  EXPECT_NEAR(-out.force_on_a.x() / (s.model->total_mass() * s.g * std::sin(theta)), 1.0, 1e-3);
  EXPECT_NEAR(out.tangential_force / out.normal_force, 0.35, 1e-3);
}

// theta = 30 deg > atan(mu_s): the block slides from rest; its centroid acceleration
// along the slope (least-squares fit over 10-40 ms) is g (sin 30 - 0.3 cos 30) =
// 2.356 m/s^2 within 3%, with every contact slipping.
TEST(Friction, BlockSlidesDownInclineAtDynamicFrictionAcceleration) {
  Incline s;
  s.build();
  const double theta = 30.0 * std::numbers::pi / 180.0;
  s.set_gravity(theta);
  const double x0 = centroid(*s.model).x();
  std::vector<double> t, x;
  while (s.sim->time() < 0.04) {
    s.sim->step();
    if (s.sim->time() >= 0.01) {
      t.push_back(s.sim->time());
      x.push_back(centroid(*s.model).x());
    }
  }
  const double expected = s.g * (std::sin(theta) - 0.3 * std::cos(theta));
  const double a = fit_acceleration(t, x);
  EXPECT_NEAR(a / expected, 1.0, 0.03) << "a = " << a << " m/s^2, analytic " << expected;
  RecordProperty("a_over_analytic", std::to_string(a / expected));
  RecordProperty("relative_balance", std::to_string(s.sim->energies().relative_balance_error()));
  const ContactPairOutput& out = s.sim->pair_outputs()[0];
  EXPECT_EQ(out.slipping, out.active);
  EXPECT_NEAR(out.tangential_force / out.normal_force, 0.3, 1e-9);
  // Sliding dissipates mu_d N times the slip distance: the friction work equals
  // 0.3 m g cos(theta) times the centroid's travel within 5% (the nodes' slip differs
  // from the centroid's travel by the block's elastic shear and rocking, and the first
  // steps' breakaway adds the released stick spring energy).
  const CoSimEnergy& E = s.sim->energies();
  const double slide = centroid(*s.model).x() - x0;
  const double expected_work = 0.3 * s.model->total_mass() * s.g * std::cos(theta) * slide;
  EXPECT_NEAR(E.contact.friction_work / expected_work, 1.0, 0.05);
  RecordProperty("friction_work_over_mu_d_N_slide", std::to_string(E.contact.friction_work / expected_work));
  EXPECT_LT(E.relative_balance_error(), 0.01);
}

namespace {

// The block rests on a kinematic belt (plane z = 0) under gravity; after 10 ms the
// belt accelerates along x at a_belt to speed V (trapezoidal velocity ramp).
struct Conveyor {
  double a_belt = 2.0, speed = 0.04, t0 = 0.01;
  BlockSpec block;
  std::unique_ptr<fe::Model> model;
  SimpleRigidSystem rigid;
  std::unique_ptr<CoSimulation> sim;

  double belt_velocity(double t) const { return std::clamp(a_belt * (t - t0), 0.0, speed); }
  double belt_position(double t) const {
    const double tr = speed / a_belt;  // ramp duration
    if (t <= t0) return 0.0;
    if (t <= t0 + tr) return 0.5 * a_belt * (t - t0) * (t - t0);
    return 0.5 * speed * tr + speed * (t - t0 - tr);
  }
  void build() {
    fe::ModelOptions options;
    options.gravity = Vec3(0, 0, -9.81);
    model = std::make_unique<fe::Model>(
        block.mesh(), std::vector<fe::BlockSettings>{fe::BlockSettings{block.material, {}, {}}}, options);
    rigid.add_kinematic("belt", PlaneShape{0.5, 0.05},
                        translating_motion(
                            Pose{}, [this](double t) { return Vec3(belt_position(t), 0, 0); },
                            [this](double t) { return Vec3(belt_velocity(t), 0, 0); }));
    sim = std::make_unique<CoSimulation>();
    sim->set_rigid_system(rigid);
    const int body = sim->add_fe_body(*model, {"block"});
    ContactPairDefinition d;
    d.name = "block-belt";
    d.a = BodyRef::fe(body);
    d.b = BodyRef::rigid(0);
    d.parameters.damping_ratio = 0.5;
    d.parameters.friction = kPaperLaw;
    sim->add_contact(d);
    sim->initialize();
  }
  // Runs to `end`, fitting the centroid acceleration over [fit_begin, fit_end].
  double run(double end, double fit_begin, double fit_end, int* max_slipping = nullptr) {
    std::vector<double> t, x;
    int slipping = 0;
    while (sim->time() < end) {
      sim->step();
      if (sim->time() >= fit_begin && sim->time() <= fit_end) {
        t.push_back(sim->time());
        x.push_back(centroid(*model).x());
        slipping = std::max(slipping, sim->pair_outputs()[0].slipping);
      }
    }
    if (max_slipping) *max_slipping = slipping;
    return fit_acceleration(t, x);
  }
};

}  // namespace

// a_belt = 2 m/s^2 < mu_s g = 3.92 m/s^2: the (stiff, flat) block sticks and follows
// the belt; its acceleration during the ramp is a_belt within 3%, it ends at the
// belt speed within 3% and no contact slips.
TEST(Friction, BlockOnConveyorFollowsBeltAccelerationBelowStaticLimit) {
  Conveyor c;
  c.block = stiff_flat_block();
  c.build();
  int slipping = 0;
  const double ramp = c.speed / c.a_belt;  // 20 ms
  const double a = c.run(c.t0 + ramp + 0.01, c.t0 + 0.1 * ramp, c.t0 + 0.9 * ramp, &slipping);
  EXPECT_NEAR(a / c.a_belt, 1.0, 0.03) << "a = " << a;
  RecordProperty("a_over_belt", std::to_string(a / c.a_belt));
  RecordProperty("v_over_belt", std::to_string(centroid_velocity(*c.model).x() / c.speed));
  EXPECT_NEAR(centroid_velocity(*c.model).x() / c.speed, 1.0, 0.03);
  EXPECT_EQ(c.sim->pair_outputs()[0].slipping, 0);
  EXPECT_EQ(slipping, 0) << "no contact should slip during the ramp";
}

// a_belt = 8 m/s^2 > mu_s g: the rubber block slips and accelerates at mu_d g = 2.943 m/s^2
// (within 3%) until it catches the belt (V = 0.08 m/s after 27 ms), then sticks.
TEST(Friction, BlockOnConveyorSlipsAtDynamicFrictionAboveStaticLimit) {
  Conveyor c;
  c.a_belt = 8.0;
  c.speed = 0.08;
  c.build();
  const double mu_d_g = 0.3 * 9.81;
  const double catch_up = c.speed / mu_d_g;
  const double a = c.run(c.t0 + catch_up + 0.01, c.t0 + 0.002, c.t0 + 0.9 * catch_up);
  EXPECT_NEAR(a / mu_d_g, 1.0, 0.03) << "a = " << a;
  RecordProperty("a_over_mu_d_g", std::to_string(a / mu_d_g));
  EXPECT_NEAR(centroid_velocity(*c.model).x() / c.speed, 1.0, 0.03);
  EXPECT_EQ(c.sim->pair_outputs()[0].slipping, 0) << "the block should stick once it has caught up";
}

namespace {

// A rubber pad (Neo-Hookean, E 2 MPa, nu 0.49, 20 x 20 x 4 mm, 4 x 4 x 2 hexes) set on
// the rigid slope with gravity applied at t = 0 (no ramp: the penalty transient at
// first contact loads the interface suddenly). Returns the centroid's displacement
// along the slope over [t_begin, t_end] and its fitted acceleration there.
struct PadRun {
  double displacement, acceleration, velocity_gain, settle;
  int slipping, active;
  double friction_over_load;  // friction along the slope over m g sin(theta) at t_end
};
PadRun pad_on_slope(double tan_theta, double mu_s, double mu_d, double t_begin, double t_end) {
  Incline s;
  s.block.material = material(fe::MaterialModel::NeoHookean, 2e6, 0.49, 1000.0);
  s.law = {mu_s, mu_d, 0.0};
  s.build();
  const double theta = std::atan(tan_theta);
  s.set_gravity(theta);
  const double x0 = centroid(*s.model).x();
  std::vector<double> t, x;
  double v_begin = 0.0;
  while (s.sim->time() < t_end) {
    s.sim->step();
    if (s.sim->time() >= t_begin) {
      if (t.empty()) v_begin = centroid_velocity(*s.model).x();
      t.push_back(s.sim->time());
      x.push_back(centroid(*s.model).x());
    }
  }
  const ContactPairOutput& out = s.sim->pair_outputs()[0];
  const double load = s.model->total_mass() * s.g * std::sin(theta);
  return {x.back() - x.front(),
          fit_acceleration(t, x),
          centroid_velocity(*s.model).x() - v_begin,
          x.front() - x0,
          out.slipping,
          out.active,
          -out.force_on_a.x() / load};
}

}  // namespace

// mu_s = 0.4 > tan(theta) = 0.35 > mu_d = 0.3: the pad holds. The penalty transient
// (no normal force yet when gravity starts, then +-40% swings) sets its contacts
// slipping at up to 1e-3 m/s within the first 0.3 ms; inside the stick band
// (friction.hpp, Karnopp) they feel mu_s N > m g sin(theta), decelerate and stick
// again. Measured: 0.99 um of settling slide in the first 20 ms, then 7e-10 m over
// 20-60 ms with all 25 contacts sticking. Asserted: under 0.1 um over 20-60 ms
// (sliding at g (sin - mu_d cos) = 0.46 m/s^2 would cover 370 um from rest), under
// 5 um of settling, every contact sticking at the end and friction carrying
// m g sin(theta) within 5% (the pad's residual vibration). Before the band the pad
// slid away at 0.47 m/s^2 (0.79 mm over 20-60 ms).
TEST(Friction, RubberPadUnderSuddenGravityHoldsOnSlopeBelowStaticFriction) {
  const PadRun r = pad_on_slope(0.35, 0.4, 0.3, 0.02, 0.06);
  RecordProperty("displacement_m", sci(r.displacement));
  RecordProperty("settle_m", sci(r.settle));
  RecordProperty("friction_over_load", std::to_string(r.friction_over_load));
  EXPECT_LT(std::abs(r.displacement), 1e-7) << "a = " << r.acceleration << " m/s^2";
  EXPECT_LT(std::abs(r.settle), 5e-6);
  EXPECT_EQ(r.slipping, 0);
  EXPECT_EQ(r.active, 25);
  EXPECT_NEAR(r.friction_over_load, 1.0, 0.05);
}

// mu_s = 0.33 <= tan(theta) = 0.35: the pad slides; its acceleration along the slope
// (fit over 10-60 ms, the pad's rocking averaged out) is g (sin - mu_d cos) =
// 0.46 m/s^2 within 3% (measured 1.025); its velocity gain over the window is a x 50 ms
// within 5% (measured 1.034: two single-step velocities carry the pad's rocking).
TEST(Friction, RubberPadUnderSuddenGravitySlidesAtDynamicFrictionAboveStaticLimit) {
  const PadRun r = pad_on_slope(0.35, 0.33, 0.3, 0.01, 0.06);
  const double theta = std::atan(0.35);
  const double expected = 9.81 * (std::sin(theta) - 0.3 * std::cos(theta));
  RecordProperty("a_over_analytic", std::to_string(r.acceleration / expected));
  RecordProperty("dv_over_analytic", std::to_string(r.velocity_gain / (expected * 0.05)));
  EXPECT_NEAR(r.acceleration / expected, 1.0, 0.03) << "a = " << r.acceleration;
  EXPECT_NEAR(r.velocity_gain / (expected * 0.05), 1.0, 0.05) << "dv = " << r.velocity_gain;
}
