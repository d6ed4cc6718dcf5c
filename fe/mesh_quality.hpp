#pragma once
// Reference-mesh quality: what a user checks before running a mesh (element count,
// corner Jacobians, edge lengths, aspect ratios), and the shortest edge that sizes
// finite-difference probes. Measures only; the caller decides what is acceptable.
#include <cstdint>

#include "fe/mesh.hpp"

namespace cosim::fe {

struct MeshQuality {
  Index nodes = 0, elements = 0;
  // Scaled Jacobian of each element corner: det(e1, e2, e3) / (|e1| |e2| |e3|) of the
  // three edges leaving the corner in right-handed order (Knupp, "Achieving finite
  // element mesh quality via optimization of the Jacobian matrix norm and associated
  // quantities", IJNME 48 (2000); the Verdict library's hex and tet scaled Jacobian).
  // 1 for a cube corner and (with the sqrt(2) of Verdict's tet normalisation) for a
  // regular tet; <= 0 at an inverted or degenerate corner.
  double min_scaled_jacobian = 0.0, max_scaled_jacobian = 0.0;
  double min_edge_m = 0.0, max_edge_m = 0.0;
  double max_aspect_ratio = 0.0;  // max over elements of longest / shortest edge
  Index inverted_elements = 0;    // elements with a corner of scaled Jacobian <= 0
  Index first_inverted = -1;      // the global id of the first of them, -1 if none
  Index worst_element = -1;       // the element of min_scaled_jacobian
};

// Measures every element of `mesh` (its reference coordinates).
MeshQuality measure_mesh_quality(const Mesh& mesh);

// The shortest element edge of `mesh` (m); 0 for a mesh without elements.
double shortest_element_edge(const Mesh& mesh);

}  // namespace cosim::fe
