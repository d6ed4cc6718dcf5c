// The scene as JSON, with the scene file's keys: what runs (defaults filled, `auto`
// choices and finger recipes as their effective values, rpm levels as levels_rad_s),
// written by the visit functions (src/scene/visit.hpp) through a JsonArchive.
#include "src/scene/parser.hpp"
#include "src/scene/visit.hpp"

namespace cosim::app {

Json scene_to_json(const SceneSpec& s) {
  SceneSpec copy = s;  // the visits take the spec by reference, as the reader fills it
  scene_detail::JsonArchive a;
  visit(a, copy);
  return a.take();
}

}  // namespace cosim::app
