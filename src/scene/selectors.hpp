#pragma once
// Node selectors as written in a scene: a node set name ("root", "tip", a Gmsh
// physical group) or a coordinate predicate on the local reference coordinates
// ("x<=0", "y > 0.01", "z==0"; NodeSelector in src/scene/spec.hpp).
#include <string>

#include "src/scene/spec.hpp"

namespace cosim::app {

// Parses a node selector ("tip", "x<=0"); throws std::invalid_argument with the reason.
NodeSelector parse_node_selector(const std::string& text);

}  // namespace cosim::app
