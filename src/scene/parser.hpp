#pragma once
// Scene files: YAML -> validated SceneSpec (src/scene/spec.hpp).
//
// Every key is described once, in a schema table (scene_schema()): its path pattern,
// type, unit, default, range, whether it is required, and a doc string. The same
// table drives validation, the defaults, `--set` overrides and the generated
// documentation (scene_schema_markdown(), `cosim scene-schema`).
//
// Errors are SceneError with the file, the 1-based line and column of the offending
// YAML node (yaml-cpp's Mark) and the dotted key path, in the same syntax as --set
// ("fe_bodies.0.damping.alpha"). Classes: YAML syntax, unknown key (with a
// did-you-mean suggestion), duplicate key, missing required key, wrong type (a
// string where a number is expected, a list of the wrong length), out-of-range value
// (naming the range and unit), unknown enum value (listing the allowed ones), and
// cross-reference errors (a contact naming a body that does not exist...).
//
// Overrides `--set dotted.key=value` are applied to the YAML tree before validation:
// the value is YAML (a number, a string, a flow list `[0,-9.81,0]`, a flow map), list
// entries are addressed by index (`fe_bodies.0.damping.alpha=120`, also inside
// number lists: `simulation.gravity.1=-9.80665`), and keys the scene leaves out may be
// set as long as the schema knows them. An override naming a key the schema does not
// know is an error with a did-you-mean suggestion; errors in overridden values name
// `--set KEY=VALUE` instead of a line and column.
#include <stdexcept>
#include <string>
#include <vector>

#include "src/common/json.hpp"
#include "src/common/text.hpp"
#include "src/scene/spec.hpp"

namespace cosim::app {

class SceneError : public std::runtime_error {
 public:
  // line and column are 1-based, 0 when unknown. `override_arg` is the --set argument
  // the error is about ("" for errors in the file).
  SceneError(std::string file, int line, int column, std::string key_path, std::string message,
             std::string override_arg = "");
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  int column() const { return column_; }
  const std::string& key_path() const { return key_path_; }
  const std::string& message() const { return message_; }
  const std::string& override_arg() const { return override_arg_; }

 private:
  std::string file_;
  int line_, column_;
  std::string key_path_, message_, override_arg_;
};

// Reads and validates a scene file; relative paths inside it (mesh files) are resolved
// against its directory. An unreadable file is a SceneError with line 0.
SceneSpec load_scene(const std::string& path, const std::vector<std::string>& overrides = {});
// The same on text; `name` is used in messages and its directory (if any) resolves
// relative paths (the current directory otherwise).
SceneSpec parse_scene(const std::string& text, const std::string& name, const std::vector<std::string>& overrides = {});

// The resolved scene as JSON, with the scene file's keys (defaults filled, rpm levels
// as levels_rad_s, finger recipes resolved). JSON is YAML: parse_scene() of
// to_json(spec).dump() gives the same spec back.
Json scene_to_json(const SceneSpec& spec);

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
  // Map: exactly one (one_of_required) or at most one of these children.
  std::vector<std::string> one_of;
  bool one_of_required = false;
  std::string doc;
};

// The table, in document order (parents before children).
const std::vector<SchemaEntry>& scene_schema();
// A markdown table of every key: | key | type | unit | default | range / values | required | description |
std::string scene_schema_markdown();

// ---- helpers (exposed for tests) -----------------------------------------------------
// Parses a node selector ("tip", "x<=0"); throws std::invalid_argument with the reason.
NodeSelector parse_node_selector(const std::string& text);

}  // namespace cosim::app
