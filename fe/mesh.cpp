#include "fe/mesh.hpp"

#include <algorithm>
#include <limits>

#include "fe/error.hpp"
#include "fe/geometry.hpp"

namespace cosim::fe {

const char* to_string(ElementType type) {
  switch (type) {
    case ElementType::Hex8: return "hex8";
    case ElementType::Tet4: return "tet4";
  }
  return "unknown";
}

Index Mesh::num_elements() const {
  Index n = 0;
  for (const auto& block : blocks) n += block.num_elements();
  return n;
}

Index Mesh::add_node(double px, double py, double pz) {
  x.push_back(px);
  y.push_back(py);
  z.push_back(pz);
  return static_cast<Index>(x.size() - 1);
}

Index Mesh::global_element_id(std::size_t b, Index e) const {
  Index offset = 0;
  for (std::size_t i = 0; i < b; ++i) offset += blocks[i].num_elements();
  return offset + e;
}

void Mesh::validate() const {
  if (y.size() != x.size() || z.size() != x.size())
    throw InvalidParameter("mesh", "coordinate arrays differ in length");
  const Index n = num_nodes();
  Index global = 0;
  for (const auto& block : blocks) {
    const int npe = nodes_per_element(block.type);
    if (block.connectivity.size() % npe != 0)
      throw InvalidParameter("mesh", "block '" + block.name + "' connectivity is not a multiple of " +
                                         std::to_string(npe));
    for (Index e = 0; e < block.num_elements(); ++e, ++global) {
      const Index* nodes = block.element_nodes(e);
      double p[8][3];
      for (int a = 0; a < npe; ++a) {
        if (nodes[a] < 0 || nodes[a] >= n)
          throw InvalidParameter("mesh", "element " + std::to_string(global) + " refers to node " +
                                             std::to_string(nodes[a]) + " outside 0.." +
                                             std::to_string(n - 1));
        p[a][0] = x[nodes[a]];
        p[a][1] = y[nodes[a]];
        p[a][2] = z[nodes[a]];
      }
      const double volume = block.type == ElementType::Hex8 ? hex8_volume(p) : tet4_volume(p);
      if (!(volume > 0.0))
        throw InvalidParameter("mesh", "element " + std::to_string(global) +
                                           " has non-positive volume " + std::to_string(volume) +
                                           " (inverted or degenerate node order)");
    }
  }
  for (const auto& [name, nodes] : node_sets)
    for (Index i : nodes)
      if (i < 0 || i >= n)
        throw InvalidParameter("mesh", "node set '" + name + "' refers to node " + std::to_string(i));
  const Index ne = num_elements();
  for (const auto& [name, elements] : element_sets)
    for (Index i : elements)
      if (i < 0 || i >= ne)
        throw InvalidParameter("mesh",
                               "element set '" + name + "' refers to element " + std::to_string(i));
}

std::array<double, 6> Mesh::bounding_box() const {
  constexpr double inf = std::numeric_limits<double>::infinity();
  std::array<double, 6> box{inf, inf, inf, -inf, -inf, -inf};
  for (Index i = 0; i < num_nodes(); ++i) {
    box[0] = std::min(box[0], x[i]);
    box[1] = std::min(box[1], y[i]);
    box[2] = std::min(box[2], z[i]);
    box[3] = std::max(box[3], x[i]);
    box[4] = std::max(box[4], y[i]);
    box[5] = std::max(box[5], z[i]);
  }
  return box;
}

}  // namespace cosim::fe
