#pragma once
// Typed errors of the FE module. Each carries the context a user needs to find the
// cause (parameter name, file:line, element id / step / time); the library never
// exits, the command line turns these into one-line messages and a non-zero status.
#include <cstdint>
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
      : Error(located(file, line, reason)),
        file_(std::move(file)),
        line_(line) {}
  const std::string& file() const { return file_; }
  int line() const { return line_; }

 private:
  std::string file_;
  int line_;
};

// An element whose volume ratio J = det F dropped to zero or below during a run.
class InvertedElementError : public Error {
 public:
  InvertedElementError(std::int64_t element, std::int64_t step, double time, double jacobian)
      : Error("element " + std::to_string(element) + " inverted (J = " + std::to_string(jacobian) + ") at step " +
              std::to_string(step) + ", t = " + std::to_string(time) + " s"),
        element_(element),
        step_(step),
        time_(time),
        jacobian_(jacobian) {}
  std::int64_t element() const { return element_; }
  std::int64_t step() const { return step_; }
  double time() const { return time_; }
  double jacobian() const { return jacobian_; }

 private:
  std::int64_t element_, step_;
  double time_, jacobian_;
};

// NaN or Inf in the nodal state, caught in the step that produced it.
class NonFiniteStateError : public Error {
 public:
  NonFiniteStateError(std::int64_t node, std::int64_t step, double time, const std::string& what)
      : Error("non-finite " + what + " at node " + std::to_string(node) + " at step " + std::to_string(step) +
              ", t = " + std::to_string(time) + " s"),
        node_(node),
        step_(step),
        time_(time) {}
  std::int64_t node() const { return node_; }
  std::int64_t step() const { return step_; }
  double time() const { return time_; }

 private:
  std::int64_t node_, step_;
  double time_;
};

}  // namespace cosim::fe
