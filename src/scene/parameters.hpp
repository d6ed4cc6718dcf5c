#pragma once
// Scene parameters: named values a scene declares once and uses anywhere, so that a
// sweep or a variant changes one value on the command line (`--set load.mass_kg=0.052`)
// instead of every place it appears.
//
//   parameters:
//     drum.radius_m: 0.083
//     finger.angle_deg: 11.25
//     football.model: deformable          # a string parameter
//   ...
//     translation_m: ["${drum.radius_m * cos(finger.angle_deg * pi / 180)}", 0.05, 0]
//     when: "${football.model} == rigid"  # list entries may be switched on and off
//
// A reference `${EXPR}` inside any scalar of the scene is replaced by its value:
//   * EXPR a bare string parameter: its text ("${football.model}" -> "deformable");
//   * otherwise an arithmetic expression over numbers and numeric parameters, written
//     with 17 significant digits: + - * / ^ (power, right-associative), unary minus,
//     parentheses, the constant pi and the functions sin cos tan asin acos atan atan2
//     sqrt abs exp log min max (radians).
// A scalar that is exactly one numeric reference becomes a number even when quoted
// (YAML needs the quotes inside flow lists: [ "${x}", 0, 0 ]).
//
// Parameter names: [A-Za-z_][A-Za-z0-9_.]* (dots group them: load.mass_kg). A
// parameter's value may refer to parameters declared before it. Conditions
// (`when:` of list entries) are, after substitution, `true`, `false`, or `A op B`
// with op one of == != (text, or numbers when both sides are numbers) < <= > >=
// (numbers).
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "src/scene/conditions.hpp"  // evaluate_condition(), for the callers of this header

namespace cosim::app {

// A malformed expression or an unknown name; `offset` is the 0-based character of the
// expression text where the problem is.
class ExpressionError : public std::runtime_error {
 public:
  ExpressionError(const std::string& message, std::size_t offset) : std::runtime_error(message), offset_(offset) {}
  std::size_t offset() const { return offset_; }

 private:
  std::size_t offset_;
};

struct SceneParameter {
  std::string name;
  std::string text;              // the value as written (or as set), before substitution
  std::string value;             // resolved text
  std::optional<double> number;  // the value when it is a number
  bool overridden = false;       // set by --set
};

class SceneParameters {
 public:
  static bool valid_name(const std::string& name);

  // Declares `name` with its value text (in order; a duplicate is std::invalid_argument).
  void declare(const std::string& name, const std::string& text);
  bool has(const std::string& name) const { return find(name) != nullptr; }
  // Replaces a declared parameter's text (an override).
  void set(const std::string& name, const std::string& text);
  // Resolves every value in declaration order (each may use the ones before it).
  // Throws ExpressionError naming the parameter.
  void resolve();

  // `text` with every ${...} replaced; sets `*single_numeric` when the whole text was
  // one numeric reference. Throws ExpressionError (offset into `text`).
  std::string substitute(const std::string& text, bool* single_numeric = nullptr) const;
  // Evaluates an arithmetic expression (no ${}).
  double evaluate(const std::string& expression) const;

  const std::vector<SceneParameter>& all() const { return parameters_; }
  std::vector<std::string> names() const;
  const SceneParameter* find(const std::string& name) const;

 private:
  std::vector<SceneParameter> parameters_;
  std::size_t resolved_ = 0;  // parameters [0, resolved_) are visible to expressions
};

}  // namespace cosim::app
