// The glue between a scene's YAML tree and its parameters (src/scene/parameters.hpp):
// the `parameters:` block, `--set NAME=VALUE` of a parameter, and ${...} substitution.
#include <algorithm>

#include "src/common/text.hpp"
#include "src/scene/schema_index.hpp"
#include "src/scene/yaml_tree.hpp"

namespace cosim::app::scene_detail {

// Takes the `parameters` map out of the tree (the validator never sees it) and declares
// its entries; `where` receives each parameter's location.
SceneParameters take_parameters(YAML::Node& root, const std::string& file, std::map<std::string, Location>& where) {
  SceneParameters params;
  if (!root.IsDefined() || !root.IsMap()) return params;
  const YAML::Node block = root[kParametersKey];
  if (!block.IsDefined()) return params;
  const Location block_at = location_of(block.Mark());
  if (!block.IsNull() && !block.IsMap())
    throw SceneError(file, block_at.line, block_at.column, kParametersKey,
                     "expected a map of NAME: VALUE, got " + describe(block));
  const std::vector<std::string>& top_keys = schema().keys("");
  if (block.IsMap()) {
    for (auto it = block.begin(); it != block.end(); ++it) {
      const Location at = location_of(it->first.Mark());
      const std::string name = it->first.IsScalar() ? it->first.Scalar() : "";
      const std::string path = parameter_path(name);
      if (!SceneParameters::valid_name(name))
        throw SceneError(file, at.line, at.column, path,
                         "invalid parameter name '" + name + "': use [A-Za-z_][A-Za-z0-9_.]* (not 'pi')");
      const std::string head = name.substr(0, name.find('.'));
      if (std::find(top_keys.begin(), top_keys.end(), head) != top_keys.end())
        throw SceneError(file, at.line, at.column, path,
                         "parameter '" + name + "' would shadow the scene key '" + head + "' in --set; rename it");
      if (params.has(name)) throw SceneError(file, at.line, at.column, path, "duplicate parameter '" + name + "'");
      const YAML::Node value = it->second;
      if (!value.IsScalar()) {
        const Location vat = location_of(value.Mark());
        throw SceneError(file, vat.line, vat.column, path, "a parameter is a number or a text, got " + describe(value));
      }
      params.declare(name, value.Scalar());
      where[name] = location_of(value.Mark());
    }
  }
  root.remove(kParametersKey);
  return params;
}

// Applies the --set arguments that name a parameter (NAME=VALUE or parameters.NAME=VALUE)
// and returns the others, which address the tree.
std::vector<std::string> set_parameters(SceneParameters& params, const std::vector<std::string>& overrides,
                                        const std::string& file) {
  std::vector<std::string> rest;
  for (const std::string& arg : overrides) {
    const std::size_t eq = arg.find('=');
    if (eq == std::string::npos || eq == 0) {
      rest.push_back(arg);  // apply_override reports the syntax
      continue;
    }
    std::string key = trim(arg.substr(0, eq));
    const std::string prefix = parameter_path("");
    const bool prefixed = key.rfind(prefix, 0) == 0;
    if (prefixed) key = key.substr(prefix.size());
    if (!params.has(key)) {
      const std::vector<std::string>& top_keys = schema().keys("");
      // "fe_bodies[finger].x": a list entry by name is a scene key too.
      const std::string head = key.substr(0, key.find_first_of(".["));
      if (!prefixed && std::find(top_keys.begin(), top_keys.end(), head) != top_keys.end()) {
        rest.push_back(arg);
        continue;
      }
      if (!prefixed) {
        std::string guess = did_you_mean(key, params.names());
        if (guess.empty()) {
          guess = did_you_mean(head, top_keys);
        }
        throw SceneError(
            file, 0, 0, key,
            "unknown key or parameter '" + key + "'" + (guess.empty() ? "" : " (did you mean '" + guess + "'?)") +
                "; scene keys: " + join(top_keys) +
                (params.all().empty() ? "; the scene declares no parameters" : "; parameters: " + join(params.names())),
            arg);
      }
      const std::string guess = did_you_mean(key, params.names());
      throw SceneError(file, 0, 0, parameter_path(key),
                       "unknown parameter '" + key + "'" + (guess.empty() ? "" : " (did you mean '" + guess + "'?)") +
                           (params.all().empty() ? "; the scene declares no parameters"
                                                 : "; the scene declares: " + join(params.names())),
                       arg);
    }
    YAML::Node value;
    try {
      value = YAML::Load(arg.substr(eq + 1));
    } catch (const YAML::Exception& ex) {
      throw SceneError(file, 0, 0, parameter_path(key), "the value is not valid YAML: " + ex.msg, arg);
    }
    if (!value.IsScalar())
      throw SceneError(file, 0, 0, parameter_path(key), "a parameter is a number or a text, got " + describe(value),
                       arg);
    params.set(key, value.Scalar());
  }
  return rest;
}

// Replaces every ${...} in the tree's scalars (keys are left alone).
void substitute_parameters(YAML::Node node, const SceneParameters& params, const std::string& file,
                           const std::string& path) {
  if (node.IsScalar()) {
    const std::string& text = node.Scalar();
    if (text.find("${") == std::string::npos) return;
    bool numeric = false;
    std::string value;
    try {
      value = params.substitute(text, &numeric);
    } catch (const ExpressionError& e) {
      const Location at = location_of(node.Mark());
      throw SceneError(file, at.line, at.column, path, e.what());
    }
    node = value;
    if (numeric) node.SetTag("?");  // a quoted "${x}" of a number is a number
    return;
  }
  if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i)
      substitute_parameters(node[i], params, file, join_pattern(path, std::to_string(i)));
    return;
  }
  if (node.IsMap())
    for (auto it = node.begin(); it != node.end(); ++it)
      substitute_parameters(it->second, params, file,
                            join_pattern(path, it->first.IsScalar() ? it->first.Scalar() : std::string("?")));
}

}  // namespace cosim::app::scene_detail
