// Frequency-range damping (fe/frequency_range_damping.hpp): the fitted series' damping
// ratio over the band, and through the explicit solver the log decrement of two bending
// modes inside the band, with and without a tip mass, against the requested zeta.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "beam_fixtures.hpp"
#include "fe/error.hpp"
#include "fe/frequency_range_damping.hpp"
#include "fe/mesh_generators.hpp"
#include "fe/modal.hpp"
#include "fe/model.hpp"

using namespace cosim::fe;
using cosim::fe::testing::Cantilever;
using cosim::fe::testing::local_maxima;
using cosim::fe::testing::nodes_at;

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

double series_zeta(const std::vector<PronyTerm>& terms, double f_hz) {
  const double w = kTwoPi * f_hz;
  return 0.5 * series_loss_modulus(terms, w) / series_storage_modulus(terms, w);
}

// A 10 x 20 mm, 100 mm rubber cantilever along x (2 x 4 x 20 hexes, nu = 0.45 for a
// larger step), clamped at x = 0, bending most easily along y.
Mesh cantilever_mesh() {
  BoxMeshSpec spec;
  spec.lx = 0.1, spec.ly = 0.01, spec.lz = 0.02;
  spec.nx = 20, spec.ny = 2, spec.nz = 4;
  return make_box_mesh(spec);
}
MaterialParameters cantilever_material() {
  MaterialParameters m;
  m.poisson_ratio = 0.45;
  return m;
}

// Damping ratio of the elastic twin's `bending`-th mode bending along y (0: the first)
// from the decay of its modal coordinate q = phi^T M (x - X) over `cycles` periods,
// the mode excited alone by an initial velocity along its shape.
double measured_zeta(const FrequencyRangeDamping& damping, int bending, double tip_mass, double cycles,
                     double* frequency_hz = nullptr) {
  auto build = [&](const FrequencyRangeDamping& d) {
    ModelOptions options;
    options.frequency_range = d;
    auto model = std::make_unique<Model>(cantilever_mesh(), std::vector<BlockSettings>{{cantilever_material(), {}, {}}},
                                         options);
    model->fix_nodes(nodes_at(model->mesh(), 0, 0.0));
    if (tip_mass > 0.0) {
      const std::vector<Index> tip = nodes_at(model->mesh(), 0, 0.1);
      for (Index i : tip) model->add_point_mass(i, tip_mass / static_cast<double>(tip.size()));
    }
    return model;
  };
  std::unique_ptr<Model> elastic = build({});
  elastic->initialize();
  const ModalResult modes = compute_modes(*elastic, 8);
  int mode = -1;
  for (int k = 0, seen = 0; k < static_cast<int>(modes.kinds.size()) && mode < 0; ++k)
    if (modes.kinds[static_cast<std::size_t>(k)] == ModeKind::Bending &&
        std::abs(modes.measures[static_cast<std::size_t>(k)].bending_direction.y()) > 0.9 && seen++ == bending)
      mode = k;
  EXPECT_GE(mode, 0);
  if (mode < 0) return 0.0;
  const Eigen::VectorXd phi = modes.shapes.col(mode);
  const double w = modes.angular_frequencies[static_cast<std::size_t>(mode)];
  if (frequency_hz) *frequency_hz = modes.frequencies_hz[static_cast<std::size_t>(mode)];

  std::unique_ptr<Model> model = build(damping);
  const double amplitude = 1e-4;  // modal velocity (sqrt(kg) m/s): small strain
  for (Index i = 0; i < model->num_nodes(); ++i)
    model->set_initial_velocity(i, amplitude * Vec3(phi[3 * i], phi[3 * i + 1], phi[3 * i + 2]));
  model->initialize();
  const std::vector<double>& mass = model->nodal_mass();
  const Mesh& mesh = model->mesh();
  auto modal_coordinate = [&] {
    double q = 0.0;
    const auto& x = model->positions();
    const std::vector<double>* X[3] = {&mesh.x, &mesh.y, &mesh.z};
    for (Index i = 0; i < model->num_nodes(); ++i)
      for (int c = 0; c < 3; ++c) q += phi[3 * i + c] * mass[i] * (x[c][i] - (*X[c])[i]);
    return q;
  };
  // Peaks of q (parabolic refinement) over the run.
  const double period = kTwoPi / w, end = cycles * period;
  std::vector<double> t, q;
  while (model->time() < end) {
    model->step(model->stable_time_step());
    t.push_back(model->time());
    q.push_back(modal_coordinate());
  }
  const auto peaks = local_maxima(t, q);
  EXPECT_GE(peaks.size(), 3u);
  if (peaks.size() < 3) return 0.0;
  const std::size_t n = peaks.size() - 1;
  const double delta = std::log(peaks.front().second / peaks.back().second) / static_cast<double>(n);
  return delta / std::sqrt(kTwoPi * kTwoPi + delta * delta);
}

}  // namespace

