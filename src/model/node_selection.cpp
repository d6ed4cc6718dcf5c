#include "src/model/node_selection.hpp"

#include <algorithm>

#include "src/common/text.hpp"
#include "src/model/model_error.hpp"

namespace cosim::app {

std::vector<fe::Index> evaluate_node_selector(const fe::Mesh& mesh, const std::array<std::vector<double>, 3>& local,
                                              const NodeSelector& s, double tolerance) {
  // Set terms as membership flags, looked up once.
  std::vector<std::vector<const std::vector<fe::Index>*>> sets(s.any_of.size());
  for (std::size_t g = 0; g < s.any_of.size(); ++g)
    for (const NodeSelector::Term& t : s.any_of[g]) {
      if (t.kind != NodeSelector::Kind::Set) continue;
      const auto it = mesh.node_sets.find(t.set);
      if (it == mesh.node_sets.end()) {
        std::string known;
        for (const auto& [name, set] : mesh.node_sets) known += (known.empty() ? "" : ", ") + name;
        throw std::invalid_argument("the mesh has no node set \"" + t.set + "\"" +
                                    (known.empty() ? " (it has none)" : " (it has: " + known + ")"));
      }
      sets[g].push_back(&it->second);
    }
  const fe::Index n = mesh.num_nodes();
  std::vector<unsigned char> selected(static_cast<std::size_t>(n), 0), in_sets;
  for (std::size_t g = 0; g < s.any_of.size(); ++g) {
    // The group's sets intersected (all nodes when it has none), then its predicates.
    in_sets.assign(static_cast<std::size_t>(n), sets[g].empty() ? 1 : 0);
    for (std::size_t k = 0; k < sets[g].size(); ++k) {
      std::vector<unsigned char> member(static_cast<std::size_t>(n), 0);
      for (const fe::Index i : *sets[g][k])
        if (i >= 0 && i < n) member[static_cast<std::size_t>(i)] = 1;
      for (fe::Index i = 0; i < n; ++i)
        in_sets[static_cast<std::size_t>(i)] =
            k == 0 ? member[static_cast<std::size_t>(i)]
                   : (in_sets[static_cast<std::size_t>(i)] & member[static_cast<std::size_t>(i)]);
    }
    for (fe::Index i = 0; i < n; ++i) {
      const auto u = static_cast<std::size_t>(i);
      if (!in_sets[u] || selected[u]) continue;
      const Vec3d p{local[0][u], local[1][u], local[2][u]};
      selected[u] = std::all_of(s.any_of[g].begin(), s.any_of[g].end(), [&](const NodeSelector::Term& t) {
        return t.kind == NodeSelector::Kind::Set || t.matches(p, tolerance);
      });
    }
  }
  std::vector<fe::Index> nodes;
  for (fe::Index i = 0; i < n; ++i)
    if (selected[static_cast<std::size_t>(i)]) nodes.push_back(i);
  return nodes;
}

std::vector<fe::Index> select_nodes(const fe::Mesh& mesh, const std::array<std::vector<double>, 3>& local,
                                    const NodeSelector& s, const std::string& k, const std::string& body) {
  // Slack for <=, >=, ==: a millionth of the mesh size, so "x<=0" catches x = -1e-18.
  const auto box = mesh.bounding_box();
  const double size = std::max({box[3] - box[0], box[4] - box[1], box[5] - box[2]});
  // A single node set keeps its own order (a probe's mean, a load's split follow it).
  if (s.any_of.size() == 1 && s.any_of[0].size() == 1 && s.any_of[0][0].kind == NodeSelector::Kind::Set) {
    const auto it = mesh.node_sets.find(s.any_of[0][0].set);
    if (it != mesh.node_sets.end() && !it->second.empty()) return it->second;
  }
  std::vector<fe::Index> nodes;
  try {
    nodes = evaluate_node_selector(mesh, local, s, 1e-6 * size);
  } catch (const std::invalid_argument& e) {
    throw SceneRuntimeError(k, e.what());
  }
  if (nodes.empty())
    throw SceneRuntimeError(
        k, "\"" + s.text + "\" selects no node of " + (body.empty() ? std::string("the mesh") : "FE body " + body));
  return nodes;
}

}  // namespace cosim::app
