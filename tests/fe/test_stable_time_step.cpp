#include "fe/stable_time_step.hpp"

#include <gtest/gtest.h>

using namespace cosim::fe;

// Paper Table 2: L1 = 10 mm, E = 69 GPa, rho = 2700, nu = 0.33, c = 5355 m/s.
TEST(StableTimeStep, ReproducesTable2) {
  const double E = 69e9, rho = 2700, nu = 0.33, L1 = 0.01;
  const auto tri = reference_element_stable_step(StableStepElement::ShellTri, L1, L1, 0, E, rho, nu);
  const auto quad1 = reference_element_stable_step(StableStepElement::ShellQuad, L1, L1, 0, E, rho, nu);
  const auto quad2 = reference_element_stable_step(StableStepElement::ShellQuad, L1, 0.5 * L1, 0, E, rho, nu);
  EXPECT_NEAR(tri.wave_speed, 5355, 0.5);
  EXPECT_NEAR(tri.characteristic_length / L1, 0.71, 0.005);
  EXPECT_NEAR(quad1.characteristic_length / L1, 1.0, 1e-12);
  EXPECT_NEAR(quad2.characteristic_length / L1, 0.5, 1e-12);
  EXPECT_NEAR(tri.critical_step * 1e6, 1.32, 0.005);
  EXPECT_NEAR(quad1.critical_step * 1e6, 1.87, 0.005);
  EXPECT_NEAR(quad2.critical_step * 1e6, 0.93, 0.005);
  // The paper derived its step counts from dt_c already rounded to 3 digits (1/1.32 us
  // = 758) and quad 2 as twice quad 1 (1070); the unrounded counts 757.3 / 534.8 /
  // 1070.9 agree with the printed ones to 3 significant digits within 0.15%.
  EXPECT_NEAR(1e-3 / tri.critical_step, 758, 758 * 1.5e-3);
  EXPECT_NEAR(1e-3 / quad1.critical_step, 535, 535 * 1.5e-3);
  EXPECT_NEAR(1e-3 / quad2.critical_step, 1070, 1070 * 1.5e-3);
}
