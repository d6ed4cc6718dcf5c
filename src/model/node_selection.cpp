#include "src/model/node_selection.hpp"

#include <algorithm>

#include "src/common/text.hpp"
#include "src/model/model_error.hpp"

namespace cosim::app {

std::vector<fe::Index> select_nodes(const fe::Mesh& mesh, const std::array<std::vector<double>, 3>& local,
                                    const NodeSelector& s, const std::string& k) {
  std::vector<fe::Index> nodes;
  if (s.kind == NodeSelector::Kind::Set) {
    const auto it = mesh.node_sets.find(s.set);
    if (it == mesh.node_sets.end()) {
      std::string known;
      for (const auto& [name, set] : mesh.node_sets) known += (known.empty() ? "" : ", ") + name;
      throw SceneRuntimeError(k, "the mesh has no node set \"" + s.set + "\"" +
                                     (known.empty() ? " (it has none)" : " (it has: " + known + ")"));
    }
    nodes = it->second;
  } else {
    // Slack for <=, >=, ==: a millionth of the mesh size, so "x<=0" catches x = -1e-18.
    const auto box = mesh.bounding_box();
    const double size = std::max({box[3] - box[0], box[4] - box[1], box[5] - box[2]});
    const double tolerance = 1e-6 * size;
    for (fe::Index i = 0; i < mesh.num_nodes(); ++i)
      if (s.matches({local[0][i], local[1][i], local[2][i]}, tolerance)) nodes.push_back(i);
  }
  if (nodes.empty()) throw SceneRuntimeError(k, "\"" + s.text + "\" selects no node of the mesh");
  return nodes;
}

}  // namespace cosim::app
