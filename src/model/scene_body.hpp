#pragma once
// Choosing one FE body of a scene by the name a command line gives (`--body`), for the
// commands that work on a single body of a scene (`cosim modal --scene`, `cosim timing`).
#include <string>

#include "src/scene/spec.hpp"

namespace cosim::app {

// Index into spec.fe_bodies of the body named `name`, or of the only FE body when
// `name` is empty. Throws fe::InvalidParameter(flag, ...) naming `scene` when the
// scene has no such body (with a did-you-mean suggestion and the list of FE bodies)
// or, for an empty name, when it has not exactly one.
int select_fe_body(const SceneSpec& spec, const std::string& name, const std::string& scene,
                   const std::string& flag = "--body");

}  // namespace cosim::app
