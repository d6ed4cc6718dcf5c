// Node selectors (src/scene/selectors.cpp): set names and coordinate predicates.
#include <gtest/gtest.h>

#include <stdexcept>

#include "src/scene/selectors.hpp"

using namespace cosim::app;

TEST(SceneHelpers, NodeSelectorParsing) {
  const NodeSelector a = parse_node_selector("x<=0");
  EXPECT_EQ(a.kind, NodeSelector::Kind::Predicate);
  EXPECT_TRUE(a.matches({0.0, 5.0, 5.0}, 1e-9));
  EXPECT_TRUE(a.matches({1e-10, 0, 0}, 1e-9));
  EXPECT_FALSE(a.matches({1e-3, 0, 0}, 1e-9));
  const NodeSelector b = parse_node_selector(" y > 0.01 ");
  EXPECT_EQ(b.axis, 1);
  EXPECT_EQ(b.op, NodeSelector::Op::Gt);
  EXPECT_FALSE(b.matches({0, 0.01, 0}, 1e-9));
  const NodeSelector c = parse_node_selector("z==-2.5e-3");
  EXPECT_EQ(c.op, NodeSelector::Op::Eq);
  EXPECT_DOUBLE_EQ(c.value, -2.5e-3);
  EXPECT_EQ(parse_node_selector("tip_center").kind, NodeSelector::Kind::Set);
  EXPECT_THROW(parse_node_selector("x=>1"), std::invalid_argument);
  EXPECT_THROW(parse_node_selector("x<1m"), std::invalid_argument);
}
