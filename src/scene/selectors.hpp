#pragma once
// Node selectors as written in a scene (NodeSelector in src/scene/spec.hpp): node set
// names and coordinate predicates on the local reference coordinates, combined with
// && (or ","), || and parentheses: "tip", "x<=0", "x>=0.1 && y>=0.005",
// "root || (x<=0 && z>=0)". The one parser of scenes and `cosim modal --fix`.
#include <string>

#include "src/scene/spec.hpp"

namespace cosim::app {

// The grammar, for messages.
extern const char* const kNodeSelectorSyntax;

// Parses a node selector; throws std::invalid_argument naming the offending part.
NodeSelector parse_node_selector(const std::string& text);

}  // namespace cosim::app
