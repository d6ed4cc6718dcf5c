#pragma once
// The application's one root error type. Every error that reaches the command line
// derives from cosim::app::Error and carries the context a user needs to find the
// cause: the file and 1-based line (0 = unknown), the setting in --set syntax
// ("fe_bodies.0.damping.alpha"), the body, and the step and time of a run. The engine
// libraries (fe/, rigid/, coupling/) keep their own typed errors (fe depends on Eigen
// only); the application converts them at its boundary with rethrow_with_context(),
// so a message always names where it happened. The command line prints what() as one
// line.
#include <cstdint>
#include <exception>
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

// Rethrows the exception in flight as an app::Error: an app::Error unchanged, an
// engine error (fe::, rigid::, coupling:: or any std::exception) wrapped with
// `context` prepended to its message. Use it in a catch (...) block at a layer's
// boundary.
[[noreturn]] void rethrow_with_context(const ErrorContext& context);

}  // namespace cosim::app
