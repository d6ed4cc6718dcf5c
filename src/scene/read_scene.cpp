// Reading a whole scene from a validated tree: the visit functions (src/scene/visit.hpp)
// through a ReadArchive, with their check() hooks (the rules that join fields and the
// cross-references between entries).
#include "src/scene/visit.hpp"
#include "src/scene/yaml_tree.hpp"

namespace cosim::app::scene_detail {

SceneSpec read_scene(const Context& ctx, const std::filesystem::path& base_dir, const YAML::Node& root) {
  const Reader r(ctx, base_dir);
  ReadArchive a(r, Level{root, "", ""});
  SceneSpec spec;
  visit(a, spec);
  return spec;
}

}  // namespace cosim::app::scene_detail
