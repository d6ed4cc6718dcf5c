// Finger recipes (src/scene/finger_recipe.cpp): the spec keeps what the file says,
// effective_finger() fills the rest from the model (paper Table 5).
#include <gtest/gtest.h>

#include "src/scene/finger_recipe.hpp"

using namespace cosim::app;

TEST(SceneFingerRecipe, ModelsOfThePaper) {
  FingerGeneratorSpec f;  // SM-A, 4.5 in
  FingerRecipe r = effective_finger(f);
  EXPECT_EQ(r.divisions_section, 5);
  EXPECT_EQ(r.divisions_length, 29);  // Table 5
  EXPECT_EQ(r.rib_count, 0);
  EXPECT_EQ(r.root_taper_scale, 1.0);
  f.model = FingerModel::SmB;
  r = effective_finger(f);
  EXPECT_EQ(r.divisions_section, 9);
  EXPECT_EQ(r.divisions_length, 58);
  f.model = FingerModel::Dm;
  f.length_m = 0.0762;  // 3 in: Table 8's 20 divisions
  r = effective_finger(f);
  EXPECT_EQ(r.divisions_length, 20);
  EXPECT_EQ(r.rib_count, 4);
  EXPECT_DOUBLE_EQ(r.root_taper_length_m, 0.2 * 0.0762);
  EXPECT_DOUBLE_EQ(r.rib_width_m, 2.5 * 0.0762 / 20);
}

TEST(SceneFingerRecipe, GivenValuesWinAndRibWidthFollowsDivisions) {
  FingerGeneratorSpec f;
  f.model = FingerModel::Dm;
  f.divisions_length = 58;
  f.rib_count = 2;
  const FingerRecipe r = effective_finger(f);
  EXPECT_EQ(r.divisions_length, 58);
  EXPECT_EQ(r.rib_count, 2);
  // The recipe's rib width is 2.5 axial elements of the divisions that run.
  EXPECT_DOUBLE_EQ(r.rib_width_m, 2.5 * f.length_m / 58);
  f.rib_width_m = 0.01;
  EXPECT_EQ(effective_finger(f).rib_width_m, 0.01);
}
