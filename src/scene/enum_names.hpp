#pragma once
// One name table per enum: a constexpr array of {value, "name"} pairs. to_string(),
// the parse that refuses unknown names (listing the allowed ones, never a silent
// default) and the list of allowed names for the schema are all generated from it,
// so a name is written once.
#include <array>
#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "src/common/text.hpp"

namespace cosim::app {

template <class Enum>
struct EnumName {
  Enum value;
  const char* name;
};

template <class Enum, std::size_t N>
using NameTable = std::array<EnumName<Enum>, N>;

// The name of `value`; "?" only for a value missing from the table (a programming
// error that the enum round-trip tests catch).
template <class Enum, std::size_t N>
const char* name_of(const NameTable<Enum, N>& table, Enum value) {
  for (const auto& entry : table)
    if (entry.value == value) return entry.name;
  return "?";
}

template <class Enum, std::size_t N>
std::optional<Enum> find_enum(const NameTable<Enum, N>& table, std::string_view name) {
  for (const auto& entry : table)
    if (name == entry.name) return entry.value;
  return std::nullopt;
}

template <class Enum, std::size_t N>
std::vector<std::string> names_of(const NameTable<Enum, N>& table) {
  std::vector<std::string> names;
  for (const auto& entry : table) names.emplace_back(entry.name);
  return names;
}

// The value named `name`; an unknown name throws std::invalid_argument
// "unknown value 'X' (did you mean 'Y'?); allowed: a, b, c".
template <class Enum, std::size_t N>
Enum parse_enum(const NameTable<Enum, N>& table, const std::string& name) {
  if (const auto value = find_enum(table, name)) return *value;
  const std::vector<std::string> names = names_of(table);
  throw std::invalid_argument("unknown value '" + name + "'" + did_you_mean_suffix(name, names) +
                              "; allowed: " + join(names));
}

}  // namespace cosim::app
