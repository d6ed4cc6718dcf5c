#include "src/model/rigid_shapes.hpp"

#include "rigid/error.hpp"
#include "rigid/surface_mesh_io.hpp"
#include "src/model/model_error.hpp"
#include "src/model/placement.hpp"

namespace cosim::app {

rigid::Shape make_rigid_shape(const RigidShapeSpec& s, const std::string& k) {
  switch (s.kind) {
    case RigidShapeSpec::Kind::Box: return rigid::Box{to_vector(s.half_extents_m)};
    case RigidShapeSpec::Kind::Cylinder: return rigid::Cylinder{s.radius_m, s.half_height_m};
    case RigidShapeSpec::Kind::Plane: return rigid::Plane{};
    case RigidShapeSpec::Kind::Ellipsoid: return rigid::Ellipsoid{to_vector(s.semi_axes_m)};
    case RigidShapeSpec::Kind::Mesh: break;
  }
  try {
    return rigid::read_surface_mesh(s.mesh_file);
  } catch (const rigid::Error& e) {
    throw SceneRuntimeError(k + ".shape.mesh.file", e.what());
  }
}

}  // namespace cosim::app
