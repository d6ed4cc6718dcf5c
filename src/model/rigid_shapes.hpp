#pragma once
// A rigid body's collision shape as its spec says: box, cylinder, plane, ellipsoid, or
// a closed triangle surface read from an OBJ or STL file.
#include <string>

#include "rigid/shapes.hpp"
#include "src/scene/spec.hpp"

namespace cosim::app {

// Throws SceneRuntimeError naming `key` (the body's key, "rigid_bodies.0") +
// ".shape.mesh.file" for a surface that cannot be read.
rigid::Shape make_rigid_shape(const RigidShapeSpec& shape, const std::string& key);

}  // namespace cosim::app
