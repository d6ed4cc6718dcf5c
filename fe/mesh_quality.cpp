#include "fe/mesh_quality.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cosim::fe {
namespace {

// The three neighbours of each corner, right-handed (det > 0 for a valid element):
// C3D8 / VTK_HEXAHEDRON bottom face 0-1-2-3 counter-clockwise seen from the top 4-7,
// C3D4 / VTK_TETRA with node 3 on the positive side of 0-1-2.
constexpr int kHexCorner[8][3] = {{1, 3, 4}, {2, 0, 5}, {3, 1, 6}, {0, 2, 7},
                                  {7, 5, 0}, {4, 6, 1}, {5, 7, 2}, {6, 4, 3}};
constexpr int kTetCorner[4][3] = {{1, 2, 3}, {2, 0, 3}, {0, 1, 3}, {1, 0, 2}};
constexpr int kHexEdges[12][2] = {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {4, 5}, {5, 6},
                                  {6, 7}, {7, 4}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
constexpr int kTetEdges[6][2] = {{0, 1}, {1, 2}, {2, 0}, {0, 3}, {1, 3}, {2, 3}};

double distance(const double a[3], const double b[3]) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

// Shortest and longest edge of element `e`.
void edge_range(const ElementBlock& block, const double p[8][3], double& shortest, double& longest) {
  shortest = std::numeric_limits<double>::infinity();
  longest = 0.0;
  const bool hex = block.type == ElementType::Hex8;
  const int count = hex ? 12 : 6;
  for (int k = 0; k < count; ++k) {
    const int* edge = hex ? kHexEdges[k] : kTetEdges[k];
    const double l = distance(p[edge[0]], p[edge[1]]);
    shortest = std::min(shortest, l);
    longest = std::max(longest, l);
  }
}

// Minimum over the corners of the scaled Jacobian (see MeshQuality).
double min_corner_scaled_jacobian(const ElementBlock& block, const double p[8][3]) {
  const bool hex = block.type == ElementType::Hex8;
  const int corners = hex ? 8 : 4;
  // Verdict's tet normalisation: a regular tet's corner gives 1/sqrt(2) unscaled.
  const double scale = hex ? 1.0 : std::sqrt(2.0);
  double lowest = std::numeric_limits<double>::infinity();
  for (int a = 0; a < corners; ++a) {
    const int* n = hex ? kHexCorner[a] : kTetCorner[a];
    double e[3][3];
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 3; ++c) e[k][c] = p[n[k]][c] - p[a][c];
    const double det = e[0][0] * (e[1][1] * e[2][2] - e[1][2] * e[2][1]) -
                       e[0][1] * (e[1][0] * e[2][2] - e[1][2] * e[2][0]) +
                       e[0][2] * (e[1][0] * e[2][1] - e[1][1] * e[2][0]);
    const double lengths = std::sqrt((e[0][0] * e[0][0] + e[0][1] * e[0][1] + e[0][2] * e[0][2]) *
                                     (e[1][0] * e[1][0] + e[1][1] * e[1][1] + e[1][2] * e[1][2]) *
                                     (e[2][0] * e[2][0] + e[2][1] * e[2][1] + e[2][2] * e[2][2]));
    // A corner with a zero-length edge is degenerate: 0, not 0/0.
    const double scaled = lengths > 0.0 ? scale * det / lengths : 0.0;
    lowest = std::min(lowest, std::isfinite(scaled) ? scaled : 0.0);
  }
  return lowest;
}

}  // namespace

MeshQuality measure_mesh_quality(const Mesh& mesh) {
  MeshQuality q;
  q.nodes = mesh.num_nodes();
  q.min_scaled_jacobian = std::numeric_limits<double>::infinity();
  q.max_scaled_jacobian = -std::numeric_limits<double>::infinity();
  q.min_edge_m = std::numeric_limits<double>::infinity();
  Index global = 0;
  double p[8][3];
  for (const ElementBlock& block : mesh.blocks)
    for (Index e = 0; e < block.num_elements(); ++e, ++global) {
      element_coordinates(mesh, block, e, p);
      const double sj = min_corner_scaled_jacobian(block, p);
      if (sj < q.min_scaled_jacobian) {
        q.min_scaled_jacobian = sj;
        q.worst_element = global;
      }
      q.max_scaled_jacobian = std::max(q.max_scaled_jacobian, sj);
      if (!(sj > 0.0)) {
        if (q.inverted_elements == 0) q.first_inverted = global;
        ++q.inverted_elements;
      }
      double shortest = 0.0, longest = 0.0;
      edge_range(block, p, shortest, longest);
      q.min_edge_m = std::min(q.min_edge_m, shortest);
      q.max_edge_m = std::max(q.max_edge_m, longest);
      const double aspect = shortest > 0.0 ? longest / shortest : std::numeric_limits<double>::infinity();
      q.max_aspect_ratio = std::max(q.max_aspect_ratio, aspect);
    }
  q.elements = global;
  if (global == 0) q.min_scaled_jacobian = q.max_scaled_jacobian = q.min_edge_m = 0.0;
  return q;
}

double shortest_element_edge(const Mesh& mesh) {
  double shortest_all = std::numeric_limits<double>::infinity();
  double p[8][3];
  for (const ElementBlock& block : mesh.blocks)
    for (Index e = 0; e < block.num_elements(); ++e) {
      element_coordinates(mesh, block, e, p);
      double shortest = 0.0, longest = 0.0;
      edge_range(block, p, shortest, longest);
      shortest_all = std::min(shortest_all, shortest);
    }
  return std::isfinite(shortest_all) ? shortest_all : 0.0;
}

}  // namespace cosim::fe
