#pragma once
// A small ordered JSON value for the command line's machine-readable output. Keys
// keep insertion order so that output is stable and diffable; non-finite numbers are
// written as null (JSON has no NaN).
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace cosim::app {

class Json {
 public:
  using Array = std::vector<Json>;
  using Object = std::vector<std::pair<std::string, Json>>;

  Json() : value_(nullptr) {}
  Json(std::nullptr_t) : value_(nullptr) {}
  Json(bool b) : value_(b) {}
  Json(int i) : value_(static_cast<std::int64_t>(i)) {}
  Json(long i) : value_(static_cast<std::int64_t>(i)) {}
  Json(long long i) : value_(static_cast<std::int64_t>(i)) {}
  Json(unsigned i) : value_(static_cast<std::int64_t>(i)) {}
  Json(unsigned long i) : value_(static_cast<std::int64_t>(i)) {}
  Json(double d) : value_(d) {}
  Json(const char* s) : value_(std::string(s)) {}
  Json(std::string s) : value_(std::move(s)) {}
  Json(Array a) : value_(std::move(a)) {}
  Json(Object o) : value_(std::move(o)) {}
  template <typename T>
  static Json array_of(const std::vector<T>& values) {
    Array a;
    a.reserve(values.size());
    for (const auto& v : values) a.emplace_back(v);
    return Json(std::move(a));
  }
  static Json object() { return Json(Object{}); }

  // Appends (or replaces) a key of an object value.
  Json& set(const std::string& key, Json value);
  std::string dump(int indent = 2) const;
  // The members of an object value, in order (null for the other kinds).
  const Object* members() const { return std::get_if<Object>(&value_); }
  // The elements of an array value (null for the other kinds).
  const Array* items() const { return std::get_if<Array>(&value_); }
  // The member `key` of an object value (null when absent or not an object).
  const Json* find(const std::string& key) const;
  // A number value (an integer converted), nullopt for the other kinds.
  std::optional<double> number() const;
  // A number, boolean or string as the text of one table cell (numbers as dump() writes
  // them, strings unquoted, null ""); nullopt for arrays and objects.
  std::optional<std::string> scalar_text() const;

 private:
  void dump_to(std::string& out, int indent, int depth) const;
  std::variant<std::nullptr_t, bool, std::int64_t, double, std::string, Array, Object> value_;
};

}  // namespace cosim::app
