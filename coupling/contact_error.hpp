#pragma once
// Typed errors of the coupling layer.
#include <stdexcept>
#include <string>

namespace cosim::coupling {

class ContactError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
// An invalid contact set-up value, naming the parameter.
class InvalidContactParameter : public ContactError {
 public:
  InvalidContactParameter(std::string parameter, const std::string& reason)
      : ContactError(parameter + ": " + reason), parameter_(std::move(parameter)) {}
  const std::string& parameter() const { return parameter_; }

 private:
  std::string parameter_;
};

}  // namespace cosim::coupling
