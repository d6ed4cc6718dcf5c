#pragma once
// The application's root error type: the errors of the src/ layers (scene, model,
// io, records, studies) derive from cosim::app::Error and carry the context a user needs to
// find the cause: the file and 1-based line (0 = unknown), the setting in --set syntax
// ("fe_bodies.0.damping.alpha"), the body, and the step and time of a run. The engine
// libraries (fe/, rigid/, coupling/) keep their own typed errors (fe depends on Eigen
// only); the model layer converts those raised while building a scene into
// SceneRuntimeError naming the setting, and an FE body's state errors (inverted
// element, non-finite state, zero stable step) into FeStateError naming the body, step
// and time. The command line prints what() as one line.
#include <cstdint>
#include <stdexcept>
#include <string>

namespace cosim::app {

struct ErrorContext {
  std::string file;        // a scene, mesh, record or output file
  int line = 0;            // 1-based; 0 = not tied to a line
  int column = 0;          // 1-based; 0 = unknown
  std::string key;         // the setting, in --set syntax
  std::string body;        // an FE or rigid body name
  std::int64_t step = -1;  // the run's step (-1 = not in a run)
  double time_s = -1.0;    // the run's time (s; < 0 = not in a run)

  // "FILE:LINE:COL: KEY: " / "body B, step N, t = T s: " (the parts that are set).
  std::string prefix() const;
};

// `text` as one line for an error message: every control character (a newline in a
// YAML key that a broken file made span lines, a tab) becomes a space, and a text over
// `max_chars` is cut there with "..." (a key of thousands of characters stays readable).
std::string one_line(const std::string& text, std::size_t max_chars = 1000);

// what() is one_line(context.prefix() + message): the command line prints it as one line.
class Error : public std::runtime_error {
 public:
  Error(ErrorContext context, std::string message);
  const ErrorContext& context() const { return context_; }
  // The message without the context prefix.
  const std::string& message() const { return message_; }

 private:
  ErrorContext context_;
  std::string message_;
};

}  // namespace cosim::app
