#include "src/model/scene_body.hpp"

#include <vector>

#include "fe/error.hpp"
#include "src/scene/parser.hpp"

namespace cosim::app {

int select_fe_body(const SceneSpec& spec, const std::string& name, const std::string& scene, const std::string& flag) {
  std::vector<std::string> names;
  std::string listed;
  for (const FeBodySpec& b : spec.fe_bodies) {
    names.push_back(b.name);
    listed += (listed.empty() ? "" : ", ") + b.name;
  }
  if (name.empty()) {
    if (names.size() != 1)
      throw fe::InvalidParameter(flag, scene + " has " + std::to_string(names.size()) + " FE bodies" +
                                           (names.empty() ? "" : " (" + listed + "); name one"));
    return 0;
  }
  for (std::size_t k = 0; k < names.size(); ++k)
    if (names[k] == name) return static_cast<int>(k);
  const std::string guess = did_you_mean(name, names);
  throw fe::InvalidParameter(flag, "no FE body '" + name + "' in " + scene +
                                       (guess.empty() ? "" : " (did you mean '" + guess + "'?)") +
                                       (names.empty() ? "; it has none" : "; FE bodies: " + listed));
}

}  // namespace cosim::app
