#pragma once
// Typed errors of the FE module. Each carries the context a user needs to find the
// cause (parameter name, file:line, element id / step / time); the library never
// exits, the command line turns these into one-line messages and a non-zero status.
#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace cosim::fe {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "FILE:LINE: reason" (":LINE" only when line > 0). Built with append(): GCC 12 warns
// falsely (-Wrestrict) on ":" + std::to_string(...).
inline std::string located(const std::string& file, int line, const std::string& reason) {
  std::string s = file;
  if (line > 0) s.append(":").append(std::to_string(line));
  return s.append(": ").append(reason);
}

// A user-supplied value outside its valid range (material constants, mesh sizes...).
class InvalidParameter : public Error {
 public:
  InvalidParameter(std::string parameter, const std::string& reason)
      : Error(parameter + ": " + reason), parameter_(std::move(parameter)) {}
  const std::string& parameter() const { return parameter_; }

 private:
  std::string parameter_;
};

// A malformed mesh file; `line` is 1-based, 0 when the error is not tied to a line.
class MeshFileError : public Error {
 public:
  MeshFileError(std::string file, int line, const std::string& reason)
      : Error(located(file, line, reason)), file_(std::move(file)), line_(line) {}
  const std::string& file() const { return file_; }
  int line() const { return line_; }

 private:
  std::string file_;
  int line_;
};

// "body 'NAME': " for a named body, "" otherwise.
inline std::string body_prefix(const std::string& body) { return body.empty() ? "" : "body '" + body + "': "; }

// An element whose volume ratio J = det F dropped to zero or below during a run.
// `body` is the model's name (ModelOptions::name; "" when unnamed); reason() is the
// message without body, step and time, for callers that carry those as context.
class InvertedElementError : public Error {
 public:
  InvertedElementError(std::int64_t element, std::int64_t step, double time, double jacobian, std::string body = "")
      : Error(body_prefix(body) + reason_text(element, jacobian) + " at step " + std::to_string(step) +
              ", t = " + std::to_string(time) + " s"),
        element_(element),
        step_(step),
        time_(time),
        jacobian_(jacobian),
        body_(std::move(body)) {}
  std::int64_t element() const { return element_; }
  std::int64_t step() const { return step_; }
  double time() const { return time_; }
  double jacobian() const { return jacobian_; }
  const std::string& body() const { return body_; }
  std::string reason() const { return reason_text(element_, jacobian_); }

 private:
  static std::string reason_text(std::int64_t element, double jacobian) {
    return "element " + std::to_string(element) + " inverted (J = " + std::to_string(jacobian) + ")";
  }
  std::int64_t element_, step_;
  double time_, jacobian_;
  std::string body_;
};

// NaN or Inf in the nodal state, caught in the step that produced it.
class NonFiniteStateError : public Error {
 public:
  NonFiniteStateError(std::int64_t node, std::int64_t step, double time, const std::string& what, std::string body = "")
      : Error(body_prefix(body) + "non-finite " + what + " at node " + std::to_string(node) + " at step " +
              std::to_string(step) + ", t = " + std::to_string(time) + " s"),
        node_(node),
        step_(step),
        time_(time),
        reason_("non-finite " + what + " at node " + std::to_string(node)),
        body_(std::move(body)) {}
  std::int64_t node() const { return node_; }
  std::int64_t step() const { return step_; }
  double time() const { return time_; }
  const std::string& body() const { return body_; }
  const std::string& reason() const { return reason_; }

 private:
  std::int64_t node_, step_;
  double time_;
  std::string reason_, body_;
};

// A stable time step that is zero, negative or not finite after a step (or at the
// start): the state is finite but no step can follow, e.g. positions so large that the
// elements' sizes vanish in their rounding.
class StableStepError : public Error {
 public:
  StableStepError(double stable_step, std::int64_t step, double time, std::string body = "")
      : Error(body_prefix(body) + reason_text(stable_step) + " at step " + std::to_string(step) +
              ", t = " + std::to_string(time) + " s"),
        step_(step),
        time_(time),
        reason_(reason_text(stable_step)),
        body_(std::move(body)) {}
  std::int64_t step() const { return step_; }
  double time() const { return time_; }
  const std::string& body() const { return body_; }
  const std::string& reason() const { return reason_; }

 private:
  static std::string reason_text(double stable_step) {
    char value[32];
    std::snprintf(value, sizeof value, "%g", stable_step);
    return std::string("the stable time step is ") + value +
           " s (an element's current size or wave speed is 0 or not finite: positions or velocities out of "
           "range?)";
  }
  std::int64_t step_;
  double time_;
  std::string reason_, body_;
};

}  // namespace cosim::fe