// The fitted series holds zeta within 3% over bands up to 30:1 and zeta up to 0.1;
// the modulus at the band's centre is the material's.
TEST(FrequencyRangeDamping, FittedSeriesHoldsZetaOverTheBand) {
  for (const FrequencyRangeDamping d :
       {FrequencyRangeDamping{0.05, 2, 40}, FrequencyRangeDamping{0.1, 1, 30}, FrequencyRangeDamping{0.02, 10, 100}}) {
    const FrequencyRangeSeries s = frequency_range_series(d, kMaxPronyTerms);
    ASSERT_FALSE(s.terms.empty());
    EXPECT_LE(static_cast<int>(s.terms.size()), kMaxPronyTerms);
    EXPECT_LT(s.largest_zeta_error, 0.03) << d.zeta << " " << d.f_low_hz << "-" << d.f_high_hz;
    for (double f = d.f_low_hz; f <= d.f_high_hz; f *= 1.1)
      EXPECT_NEAR(series_zeta(s.terms, f) / d.zeta, 1.0, 0.03) << f << " Hz";
    const double centre = kTwoPi * std::sqrt(d.f_low_hz * d.f_high_hz);
    EXPECT_NEAR(s.modulus_scale * series_storage_modulus(s.terms, centre), 1.0, 1e-12);
    // Outside the band the damping falls away (the series is a band, not a viscosity).
    EXPECT_LT(series_zeta(s.terms, d.f_low_hz / 100.0), 0.5 * d.zeta);
    EXPECT_LT(series_zeta(s.terms, d.f_high_hz * 100.0), 0.5 * d.zeta);
  }
}

TEST(FrequencyRangeDamping, BadBandsAreRefusedByName) {
  auto message = [](const FrequencyRangeDamping& d) {
    try {
      frequency_range_series(d, kMaxPronyTerms);
    } catch (const InvalidParameter& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message({0.05, 10, 5}).find("f_high_hz"), std::string::npos);
  EXPECT_NE(message({0.05, 0, 5}).find("f_low_hz"), std::string::npos);
  EXPECT_NE(message({0.3, 1, 5}).find("zeta"), std::string::npos);
  EXPECT_NE(message({0.05, 1, 1e4}).find("f_high_hz"), std::string::npos);  // 10000:1
  EXPECT_EQ(message({0.0, 0, 0}), "");                                      // off
}

// The first two bending modes (about 12 and 75 Hz) in a 30:1 band, and the first with a
// tip mass that lowers its frequency by a third or more: each decays with the requested zeta within 10%.
// (Mass-proportional damping tuned to mode 1 would give mode 2 zeta / 6.3 and the loaded mode 2 zeta.)
TEST(FrequencyRangeDamping, ModesInTheBandDecayWithTheRequestedZeta) {
  const FrequencyRangeDamping d{0.05, 4, 120};
  double f1 = 0, f2 = 0, f1_loaded = 0;
  const double zeta1 = measured_zeta(d, 0, 0.0, 3.0, &f1);
  const double zeta2 = measured_zeta(d, 1, 0.0, 4.0, &f2);
  const double zeta1_loaded = measured_zeta(d, 0, 0.02, 3.0, &f1_loaded);
  EXPECT_NEAR(zeta1 / d.zeta, 1.0, 0.1) << f1 << " Hz";
  EXPECT_NEAR(zeta2 / d.zeta, 1.0, 0.1) << f2 << " Hz";
  EXPECT_NEAR(zeta1_loaded / d.zeta, 1.0, 0.1) << f1_loaded << " Hz";
  EXPECT_GT(f2 / f1, 5.0);
  EXPECT_LT(f1_loaded / f1, 0.7);
  std::printf("zeta: mode 1 %.4f at %.2f Hz, mode 2 %.4f at %.2f Hz, mode 1 with a tip mass %.4f at %.2f Hz\n", zeta1,
              f1, zeta2, f2, zeta1_loaded, f1_loaded);
}

// zeta = 0 is the elastic model bit for bit.
TEST(FrequencyRangeDamping, ZeroZetaIsTheUndampedModel) {
  Cantilever beam;
  beam.n_length = 10, beam.n_section = 2;
  auto run = [&](const FrequencyRangeDamping& d) {
    ModelOptions options;
    options.frequency_range = d;
    Model model(beam.mesh(), {BlockSettings{beam.material, {}, {}}}, options);
    model.fix_nodes(nodes_at(model.mesh(), 0, 0.0));
    for (Index i : nodes_at(model.mesh(), 0, beam.length)) model.set_initial_velocity(i, Vec3(0, 0.5, 0));
    model.initialize();
    model.run_until(2e-3);
    return model.positions();
  };
  EXPECT_EQ(run({}), run({0.0, 3, 30}));
}
