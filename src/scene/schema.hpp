#pragma once
// The scene file's keys, one entry each (scene_schema()): path pattern, type, unit,
// default, range, whether it is required, and a doc string, built by the visit
// functions (src/scene/visit.hpp) on a default-constructed spec: the default text is
// the member initialiser. The table drives validation (src/scene/validator.cpp),
// `--set` (src/scene/overrides.cpp) and the generated documentation
// (scene_schema_markdown(), `cosim scene-schema`, the README's scene file reference).
// Enum values come from the spec's name tables.
#include <string>
#include <vector>

namespace cosim::app {

// ---- the schema ----------------------------------------------------------------------
enum class SchemaType {
  Map,           // a mapping with the child keys of the table
  MapList,       // a list of mappings (children under "<path>[]")
  Number,        // a finite number
  Integer,       // an integer
  Bool,          // true | false
  String,        // any string
  Name,          // an identifier [A-Za-z0-9_-]+ (body, probe names; used in HDF5 paths)
  Enum,          // one of enum_values
  Vec3,          // [x, y, z] numbers
  IntVec3,       // [i, j, k] integers
  NameList,      // a list of names
  NamePair,      // [name, name]
  Levels,        // [[t_s, value], ...], t_s >= 0 strictly increasing
  Path,          // a file path, extension one of `extensions` ("" allowed when not required)
  NodeSelector,  // a node set name or a predicate "x<=0" (axis x|y|z, <= >= < > ==, number m)
  SelectorList,  // a list of node selectors
};
const char* to_string(SchemaType type);

struct SchemaEntry {
  std::string path;  // pattern: "fe_bodies[].mesh.finger.length_m"
  SchemaType type = SchemaType::Number;
  std::string unit;           // "m", "Pa", "-" (dimensionless), "" (not a quantity)
  std::string default_value;  // YAML text of the default; "" = none
  std::string default_doc;    // shown instead of default_value when set ("model's recipe")
  bool required = false;
  // Range of a number (of each element of a list): min <= / < value <= / < max.
  bool has_min = false, min_open = false, has_max = false, max_open = false;
  double min = 0.0, max = 0.0;
  bool nonzero = false;                  // Vec3: not the zero vector
  std::vector<std::string> enum_values;  // Enum
  std::vector<std::string> extensions;   // Path: allowed extensions (".msh"), lower case
  // Map (or each entry of a list): exactly one (one_of_required) or at most one of these
  // children, the alternatives of its visit.
  std::vector<std::string> one_of;
  bool one_of_required = false;
  std::string only_for;      // only these entries take the key ("dynamic bodies"); "" = all
  std::string required_for;  // these entries need the key; "" = see `required`
  std::string doc;
};

// Keys the scene reader handles before or beside the visits.
inline constexpr char kWhenKey[] = "when";              // a list entry's condition (src/scene/conditions.hpp)
inline constexpr char kParametersKey[] = "parameters";  // the parameters block (src/scene/parameters.hpp)

// The table, in document order (parents before children).
const std::vector<SchemaEntry>& scene_schema();
// A markdown table of every key: | key | type | unit | default | range / values | required | description |
std::string scene_schema_markdown();

}  // namespace cosim::app
