#pragma once
// Mesh readers (Gmsh MSH 4.1 ASCII, Abaqus / CalculiX .inp) and writers (.inp for the
// CalculiX cross-check, VTK XML .vtu / .pvd for ParaView). Readers run in linear time
// and throw MeshFileError(file, line, reason) with the 1-based line of the problem.
#include <iosfwd>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "fe/mesh.hpp"

namespace cosim::fe {

// Reads a mesh by extension: ".msh" (Gmsh 4.1 ASCII) or ".inp" (Abaqus / CalculiX),
// case-insensitive; any other extension throws InvalidParameter("--mesh", ...), an
// unreadable file MeshFileError(path, 0, ...). Both readers drop nodes that no volume
// element references (they would carry no mass; node sets follow the renumbering), and
// the result passes Mesh::validate().
Mesh read_mesh(const std::string& path);

// Gmsh MSH 4.1 ASCII. Volume elements: type 5 (hex8) and 4 (tet4), one block per
// (type, physical volume group) in order of first appearance, named by the physical
// name, "volume_<tag>" for an unnamed group or "volume_0" for elements in no group; each
// physical volume group is also an element set. Surface tri / quad (2 / 3) and point
// (15) elements of physical groups become node sets named by the physical name
// ("surface_<tag>", "point_<tag>" when unnamed). Other lower-dimensional types are
// skipped; other volume types (prisms, second order...) are an error, since dropping
// them would silently lose material. `name` is used in messages.
Mesh read_gmsh_msh(const std::string& path);
Mesh read_gmsh_msh(std::istream& in, const std::string& name);

// Abaqus / CalculiX input: *NODE, *ELEMENT (TYPE = C3D8, C3D8R, C3D8I -> hex8, C3D4 ->
// tet4; ELSET= names the block, else the type name, e.g. "C3D8R"; *ELEMENT keywords of
// the same block name and type append to one block; ELSET= of *ELEMENT can be used in
// later *ELSET data but is not copied into Mesh::element_sets, the block carries it),
// *NSET / *ELSET (labels, set names, or GENERATE first, last[, step]), `**` comments,
// case-insensitive keywords, element records continued over lines ending in a comma.
// Other keywords and their data are skipped, except *INCLUDE / INPUT= and *NODE,
// SYSTEM=C|S, which are errors (the mesh would be incomplete or wrong). Labels map to
// dense 0-based indices in order of definition; sets come out sorted unique.
Mesh read_abaqus_inp(const std::string& path);
Mesh read_abaqus_inp(std::istream& in, const std::string& name);

// Writes *NODE, one *ELEMENT per block (hexes as `element_type`, one of C3D8, C3D8R,
// C3D8I; tets as C3D4; ELSET = block name), *NSET per node set and *ELSET per element
// set, labels 1-based (node i -> i + 1, global element e -> e + 1), at most 16 per line.
// Coordinates are written in the shortest form that round-trips (std::to_chars), so
// read_mesh gives back the same doubles, connectivity, blocks and sets. Names with
// blanks, commas, quotes, '*' or '=' throw InvalidParameter("mesh", ...).
void write_inp(const Mesh& mesh, const std::string& path, const std::string& element_type = "C3D8R");

// Writes a VTK XML UnstructuredGrid (raw appended binary, 64-bit headers) with the
// current coordinates (x, y, z: one value per node), cell types 12 (hex) and 10 (tet).
// A point field holds 1 or 3 values per node, a cell field 1, 3, 6 or 9 values per
// element, component-interleaved (node 0 x, y, z, node 1 x, ...). Other sizes throw
// InvalidParameter(field name, ...). Writes path + ".tmp" and renames it, so a failure
// never leaves a half-written `path`; I/O failures throw Error.
void write_vtu(const std::string& path, const Mesh& mesh, std::span<const double> x, std::span<const double> y,
               std::span<const double> z, const std::map<std::string, std::vector<double>>& point_fields = {},
               const std::map<std::string, std::vector<double>>& cell_fields = {});

// ParaView collection of (time s, .vtu file name as referenced from the .pvd) for an
// animation; same temporary-file-and-rename rule as write_vtu.
// Escapes &, <, >, " and ' for XML text and attribute values (VTU, PVD, XDMF).
std::string xml_escape(std::string_view text);

void write_pvd(const std::string& path, const std::vector<std::pair<double, std::string>>& series);

}  // namespace cosim::fe
