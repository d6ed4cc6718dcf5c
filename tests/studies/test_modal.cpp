// The modal study called directly (src/studies/modal.hpp): a clamped box through the
// options struct, the coordinate conditions of `fix`, and inputs named by their
// options field (never a command-line flag).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "src/studies/modal.hpp"
#include "src/studies/study_input.hpp"

namespace cosim::app {
namespace {

// A 100 x 10 x 10 mm rubber cantilever of 20 x 2 x 2 hexes, clamped at x = 0.
ModalStudyOptions cantilever() {
  ModalStudyOptions o;
  o.box = fe::BoxMeshSpec{{0.0, 0.0, 0.0}, 0.1, 0.01, 0.01, 20, 2, 2};  // origin, lx, ly, lz, nx, ny, nz
  o.E = 6.1e6;
  o.nu = 0.49;
  o.rho = 1000.0;
  o.fix = "x<=0";
  o.modes = 2;
  return o;
}

std::string rejected_input(const ModalStudyOptions& o) {
  try {
    run_modal_study(o);
  } catch (const InvalidStudyInput& e) {
    EXPECT_EQ(std::string(e.what()).find("--"), std::string::npos) << "names a flag: " << e.what();
    return e.input();
  }
  return "";
}

// The square section bends alike in y and z: the two lowest modes are a bending pair
// of (nearly) one frequency, near Euler-Bernoulli's f1 = 1.875^2 / (2 pi L^2)
// sqrt(E I / (rho A)) (shear and the coarse section make the solid somewhat softer).
TEST(ModalStudy, ClampedBoxHasABendingPairNearEulerBernoulli) {
  const ModalStudyResult r = run_modal_study(cantilever());
  ASSERT_EQ(r.modes.frequencies_hz.size(), 2u);
  EXPECT_EQ(r.modes.kinds[0], fe::ModeKind::Bending);
  EXPECT_EQ(r.modes.kinds[1], fe::ModeKind::Bending);
  EXPECT_NEAR(r.modes.frequencies_hz[1] / r.modes.frequencies_hz[0], 1.0, 1e-3);
  const double a = 0.01, L = 0.1, I = a * a * a * a / 12.0;
  const double f1 = 1.875104 * 1.875104 / (2.0 * M_PI * L * L) * std::sqrt(6.1e6 * I / (1000.0 * a * a));
  EXPECT_NEAR(r.modes.frequencies_hz[0] / f1, 1.0, 0.15) << r.modes.frequencies_hz[0] << " vs " << f1;
  EXPECT_EQ(r.nodes, 21 * 3 * 3);
  EXPECT_EQ(r.elements, 80);
  EXPECT_EQ(r.fixed_nodes, 9);  // the 3 x 3 nodes at x = 0
  EXPECT_EQ(r.element_type, "hex8");
  EXPECT_FALSE(r.tet_formulation.has_value());
  EXPECT_NEAR(r.mass, 1000.0 * 0.1 * 0.01 * 0.01, 1e-12);
  EXPECT_EQ(r.body, "");
  EXPECT_EQ(r.fix, "x<=0");
}

// --fix is a scene node selector (one parser): && or "," join terms, "=" reads as "==".
TEST(ModalStudy, FixSelectorJoinsWithAndOrComma) {
  const NodeSelector s = parse_fix_selector("x<=0 && Y>=0.01, z=-2e-3");
  ASSERT_EQ(s.any_of.size(), 1u);
  const auto& c = s.any_of[0];
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c[0].axis, 0);
  EXPECT_EQ(c[0].op, NodeSelector::Op::Le);
  EXPECT_EQ(c[1].axis, 1);
  EXPECT_EQ(c[1].op, NodeSelector::Op::Ge);
  EXPECT_DOUBLE_EQ(c[1].value, 0.01);
  EXPECT_EQ(c[2].op, NodeSelector::Op::Eq);
  EXPECT_DOUBLE_EQ(c[2].value, -2e-3);
  for (const char* bad : {"q<=0", "x~0", "x<=abc", "x<=0 && "}) {
    SCOPED_TRACE(bad);
    EXPECT_THROW(parse_fix_selector(bad), InvalidStudyInput);
  }
}

TEST(ModalStudy, RejectedInputsNameTheirOptionsField) {
  auto with = [](auto change) {
    ModalStudyOptions o = cantilever();
    change(o);
    return o;
  };
  EXPECT_EQ(rejected_input(with([](ModalStudyOptions& o) { o.fix = "x<=-1"; })), "fix");  // selects no node
  EXPECT_EQ(rejected_input(with([](ModalStudyOptions& o) { o.fix = ""; })), "fix");
  EXPECT_EQ(rejected_input(with([](ModalStudyOptions& o) { o.E = -1.0; })), "E");
  EXPECT_EQ(rejected_input(with([](ModalStudyOptions& o) { o.nu = 0.5; })), "nu");
  EXPECT_EQ(rejected_input(with([](ModalStudyOptions& o) { o.modes = 0; })), "modes");
  EXPECT_EQ(rejected_input(with([](ModalStudyOptions& o) { o.axis.push_back('w'); })), "axis");
  EXPECT_EQ(rejected_input(with([](ModalStudyOptions& o) { o.material = "rubber"; })), "material");
  EXPECT_EQ(rejected_input(with([](ModalStudyOptions& o) { o.element_formulation = "quadratic"; })),
            "element_formulation");
  EXPECT_EQ(rejected_input(with([](ModalStudyOptions& o) { o.inp_hex_type = "C3D20"; })), "inp_hex_type");
  ModalStudyOptions two_bodies = cantilever();  // a mesh file beside the box
  two_bodies.mesh.append("other.msh");
  EXPECT_EQ(rejected_input(two_bodies), "mesh");
  EXPECT_EQ(rejected_input(with([](ModalStudyOptions& o) { o.box->nx = 0; })), "box");
  // In range, but outside double precision together: a wave speed sqrt(E / rho) of inf
  // (was "the stable time step is 0 s"), and a 1e-300 m box whose elements have zero
  // volume (was "mesh: element 0 has non-positive volume").
  EXPECT_EQ(rejected_input(with([](ModalStudyOptions& o) {
              o.E = 1e308;
              o.rho = 1e-300;
            })),
            "E");
  EXPECT_EQ(rejected_input(with([](ModalStudyOptions& o) { o.box->lx = o.box->ly = o.box->lz = 1e-300; })), "box");
}

}  // namespace
}  // namespace cosim::app
