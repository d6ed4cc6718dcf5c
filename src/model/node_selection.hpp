#pragma once
// Nodes chosen by a node selector (node set names and coordinate predicates combined
// with && and ||; src/scene/selectors.hpp), evaluated on the body's local (unplaced)
// coordinates.
#include <array>
#include <stdexcept>
#include <string>
#include <vector>

#include "fe/mesh.hpp"
#include "src/scene/spec.hpp"

namespace cosim::app {

// The selected nodes, ascending; predicates take `tolerance` (m) of slack (see
// NodeSelector::Term::matches). A set the mesh lacks throws std::invalid_argument
// listing the mesh's sets. An empty selection is not an error here.
std::vector<fe::Index> evaluate_node_selector(const fe::Mesh& mesh, const std::array<std::vector<double>, 3>& local,
                                              const NodeSelector& selector, double tolerance);

// The scene's selection: a millionth of the mesh size of slack; an unknown set or an
// empty selection is a SceneRuntimeError naming `key` (and the body, when given).
std::vector<fe::Index> select_nodes(const fe::Mesh& mesh, const std::array<std::vector<double>, 3>& local,
                                    const NodeSelector& selector, const std::string& key, const std::string& body = "");

}  // namespace cosim::app
