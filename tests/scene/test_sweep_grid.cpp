// The grid of `cosim sweep` (src/scene/sweep_grid.hpp): flow lists and comma lists,
// list values, the Cartesian product in order, refusals naming the --grid argument,
// and reading a run's JSON summary back.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "src/common/error.hpp"
#include "src/scene/sweep_grid.hpp"

namespace cosim::app {
namespace {

std::string error_of(const std::string& argument) {
  try {
    parse_grid_argument(argument);
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(SweepGrid, ParsesFlowAndCommaListsAndListValues) {
  const GridAxis a = parse_grid_argument("hand.initial_angle_deg=[30,33, 35]");
  EXPECT_EQ(a.key, "hand.initial_angle_deg");
  EXPECT_EQ(a.values, (std::vector<std::string>{"30", "33", "35"}));
  EXPECT_EQ(parse_grid_argument("load.mass_kg=0, 0.052").values, (std::vector<std::string>{"0", "0.052"}));
  EXPECT_EQ(parse_grid_argument("simulation.gravity=[[0,0,-9.81],[0, 0, -4.9]]").values,
            (std::vector<std::string>{"[0, 0, -9.81]", "[0, 0, -4.9]"}));
  EXPECT_EQ(parse_grid_argument("football.model=[rigid, deformable]").values,
            (std::vector<std::string>{"rigid", "deformable"}));
}

TEST(SweepGrid, CasesAreTheProductWithTheFirstGridSlowest) {
  const auto cases = grid_cases({parse_grid_argument("a=[1,2]"), parse_grid_argument("b=x,y,z")});
  ASSERT_EQ(cases.size(), 6u);
  EXPECT_EQ(cases[0], (std::vector<std::string>{"a=1", "b=x"}));
  EXPECT_EQ(cases[2], (std::vector<std::string>{"a=1", "b=z"}));
  EXPECT_EQ(cases[3], (std::vector<std::string>{"a=2", "b=x"}));
  EXPECT_THROW(grid_cases({parse_grid_argument("a=[1,2]"), parse_grid_argument("a=[3]")}), Error);
  // 10^6 cases: refused before anything is built.
  std::vector<GridAxis> big;
  for (int k = 0; k < 6; ++k) big.push_back(parse_grid_argument("k" + std::to_string(k) + "=0,1,2,3,4,5,6,7,8,9"));
  EXPECT_THROW(grid_cases(big), Error);
}

TEST(SweepGrid, BadArgumentsAreNamed) {
  EXPECT_NE(error_of("load.mass_kg").find("--grid load.mass_kg: expected KEY=VALUES"), std::string::npos);
  EXPECT_NE(error_of("=[1,2]").find("empty key"), std::string::npos);
  EXPECT_NE(error_of("a=[1, 2").find("not a YAML flow list"), std::string::npos);
  EXPECT_NE(error_of("a=[]").find("no values"), std::string::npos);
  EXPECT_NE(error_of("a=1,,2").find("an empty value"), std::string::npos);
  EXPECT_NE(error_of("a=[{b: 1}]").find("scalar or a flow list"), std::string::npos);
}

TEST(SweepGrid, ReadsAJsonSummaryBack) {
  const auto j = json_from_text(
      "{\"steps\": 929, \"dt_s\": 1.5e-05, \"completed\": true, \"name\": \"42\", "
      "\"stop_reason\": \"\", \"list\": [1, 2], \"none\": null}");
  ASSERT_TRUE(j.has_value());
  ASSERT_NE(j->members(), nullptr);
  const auto& m = *j->members();
  ASSERT_EQ(m.size(), 7u);
  EXPECT_EQ(m[0].first, "steps");
  EXPECT_EQ(m[0].second.scalar_text(), "929");
  EXPECT_EQ(m[1].second.scalar_text(), "1.5e-05");
  EXPECT_EQ(m[2].second.scalar_text(), "true");
  EXPECT_EQ(m[3].second.dump(0), "\"42\"") << "a quoted number stays a string";
  EXPECT_EQ(m[4].second.scalar_text(), "");
  EXPECT_FALSE(m[5].second.scalar_text().has_value());
  EXPECT_EQ(m[6].second.scalar_text(), "");
  EXPECT_FALSE(json_from_text("{\"a\": ").has_value());
  EXPECT_FALSE(json_from_text("12").has_value());
}

}  // namespace
}  // namespace cosim::app
