// Node selectors (src/scene/selectors.cpp): set names and coordinate predicates,
// combined with && (","), || (&& binding tighter) and parentheses.
#include <gtest/gtest.h>

#include <stdexcept>

#include "src/scene/selectors.hpp"

using namespace cosim::app;

namespace {

// Whether a selector of predicates only selects a node at p.
bool selects(const NodeSelector& s, const Vec3d& p) {
  for (const auto& group : s.any_of) {
    bool all = true;
    for (const auto& t : group) all = all && t.matches(p, 1e-9);
    if (all) return true;
  }
  return false;
}

std::string message_of(const std::string& text) {
  try {
    parse_node_selector(text);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(SceneHelpers, NodeSelectorParsing) {
  const NodeSelector a = parse_node_selector("x<=0");
  ASSERT_EQ(a.any_of.size(), 1u);
  EXPECT_EQ(a.any_of[0][0].kind, NodeSelector::Kind::Predicate);
  EXPECT_TRUE(a.any_of[0][0].matches({0.0, 5.0, 5.0}, 1e-9));
  EXPECT_TRUE(a.any_of[0][0].matches({1e-10, 0, 0}, 1e-9));
  EXPECT_FALSE(a.any_of[0][0].matches({1e-3, 0, 0}, 1e-9));
  const NodeSelector::Term b = parse_node_selector(" y > 0.01 ").any_of[0][0];
  EXPECT_EQ(b.axis, 1);
  EXPECT_EQ(b.op, NodeSelector::Op::Gt);
  EXPECT_FALSE(b.matches({0, 0.01, 0}, 1e-9));
  const NodeSelector::Term c = parse_node_selector("z==-2.5e-3").any_of[0][0];
  EXPECT_EQ(c.op, NodeSelector::Op::Eq);
  EXPECT_DOUBLE_EQ(c.value, -2.5e-3);
  const NodeSelector tip = parse_node_selector("tip_center");
  EXPECT_EQ(tip.any_of[0][0].kind, NodeSelector::Kind::Set);
  EXPECT_EQ(tip.any_of[0][0].set, "tip_center");
  EXPECT_THROW(parse_node_selector("x=>1"), std::invalid_argument);
  EXPECT_THROW(parse_node_selector("x<1m"), std::invalid_argument);
}

// && binds tighter than ||: a || b && c = a || (b && c); parentheses override; "," is &&.
TEST(SceneHelpers, CombinedSelectorsFollowPrecedence) {
  const NodeSelector s = parse_node_selector("x<=0 || y>=1 && z>=1");
  ASSERT_EQ(s.any_of.size(), 2u);
  EXPECT_EQ(s.any_of[0].size(), 1u);
  EXPECT_EQ(s.any_of[1].size(), 2u);
  EXPECT_TRUE(selects(s, {-1, 0, 0}));
  EXPECT_TRUE(selects(s, {1, 1, 1}));
  EXPECT_FALSE(selects(s, {1, 1, 0}));
  const NodeSelector p = parse_node_selector("(x<=0 || y>=1) && z>=1");
  ASSERT_EQ(p.any_of.size(), 2u);  // multiplied out: x<=0 && z>=1 || y>=1 && z>=1
  EXPECT_FALSE(selects(p, {-1, 0, 0}));
  EXPECT_TRUE(selects(p, {-1, 0, 1}));
  EXPECT_TRUE(selects(p, {1, 1, 1}));
  const NodeSelector comma = parse_node_selector("x>=0, y>=0");
  ASSERT_EQ(comma.any_of.size(), 1u);
  EXPECT_EQ(comma.any_of[0].size(), 2u);
  // A set with a predicate: the terms keep their kinds.
  const NodeSelector edge = parse_node_selector("tip && y>=0.005");
  ASSERT_EQ(edge.any_of[0].size(), 2u);
  EXPECT_EQ(edge.any_of[0][0].kind, NodeSelector::Kind::Set);
  EXPECT_EQ(edge.any_of[0][1].kind, NodeSelector::Kind::Predicate);
}

// A bad selector names the offending part.
TEST(SceneHelpers, BadCombinedSelectorsNameTheirPart) {
  EXPECT_NE(message_of("x>=0 && w<1").find("'w<1' in 'x>=0 && w<1'"), std::string::npos) << message_of("x>=0 && w<1");
  EXPECT_NE(message_of("x>=0 &&").find("empty term"), std::string::npos);
  EXPECT_NE(message_of("tip || two words").find("'two words'"), std::string::npos);
  EXPECT_NE(message_of("(x>=0 || y>=0").find("without its ')'"), std::string::npos);
  EXPECT_NE(message_of("x>=0) && y>=0").find("unexpected ')"), std::string::npos);
  EXPECT_NE(message_of("x>=0 & y>=0").find("'x>=0 & y>=0'"), std::string::npos);
}
