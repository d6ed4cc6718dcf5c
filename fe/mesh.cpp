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
      throw InvalidParameter("mesh",
                             "block '" + block.name + "' connectivity is not a multiple of " + std::to_string(npe));
    for (Index e = 0; e < block.num_elements(); ++e, ++global) {
      const Index* nodes = block.element_nodes(e);
      for (int a = 0; a < npe; ++a)
        if (nodes[a] < 0 || nodes[a] >= n)
          throw InvalidParameter("mesh", "element " + std::to_string(global) + " refers to node " +
                                             std::to_string(nodes[a]) + " outside 0.." + std::to_string(n - 1));
      const double volume = element_volume(*this, block, e);
      if (!(volume > 0.0))
        throw InvalidParameter("mesh", "element " + std::to_string(global) + " has non-positive volume " +
                                           std::to_string(volume) + " (inverted or degenerate node order)");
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
        throw InvalidParameter("mesh", "element set '" + name + "' refers to element " + std::to_string(i));
}

void element_coordinates(const Mesh& mesh, const ElementBlock& block, Index e, double p[8][3]) {
  const Index* nodes = block.element_nodes(e);
  for (int a = 0; a < nodes_per_element(block.type); ++a) {
    p[a][0] = mesh.x[nodes[a]];
    p[a][1] = mesh.y[nodes[a]];
    p[a][2] = mesh.z[nodes[a]];
  }
}

double element_volume(const Mesh& mesh, const ElementBlock& block, Index e) {
  double p[8][3];
  element_coordinates(mesh, block, e, p);
  return block.type == ElementType::Hex8 ? hex8_volume(p) : tet4_volume(p);
}

double mesh_volume(const Mesh& mesh) {
  double total = 0.0;
  for (const auto& block : mesh.blocks)
    for (Index e = 0; e < block.num_elements(); ++e) total += element_volume(mesh, block, e);
  return total;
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

namespace cosim::fe {

namespace {
// A face keyed by its sorted node tuple; triangles pad the fourth slot with -1 so that
// a triangle never compares equal to a quad.
struct FaceRecord {
  std::array<Index, 4> key;
  BoundaryFace face;
};
}  // namespace

BoundarySurface extract_boundary(const Mesh& mesh) {
  // Collect every element face in (element, local face) order, so that the output,
  // which keeps this order, is deterministic.
  std::vector<FaceRecord> records;
  std::size_t total_faces = 0;
  for (const auto& block : mesh.blocks)
    total_faces += static_cast<std::size_t>(block.num_elements()) * (block.type == ElementType::Hex8 ? 6 : 4);
  records.reserve(total_faces);

  Index global = 0;
  for (const auto& block : mesh.blocks) {
    for (Index e = 0; e < block.num_elements(); ++e, ++global) {
      const Index* nodes = block.element_nodes(e);
      auto add = [&](const int* local, int count) {
        FaceRecord record{};
        record.face.num_nodes = count;
        record.face.element = global;
        record.key = {-1, -1, -1, -1};
        for (int a = 0; a < count; ++a) record.face.nodes[a] = record.key[a] = nodes[local[a]];
        if (count == 3) record.face.nodes[3] = -1;
        std::sort(record.key.begin(), record.key.begin() + count);
        records.push_back(record);
      };
      if (block.type == ElementType::Hex8)
        for (const auto& f : kHexFaces) add(f, 4);
      else
        for (const auto& f : kTetFaces) add(f, 3);
    }
  }

  // Sort face indices by key (O(F log F)); equal keys are adjacent, and a face whose key
  // occurs exactly once belongs to one element only, i.e. lies on the boundary.
  std::vector<std::size_t> order(records.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return records[a].key != records[b].key ? records[a].key < records[b].key : a < b;
  });
  std::vector<char> on_boundary(records.size(), 0);
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i + 1;
    while (j < order.size() && records[order[j]].key == records[order[i]].key) ++j;
    if (j - i == 1) on_boundary[order[i]] = 1;
    i = j;
  }

  BoundarySurface surface;
  for (std::size_t i = 0; i < records.size(); ++i) {
    if (!on_boundary[i]) continue;
    const BoundaryFace& face = records[i].face;
    surface.faces.push_back(face);
    for (int a = 0; a < face.num_nodes; ++a) surface.nodes.push_back(face.nodes[a]);
  }
  std::sort(surface.nodes.begin(), surface.nodes.end());
  surface.nodes.erase(std::unique(surface.nodes.begin(), surface.nodes.end()), surface.nodes.end());
  return surface;
}

}  // namespace cosim::fe
