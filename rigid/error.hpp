#pragma once
// Typed errors of the rigid module (same shape as fe/error.hpp, which rigid must not
// include: rigid knows nothing about FE). The library never exits; the command line
// turns these into one-line messages and a non-zero status.
#include <stdexcept>
#include <string>
#include <utility>

namespace cosim::rigid {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A user-supplied value outside its valid range (profile levels, a_max, shape sizes,
// masses, time steps, body ids...). `parameter()` names the offending field.
class InvalidParameter : public Error {
 public:
  InvalidParameter(std::string parameter, const std::string& reason)
      : Error(parameter + ": " + reason), parameter_(std::move(parameter)) {}
  const std::string& parameter() const { return parameter_; }

 private:
  std::string parameter_;
};

}  // namespace cosim::rigid
