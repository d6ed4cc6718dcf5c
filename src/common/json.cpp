#include "src/common/json.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace cosim::app {

Json& Json::set(const std::string& key, Json value) {
  auto* object = std::get_if<Object>(&value_);
  if (!object) throw std::logic_error("Json::set on a non-object");
  for (auto& [k, v] : *object)
    if (k == key) {
      v = std::move(value);
      return *this;
    }
  object->emplace_back(key, std::move(value));
  return *this;
}

namespace {
void escape(std::string& out, const std::string& s) {
  out += '"';
  for (char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += c;
        }
    }
  }
  out += '"';
}
void newline(std::string& out, int indent, int depth) {
  if (indent <= 0) return;
  out += '\n';
  out.append(static_cast<std::size_t>(indent * depth), ' ');
}
}  // namespace

const Json* Json::find(const std::string& key) const {
  if (const Object* o = members())
    for (const auto& [k, v] : *o)
      if (k == key) return &v;
  return nullptr;
}

std::optional<double> Json::number() const {
  if (const auto* i = std::get_if<std::int64_t>(&value_)) return static_cast<double>(*i);
  if (const double* d = std::get_if<double>(&value_)) return *d;
  return std::nullopt;
}

std::optional<std::string> Json::scalar_text() const {
  if (std::holds_alternative<Array>(value_) || std::holds_alternative<Object>(value_)) return std::nullopt;
  if (const auto* text = std::get_if<std::string>(&value_)) return *text;
  if (std::holds_alternative<std::nullptr_t>(value_)) return std::string();
  return dump(0);
}

void Json::dump_to(std::string& out, int indent, int depth) const {
  if (std::holds_alternative<std::nullptr_t>(value_)) {
    out += "null";
  } else if (const bool* b = std::get_if<bool>(&value_)) {
    out += *b ? "true" : "false";
  } else if (const auto* i = std::get_if<std::int64_t>(&value_)) {
    out += std::to_string(*i);
  } else if (const double* d = std::get_if<double>(&value_)) {
    if (!std::isfinite(*d)) {
      out += "null";
    } else {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.10g", *d);
      out += buf;
    }
  } else if (const auto* s = std::get_if<std::string>(&value_)) {
    escape(out, *s);
  } else if (const auto* a = std::get_if<Array>(&value_)) {
    out += '[';
    bool scalars = true;
    for (const auto& v : *a)
      if (std::holds_alternative<Array>(v.value_) || std::holds_alternative<Object>(v.value_)) scalars = false;
    for (std::size_t k = 0; k < a->size(); ++k) {
      if (k) out += scalars ? ", " : ",";
      if (!scalars) newline(out, indent, depth + 1);
      (*a)[k].dump_to(out, indent, depth + 1);
    }
    if (!scalars && !a->empty()) newline(out, indent, depth);
    out += ']';
  } else if (const auto* o = std::get_if<Object>(&value_)) {
    out += '{';
    for (std::size_t k = 0; k < o->size(); ++k) {
      if (k) out += ',';
      newline(out, indent, depth + 1);
      escape(out, (*o)[k].first);
      out += indent > 0 ? ": " : ":";
      (*o)[k].second.dump_to(out, indent, depth + 1);
    }
    if (!o->empty()) newline(out, indent, depth);
    out += '}';
  }
}

std::string Json::dump(int indent) const {
  std::string out;
  dump_to(out, indent, 0);
  return out;
}

}  // namespace cosim::app
