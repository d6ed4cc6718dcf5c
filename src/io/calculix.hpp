#pragma once
// CalculiX (ccx) as a peer code for modal cross-checks: a *FREQUENCY deck of an
// explicit Model, and the eigenvalue table of ccx's .dat output.
//
// The deck is two files: the mesh, written by fe::write_inp (so that `cosim modal
// --mesh` reads it back unchanged), and the analysis, which *INCLUDEs it by file name
// (run ccx in the deck's directory). The analysis holds, per mesh block, a linear
// elastic material with the block's E and nu (the tangent of our Neo-Hookean law at
// the reference state is Hooke's law with the same constants, fe/stiffness.hpp), the
// fixed components and prescribed nodes as *BOUNDARY, and one *FREQUENCY step.
//
// Mass: `Lumped` gives ccx exactly the explicit solver's diagonal mass (row-sum element
// masses, point masses, mass scaling) as one MASS element per node, the material's
// density being set to 1e-12 of the body's so that ccx's own consistent mass adds
// nothing measurable (a relative 1e-12); with C3D4 tets this is our constant-strain
// tet4 formulation exactly. `Consistent` gives the material its density and no MASS
// elements: ccx then uses its consistent mass (and the body's point masses are left
// out: refused, so that the two decks describe the same body).
#include <istream>
#include <string>
#include <vector>

#include "fe/model.hpp"

namespace cosim::app {

enum class CalculixMass { Lumped, Consistent };
CalculixMass parse_calculix_mass(const std::string& name);  // "lumped", "consistent"

struct CalculixDeckOptions {
  int modes = 10;                  // eigenvalues ccx computes (>= 1)
  std::string hex_type = "C3D8R";  // hexes as C3D8R, C3D8I or C3D8; tets are C3D4
  CalculixMass mass = CalculixMass::Lumped;
};

// Writes `deck_path` (.inp, the analysis) and beside it `<stem>_mesh.inp` (the mesh);
// returns the mesh file's path. Each file is written to a temporary name and renamed.
// Throws fe::InvalidParameter for a bad option, duplicate block names or point masses
// with Consistent mass.
std::string write_calculix_frequency_deck(const fe::Model& model, const std::string& deck_path,
                                          const CalculixDeckOptions& options = {});

// Frequencies (Hz, the CYCLES/TIME column) of the "E I G E N V A L U E   O U T P U T"
// table of a ccx .dat file, in mode order. Throws fe::Error naming `name` when the
// table is missing or a row does not parse.
std::vector<double> parse_calculix_frequencies(std::istream& dat, const std::string& name);
std::vector<double> read_calculix_frequencies(const std::string& dat_path);

}  // namespace cosim::app
