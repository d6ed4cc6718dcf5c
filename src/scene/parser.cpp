// The public entry points: a scene's text -> parameters, --set overrides, ${...}
// substitution, validation, reading (the steps of src/scene/yaml_tree.hpp).
#include "src/scene/parser.hpp"

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <utility>

#include "src/common/text.hpp"
#include "src/scene/schema_index.hpp"
#include "src/scene/yaml_tree.hpp"

namespace cosim::app {

using namespace scene_detail;

SceneSpec parse_scene(const std::string& text, const std::string& name, const std::vector<std::string>& overrides) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& ex) {
    const Location l = location_of(ex.mark);
    throw SceneError(name, l.line, l.column, "", "YAML syntax error: " + ex.msg);
  } catch (const YAML::Exception& ex) {
    const Location l = location_of(ex.mark);
    throw SceneError(name, l.line, l.column, "", "YAML error: " + ex.msg);
  }
  check_tree_limits(root, name, "the scene");  // before any walk: an alias bomb stops here
  std::map<std::string, Location> parameter_at;
  SceneParameters params = take_parameters(root, name, parameter_at);
  const std::vector<std::string> tree_overrides = set_parameters(params, overrides, name);
  try {
    params.resolve();
  } catch (const ExpressionError& e) {
    // Attribute the error to the parameter's line (or its --set argument).
    for (const SceneParameter& p : params.all()) {
      if (std::string(e.what()).rfind("parameter '" + p.name + "':", 0) != 0) continue;
      if (p.overridden)
        for (auto it = overrides.rbegin(); it != overrides.rend(); ++it) {
          const std::string k = trim(it->substr(0, it->find('=')));
          if (k == p.name || k == parameter_path(p.name))
            throw SceneError(name, 0, 0, parameter_path(p.name), e.what(), *it);
        }
      const Location at = parameter_at[p.name];
      throw SceneError(name, at.line, at.column, parameter_path(p.name), e.what());
    }
    throw SceneError(name, 0, 0, kParametersKey, e.what());
  }
  std::vector<OverrideRecord> records;
  for (const std::string& arg : tree_overrides)
    for (OverrideRecord& record : apply_override(root, arg, name)) records.push_back(std::move(record));
  if (!tree_overrides.empty()) check_tree_limits(root, name, "the scene with its --set values");
  substitute_parameters(root, params, name, "");

  Context ctx(name, records);
  validate_tree(ctx, root);
  std::filesystem::path base = std::filesystem::path(name).parent_path();
  if (base.empty()) base = ".";
  SceneSpec spec = read_scene(ctx, base, root);
  spec.source_name = name;
  spec.source_dir = base.string();
  spec.source_text = text;
  spec.overrides = overrides;
  for (const SceneParameter& p : params.all()) spec.parameters.emplace_back(p.name, p.value);
  return spec;
}

SceneSpec load_scene(const std::string& path, const std::vector<std::string>& overrides) {
  std::error_code ec;
  // An ifstream opens a directory and reads it as empty: "missing key simulation".
  if (std::filesystem::is_directory(path, ec))
    throw SceneError(path, 0, 0, "", "is a directory, not a scene file (give the .yaml file)");
  if (!std::filesystem::exists(path, ec)) throw SceneError(path, 0, 0, "", "cannot read the scene file: no such file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SceneError(path, 0, 0, "", "cannot read the scene file");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw SceneError(path, 0, 0, "", "cannot read the scene file");
  return parse_scene(text.str(), path, overrides);
}

}  // namespace cosim::app
