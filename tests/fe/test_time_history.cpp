// The shared history g(t) of loads and gravity (fe/time_history.hpp): each shape's
// values at known points, the table's interpolation and holds, integrals, refusals.
#include "fe/time_history.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace cosim::fe {
namespace {

TEST(TimeHistory, ShapesTakeTheirClosedFormValues) {
  const double pi = std::numbers::pi;
  TimeHistory h{HistoryShape::Cosine, 1.0, 2.0, {}};
  EXPECT_EQ(h.at(0.5), 0.0);
  EXPECT_DOUBLE_EQ(h.at(2.0), 0.5);  // (1 - cos(pi / 2)) / 2
  EXPECT_DOUBLE_EQ(h.at(1.5), (1.0 - std::cos(pi / 4)) / 2);
  EXPECT_EQ(h.at(3.0), 1.0);
  EXPECT_EQ(h.at(10.0), 1.0);
  h.shape = HistoryShape::Ramp;
  EXPECT_DOUBLE_EQ(h.at(1.5), 0.25);
  EXPECT_EQ(h.at(4.0), 1.0);
  h.shape = HistoryShape::HalfSine;
  EXPECT_DOUBLE_EQ(h.at(2.0), 1.0);
  EXPECT_EQ(h.at(3.5), 0.0);
  h.shape = HistoryShape::Constant;
  EXPECT_EQ(h.at(2.0), 1.0);
  EXPECT_EQ(h.at(3.5), 0.0);
  h.duration = 0.0;
  EXPECT_EQ(h.at(100.0), 1.0);
  h.shape = HistoryShape::Cosine;
  EXPECT_EQ(h.at(1.0), 1.0);  // T = 0: a step at start
}

TEST(TimeHistory, TableIsPiecewiseLinearAndHeldAtBothEnds) {
  TimeHistory h{
      HistoryShape::Tabulated, 1.0, 0.0, {{0.1, 2.0}, {0.2, 4.0}, {0.4, 0.0}}};  // times relative to start = 1 s
  EXPECT_EQ(h.at(0.0), 2.0);                                                     // the first value before the table
  EXPECT_DOUBLE_EQ(h.at(1.15), 3.0);
  EXPECT_DOUBLE_EQ(h.at(1.3), 2.0);
  EXPECT_EQ(h.at(9.0), 0.0);
  // Trapezoids: but the first value (2) is held before the table: never ends.
  EXPECT_TRUE(std::isinf(h.integral()));
  h.table = {{0.0, 0.0}, {0.1, 1.0}, {0.3, 0.0}};
  EXPECT_DOUBLE_EQ(h.integral(), 0.15);
}

TEST(TimeHistory, IntegralsOfTheEndingShapes) {
  EXPECT_DOUBLE_EQ((TimeHistory{HistoryShape::HalfSine, 0.0, 0.3, {}}).integral(), 0.6 / std::numbers::pi);
  EXPECT_DOUBLE_EQ((TimeHistory{HistoryShape::Constant, 5.0, 0.3, {}}).integral(), 0.3);
  EXPECT_TRUE(std::isinf((TimeHistory{HistoryShape::Ramp, 0.0, 0.3, {}}).integral()));
  EXPECT_TRUE(std::isinf((TimeHistory{HistoryShape::Cosine, 0.0, 0.3, {}}).integral()));
}

TEST(TimeHistory, BadTablesAreNamed) {
  EXPECT_NE(history_table_problem({}), "");
  const HistoryPoint repeated[] = {{0.0, 1.0}, {0.0, 2.0}};
  EXPECT_NE(history_table_problem(repeated).find("increase"), std::string::npos);
  const HistoryPoint nan[] = {{0.0, std::nan("")}};
  EXPECT_NE(history_table_problem(nan).find("finite"), std::string::npos);
  const HistoryPoint good[] = {{0.0, 0.0}, {1.0, 1.0}};
  EXPECT_EQ(history_table_problem(good), "");
}

}  // namespace
}  // namespace cosim::fe
