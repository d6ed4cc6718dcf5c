#include "src/scene/parameters.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>

#include "src/common/text.hpp"

namespace cosim::app {

namespace {

bool is_name_start(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; }
bool is_name_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.'; }

// Recursive descent over
//   sum     := product (('+' | '-') product)*
//   product := unary (('*' | '/') unary)*
//   unary   := ('-' | '+') unary | power
//   power   := primary ('^' unary)?
//   primary := number | name | name '(' sum (',' sum)* ')' | '(' sum ')'
class ExpressionParser {
 public:
  ExpressionParser(const std::string& text, const SceneParameters& parameters, std::size_t visible)
      : s_(text), parameters_(parameters), visible_(visible) {}

  double parse() {
    const double v = sum();
    skip();
    if (pos_ != s_.size()) fail("unexpected '" + std::string(1, s_[pos_]) + "'");
    if (!std::isfinite(v)) throw ExpressionError("the expression '" + s_ + "' is not finite", 0);
    return v;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw ExpressionError("in '" + s_ + "' at character " + std::to_string(pos_ + 1) + ": " + what, pos_);
  }
  void skip() {
    while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
  }
  bool accept(char c) {
    skip();
    if (pos_ < s_.size() && s_[pos_] == c) {
      ++pos_;
      return true;
    }
    return false;
  }
  double sum() {
    double v = product();
    while (true) {
      if (accept('+'))
        v += product();
      else if (accept('-'))
        v -= product();
      else
        return v;
    }
  }
  double product() {
    double v = unary();
    while (true) {
      if (accept('*')) {
        v *= unary();
      } else if (accept('/')) {
        const std::size_t at = pos_;
        const double d = unary();
        if (d == 0.0) {
          pos_ = at;
          fail("division by zero");
        }
        v /= d;
      } else {
        return v;
      }
    }
  }
  double unary() {
    if (accept('-')) return -unary();
    if (accept('+')) return unary();
    return power();
  }
  double power() {
    const double base = primary();
    if (accept('^')) return std::pow(base, unary());
    return base;
  }
  double primary() {
    skip();
    if (pos_ >= s_.size()) fail("expected a number, a name or '('");
    const char c = s_[pos_];
    if (c == '(') {
      ++pos_;
      const double v = sum();
      if (!accept(')')) fail("expected ')'");
      return v;
    }
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') {
      const char* begin = s_.c_str() + pos_;
      char* end = nullptr;
      const double v = std::strtod(begin, &end);
      if (end == begin) fail("malformed number");
      pos_ += static_cast<std::size_t>(end - begin);
      return v;
    }
    if (!is_name_start(c)) fail("unexpected '" + std::string(1, c) + "'");
    const std::size_t start = pos_;
    while (pos_ < s_.size() && is_name_char(s_[pos_])) ++pos_;
    const std::string name = s_.substr(start, pos_ - start);
    if (accept('(')) return call(name, start);
    if (name == "pi") return std::numbers::pi;
    const SceneParameter* p = parameters_.find(name);
    const std::vector<SceneParameter>& all = parameters_.all();
    const bool visible = p && static_cast<std::size_t>(p - all.data()) < visible_;
    if (!visible) {
      pos_ = start;
      std::string known;
      for (std::size_t i = 0; i < visible_ && i < all.size(); ++i) known += (known.empty() ? "" : ", ") + all[i].name;
      fail("unknown parameter '" + name + "'" +
           (p ? " (it is declared later; a parameter may only use the ones before it)" : "") +
           (known.empty() ? "; the scene declares none before this point" : "; known: " + known));
    }
    if (!p->number) {
      pos_ = start;
      fail("parameter '" + name + "' is the text '" + p->value + "', not a number");
    }
    return *p->number;
  }
  double call(const std::string& name, std::size_t start) {
    std::vector<double> args;
    if (!accept(')')) {
      do args.push_back(sum());
      while (accept(','));
      if (!accept(')')) fail("expected ')' or ','");
    }
    struct Function {
      const char* name;
      std::size_t arity;
      double (*f)(double, double);
    };
    static const Function functions[] = {
        {"sin", 1, [](double a, double) { return std::sin(a); }},
        {"cos", 1, [](double a, double) { return std::cos(a); }},
        {"tan", 1, [](double a, double) { return std::tan(a); }},
        {"asin", 1, [](double a, double) { return std::asin(a); }},
        {"acos", 1, [](double a, double) { return std::acos(a); }},
        {"atan", 1, [](double a, double) { return std::atan(a); }},
        {"atan2", 2, [](double a, double b) { return std::atan2(a, b); }},
        {"sqrt", 1, [](double a, double) { return std::sqrt(a); }},
        {"abs", 1, [](double a, double) { return std::abs(a); }},
        {"exp", 1, [](double a, double) { return std::exp(a); }},
        {"log", 1, [](double a, double) { return std::log(a); }},
        {"min", 2, [](double a, double b) { return std::min(a, b); }},
        {"max", 2, [](double a, double b) { return std::max(a, b); }},
    };
    for (const Function& f : functions) {
      if (name != f.name) continue;
      if (args.size() != f.arity) {
        pos_ = start;
        fail(name + "() takes " + std::to_string(f.arity) + " argument" + (f.arity == 1 ? "" : "s") + ", got " +
             std::to_string(args.size()));
      }
      const double v = f.f(args[0], args.size() > 1 ? args[1] : 0.0);
      if (!std::isfinite(v)) {
        pos_ = start;
        fail(name + "() is not finite for these arguments");
      }
      return v;
    }
    pos_ = start;
    fail("unknown function '" + name + "' (known: sin cos tan asin acos atan atan2 sqrt abs exp log min max)");
  }

