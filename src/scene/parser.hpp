#pragma once
// Scene files: YAML -> validated SceneSpec (src/scene/spec.hpp). The layer's public
// header: it brings the spec, SceneError (scene_error.hpp), the schema table
// (schema.hpp) and node selectors (selectors.hpp).
//
// Every key is described once, in one visit function per spec struct (visit.hpp): its
// name, unit, range and doc; its type is the field's C++ type, its default the member
// initialiser. The archives (archive.hpp) turn the visits into the schema table
// (scene_schema(): validation, `--set` overrides, the generated documentation
// scene_schema_markdown(), `cosim scene-schema`), the reader and the JSON writer.
// Files, one job each: visit.hpp (the settings and the rules that join them),
// archive.hpp/.cpp (schema, read and JSON archives), schema.cpp (the table),
// validator.cpp, overrides.cpp, scene_parameters.cpp (parameters.cpp, conditions:
// `when:`), reader.hpp + read_scene.cpp, json_writer.cpp, schema_doc.cpp,
// finger_recipe.cpp, spec.cpp (enum names, `auto` choices, load histories).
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
// number lists: `simulation.gravity.1=-9.80665`) or by their name
// (`fe_bodies[finger].damping.alpha=120`: every entry of that name; an unknown name
// lists the names), and keys the scene leaves out may be
// set as long as the schema knows them. An override naming a key the schema does not
// know is an error with a did-you-mean suggestion; errors in overridden values name
// `--set KEY=VALUE` instead of a line and column.
#include <string>
#include <vector>

#include "src/common/json.hpp"
#include "src/common/text.hpp"
#include "src/scene/scene_error.hpp"
#include "src/scene/schema.hpp"
#include "src/scene/selectors.hpp"
#include "src/scene/spec.hpp"

namespace cosim::app {

// Reads and validates a scene file; relative paths inside it (mesh files) are resolved
// against its directory. An unreadable file is a SceneError with line 0.
SceneSpec load_scene(const std::string& path, const std::vector<std::string>& overrides = {});
// The same on text; `name` is used in messages and its directory (if any) resolves
// relative paths (the current directory otherwise).
SceneSpec parse_scene(const std::string& text, const std::string& name, const std::vector<std::string>& overrides = {});

// The scene as JSON, with the scene file's keys and what runs (defaults filled, rpm
// levels as levels_rad_s, finger recipes, `auto` choices and a finger_tip probe's
// node set as their effective values). JSON is YAML: parse_scene() of
// scene_to_json(spec).dump() runs the same scene (its JSON is the same).
Json scene_to_json(const SceneSpec& spec);

}  // namespace cosim::app
