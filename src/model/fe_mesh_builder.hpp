#pragma once
// An FE body's mesh as its spec says: a generator (box, finger, ellipsoid with an
// optional half cut) or a file (.msh, .inp), then the element choice (tet4 splits
// hexes into six tets; hex8 on a tet mesh is refused). In the body's local frame.
#include <string>
#include <vector>

#include "fe/mesh.hpp"
#include "fe/mesh_quality.hpp"
#include "src/scene/spec.hpp"

namespace cosim::app {

// Throws SceneRuntimeError naming `key` (the body's key, "fe_bodies.0") + ".mesh" or
// ".element".
// A generated mesh whose FE model (fe::estimated_model_bytes) would exceed
// fe_memory_limit_bytes(memory_limit_gib) is refused before it is generated, a mesh
// file's once read.
fe::Mesh build_fe_mesh(const FeBodySpec& body, const std::string& key, double memory_limit_gib = 0.0);

// The memory an FE body may take: `limit_gib` GiB (simulation.memory_limit_gib) when
// > 0, else half the machine's physical memory (0 = unknown, no limit).
double fe_memory_limit_bytes(double limit_gib = 0.0);
// Throws SceneRuntimeError(key) with the estimate when a model of `elements` x `type`
// on `nodes` nodes would need more than `limit` bytes (limit <= 0: no check);
// `limit_source` says where the limit comes from.
void check_fe_memory(double elements, double nodes, fe::ElementType type, const std::string& key, double limit,
                     const std::string& limit_source = "half the physical memory");

// One FE body's mesh as built for a run, measured (`cosim check-scene`).
struct FeMeshReport {
  std::string body;           // the body's name
  std::string element_types;  // "hex8", "tet4" or "hex8+tet4"
  fe::MeshQuality quality;
};

// Builds every FE body's mesh (build_fe_mesh: generators, files, the tet split, the
// memory limit) and measures it. A mesh with an inverted or degenerate element (a
// corner of scaled Jacobian <= 0) throws SceneRuntimeError naming the body's mesh
// setting, the element, its scaled Jacobian and the count of such elements.
std::vector<FeMeshReport> check_fe_meshes(const SceneSpec& spec);

}  // namespace cosim::app
