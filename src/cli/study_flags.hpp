#pragma once
// Studies (src/studies/) name a wrong input by its options field ("lengths",
// "measure_steps"); the commands report it under the flag the user typed. By
// convention a flag is the field with "--" in front and '_' written '-'
// ("measure_steps" -> "--measure-steps"); `renamed` lists the exceptions
// ({"relative_tolerance", "--tolerance"}). An input that is not a plain field name (a
// map file's "FILE:LINE: channel.probe") is reported as it is.
#include <cctype>
#include <map>
#include <string>
#include <utility>

#include "fe/error.hpp"
#include "src/studies/study_input.hpp"

namespace cosim::app {

using FlagNames = std::map<std::string, std::string>;

inline std::string flag_of(const std::string& field, const FlagNames& renamed = {}) {
  if (const auto it = renamed.find(field); it != renamed.end()) return it->second;
  for (char c : field)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return field;
  std::string flag = "--" + field;
  for (char& c : flag)
    if (c == '_') c = '-';
  return flag;
}

// Calls `study()`; an InvalidStudyInput is rethrown named by the field's flag
// ("--lengths: lengths must be ..."), still an app::Error.
template <class Study>
decltype(auto) with_flag_names(Study&& study, const FlagNames& renamed = {}) {
  try {
    return std::forward<Study>(study)();
  } catch (const InvalidStudyInput& e) {
    throw InvalidStudyInput(flag_of(e.input(), renamed), e.reason());
  }
}

}  // namespace cosim::app
