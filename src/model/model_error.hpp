#pragma once
// The model layer's error: a scene that cannot be built into runtime objects (a node
// set the mesh lacks, a selector that selects nothing, a probe naming a missing body,
// a mesh file that fails to read). key() is the offending setting in --set syntax
// ("fe_bodies.0.constraints.fixed.1").
#include <cstdint>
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

// An FE body's state failed in a run or at its start (an inverted element, a non-finite
// position or velocity): the context names the body's setting ("fe_bodies.0"), the
// body, the step and the time; the message is the engine's reason ("element 3
// inverted (J = -0.2)").
class FeStateError : public Error {
 public:
  FeStateError(std::string key, std::string body, std::int64_t step, double time_s, const std::string& message)
      : Error(context_for(std::move(key), std::move(body), step, time_s), message) {}

 private:
  static ErrorContext context_for(std::string key, std::string body, std::int64_t step, double time_s) {
    ErrorContext c;
    c.key = std::move(key);
    c.body = std::move(body);
    c.step = step;
    c.time_s = time_s;
    return c;
  }
};

// The initial equilibrium stage did not settle within its pseudo-time limit: the
// context names the setting and the FE body that holds the most kinetic energy.
class EquilibriumStageError : public Error {
 public:
  EquilibriumStageError(std::string key, std::string body, const std::string& message)
      : Error(context_for(std::move(key), std::move(body)), message) {}

 private:
  static ErrorContext context_for(std::string key, std::string body) {
    ErrorContext c;
    c.key = std::move(key);
    c.body = std::move(body);
    return c;
  }
};

// "list.index" or "list.index.rest": a list entry's key in --set syntax.
std::string list_key(const std::string& list, std::size_t index, const std::string& rest = "");

}  // namespace cosim::app
