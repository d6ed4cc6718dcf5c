#include "src/model/finger_models.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>

#include "fe/error.hpp"

namespace cosim::app {

FingerModel parse_finger_model(const std::string& name) {
  std::string n = name;
  for (char& c : n) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (n == "sm-a") return FingerModel::SmA;
  if (n == "sm-b") return FingerModel::SmB;
  if (n == "sm-c") return FingerModel::SmC;
  if (n == "dm") return FingerModel::Dm;
  throw fe::InvalidParameter("--model", "unknown finger model '" + name + "' (expected SM-A, SM-B, SM-C or DM)");
}

const char* to_string(FingerModel model) {
  switch (model) {
    case FingerModel::SmA: return "SM-A";
    case FingerModel::SmB: return "SM-B";
    case FingerModel::SmC: return "SM-C";
    case FingerModel::Dm: return "DM";
  }
  return "?";
}

fe::FingerMeshSpec finger_mesh_spec(FingerModel model, const FingerGeometry& g) {
  if (!(g.length > 0.0) || !(g.semi_axis_y > 0.0) || !(g.semi_axis_z > 0.0))
    throw fe::InvalidParameter("finger", "length and semi-axes must be > 0 m");
  // Axial element lengths: SM-A 3.89 mm gives Table 5's 29 divisions on the 114.3 mm
  // finger and Table 8's 20 on the 76.2 mm fingers C, D, E (500 elements / 756 nodes);
  // any length in (3.875, 3.908) mm gives both. SM-B: 114.3 mm / 58 (Table 5).
  const double axial = model == FingerModel::SmB ? 0.1143 / 58 : 0.00389;
  fe::FingerMeshSpec spec;
  spec.length = g.length;
  spec.semi_axis_y = g.semi_axis_y;
  spec.semi_axis_z = g.semi_axis_z;
  spec.divisions_section = model == FingerModel::SmB ? 9 : 5;
  spec.divisions_length = std::max(4, static_cast<int>(std::lround(g.length / axial)));
  if (model == FingerModel::Dm) {
    // Tapered fixed end: 40% thicker at the root, blending over the first 20%;
    // four ribs 1.5 mm high on the back, each 2.5 axial elements wide.
    spec.root_taper_length = 0.2 * g.length;
    spec.root_taper_scale = 1.4;
    spec.rib_count = 4;
    spec.rib_height = 0.0015;
    spec.rib_width = 2.5 * g.length / spec.divisions_length;
  }
  return spec;
}

fe::Mesh make_finger(FingerModel model, const FingerGeometry& geometry) {
  fe::Mesh mesh = fe::make_finger_mesh(finger_mesh_spec(model, geometry));
  if (model == FingerModel::SmC) mesh = fe::split_hex_to_tets(mesh);
  return mesh;
}

fe::BlockSettings finger_block_settings(FingerModel model, const fe::MaterialParameters& material) {
  fe::BlockSettings settings;
  settings.material = material;
  settings.tet_formulation = (model == FingerModel::SmC && material.model == fe::MaterialModel::NeoHookean)
                                 ? fe::TetFormulation::NodalPressure
                                 : fe::TetFormulation::ConstantStrain;
  return settings;
}

}  // namespace cosim::app