  const std::string& s_;
  const SceneParameters& parameters_;
  std::size_t visible_;
  std::size_t pos_ = 0;
};

}  // namespace

bool SceneParameters::valid_name(const std::string& name) {
  if (name.empty() || !is_name_start(name[0]) || name.back() == '.') return false;
  for (std::size_t i = 0; i < name.size(); ++i) {
    if (!is_name_char(name[i])) return false;
    if (name[i] == '.' && (i + 1 >= name.size() || !is_name_start(name[i + 1]))) return false;
  }
  return name != "pi";
}

const SceneParameter* SceneParameters::find(const std::string& name) const {
  for (const SceneParameter& p : parameters_)
    if (p.name == name) return &p;
  return nullptr;
}

std::vector<std::string> SceneParameters::names() const {
  std::vector<std::string> out;
  for (const SceneParameter& p : parameters_) out.push_back(p.name);
  return out;
}

void SceneParameters::declare(const std::string& name, const std::string& text) {
  if (!valid_name(name)) throw std::invalid_argument("invalid parameter name '" + name + "'");
  if (has(name)) throw std::invalid_argument("duplicate parameter '" + name + "'");
  parameters_.push_back({name, text, text, parse_number(text), false});
  resolved_ = 0;
}

void SceneParameters::set(const std::string& name, const std::string& text) {
  for (SceneParameter& p : parameters_)
    if (p.name == name) {
      p.text = text;
      p.overridden = true;
      resolved_ = 0;
      return;
    }
  throw std::invalid_argument("unknown parameter '" + name + "'");
}

void SceneParameters::resolve() {
  for (resolved_ = 0; resolved_ < parameters_.size(); ++resolved_) {
    SceneParameter& p = parameters_[resolved_];
    try {
      p.value = substitute(p.text);
    } catch (const ExpressionError& e) {
      throw ExpressionError("parameter '" + p.name + "': " + e.what(), e.offset());
    }
    p.number = parse_number(p.value);
  }
}

double SceneParameters::evaluate(const std::string& expression) const {
  return ExpressionParser(expression, *this, resolved_).parse();
}

std::string SceneParameters::substitute(const std::string& text, bool* single_numeric) const {
  if (single_numeric) *single_numeric = false;
  std::string out;
  std::size_t pos = 0;
  std::size_t references = 0;
  bool last_numeric = false;
  while (true) {
    const std::size_t open = text.find("${", pos);
    if (open == std::string::npos) break;
    const std::size_t close = text.find('}', open + 2);
    if (close == std::string::npos) throw ExpressionError("'${' without a closing '}' in '" + text + "'", open);
    out.append(text, pos, open - pos);
    const std::string expression = text.substr(open + 2, close - open - 2);
    // A bare name of a text parameter is replaced by its text.
    std::size_t b = 0, e = expression.size();
    while (b < e && std::isspace(static_cast<unsigned char>(expression[b]))) ++b;
    while (e > b && std::isspace(static_cast<unsigned char>(expression[e - 1]))) --e;
    const SceneParameter* bare = find(expression.substr(b, e - b));
    const bool visible = bare && static_cast<std::size_t>(bare - parameters_.data()) < resolved_;
    if (visible && !bare->number) {
      out += bare->value;
      last_numeric = false;
    } else {
      try {
        out += format_number(evaluate(expression), 17);  // round-trips a double
      } catch (const ExpressionError& err) {
        throw ExpressionError(err.what(), open + 2 + err.offset());
      }
      last_numeric = true;
    }
    ++references;
    pos = close + 1;
  }
  if (references == 0) return text;
  out.append(text, pos, std::string::npos);
  if (single_numeric) {
    std::size_t b = 0, e = text.size();
    while (b < e && std::isspace(static_cast<unsigned char>(text[b]))) ++b;
    while (e > b && std::isspace(static_cast<unsigned char>(text[e - 1]))) --e;
    *single_numeric = references == 1 && last_numeric && text.compare(b, 2, "${") == 0 && text[e - 1] == '}' &&
                      text.find('}', b) == e - 1;
  }
  return out;
}

}  // namespace cosim::app
