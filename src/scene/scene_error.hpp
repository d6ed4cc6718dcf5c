#pragma once
// The scene layer's error: an app::Error (src/common/error.hpp) whose context holds
// the scene file, the 1-based line and column of the offending YAML node and the
// dotted key path in --set syntax ("fe_bodies.0.damping.alpha"). An error in a --set
// value names the argument instead of a line:
//   "FILE:LINE:COL: KEY: MESSAGE" or "FILE: --set ARG: KEY: MESSAGE".
#include <string>

#include "src/common/error.hpp"

namespace cosim::app {

class SceneError : public Error {
 public:
  // line and column are 1-based, 0 when unknown. `override_arg` is the --set argument
  // the error is about ("" for errors in the file).
  SceneError(std::string file, int line, int column, std::string key_path, std::string message,
             std::string override_arg = "");
  const char* what() const noexcept override { return text_.c_str(); }
  const std::string& file() const { return context().file; }
  int line() const { return context().line; }
  int column() const { return context().column; }
  const std::string& key_path() const { return context().key; }
  const std::string& override_arg() const { return override_arg_; }

 private:
  std::string override_arg_;
  std::string text_;  // what(): the context prefix with the --set argument in it
};

}  // namespace cosim::app
