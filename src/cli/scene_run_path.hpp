#pragma once
// TEMPORARY (restructure in progress): the run path of `cosim run` (src/cli/cmd_run.cpp)
// for a spec that is already built, so that `cosim impulse` runs its preset scene
// through exactly the same path. src/studies/scene_run.hpp takes it over.
#include <string>
#include <vector>

#include "src/scene/spec.hpp"

namespace cosim::app {

struct RunOptions {
  std::string scene;  // the scene file; for a built spec, the label of the outputs (<label>.h5)
  std::vector<std::string> overrides;
  std::string out = "out";
  bool json = false;
  bool quiet = false;
};

// Builds, runs and writes `spec` as `cosim run` does (time history, fields, plots,
// summary on stdout); `options.scene` names the outputs and the summary's "scene".
void run_scene_spec(const SceneSpec& spec, const RunOptions& options);

}  // namespace cosim::app
