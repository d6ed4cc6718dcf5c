// Damping identification (src/studies/damping.hpp, src/studies/measured_record.hpp, `cosim damping`):
// alpha_cr of a small clamped beam against 2 omega1 of the same model, the fit
// recovering a known alpha (and E) from a synthetic record made by the solver with
// added noise, the rigid frame fit, and one-line errors for bad inputs.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <type_traits>

#include "src/scene/parser.hpp"
#include "src/studies/damping.hpp"
#include "src/studies/measured_record.hpp"
#include "src/studies/study_input.hpp"
#include "tests/support/run_command.hpp"

namespace cosim::app {
namespace {

namespace fs = std::filesystem;
using test::run_cosim;
using test::TempDir;

// A 100 x 10 x 10 mm rubber cantilever, 10 x 2 x 2 hexes: f1 about 6 Hz, a fraction of
// a second of explicit run per period.
std::string beam_scene(const std::string& gravity, const std::string& initial_velocity, double E, double alpha) {
  std::ostringstream s;
  s << "simulation: {end_time_s: 1.0, gravity: " << gravity << "}\n"
    << "fe_bodies:\n"
    << "  - name: beam\n"
    << "    mesh: {box: {lengths_m: [0.1, 0.01, 0.01], divisions: [10, 2, 2], origin_m: [0, -0.005, -0.005]}}\n"
    << "    material: {model: neo-hookean, E: " << E << ", nu: 0.45, rho: 1000}\n"
    << "    damping: {alpha: " << alpha << "}\n"
    << "    constraints: {fixed: [\"x<=0\"]}\n"
    << "    initial_velocity_m_s: " << initial_velocity << "\n"
    << "probes:\n"
    << "  - {name: tip, kind: point, body: beam, nearest_to_m: [0.1, 0, 0.005]}\n"
    << "output: {every_s: 1.0e-3, plots: false}\n";
  return s.str();
}

TEST(DampingCritical, SmallBeamAlphaCrIsTwiceOmega1WithinTheDetectionLimit) {
  // Single-mode (SDOF) limit: zeta = alpha / (2 omega1) = 1 at alpha_cr = 2 omega1; the
  // overshoot threshold and run length see oscillation only up to
  // sdof_detectable_zeta (0.986 with the defaults), so alpha_cr / (2 omega1) lies in
  // [0.986 - tolerance, 1].
  const SceneSpec spec = parse_scene(beam_scene("[0, 0, 0]", "[0, -0.05, 0]", 1e6, 0.0), "beam.yaml");
  CriticalOptions o;
  const CriticalResult r = critical_alpha(spec, o);
  const double ratio = r.alpha_cr / (2.0 * r.omega1);
  // Euler-Bernoulli cantilever: f1 = 1.8751^2 / (2 pi L^2) sqrt(E h^2 / (12 rho)) =
  // 5.108 Hz; the 10 x 2 x 2 hex model within 4% (`cosim modal`: 5.249 Hz, +2.75%;
  // stiffer than the beam by its coarse mesh, +0.76% at 20 x 2 x 2, README).
  const double L = 0.1, h = 0.01, E = 1e6, rho = 1000.0;
  const double f_eb = 1.87510407 * 1.87510407 / (2 * std::numbers::pi * L * L) * std::sqrt(E * h * h / 12.0 / rho);
  EXPECT_NEAR(r.omega1 / (2 * std::numbers::pi * f_eb), 1.0, 0.04);
  EXPECT_GE(ratio, r.sdof_detectable_zeta - o.relative_tolerance);
  EXPECT_LE(ratio, 1.0 + o.relative_tolerance);
  EXPECT_LE(r.bracket_high - r.bracket_low, o.relative_tolerance * r.alpha_cr * 1.0001);
  EXPECT_LE(r.runs.size(), 12u);
  // Every run below the bracket oscillates, every run above does not.
  for (const CriticalRun& run : r.runs) {
    if (run.alpha <= r.bracket_low) {
      EXPECT_TRUE(run.oscillatory) << run.alpha;
    }
    if (run.alpha >= r.bracket_high) {
      EXPECT_FALSE(run.oscillatory) << run.alpha;
    }
  }
}

TEST(DampingCritical, RejectsASceneWithGravity) {
  const SceneSpec spec = parse_scene(beam_scene("[0, -9.81, 0]", "[0, -0.05, 0]", 1e6, 0.0), "beam.yaml");
  try {
    critical_alpha(spec, {});
    FAIL() << "no error";
  } catch (const InvalidStudyInput& e) {  // an app::Error naming the scene key
    EXPECT_EQ(e.input(), "simulation.gravity");
    EXPECT_NE(std::string(e.what()).find("simulation.gravity"), std::string::npos) << e.what();
  }
}

TEST(DampingCritical, SdofDetectableZeta) {
  // exp(-pi z / sqrt(1 - z^2)) = threshold.
  const double z = sdof_detectable_zeta(1e-8, 100.0);
  EXPECT_NEAR(std::exp(-std::numbers::pi * z / std::sqrt(1 - z * z)), 1e-8, 1e-12);
  // Run-length limit: zero crossing at pi / wd = 2 pi periods / w.
  EXPECT_NEAR(sdof_detectable_zeta(1e-30, 2.0), std::sqrt(1 - 1.0 / 16.0), 1e-12);
}

// A finger rig's record: the tip's y displacement against time, already in the scene
// frame (no markers, no frame fit), released at t = 0 with no rest baseline.
TEST(MeasuredRecord, ADisplacementColumnIsTheChannelInTheSceneFrame) {
  TempDir dir("cosim-record");
  std::ofstream(dir.path() / "tip.csv") << "t_s,tip_y_m\n0,0\n0.001,-0.0004\n0.002,-0.0011\n0.003,-0.0015\n";
  auto write_map = [&](const std::string& channel) {
    std::ofstream(dir.path() / "map.yaml") << "time_column: t_s\n"
                                              "displacements:\n  tip: {y: tip_y_m}\n"
                                           << channel
                                           << "frame: {fit: identity}\n"
                                              "release: {detect: time, time_s: 0, baseline_s: 0}\n";
    return (dir.path() / "map.yaml").string();
  };
  const ChannelMap map = load_channel_map(write_map("channel: {displacement: tip, probe: finger_tip}\n"));
  EXPECT_TRUE(map.channel_is_displacement);
  EXPECT_EQ(map.components, (std::array<bool, 3>{false, true, false})) << "the components the record has";
  const MeasuredChannel record = read_measured_channel((dir.path() / "tip.csv").string(), map);
  ASSERT_EQ(record.time_s.size(), 4u);
  EXPECT_DOUBLE_EQ(record.time_s[2], 0.002);
  EXPECT_DOUBLE_EQ(record.displacement_m[2][1], -0.0011);
  EXPECT_DOUBLE_EQ(record.displacement_m[2][0], 0.0);
  EXPECT_DOUBLE_EQ(record.displacement_m[2][2], 0.0);
  // Comparing a component the record lacks, or naming no entry, is refused with the line.
  try {
    load_channel_map(write_map("channel: {displacement: tip, probe: finger_tip, components: [x, y]}\n"));
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("map.yaml:4:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("has no x column"), std::string::npos) << e.what();
  }
  EXPECT_THROW(load_channel_map(write_map("channel: {displacement: tap, probe: finger_tip}\n")), Error);
  EXPECT_THROW(load_channel_map(write_map("channel: {displacement: tip, marker: tip, probe: finger_tip}\n")), Error);
}

TEST(RigidFrameFit, RecoversARotationAndTranslation) {
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized())).toRotationMatrix();
  const Eigen::Vector3d t(0.1, -0.2, 0.3);
  std::vector<Eigen::Vector3d> from{{0, 0, 0}, {0.1, 0, 0}, {0, 0.03, 0}, {0.02, 0.01, 0.05}}, to;
  for (const auto& p : from) to.push_back(R * p + t);
  const RigidTransform fit = fit_rigid_transform(from, to);
  EXPECT_LT((fit.rotation - R).norm(), 1e-12);
  EXPECT_LT((fit.translation - t).norm(), 1e-12);
  EXPECT_LT(fit.rms_m, 1e-12);
  EXPECT_THROW(fit_rigid_transform({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}, {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}), StudyError);
}

// A synthetic motion-capture record of the beam released under gravity: the solver's
// tip history with alpha = 4 1/s, sampled at 100 Hz from 0.2 s before the release,
// 2e-5 m of Gaussian noise (seeded), in a capture frame rotated and shifted from the
// scene's, plus two markers at rest by the clamp for the frame fit.
struct SyntheticRecord {
  std::string csv, map;
};
SyntheticRecord write_synthetic_record(const fs::path& dir, double alpha_true, double E_true, double duration) {
  const SceneSpec truth = parse_scene(beam_scene("[0, -9.81, 0]", "[0, 0, 0]", E_true, alpha_true), "truth.yaml");
  const ProbeHistory h = simulate_probe(truth, 0, duration + 0.01, 1e-3);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(1.2, Eigen::Vector3d(0.3, -1, 0.5).normalized()).toRotationMatrix();
  const Eigen::Vector3d T(0.5, 0.2, -0.1);
  const Eigen::Vector3d tip0(0.1, 0.0, 0.005), a(0.0, 0.02, 0.0), b(0.0, 0.0, -0.02);
  std::mt19937 rng(12345);
  std::normal_distribution<double> noise(0.0, 2e-5);
  std::ostringstream csv;
  csv << "t_s,tip_x_m,tip_y_m,tip_z_m,a_x_m,a_y_m,a_z_m,b_x_m,b_y_m,b_z_m\n";
  for (int k = 0; k * 0.01 <= duration + 0.2 + 1e-9; ++k) {
    const double t_file = k * 0.01, t = t_file - 0.2;
    Eigen::Vector3d u = Eigen::Vector3d::Zero();
    if (t > 0) {
      std::size_t j = 0;
      while (j + 1 < h.time_s.size() && h.time_s[j + 1] < t) ++j;
      const double w = (t - h.time_s[j]) / (h.time_s[j + 1] - h.time_s[j]);
      for (int c = 0; c < 3; ++c) u[c] = (1 - w) * h.displacement_m[j][c] + w * h.displacement_m[j + 1][c];
    }
    csv << t_file;
    for (const Eigen::Vector3d& p : {Eigen::Vector3d(tip0 + u), a, b}) {
      const Eigen::Vector3d q = R * p + T;
      for (int c = 0; c < 3; ++c) csv << "," << q[c] + noise(rng);
    }
    csv << "\n";
  }
  SyntheticRecord r{(dir / "synthetic.csv").string(), (dir / "map.yaml").string()};
  std::ofstream(r.csv) << csv.str();
  std::ofstream(r.map) << "time_column: t_s\n"
                          "markers:\n"
                          "  tip: [tip_x_m, tip_y_m, tip_z_m]\n"
                          "  a: [a_x_m, a_y_m, a_z_m]\n"
                          "  b: [b_x_m, b_y_m, b_z_m]\n"
                          "channel: {marker: tip, probe: tip}\n"
                          "frame:\n"
                          "  fit: rigid\n"
                          "  markers: [tip, a, b]\n"
                          "  nominal: {tip: [0.1, 0, 0.005], a: [0, 0.02, 0], b: [0, 0, -0.02]}\n"
                          "  frames: 10\n"
                          "release: {detect: displacement, threshold_m: 2.0e-4, baseline_s: 0.15}\n";
  return r;
}

TEST(DampingFit, RecoversAlphaFromASyntheticNoisyRecord) {
  TempDir dir("cosim-damping");
  const SyntheticRecord files = write_synthetic_record(dir.path(), 4.0, 3e6, 0.4);
  const ChannelMap map = load_channel_map(files.map);
  const MeasuredChannel record = read_measured_channel(files.csv, map);
  EXPECT_LT(record.frame_fit_rms_m, 1e-4);
  EXPECT_NEAR(record.release_time_s, 0.2, 0.03);
  const SceneSpec spec = parse_scene(beam_scene("[0, -9.81, 0]", "[0, 0, 0]", 3e6, 1.0), "beam.yaml");
  FitOptions o;
  o.parameters = parse_fit_parameters("alpha,t0");
  o.confidence_interval = false;
  o.max_evaluations = 12;
  const FitResult r = fit_damping(spec, 0, record, o);
  EXPECT_NEAR(r.alpha, 4.0, 0.05 * 4.0) << r.evaluations << " runs";
  EXPECT_LT(r.fit.rms_m, 5e-5);  // the noise is 2e-5 per component
  EXPECT_EQ(r.zeta1 < 1.0, true);
}

TEST(DampingFit, RecoversAlphaAndELong) {
  TempDir dir("cosim-damping");
  const SyntheticRecord files = write_synthetic_record(dir.path(), 4.0, 3e6, 1.0);
  const MeasuredChannel record = read_measured_channel(files.csv, load_channel_map(files.map));
  // The scene starts 15% off in E and at alpha = 1.
  const SceneSpec spec = parse_scene(beam_scene("[0, -9.81, 0]", "[0, 0, 0]", 3.45e6, 1.0), "beam.yaml");
  FitOptions o;
  o.parameters = parse_fit_parameters("alpha,E,t0");
  o.max_evaluations = 40;
  const FitResult r = fit_damping(spec, 0, record, o);
  EXPECT_NEAR(r.E, 3e6, 0.02 * 3e6);
  EXPECT_NEAR(r.alpha, 4.0, 0.05 * 4.0);
  EXPECT_LT(r.ci_low, 4.0);
  EXPECT_GT(r.ci_high, 4.0);
  EXPECT_LT(r.ci_high - r.ci_low, 0.5 * 4.0);
}

TEST(DampingFit, ParsesTheParameterList) {
  EXPECT_EQ(parse_fit_parameters("alpha,E,beta,t0").size(), 4u);
  // InvalidStudyInput is an app::Error (one root type with context for every error).
  static_assert(std::is_base_of_v<Error, InvalidStudyInput> && std::is_base_of_v<Error, StudyError>);
  EXPECT_THROW(parse_fit_parameters("alpha,gamma"), Error);
  EXPECT_THROW(parse_fit_parameters("alpha,alpha"), Error);
  EXPECT_THROW(parse_fit_parameters("E,t0"), Error);  // no damping parameter
}

// ---- bad inputs: one line on stderr naming the place, exit 1, nothing on stdout --------

const std::string source_dir = COSIM_SOURCE_DIR;

// The first `rows` data rows of the gravity record, edited by `edit`.
std::string record_head(int rows) {
  std::ifstream in(source_dir + "/data/realbeam/gravity_a.csv");
  std::string line, out;
  for (int k = 0; k <= rows && std::getline(in, line); ++k) out += line + "\n";
  return out;
}

test::CommandResult run_fit(const fs::path& csv, const fs::path& map) {
  return run_cosim({"damping", "fit", "--scene", source_dir + "/scenes/realbeam.yaml", "--measured", csv.string(),
                    "--map", map.string(), "--json"});
}

void expect_one_line_error(const test::CommandResult& r, const std::string& needle) {
  EXPECT_EQ(r.exit_code, 1) << test::describe(r);
  EXPECT_TRUE(r.out.empty()) << test::describe(r);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << test::describe(r);
  EXPECT_NE(r.err.find(needle), std::string::npos) << "expected \"" << needle << "\"\n" << test::describe(r);
}

TEST(DampingFitErrors, MissingColumnNamesTheMapEntry) {
  TempDir dir("cosim-damping");
  std::string text = record_head(5);
  text.replace(text.find("m0_z_m"), 6, "m0_w_m");
  std::ofstream(dir.path() / "bad.csv") << text;
  const auto r = run_fit(dir.path() / "bad.csv", source_dir + "/data/realbeam/map.yaml");
  expect_one_line_error(r, "no column \"m0_z_m\"");
  EXPECT_NE(r.err.find("map.yaml:"), std::string::npos) << r.err;
}

TEST(DampingFitErrors, NonMonotonicTimeNamesTheLine) {
  TempDir dir("cosim-damping");
  std::string text = record_head(5);
  const std::size_t line4 = text.find("\n0.02,");
  text.replace(line4 + 1, 4, "0.00");  // the 3rd data row (line 4) goes back in time
  std::ofstream(dir.path() / "bad.csv") << text;
  expect_one_line_error(run_fit(dir.path() / "bad.csv", source_dir + "/data/realbeam/map.yaml"), "bad.csv:4:1: t_s");
}

TEST(DampingFitErrors, NanNamesLineAndColumn) {
  TempDir dir("cosim-damping");
  std::string text = record_head(5);
  const std::size_t line3 = text.find("\n0.01,");
  const std::size_t comma = text.find(',', line3 + 1);
  const std::size_t next = text.find(',', comma + 1);
  text.replace(comma + 1, next - comma - 1, "nan");  // line 3, column 2 (m0_x_m)
  std::ofstream(dir.path() / "bad.csv") << text;
  expect_one_line_error(run_fit(dir.path() / "bad.csv", source_dir + "/data/realbeam/map.yaml"),
                        "bad.csv:3:2: column 2 (m0_x_m)");
}

TEST(DampingFitErrors, UnknownProbeNamesTheMapLine) {
  TempDir dir("cosim-damping");
  std::ifstream in(source_dir + "/data/realbeam/map.yaml");
  std::stringstream map;
  map << in.rdbuf();
  std::string text = map.str();
  text.replace(text.find("probe: m0"), 9, "probe: m9");
  std::ofstream(dir.path() / "map.yaml") << text;
  const auto r = run_fit(source_dir + "/data/realbeam/gravity_a.csv", dir.path() / "map.yaml");
  expect_one_line_error(r, "channel.probe: the scene has no probe \"m9\"");
  EXPECT_NE(r.err.find("map.yaml:"), std::string::npos) << r.err;
}

TEST(DampingFitErrors, UnknownMapKeyNamesLineAndColumn) {
  TempDir dir("cosim-damping");
  std::ofstream(dir.path() / "map.yaml") << "time_column: t_s\nmarkerz: {}\n";
  expect_one_line_error(run_fit(source_dir + "/data/realbeam/gravity_a.csv", dir.path() / "map.yaml"),
                        "map.yaml:2:1: markerz: unknown key");
}

// frame.frames beyond the record's rows was clamped to the rows (which changed the
// frame fit and so the fit) without a word; it is refused with both figures.
TEST(DampingFitErrors, MoreFramesThanRowsIsRefused) {
  TempDir dir("cosim-damping");
  std::ifstream in(source_dir + "/data/realbeam/map.yaml");
  std::stringstream map;
  map << in.rdbuf();
  std::string text = map.str();
  text.replace(text.find("frames: 10"), 10, "frames: 100000");
  std::ofstream(dir.path() / "map.yaml") << text;
  const auto r = run_fit(source_dir + "/data/realbeam/gravity_a.csv", dir.path() / "map.yaml");
  expect_one_line_error(r, "frame.frames: 100000 frames asked for the frame fit, but ");
  EXPECT_NE(r.err.find("has 500 rows; give at most 500"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("map.yaml:"), std::string::npos) << r.err;
}

// Flags the fit would have bent silently: --t0-max < 0 fixed t0 at 0 while fitting
// it, --max-evals below the first simplex still ran the simplex.
TEST(DampingFitErrors, BoundsAndBudgetOutOfRangeAreRefused) {
  auto fit = [](const std::vector<std::string>& extra) {
    std::vector<std::string> args{"damping",    "fit",
                                  "--scene",    source_dir + "/scenes/realbeam.yaml",
                                  "--measured", source_dir + "/data/realbeam/gravity_a.csv",
                                  "--map",      source_dir + "/data/realbeam/map.yaml"};
    args.insert(args.end(), extra.begin(), extra.end());
    return run_cosim(args);
  };
  expect_one_line_error(fit({"--fit", "alpha,t0", "--t0-max", "-1"}),
                        "--t0-max: the bound on |t0| must be finite and > 0 s when t0 is fitted, got -1");
  expect_one_line_error(fit({"--t0-max", "-1"}), "--t0-max: the bound on |t0| must be finite and >= 0 s, got -1");
  expect_one_line_error(fit({"--max-evals", "0"}), "--max-evals: must be >= 2 (the first simplex of 1 fitted");
  expect_one_line_error(fit({"--fit", "alpha,E", "--max-evals", "2"}), "--max-evals: must be >= 3");
  expect_one_line_error(fit({"--sample-every", "inf"}), "--sample-every: sample interval must be finite");
}

}  // namespace
}  // namespace cosim::app
