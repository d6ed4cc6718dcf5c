#include "src/io/calculix.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "fe/error.hpp"
#include "fe/mesh_io.hpp"
#include "src/io/output_files.hpp"

namespace cosim::app {

namespace fs = std::filesystem;
using fe::Index;
using fe::InvalidParameter;

CalculixMass parse_calculix_mass(const std::string& name) {
  if (name == "lumped") return CalculixMass::Lumped;
  if (name == "consistent") return CalculixMass::Consistent;
  throw InvalidParameter("mass", "unknown mass '" + name + "' (expected lumped or consistent)");
}

namespace {

// A real as ccx reads it: ccx takes at most 20 characters per field (Fortran
// '(f20.0)' reads in its input routines; a longer field is cut, and a cut exponent
// makes the card unreadable), so 14 significant digits: "-1.2345678901234e-05".
std::string real(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.13e", v);
  return buf;
}

// fe::write_inp writes the shortest text that round-trips; ccx reads the first 20
// characters of each field (see real()). A longer fixed-notation coordinate only loses
// digits beyond the 16th significant one, but a longer scientific one would lose its
// exponent: refuse that (it needs a coordinate below 1e-4 m with 17 significant digits).
void require_ccx_readable_coordinates(const std::string& mesh_file) {
  std::ifstream in(mesh_file);
  std::string line;
  bool nodes = false;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line[0] == '*') {
      nodes = line.rfind("*NODE", 0) == 0 && line.rfind("*NODE FILE", 0) != 0;
      continue;
    }
    if (!nodes) continue;
    std::istringstream fields(line);
    std::string field;
    while (std::getline(fields, field, ',')) {
      field.erase(0, field.find_first_not_of(' '));
      if (field.size() > 20 && field.find_first_of("eE") != std::string::npos) {
        std::error_code ignored;
        fs::remove(mesh_file, ignored);
        throw InvalidParameter("mesh", mesh_file + ":" + std::to_string(number) + ": coordinate '" + field +
                                           "' is longer than the 20 characters ccx reads");
      }
    }
  }
}

}  // namespace

