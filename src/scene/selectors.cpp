#include "src/scene/selectors.hpp"

#include <stdexcept>
#include <string_view>

#include "src/common/text.hpp"
#include "src/scene/yaml_tree.hpp"

namespace cosim::app {

const char* const kNodeSelectorSyntax =
    "node set names and predicates like x<=0, y>0.01, z==0 joined by && (or ,) and ||, with optional parentheses";

namespace {

using Term = NodeSelector::Term;
using Groups = std::vector<std::vector<Term>>;  // || of &&

// One term: a node set name or "axis op number".
Term parse_term(const std::string& term_in, const std::string& whole) {
  Term t;
  t.text = trim(term_in);
  const std::string& text = t.text;
  const std::string where = text == trim(whole) ? "'" + text + "'" : "'" + text + "' in '" + whole + "'";
  if (text.empty()) throw std::invalid_argument("empty term in '" + whole + "' (" + kNodeSelectorSyntax + ")");
  const std::size_t op_pos = text.find_first_of("<>=");
  if (op_pos == std::string::npos) {
    if (!scene_detail::is_name(text))
      throw std::invalid_argument(where + " is neither a node set name ([A-Za-z0-9_-]+) nor a predicate like \"x<=0\"");
    t.kind = NodeSelector::Kind::Set;
    t.set = text;
    return t;
  }
  t.kind = NodeSelector::Kind::Predicate;
  const std::string axis = trim(text.substr(0, op_pos));
  if (axis.size() != 1 || std::string_view("xyzXYZ").find(axis[0]) == std::string_view::npos)
    throw std::invalid_argument("predicate " + where + ": the coordinate must be x, y or z");
  t.axis = (axis[0] | 0x20) - 'x';
  std::size_t value_pos = op_pos + 1;
  const char c0 = text[op_pos];
  const char c1 = op_pos + 1 < text.size() ? text[op_pos + 1] : '\0';
  if (c0 == '<' && c1 == '=') {
    t.op = NodeSelector::Op::Le, value_pos = op_pos + 2;
  } else if (c0 == '>' && c1 == '=') {
    t.op = NodeSelector::Op::Ge, value_pos = op_pos + 2;
  } else if (c0 == '=' && c1 == '=') {
    t.op = NodeSelector::Op::Eq, value_pos = op_pos + 2;
  } else if (c0 == '<') {
    t.op = NodeSelector::Op::Lt;
  } else if (c0 == '>') {
    t.op = NodeSelector::Op::Gt;
  } else if (c0 == '=' && c1 != '>' && c1 != '<') {
    t.op = NodeSelector::Op::Eq;
  } else {
    throw std::invalid_argument("predicate " + where + ": the operator must be <=, >=, <, > or ==");
  }
  const auto value = parse_number(text.substr(value_pos));
  if (!value) throw std::invalid_argument("predicate " + where + ": expected a number (m) after the operator");
  t.value = *value;
  return t;
}

// Recursive descent, each level returning its disjunctive normal form:
//   or := and ('||' and)*     and := factor (('&&' | ',') factor)*
//   factor := '(' or ')' | term
class Parser {
 public:
  explicit Parser(const std::string& text) : text_(text) {}
  Groups parse() {
    Groups g = parse_or();
    skip_space();
    if (at_ < text_.size())
      throw std::invalid_argument("unexpected '" + text_.substr(at_) + "' in '" + text_ + "' (" + kNodeSelectorSyntax +
                                  ")");
    return g;
  }

 private:
  void skip_space() {
    while (at_ < text_.size() && (text_[at_] == ' ' || text_[at_] == '\t')) ++at_;
  }
  bool take(std::string_view token) {
    skip_space();
    if (std::string_view(text_).substr(at_, token.size()) != token) return false;
    at_ += token.size();
    return true;
  }
  Groups parse_or() {
    Groups out = parse_and();
    while (take("||")) {
      Groups more = parse_and();
      out.insert(out.end(), more.begin(), more.end());
    }
    return out;
  }
  Groups parse_and() {
    Groups out = parse_factor();
    while (take("&&") || take(",")) {
      const Groups right = parse_factor();
      Groups product;  // (a || b) && (c || d) = a&&c || a&&d || b&&c || b&&d
      for (const auto& l : out)
        for (const auto& r : right) {
          product.push_back(l);
          product.back().insert(product.back().end(), r.begin(), r.end());
        }
      out = std::move(product);
    }
    return out;
  }
  Groups parse_factor() {
    if (take("(")) {
      Groups inner = parse_or();
      if (!take(")")) throw std::invalid_argument("a '(' without its ')' in '" + text_ + "'");
      return inner;
    }
    skip_space();
    const std::size_t start = at_;
    while (at_ < text_.size() && text_[at_] != ',' && text_[at_] != '(' && text_[at_] != ')' &&
           text_.compare(at_, 2, "&&") != 0 && text_.compare(at_, 2, "||") != 0)
      ++at_;
    return {{parse_term(text_.substr(start, at_ - start), text_)}};
  }

  const std::string& text_;
  std::size_t at_ = 0;
};

}  // namespace

NodeSelector parse_node_selector(const std::string& text) {
  NodeSelector sel;
  sel.text = text;
  sel.any_of = Parser(text).parse();
  return sel;
}

}  // namespace cosim::app
