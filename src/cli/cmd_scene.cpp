// `cosim scene-schema` and `cosim check-scene`: the scene-file reference generated
// from the schema table, and validation of a scene (with --set overrides) printing
// the resolved scene. Registered by register_scene_commands (called from main.cpp).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "src/common/json.hpp"
#include "src/common/text.hpp"
#include "src/model/fe_mesh_builder.hpp"
#include "src/scene/parser.hpp"

namespace cosim::app {
namespace {

struct CheckSceneOptions {
  std::string scene;
  std::vector<std::string> overrides;
  bool json = false;
};

void run_check_scene(const CheckSceneOptions& o) {
  const SceneSpec spec = load_scene(o.scene, o.overrides);
  // The meshes as a run builds them: a mesh file that fails to read, an inverted
  // element or a mesh over the memory limit fails here, not at the start of the run.
  const std::vector<FeMeshReport> meshes = check_fe_meshes(spec);
  if (o.json) {
    std::printf("%s\n", scene_to_json(spec).dump().c_str());
    return;
  }
  auto names = [](const auto& bodies) {
    std::string s;
    for (const auto& b : bodies) s += (s.empty() ? "" : ", ") + b.name;
    return s.empty() ? std::string() : " (" + s + ")";
  };
  std::printf("%s: OK: %zu FE bodies%s, %zu rigid bodies%s, %zu contacts, %zu probes, end time %g s%s\n",
              o.scene.c_str(), spec.fe_bodies.size(), names(spec.fe_bodies).c_str(), spec.rigid_bodies.size(),
              names(spec.rigid_bodies).c_str(), spec.contacts.size(), spec.probes.size(), spec.simulation.end_time_s,
              o.overrides.empty() ? "" : (", " + std::to_string(o.overrides.size()) + " overrides").c_str());
  for (const FeMeshReport& m : meshes) {
    const fe::MeshQuality& q = m.quality;
    std::printf("  mesh %s: %d %s elements, %d nodes; scaled Jacobian %s..%s, edges %s..%s m, max aspect %s\n",
                m.body.c_str(), q.elements, m.element_types.c_str(), q.nodes,
                format_number(q.min_scaled_jacobian, 3).c_str(), format_number(q.max_scaled_jacobian, 3).c_str(),
                format_number(q.min_edge_m, 3).c_str(), format_number(q.max_edge_m, 3).c_str(),
                format_number(q.max_aspect_ratio, 3).c_str());
  }
}

void run_scene_schema(bool json) {
  if (!json) {
    std::printf("%s", scene_schema_markdown().c_str());
    return;
  }
  Json::Array keys;
  for (const SchemaEntry& e : scene_schema()) {
    Json j = Json::object();
    j.set("key", e.path).set("type", to_string(e.type)).set("unit", e.unit).set("required", e.required);
    j.set("default", e.default_doc.empty() ? e.default_value : e.default_doc);
    if (e.has_min) j.set(e.min_open ? "greater_than" : "at_least", e.min);
    if (e.has_max) j.set(e.max_open ? "less_than" : "at_most", e.max);
    if (!e.enum_values.empty()) j.set("values", Json::array_of(e.enum_values));
    if (!e.extensions.empty()) j.set("extensions", Json::array_of(e.extensions));
    if (!e.one_of.empty()) j.set(e.one_of_required ? "exactly_one_of" : "at_most_one_of", Json::array_of(e.one_of));
    j.set("description", e.doc);
    keys.push_back(j);
  }
  std::printf("%s\n", Json(keys).dump().c_str());
}

}  // namespace

void register_scene_commands(CLI::App& app) {
  auto check = std::make_shared<CheckSceneOptions>();
  CLI::App* cmd =
      app.add_subcommand("check-scene", "Validate a scene file (with --set overrides) and print the resolved scene");
  cmd->add_option("scene", check->scene, "scene file (YAML)")->required();
  cmd->add_option("--set", check->overrides, "override a key: dotted.key=value (YAML value), repeatable")
      ->allow_extra_args(false);
  cmd->add_flag("--json", check->json, "print the resolved scene as JSON on stdout");
  cmd->callback([check]() { run_check_scene(*check); });

  auto schema_json = std::make_shared<bool>(false);
  CLI::App* schema_cmd =
      app.add_subcommand("scene-schema", "Print every scene-file key with its type, unit, default and range");
  schema_cmd->add_flag("--json", *schema_json, "print the schema as JSON instead of a markdown table");
  schema_cmd->callback([schema_json]() { run_scene_schema(*schema_json); });
}

}  // namespace cosim::app
