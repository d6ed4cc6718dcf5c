#include "src/model/fe_mesh_builder.hpp"

#include "fe/error.hpp"
#include "fe/mesh_generators.hpp"
#include "fe/mesh_io.hpp"
#include "src/model/finger_models.hpp"
#include "src/model/model_error.hpp"

namespace cosim::app {

fe::Mesh build_fe_mesh(const FeBodySpec& b, const std::string& k) {
  fe::Mesh mesh;
  try {
    switch (b.mesh.kind) {
      case MeshSourceSpec::Kind::Box: {
        fe::BoxMeshSpec s;
        s.origin = b.mesh.box.origin_m;
        s.lx = b.mesh.box.lengths_m[0];
        s.ly = b.mesh.box.lengths_m[1];
        s.lz = b.mesh.box.lengths_m[2];
        s.nx = b.mesh.box.divisions[0];
        s.ny = b.mesh.box.divisions[1];
        s.nz = b.mesh.box.divisions[2];
        mesh = fe::make_box_mesh(s);
        break;
      }
      case MeshSourceSpec::Kind::Finger: {
        mesh = fe::make_finger_mesh(finger_mesh_spec(effective_finger(b.mesh.finger)));
        break;
      }
      case MeshSourceSpec::Kind::Ellipsoid:
        mesh = fe::make_ellipsoid_mesh(b.mesh.ellipsoid.semi_axes_m, b.mesh.ellipsoid.divisions);
        if (b.mesh.ellipsoid.half_axis >= 0)
          mesh = fe::keep_half_space(mesh, b.mesh.ellipsoid.half_axis, b.mesh.ellipsoid.half_positive);
        break;
      case MeshSourceSpec::Kind::File: mesh = fe::read_mesh(b.mesh.file); break;
    }
  } catch (const fe::Error& e) {
    throw SceneRuntimeError(k + ".mesh", e.what());
  }
  bool has_hex = false, has_tet = false;
  for (const auto& block : mesh.blocks) (block.type == fe::ElementType::Hex8 ? has_hex : has_tet) = true;
  const ElementChoice element = effective_element(b);
  if (element == ElementChoice::Tet4 && has_hex) {
    try {
      mesh = fe::split_hex_to_tets(mesh);
    } catch (const fe::Error& e) {
      throw SceneRuntimeError(k + ".element", e.what());
    }
  } else if (element == ElementChoice::Hex8 && has_tet) {
    throw SceneRuntimeError(k + ".element",
                            "hex8 asked for, but the mesh has tet elements (a tet mesh cannot be "
                            "turned into hexes; use auto or tet4)");
  }
  return mesh;
}

}  // namespace cosim::app
