#pragma once
// The paper's finger models (Table 5) as mesh recipes, for any finger length:
//  SM-A  hex, ~4 mm: 5 x 5 section, length / 3.89 mm divisions (4.5 in: 725 / 1080)
//  SM-B  refined hex, ~2 mm: 9 x 9 section, length / 1.97 mm (4.5 in: 4698 / 5900,
//        exactly the paper's counts)
//  SM-C  tet, ~4 mm: SM-A split into 6 tets per hex, nodal-pressure tets
//  DM    detailed: SM-A's section and length divisions with a tapered, thicker root
//        and transverse ribs on the back (hex; the paper's DM is a tet mesh of the
//        CAD part, which is not available)
// Section: constant ellipse with semi-axes 7.6 mm (y, the bending direction) and
// 12 mm (z): with it the 4.5-in SM-A finger's first bending mode is near 12.6 Hz,
// i.e. 2 w1 ~ 158 1/s, consistent with the paper's alpha_cr = 160 1/s (Table 6).
#include <string>

#include "fe/mesh.hpp"
#include "fe/mesh_generators.hpp"
#include "fe/model.hpp"

namespace cosim::app {

enum class FingerModel { SmA, SmB, SmC, Dm };
FingerModel parse_finger_model(const std::string& name);  // "SM-A", "sm-a", ...
const char* to_string(FingerModel model);

struct FingerGeometry {
  double length = 0.1143;       // m (4.5 in)
  double semi_axis_y = 0.0076;  // m
  double semi_axis_z = 0.012;   // m
};

// Mesh recipe for a model; throws InvalidParameter naming `parameter` on bad sizes.
fe::FingerMeshSpec finger_mesh_spec(FingerModel model, const FingerGeometry& geometry);
fe::Mesh make_finger(FingerModel model, const FingerGeometry& geometry);
// Element settings that go with the model (nodal-pressure tets for SM-C).
fe::BlockSettings finger_block_settings(FingerModel model, const fe::MaterialParameters& material);

}  // namespace cosim::app
