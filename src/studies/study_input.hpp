#pragma once
// The errors a study throws, both app::Error (src/common/error.hpp), so every error
// path of the application has one root type with context.
//
// InvalidStudyInput: an input outside its valid range. It names the input by its field
// in the study's options struct ("lengths", "threshold", "measure_steps"), never by a
// command-line flag: a command maps the field to its flag when it reports the error
// (src/cli/study_flags.hpp). The field is the context's key: what() is
// "input: reason".
//
// StudyError: valid inputs the study cannot work with (a record too short to fit, a
// scene without a bending mode, a probe that does not move), with what context it has
// (the record file, the scene key).
#include <stdexcept>
#include <string>

#include "fe/error.hpp"
#include "src/common/error.hpp"

namespace cosim::app {

class InvalidStudyInput : public Error {
 public:
  InvalidStudyInput(std::string input, std::string reason) : Error(keyed(std::move(input)), std::move(reason)) {}
  // The options field that is wrong.
  const std::string& input() const { return context().key; }
  // The message without the field's name.
  const std::string& reason() const { return message(); }

 private:
  static ErrorContext keyed(std::string key) {
    ErrorContext c;
    c.key = std::move(key);
    return c;
  }
};

class StudyError : public Error {
 public:
  using Error::Error;
  explicit StudyError(const std::string& message) : Error({}, message) {}
};

// An engine's InvalidParameter ("material.E: must be > 0") as the study input `input`
// that carried the value ("E: must be > 0").
[[noreturn]] inline void throw_as_input(const fe::InvalidParameter& e, const std::string& input) {
  const std::string what = e.what();
  const std::string prefix = e.parameter() + ": ";
  throw InvalidStudyInput(input, what.rfind(prefix, 0) == 0 ? what.substr(prefix.size()) : what);
}

}  // namespace cosim::app
