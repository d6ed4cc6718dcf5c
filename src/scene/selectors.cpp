#include "src/scene/selectors.hpp"

#include <stdexcept>

#include "src/common/text.hpp"
#include "src/scene/yaml_tree.hpp"

namespace cosim::app {

NodeSelector parse_node_selector(const std::string& text_in) {
  NodeSelector sel;
  sel.text = text_in;
  const std::string text = trim(text_in);
  const std::size_t op_pos = text.find_first_of("<>=");
  if (op_pos == std::string::npos) {
    if (!scene_detail::is_name(text))
      throw std::invalid_argument("'" + text_in +
                                  "' is neither a node set name ([A-Za-z0-9_-]+) nor a predicate like \"x<=0\"");
    sel.kind = NodeSelector::Kind::Set;
    sel.set = text;
    return sel;
  }
  sel.kind = NodeSelector::Kind::Predicate;
  const std::string axis = trim(text.substr(0, op_pos));
  if (axis != "x" && axis != "y" && axis != "z")
    throw std::invalid_argument("predicate '" + text_in + "': the coordinate must be x, y or z");
  sel.axis = axis[0] - 'x';
  std::size_t value_pos = op_pos + 1;
  const char c0 = text[op_pos];
  const char c1 = op_pos + 1 < text.size() ? text[op_pos + 1] : '\0';
  if (c0 == '<' && c1 == '=') {
    sel.op = NodeSelector::Op::Le, value_pos = op_pos + 2;
  } else if (c0 == '>' && c1 == '=') {
    sel.op = NodeSelector::Op::Ge, value_pos = op_pos + 2;
  } else if (c0 == '=' && c1 == '=') {
    sel.op = NodeSelector::Op::Eq, value_pos = op_pos + 2;
  } else if (c0 == '<') {
    sel.op = NodeSelector::Op::Lt;
  } else if (c0 == '>') {
    sel.op = NodeSelector::Op::Gt;
  } else {
    throw std::invalid_argument("predicate '" + text_in + "': the operator must be <=, >=, <, > or ==");
  }
  const auto value = parse_number(text.substr(value_pos));
  if (!value) throw std::invalid_argument("predicate '" + text_in + "': expected a number (m) after the operator");
  sel.value = *value;
  return sel;
}

}  // namespace cosim::app
