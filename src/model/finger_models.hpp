#pragma once
// Finger meshes from the recipes of src/scene/finger_recipe.hpp (the paper's models,
// Table 5; FingerModel and its names live there).
#include <string>

#include "fe/mesh.hpp"
#include "fe/mesh_generators.hpp"
#include "fe/model.hpp"
#include "src/scene/finger_recipe.hpp"

namespace cosim::app {

struct FingerGeometry {
  double length = 0.1143;       // m (4.5 in)
  double semi_axis_y = 0.0076;  // m
  double semi_axis_z = 0.012;   // m
};

// Mesh recipe for a model; throws InvalidParameter naming `parameter` on bad sizes.
fe::FingerMeshSpec finger_mesh_spec(FingerModel model, const FingerGeometry& geometry);
// The generator's input for an effective recipe (effective_finger()).
fe::FingerMeshSpec finger_mesh_spec(const FingerRecipe& recipe);
fe::Mesh make_finger(FingerModel model, const FingerGeometry& geometry);
// Element settings that go with the model (nodal-pressure tets for SM-C).
fe::BlockSettings finger_block_settings(FingerModel model, const fe::MaterialParameters& material);

}  // namespace cosim::app