std::string write_calculix_frequency_deck(const fe::Model& model, const std::string& deck_path,
                                          const CalculixDeckOptions& options) {
  if (options.modes < 1) throw InvalidParameter("modes", "must be >= 1, got " + std::to_string(options.modes));
  const fe::Mesh& mesh = model.mesh();
  std::set<std::string> names;
  for (const fe::ElementBlock& b : mesh.blocks)
    if (!names.insert(b.name).second)
      throw InvalidParameter("mesh", "two element blocks are named '" + b.name +
                                         "'; the deck gives each block its own section and needs distinct names");
  // Point masses are in the nodal masses but not in any density: with ccx's consistent
  // mass they would be lost. total_mass = (physical + added) + point masses.
  const double element_mass = model.physical_mass() * (1.0 + model.added_mass_fraction());
  if (options.mass == CalculixMass::Consistent && model.total_mass() > element_mass * (1.0 + 1e-9))
    throw InvalidParameter("mass",
                           "the body carries point masses, which a consistent-mass deck cannot hold; "
                           "use lumped mass");

  const fs::path deck(deck_path);
  const fs::path mesh_file = deck.parent_path() / (deck.stem().string() + "_mesh.inp");
  fe::write_inp(mesh, mesh_file.string(), options.hex_type);
  require_ccx_readable_coordinates(mesh_file.string());

  std::ostringstream out;
  out << "** cosim modal cross-check: " << mesh.num_nodes() << " nodes, " << mesh.num_elements() << " elements, "
      << (options.mass == CalculixMass::Lumped ? "lumped (explicit solver's) mass" : "consistent mass") << "\n";
  out << "*INCLUDE, INPUT=" << mesh_file.filename().string() << "\n";

  // Lumped mass: one MASS element per node, grouped by identical mass value (a *MASS
  // card holds one value per element set). Labels follow the solid elements.
  std::map<double, std::vector<Index>> nodes_by_mass;
  if (options.mass == CalculixMass::Lumped) {
    const std::vector<double>& m = model.nodal_mass();
    // Masses equal to 12 digits share a set: element masses that differ only by
    // rounding (sums of the same element shares in another order) would otherwise give
    // ccx two *MASS cards that it cannot tell apart (it then leaves elements of both
    // without mass). A relative 5e-13 is far below any difference this check resolves.
    for (Index i = 0; i < mesh.num_nodes(); ++i) {
      char key[32];
      std::snprintf(key, sizeof key, "%.12e", m[i]);
      nodes_by_mass[std::strtod(key, nullptr)].push_back(i);
    }
    Index label = mesh.num_elements();
    int group = 0;
    for (const auto& [mass, nodes] : nodes_by_mass) {
      out << "*ELEMENT, TYPE=MASS, ELSET=NODEMASS" << group++ << "\n";
      for (Index i : nodes) out << ++label << ", " << i + 1 << "\n";
    }
  }

  // Density factor: ccx needs a density for *FREQUENCY; 1e-12 of the body's keeps its
  // consistent mass a relative 1e-12 of the MASS elements'.
  const double density_factor = options.mass == CalculixMass::Lumped ? 1e-12 : 1.0;
  for (std::size_t b = 0; b < mesh.blocks.size(); ++b) {
    const fe::MaterialParameters& mat = model.block_settings()[b].material;
    // *FREQUENCY is linear: the small-strain moduli of any law.
    out << "*MATERIAL, NAME=MAT" << b << "\n*ELASTIC\n"
        << real(mat.small_strain_youngs_modulus()) << ", " << real(mat.small_strain_poisson_ratio()) << "\n*DENSITY\n"
        << real(mat.density * density_factor) << "\n";
    out << "*SOLID SECTION, ELSET=" << mesh.blocks[b].name << ", MATERIAL=MAT" << b << "\n";
  }
  {
    int group = 0;
    for (const auto& [mass, nodes] : nodes_by_mass)
      out << "*MASS, ELSET=NODEMASS" << group++ << "\n" << real(mass) << "\n";
  }

  // Constraints: fixed components (mask bits x, y, z) and prescribed nodes (all three).
  out << "*BOUNDARY\n";
  const std::vector<unsigned char>& fixed = model.fixed_mask();
  for (Index i = 0; i < mesh.num_nodes(); ++i) {
    const unsigned mask = model.is_prescribed(i) ? 7u : fixed[i];
    for (int c = 0; c < 3; ++c)
      if (mask >> c & 1u) out << i + 1 << ", " << c + 1 << ", " << c + 1 << "\n";
  }
  // *FREQUENCY: number of eigenvalues; ccx's default shift-invert Lanczos (ARPACK).
  out << "*STEP\n*FREQUENCY\n" << options.modes << "\n*END STEP\n";
  write_file_atomically(deck, out.str());
  return mesh_file.string();
}

std::vector<double> parse_calculix_frequencies(std::istream& dat, const std::string& name) {
  std::string line;
  int number = 0;
  bool found = false;
  while (std::getline(dat, line)) {
    ++number;
    if (line.find("E I G E N V A L U E   O U T P U T") != std::string::npos) {
      found = true;
      break;
    }
  }
  if (!found) throw fe::Error(name + ": no \"E I G E N V A L U E   O U T P U T\" table (did ccx finish?)");
  // Header lines, then rows "MODE  EIGENVALUE  RAD/TIME  CYCLES/TIME  IMAGINARY",
  // ended by a blank line after at least one row.
  std::vector<double> hz;
  while (std::getline(dat, line)) {
    ++number;
    std::istringstream row(line);
    int mode = 0;
    double eigenvalue = 0.0, rad = 0.0, cycles = 0.0;
    if (row >> mode >> eigenvalue >> rad >> cycles) {
      if (mode != static_cast<int>(hz.size()) + 1 || !std::isfinite(cycles))
        throw fe::Error(name + ":" + std::to_string(number) + ": unexpected eigenvalue row '" + line + "'");
      hz.push_back(cycles);
    } else if (!hz.empty() && line.find_first_not_of(" \t\r") == std::string::npos) {
      break;
    } else if (!hz.empty()) {
      throw fe::Error(name + ":" + std::to_string(number) + ": cannot read eigenvalue row '" + line + "'");
    }
  }
  if (hz.empty()) throw fe::Error(name + ": the eigenvalue table has no rows");
  return hz;
}

std::vector<double> read_calculix_frequencies(const std::string& dat_path) {
  std::ifstream in(dat_path);
  if (!in) throw fe::Error("cannot open " + dat_path);
  return parse_calculix_frequencies(in, dat_path);
}

}  // namespace cosim::app
