#pragma once
// Natural frequencies and mode kinds (bending / torsion / elongation) of a clamped
// rubber part (`cosim modal`), with exactly the discretisation the explicit solver
// integrates (one-point hexes with FB hourglass control, constant-strain or
// nodal-pressure tets, lumped mass), so that its frequencies are the ones an explicit
// run shows (fe/modal.hpp). Like the paper's modal study of its 8-inch finger (Block
// Lanczos on 10-node tets), but on the simulation's own mesh. The body is either one
// FE body of a scene exactly as `cosim run` builds it, or a mesh (file or generated)
// with one material and clamped nodes selected by coordinates. Optionally writes a
// CalculiX *FREQUENCY deck of the same body (src/io/calculix.hpp). Errors are
// InvalidStudyInput naming the options field ("fix", "E", "modes", "export_inp").
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "fe/mesh.hpp"
#include "fe/mesh_generators.hpp"
#include "fe/modal.hpp"
#include "fe/model.hpp"
#include "src/io/calculix.hpp"
#include "src/scene/spec.hpp"

namespace cosim::app {

// ---- clamped nodes ----------------------------------------------------------------------

// The clamped nodes are a node selector in the scene's syntax, by the scene's parser
// (src/scene/selectors.hpp): "x<=0 && y>=0.01, z==0", "root || x>=0.1"; an error is
// InvalidStudyInput(`input`) naming the offending part.
NodeSelector parse_fix_selector(const std::string& text, const std::string& input = "fix");
// Nodes selected on the mesh's own coordinates, within 1e-9 of the mesh size; a node set
// the mesh lacks is InvalidStudyInput(`input`).
std::vector<fe::Index> select_nodes(const fe::Mesh& mesh, const NodeSelector& selector,
                                    const std::string& input = "fix");

// ---- the study -----------------------------------------------------------------------

struct ModalStudyOptions {
  // The body: a scene's FE body when `scene` is set (overrides in --set syntax, `body`
  // "" = the only FE body); otherwise exactly one of mesh / box / finger with the
  // material and `fix` below.
  std::string scene;
  std::vector<std::string> overrides;
  std::string body;
  std::string mesh;  // .msh (Gmsh 4.1) or .inp file
  std::optional<fe::BoxMeshSpec> box;
  std::optional<fe::FingerMeshSpec> finger;
  std::string fix;                                     // clamped nodes, a node selector (parse_fix_selector)
  std::string material = "neo-hookean";                // or linear-elastic
  std::string element_formulation = "nodal-pressure";  // tets: or constant-strain
  double hourglass = 1.0;                              // hex FB hourglass stiffness coefficient
  double E = 0.0, nu = 0.0, rho = 0.0;                 // Pa, -, kg/m^3

  int modes = 10;
  std::string axis;  // "x", "y", "z" or "" (from the node cloud)
  // A CalculiX deck of the same body ("" = none), with its element and mass options.
  std::string export_inp;
  std::string inp_hex_type = "C3D8R";
  std::string inp_mass = "lumped";
};

struct ModalStudyResult {
  fe::ModalResult modes;
  long nodes = 0, elements = 0, fixed_nodes = 0;
  std::string element_type;                           // hex8, tet4 or mixed
  std::optional<fe::TetFormulation> tet_formulation;  // when the body has tets
  fe::MaterialParameters material;                    // of the first block
  double mass = 0.0;                                  // kg
  std::string body;                                   // the scene body's name ("" for a mesh)
  std::string source;                                 // what the body is, for a human table
  std::string fix;                                    // which nodes are constrained
  std::string exported_mesh;                          // the deck's mesh file ("" without export_inp)
};

ModalStudyResult run_modal_study(const ModalStudyOptions& options);

}  // namespace cosim::app
