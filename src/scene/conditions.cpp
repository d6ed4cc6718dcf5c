// `when:` conditions of list entries (fe_bodies, rigid_bodies, contacts, probes).
#include "src/scene/conditions.hpp"

#include <optional>

#include "src/common/text.hpp"
#include "src/scene/parameters.hpp"

namespace cosim::app {

bool evaluate_condition(const std::string& text_in) {
  const std::string text = trim(text_in);
  if (text == "true") return true;
  if (text == "false") return false;
  static const char* ops[] = {"==", "!=", "<=", ">=", "<", ">"};
  for (const char* op : ops) {
    const std::size_t at = text.find(op);
    if (at == std::string::npos) continue;
    const std::string o = op;
    const std::string lhs = trim(text.substr(0, at));
    const std::string rhs = trim(text.substr(at + o.size()));
    if (lhs.empty() || rhs.empty())
      throw ExpressionError("condition '" + text_in + "' needs a value on both sides of " + o, at);
    const std::optional<double> a = parse_number(lhs), b = parse_number(rhs);
    if (o == "==" || o == "!=") {
      const bool equal = (a && b) ? *a == *b : lhs == rhs;
      return o == "==" ? equal : !equal;
    }
    if (!a || !b)
      throw ExpressionError(
          "condition '" + text_in + "': " + o + " compares numbers, got '" + lhs + "' and '" + rhs + "'", at);
    if (o == "<=") return *a <= *b;
    if (o == ">=") return *a >= *b;
    if (o == "<") return *a < *b;
    return *a > *b;
  }
  throw ExpressionError("condition '" + text_in + "' is not true, false or 'A op B' (op: == != < <= > >=)", 0);
}

}  // namespace cosim::app
