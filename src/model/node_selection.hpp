#pragma once
// Nodes chosen by a scene's node selector (a node set name or a coordinate predicate),
// evaluated on the body's local (unplaced) coordinates.
#include <array>
#include <string>
#include <vector>

#include "fe/mesh.hpp"
#include "src/scene/spec.hpp"

namespace cosim::app {

// The selected nodes; an unknown set or an empty selection is a SceneRuntimeError
// naming `key` (the set error lists the mesh's sets).
std::vector<fe::Index> select_nodes(const fe::Mesh& mesh, const std::array<std::vector<double>, 3>& local,
                                    const NodeSelector& selector, const std::string& key);

}  // namespace cosim::app
