#pragma once
// An FE body's mesh as its spec says: a generator (box, finger, ellipsoid with an
// optional half cut) or a file (.msh, .inp), then the element choice (tet4 splits
// hexes into six tets; hex8 on a tet mesh is refused). In the body's local frame.
#include <string>

#include "fe/mesh.hpp"
#include "src/scene/spec.hpp"

namespace cosim::app {

// Throws SceneRuntimeError naming `key` (the body's key, "fe_bodies.0") + ".mesh" or
// ".element".
fe::Mesh build_fe_mesh(const FeBodySpec& body, const std::string& key);

}  // namespace cosim::app
