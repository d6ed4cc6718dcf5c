#include "src/scene/scene_error.hpp"

#include <utility>

namespace cosim::app {

namespace {
// Built with append() only: GCC 12 warns falsely (-Wrestrict) on "x" + std::string.
std::string scene_error_text(const std::string& file, int line, int column, const std::string& key,
                             const std::string& message, const std::string& override_arg) {
  std::string s = file;
  if (!override_arg.empty()) {
    s.append(": --set ").append(override_arg);
  } else if (line > 0) {
    s.append(":").append(std::to_string(line)).append(":").append(std::to_string(column));
  }
  s.append(": ");
  if (!key.empty()) s.append(key).append(": ");
  return s.append(message);
}

ErrorContext scene_context(std::string file, int line, int column, std::string key) {
  ErrorContext c;
  c.file = std::move(file);
  c.line = line;
  c.column = column;
  c.key = std::move(key);
  return c;
}
}  // namespace

SceneError::SceneError(std::string file, int line, int column, std::string key_path, std::string message,
                       std::string override_arg)
    : Error(scene_context(file, line, column, key_path), message),
      override_arg_(std::move(override_arg)),
      text_(one_line(scene_error_text(file, line, column, key_path, message, override_arg_))) {}

}  // namespace cosim::app
