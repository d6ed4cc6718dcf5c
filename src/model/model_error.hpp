#pragma once
// The model layer's error: a scene that cannot be built into runtime objects (a node
// set the mesh lacks, a selector that selects nothing, a probe naming a missing body,
// a mesh file that fails to read). key() is the offending setting in --set syntax
// ("fe_bodies.0.constraints.fixed.1").
#include <string>

#include "src/common/error.hpp"

namespace cosim::app {

class SceneRuntimeError : public Error {
 public:
  SceneRuntimeError(std::string key, const std::string& message) : Error(context_for(std::move(key)), message) {}
  const std::string& key() const { return context().key; }

 private:
  static ErrorContext context_for(std::string key) {
    ErrorContext c;
    c.key = std::move(key);
    return c;
  }
};

// "list.index" or "list.index.rest": a list entry's key in --set syntax.
std::string list_key(const std::string& list, std::size_t index, const std::string& rest = "");

}  // namespace cosim::app
