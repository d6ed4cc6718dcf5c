#pragma once
// The error a study throws for an input outside its valid range. It names the input by
// its field in the study's options struct ("lengths", "threshold", "measure_steps"),
// never by a command-line flag: a command maps the field to its flag when it reports
// the error (src/cli/study_flags.hpp). Derives from std::invalid_argument, so callers
// that only care that the input was wrong catch that.
#include <stdexcept>
#include <string>

#include "fe/error.hpp"

namespace cosim::app {

class InvalidStudyInput : public std::invalid_argument {
 public:
  InvalidStudyInput(std::string input, std::string reason)
      : std::invalid_argument(input + ": " + reason), input_(std::move(input)), reason_(std::move(reason)) {}
  // The options field that is wrong.
  const std::string& input() const { return input_; }
  // The message without the field's name.
  const std::string& reason() const { return reason_; }

 private:
  std::string input_, reason_;
};

// An engine's InvalidParameter ("material.E: must be > 0") as the study input `input`
// that carried the value ("E: must be > 0").
[[noreturn]] inline void throw_as_input(const fe::InvalidParameter& e, const std::string& input) {
  const std::string what = e.what();
  const std::string prefix = e.parameter() + ": ";
  throw InvalidStudyInput(input, what.rfind(prefix, 0) == 0 ? what.substr(prefix.size()) : what);
}

}  // namespace cosim::app
