#pragma once
// Unstructured solid mesh: structure-of-arrays node coordinates, element blocks per
// element type and material, named node and element sets, and the boundary surface
// (for contact and output).
#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace cosim::fe {

using Index = std::int32_t;

enum class ElementType {
  Hex8,  // 8-node hexahedron, node order as Abaqus C3D8 / VTK_HEXAHEDRON
  Tet4,  // 4-node tetrahedron, node order as Abaqus C3D4 / VTK_TETRA
};

constexpr int nodes_per_element(ElementType type) { return type == ElementType::Hex8 ? 8 : 4; }
const char* to_string(ElementType type);

// Elements of one type; `connectivity` holds nodes_per_element(type) node indices per
// element, element after element. `first_element` is the global id of its first
// element (ids run through the blocks in order), used in messages and outputs.
struct ElementBlock {
  std::string name;
  ElementType type = ElementType::Hex8;
  std::vector<Index> connectivity;

  Index num_elements() const { return static_cast<Index>(connectivity.size() / nodes_per_element(type)); }
  const Index* element_nodes(Index e) const {
    return connectivity.data() + static_cast<std::size_t>(e) * nodes_per_element(type);
  }
};

struct Mesh {
  // Reference coordinates (m), one array per component.
  std::vector<double> x, y, z;
  std::vector<ElementBlock> blocks;
  std::map<std::string, std::vector<Index>> node_sets;
  // Element sets hold global element ids (block offsets applied).
  std::map<std::string, std::vector<Index>> element_sets;

  Index num_nodes() const { return static_cast<Index>(x.size()); }
  Index num_elements() const;
  Index add_node(double px, double py, double pz);
  // Global id of element `e` of block `b`.
  Index global_element_id(std::size_t b, Index e) const;

  // Throws MeshFileError-free InvalidParameter("mesh", ...) when connectivity points
  // outside the node range, arrays disagree in size, or an element has non-positive
  // reference volume (with the element id).
  void validate() const;

  // Bounding box [min x, min y, min z, max x, max y, max z].
  std::array<double, 6> bounding_box() const;
};

// Reference volume of element `e` of `block` (exact for trilinear hexes).
// Reference coordinates of element `e` of `block`: p[a] for its nodes a (8 for a hex,
// the first 4 rows for a tet).
void element_coordinates(const Mesh& mesh, const ElementBlock& block, Index e, double p[8][3]);
double element_volume(const Mesh& mesh, const ElementBlock& block, Index e);
// Sum of all element volumes.
double mesh_volume(const Mesh& mesh);

// One boundary face: 3 (triangle) or 4 (quad) node indices, ordered so that the
// right-hand normal points out of the body; `element` is the global element id it
// belongs to.
struct BoundaryFace {
  std::array<Index, 4> nodes{};
  int num_nodes = 4;
  Index element = 0;
};

struct BoundarySurface {
  std::vector<BoundaryFace> faces;
  // Sorted unique node indices on the boundary.
  std::vector<Index> nodes;
};

// Faces that belong to exactly one element (hex faces and tet faces may be mixed).
BoundarySurface extract_boundary(const Mesh& mesh);

}  // namespace cosim::fe
