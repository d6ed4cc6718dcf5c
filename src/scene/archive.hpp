#pragma once
// Internal to src/scene: the archives that the visit functions (src/scene/visit.hpp)
// drive, in the manner of Drake's Serialize(Archive*): each visit states a field's
// key, type (from the C++ type), unit, range and doc once, in a Meta, and its default
// is the member initialiser of the struct it visits.
//   SchemaArchive  builds the schema table (src/scene/schema.hpp) from a
//                  default-constructed spec: the default text is the initialiser.
//   ReadArchive    fills a spec from a validated YAML tree: a key left out keeps its
//                  initialiser; check() hooks state the rules that join fields.
//   JsonArchive    writes a spec as JSON (scene_to_json()).
// All three share the same calls: field, optional, enumeration, map, optional_map,
// list, half, dofs, parameters, selects (the next call is one alternative of a
// variant: read sets the kind when its key is present, JSON writes it only for that
// kind; the schema adds the key to the map's one_of group), alternative (the next key
// is an alternative with no kind), marks (the next key's presence sets a flag) and
// check.
#include <yaml-cpp/yaml.h>

#include <array>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "src/common/json.hpp"
#include "src/scene/reader.hpp"
#include "src/scene/schema_index.hpp"
#include "src/scene/spec.hpp"

namespace cosim::app::scene_detail {

// What a visit says about one key besides its name and C++ type.
struct Meta {
  std::string unit, doc;
  bool is_required = false, has_default = true;
  std::string default_doc;         // shown instead of a default ("model's recipe")
  std::optional<SchemaType> type;  // Name / Path instead of String
  bool has_min = false, min_open = false, has_max = false, max_open = false;
  double min = 0.0, max = 0.0;
  bool is_nonzero = false, is_unit_vector = false, is_existing_file = false, has_when = false;
  double scale = 1.0;  // Levels: read value * scale (rpm -> rad/s)
  std::vector<std::string> file_extensions;
  bool one_alternative_required = false;  // map / list entry: exactly one (else at most one) of its alternatives
  bool in_json = true;                    // false: JSON leaves the key out
  // A key that only some entries take (only_for) or need (required_for): who they are
  // ("dynamic bodies"), whether this entry is one of them, and what this one is instead.
  std::string only_for_who, required_for_who, this_one;
  bool taken_here = true, required_here = false;
  std::string after_key;                       // JSON: written after this key (the order the writer has always had)
  std::function<std::optional<Json>()> shown;  // JSON: what runs instead of the field (effective_*())

  Meta(std::string unit_, std::string doc_) : unit(std::move(unit_)), doc(std::move(doc_)) {}
  Meta& required() { return is_required = true, has_default = false, *this; }
  Meta& no_default() { return has_default = false, *this; }
  Meta& recipe(std::string d) { return has_default = false, default_doc = std::move(d), *this; }
  Meta& gt(double v) { return has_min = true, min_open = true, min = v, *this; }
  Meta& ge(double v) { return has_min = true, min_open = false, min = v, *this; }
  Meta& lt(double v) { return has_max = true, max_open = true, max = v, *this; }
  Meta& le(double v) { return has_max = true, max_open = false, max = v, *this; }
  Meta& nonzero() { return is_nonzero = true, *this; }
  Meta& unit_vector() { return is_unit_vector = true, *this; }
  Meta& name() { return type = SchemaType::Name, *this; }
  Meta& path(std::vector<std::string> exts) {
    return type = SchemaType::Path, file_extensions = std::move(exts), *this;
  }
  Meta& existing_file() { return is_existing_file = true, *this; }
  Meta& scaled(double s) { return scale = s, *this; }
  // The alternatives (the keys after selects()/alternative() in the visit) of this map
  // or of each entry of this list: exactly one is given (else at most one).
  Meta& exactly_one_alternative() { return one_alternative_required = true, *this; }
  Meta& with_when() { return has_when = true, *this; }
  Meta& json_if(bool print) { return in_json = print, *this; }
  // A key that only `who` take ("dynamic bodies"); `holds`: this entry is one of them.
  // JSON writes it only there; a file giving it elsewhere is an error "applies to WHO
  // only (this one is THIS_ONE)"; the docs say "WHO only".
  Meta& only_for(bool holds, std::string who, std::string this_one_ = "") {
    only_for_who = std::move(who), taken_here = holds, this_one = std::move(this_one_);
    return json_if(holds);
  }
  // A key that `who` need; `holds`: this entry is one of them (missing there: an error).
  Meta& required_for(bool holds, std::string who) {
    return required_for_who = std::move(who), required_here = holds, has_default = false, *this;
  }
  Meta& json_after(std::string key) { return after_key = std::move(key), *this; }
  Meta& json_shows(std::function<std::optional<Json>()> f) { return shown = std::move(f), *this; }
};

using Levels = std::vector<rigid::ProfileLevel>;
using DofFlags = std::array<bool, 3>;

// ---- per C++ type: schema type, default text, YAML -> value, value -> JSON --------------
std::string default_number_text(double v);  // 6.1e6, 1e-4, 0.004, 0.9 (src/scene/archive.cpp)

inline SchemaType schema_type(const double*) { return SchemaType::Number; }
inline SchemaType schema_type(const int*) { return SchemaType::Integer; }
inline SchemaType schema_type(const bool*) { return SchemaType::Bool; }
inline SchemaType schema_type(const std::string*) { return SchemaType::String; }
inline SchemaType schema_type(const Vec3d*) { return SchemaType::Vec3; }
inline SchemaType schema_type(const std::array<int, 3>*) { return SchemaType::IntVec3; }
inline SchemaType schema_type(const std::vector<std::string>*) { return SchemaType::NameList; }
inline SchemaType schema_type(const std::array<std::string, 2>*) { return SchemaType::NamePair; }
inline SchemaType schema_type(const NodeSelector*) { return SchemaType::NodeSelector; }
inline SchemaType schema_type(const std::vector<NodeSelector>*) { return SchemaType::SelectorList; }
inline SchemaType schema_type(const Levels*) { return SchemaType::Levels; }

inline std::string default_text(double v) { return default_number_text(v); }
inline std::string default_text(int v) { return std::to_string(v); }
inline std::string default_text(bool v) { return v ? "true" : "false"; }
inline std::string default_text(const std::string& v) { return v.empty() ? "\"\"" : v; }
template <class T>
std::string default_text(const std::array<T, 3>& v) {
  // append() only: GCC 12 warns falsely (-Wrestrict) on "[" + std::string.
  std::string s = "[";
  s.append(default_text(v[0])).append(", ").append(default_text(v[1])).append(", ").append(default_text(v[2]));
  return s.append("]");
}
inline std::string default_text(const std::vector<std::string>& v) { return v.empty() ? "[]" : ""; }
inline std::string default_text(const std::vector<NodeSelector>& v) { return v.empty() ? "[]" : ""; }
inline std::string default_text(const std::array<std::string, 2>&) { return ""; }
inline std::string default_text(const NodeSelector&) { return ""; }
inline std::string default_text(const Levels&) { return ""; }

inline Json to_json(double v) { return Json(v); }
inline Json to_json(int v) { return Json(v); }
inline Json to_json(bool v) { return Json(v); }
inline Json to_json(const std::string& v) { return Json(v); }
template <class T>
Json to_json(const std::array<T, 3>& v) {
  return Json::Array{Json(v[0]), Json(v[1]), Json(v[2])};
}
inline Json to_json(const std::vector<std::string>& v) { return Json::array_of(v); }
inline Json to_json(const std::array<std::string, 2>& v) { return Json::Array{Json(v[0]), Json(v[1])}; }
inline Json to_json(const NodeSelector& v) { return Json(v.text); }
inline Json to_json(const std::vector<NodeSelector>& v) {
  Json::Array a;
  for (const auto& s : v) a.emplace_back(s.text);
  return a;
}
inline Json to_json(const Levels& v) {
  Json::Array a;
  for (const auto& l : v) a.push_back(Json::Array{Json(l.t_start), Json(l.value)});
  return a;
}

// The half of a symmetric model: "+z" = the half z >= 0 (axis -1: "none").
inline const std::vector<std::string>& half_names() {
  static const std::vector<std::string> names = {"none", "+x", "-x", "+y", "-y", "+z", "-z"};
  return names;
}
inline std::string half_text(int axis, bool positive) {
  return axis < 0 ? std::string("none") : std::string(positive ? "+" : "-") + static_cast<char>('x' + axis);
}
inline const char* dof_name(int d) { return name_of(kDofNames, d); }

// ---- SchemaArchive ----------------------------------------------------------------------
class SchemaArchive {
 public:
  SchemaArchive(std::vector<SchemaEntry>& out, std::string prefix) : out_(out), prefix_(std::move(prefix)) {}

  template <class K>
  SchemaArchive& selects(K&, K) {
    return alternative();
  }
  // The next key is one alternative of this map (its parent's one_of group).
  SchemaArchive& alternative() { return next_is_alternative_ = true, *this; }
  SchemaArchive& marks(bool&) { return *this; }
  template <class F>
  void check(F&&) {}

  template <class T>
  void field(const std::string& key, T& v, const Meta& m) {
    add(key, m.type.value_or(schema_type(&v)), m, default_text(v));
  }
  template <class T>
  void optional(const std::string& key, std::optional<T>&, const Meta& m) {
    add(key, m.type.value_or(schema_type(static_cast<const T*>(nullptr))), m, "");
  }
  template <class E, std::size_t N>
  void enumeration(const std::string& key, E& v, const NameTable<E, N>& names, const Meta& m) {
    add(key, SchemaType::Enum, m, name_of(names, v)).enum_values = names_of(names);
  }
  void half(const std::string& key, int& axis, bool& positive, const Meta& m) {
    add(key, SchemaType::Enum, m, half_text(axis, positive)).enum_values = half_names();
  }
  void dofs(const std::string& key, DofFlags& t, DofFlags& r, const Meta& m) {
    const bool any = t[0] || t[1] || t[2] || r[0] || r[1] || r[2];
    add(key, SchemaType::NameList, m, any ? "" : "[]");
  }
  void parameters(const std::string& key, std::vector<std::pair<std::string, std::string>>&, const Meta& m) {
    add(key, SchemaType::Map, m, "{}");
  }
  template <class F>
  void map_with(const std::string& key, const Meta& m, F&& fn) {
    const std::size_t at = index_of(add(key, SchemaType::Map, m, "{}"));
    SchemaArchive sub(out_, join_pattern(prefix_, key));
    fn(sub);
    out_[at].one_of = std::move(sub.alternatives_);
  }
  template <class S>
  void map(const std::string& key, S& s, const Meta& m) {
    map_with(key, m, [&](auto& sub) { visit(sub, s); });
  }
  template <class S>
  void optional_map(const std::string& key, std::optional<S>&, const Meta& m) {
    S s{};
    Meta none = m;
    map(key, s, none.no_default());
  }
  template <class S, class F>
  void list(const std::string& key, std::vector<S>&, const Meta& m, F&& fn) {
    const std::size_t at = index_of(add(key, SchemaType::MapList, m, "[]"));
    SchemaArchive sub(out_, join_pattern(prefix_, key) + "[]");
    S s{};
    fn(sub, s);
    if (m.has_when) {
      std::string when = "true";
      sub.field(kWhenKey, when, Meta("", kWhenDoc));
    }
    out_[at].one_of = std::move(sub.alternatives_);
  }
  template <class S>
  void list(const std::string& key, std::vector<S>& v, const Meta& m) {
    list(key, v, m, [](auto& sub, S& s) { visit(sub, s); });
  }

  static constexpr const char* kWhenDoc =
      "include this entry only when the condition holds: true, false or A op B (op == != < <= > >=) after "
      "parameter substitution, e.g. \"${football.model} == rigid\"";

 private:
  SchemaEntry& add(const std::string& key, SchemaType type, const Meta& m, std::string default_value);
  std::size_t index_of(const SchemaEntry& e) const { return static_cast<std::size_t>(&e - out_.data()); }
  std::vector<SchemaEntry>& out_;
  std::string prefix_;
  bool next_is_alternative_ = false;
  std::vector<std::string> alternatives_;  // this map's keys given after selects()/alternative()
};

// ---- ReadArchive ------------------------------------------------------------------------
// What a check() hook sees: the map being read.
class Check {
 public:
  Check(const Reader& r, const Level& m) : r_(r), m_(m) {}
  bool has(const std::string& key) const { return r_.has(m_, key); }
  const std::string& path() const { return m_.path; }
  // The concrete paths of a list's entries that are read (those whose `when` holds).
  std::vector<std::string> item_paths(const std::string& key) const {
    std::vector<std::string> out;
    for (const Level& l : r_.active_items(m_, key)) out.push_back(l.path);
    return out;
  }
  // A SceneError at `key` of this map ("" = the map itself).
  [[noreturn]] void fail(const std::string& key, const std::string& message) const {
    r_.ctx().fail(key.empty() ? m_.path : join_pattern(m_.path, key), message);
  }

 private:
  const Reader& r_;
  const Level& m_;
};

class ReadArchive {
 public:
  ReadArchive(const Reader& r, Level m) : r_(r), m_(std::move(m)) {}

  template <class K>
  ReadArchive& selects(K& kind, K value) {
    select_ = [&kind, value] { kind = value; };
    return *this;
  }
  ReadArchive& alternative() { return *this; }
  ReadArchive& marks(bool& flag) {
    select_ = [&flag] { flag = true; };
    return *this;
  }
  template <class F>
  void check(F&& fn) {
    fn(Check(r_, m_));
  }

  template <class T>
  void field(const std::string& key, T& v, const Meta& m) {
    if (!present(key, m)) return;
    read(key, v, m);
  }
  template <class T>
  void optional(const std::string& key, std::optional<T>& v, const Meta& m) {
    if (!present(key, m)) return;
    T value{};
    read(key, value, m);
    v = value;
  }
  template <class E, std::size_t N>
  void enumeration(const std::string& key, E& v, const NameTable<E, N>& names, const Meta& m) {
    if (present(key, m)) v = r_.enumeration(m_, key, names);
  }
  void half(const std::string& key, int& axis, bool& positive, const Meta& m) {
    if (!present(key, m)) return;
    const std::string h = r_.string(m_, key);
    if (h == "none") return;
    axis = h[1] - 'x';
    positive = h[0] == '+';
  }
  void dofs(const std::string& key, DofFlags& t, DofFlags& r, const Meta& m) {
    if (!present(key, m)) return;
    const std::vector<std::string> names = r_.strings(m_, key);
    for (std::size_t i = 0; i < names.size(); ++i) {
      const std::optional<int> dof = find_enum(kDofNames, names[i]);
      if (!dof)
        r_.ctx().fail(join_pattern(m_.path, key) + "." + std::to_string(i),
                      "unknown degree of freedom '" + names[i] + "'" + suggestion(names[i], names_of(kDofNames)));
      const std::size_t d = static_cast<std::size_t>(*dof);
      (d < 3 ? t[d] : r[d - 3]) = true;
    }
  }
  // Taken out of the tree before validation (src/scene/scene_parameters.cpp).
  void parameters(const std::string&, std::vector<std::pair<std::string, std::string>>&, const Meta&) {}
  template <class F>
  void map_with(const std::string& key, const Meta& m, F&& fn) {
    if (!gate(key)) return;
    if (r_.has(m_, key)) taken(key, m);
    ReadArchive sub(r_, r_.child(m_, key));
    fn(sub);
  }
  template <class S>
  void map(const std::string& key, S& s, const Meta& m) {
    map_with(key, m, [&](auto& sub) { visit(sub, s); });
  }
  template <class S>
  void optional_map(const std::string& key, std::optional<S>& v, const Meta& m) {
    if (!present(key, m)) return;
    S s{};
    map(key, s, m);
    v = s;
  }
  template <class S, class F>
  void list(const std::string& key, std::vector<S>& v, const Meta& m, F&& fn) {
    if (!gate(key)) return;
    if (r_.has(m_, key)) taken(key, m);
    for (const Level& item : m.has_when ? r_.active_items(m_, key) : r_.items(m_, key)) {
      S s{};
      ReadArchive sub(r_, item);
      fn(sub, s);
      v.push_back(std::move(s));
    }
  }
  template <class S>
  void list(const std::string& key, std::vector<S>& v, const Meta& m) {
    list(key, v, m, [](auto& sub, S& s) { visit(sub, s); });
  }

 private:
  // A key left out keeps the initialiser. A selects() alternative is read only when its
  // key is present (and then sets the kind); a map left out is still visited (its keys'
  // defaults are the initialisers, and its checks see them).
  bool gate(const std::string& key) {
    if (!select_) return true;
    const auto set = std::exchange(select_, nullptr);
    if (!r_.has(m_, key)) return false;
    set();
    return true;
  }
  // Whether `key` is given (and taken here: only_for), after gate(); a key that this
  // entry needs (required_for) and that is missing is an error.
  bool present(const std::string& key, const Meta& m) {
    if (!gate(key)) return false;
    if (!r_.has(m_, key)) {
      if (m.required_here)
        r_.ctx().fail(join_pattern(m_.path, key),
                      "missing required key '" + key + "' for " + m.required_for_who + this_one_text(m));
      return false;
    }
    taken(key, m);
    return true;
  }
  void taken(const std::string& key, const Meta& m) const {
    if (!m.taken_here)
      r_.ctx().fail(join_pattern(m_.path, key), "applies to " + m.only_for_who + " only" + this_one_text(m));
  }
  static std::string this_one_text(const Meta& m) {
    return m.this_one.empty() ? std::string() : " (this one is " + m.this_one + ")";
  }
  YAML::Node node(const std::string& key) const { return r_.get(m_, key); }
  void read(const std::string& key, double& v, const Meta&) { v = *as_number(node(key)); }
  void read(const std::string& key, int& v, const Meta&) { v = static_cast<int>(*as_integer(node(key))); }
  void read(const std::string& key, bool& v, const Meta&) { v = *as_bool(node(key)); }
  void read(const std::string& key, std::string& v, const Meta& m) {
    v = m.is_existing_file ? r_.existing_file(m_, key) : r_.string(m_, key);
  }
  void read(const std::string& key, Vec3d& v, const Meta& m) {
    v = m.is_unit_vector ? r_.unit_vec3(m_, key) : r_.vec3(m_, key);
  }
  void read(const std::string& key, std::array<int, 3>& v, const Meta&) {
    const YAML::Node n = node(key);
    for (std::size_t i = 0; i < 3; ++i) v[i] = static_cast<int>(*as_integer(n[i]));
  }
  void read(const std::string& key, std::vector<std::string>& v, const Meta&) { v = r_.strings(m_, key); }
  void read(const std::string& key, std::array<std::string, 2>& v, const Meta&) { v = r_.pair(m_, key); }
  void read(const std::string& key, NodeSelector& v, const Meta&) { v = r_.selector(m_, key); }
  void read(const std::string& key, std::vector<NodeSelector>& v, const Meta&) {
    for (const auto& s : r_.strings(m_, key)) v.push_back(parse_node_selector(s));
  }
  void read(const std::string& key, Levels& v, const Meta& m) { v = r_.levels(m_, key, m.scale); }

  const Reader& r_;
  Level m_;
  std::function<void()> select_;
};

// ---- JsonArchive ------------------------------------------------------------------------
class JsonArchive {
 public:
  template <class K>
  JsonArchive& selects(K& kind, K value) {
    selected_ = kind == value ? 1 : 0;
    return *this;
  }
  JsonArchive& alternative() { return *this; }
  JsonArchive& marks(bool& flag) { return selects(flag, true); }
  template <class F>
  void check(F&&) {}

  template <class T>
  void field(const std::string& key, T& v, const Meta& m) {
    put(key, m, [&] { return std::optional<Json>(to_json(v)); });
  }
  template <class T>
  void optional(const std::string& key, std::optional<T>& v, const Meta& m) {
    put(key, m, [&] { return v ? std::optional<Json>(to_json(*v)) : std::nullopt; });
  }
  template <class E, std::size_t N>
  void enumeration(const std::string& key, E& v, const NameTable<E, N>& names, const Meta& m) {
    put(key, m, [&] { return std::optional<Json>(Json(name_of(names, v))); });
  }
  void half(const std::string& key, int& axis, bool& positive, const Meta& m) {
    put(key, m, [&] { return std::optional<Json>(Json(half_text(axis, positive))); });
  }
  void dofs(const std::string& key, DofFlags& t, DofFlags& r, const Meta& m) {
    put(key, m, [&] {
      Json::Array locked;
      for (int d = 0; d < 6; ++d)
        if (d < 3 ? t[d] : r[d - 3]) locked.emplace_back(dof_name(d));
      return std::optional<Json>(Json(std::move(locked)));
    });
  }
  void parameters(const std::string& key, std::vector<std::pair<std::string, std::string>>& v, const Meta& m) {
    put(key, m, [&]() -> std::optional<Json> {
      if (v.empty()) return std::nullopt;
      Json params = Json::object();
      for (const auto& [name, value] : v) params.set(name, value);
      return params;
    });
  }
  template <class F>
  void map_with(const std::string& key, const Meta& m, F&& fn) {
    put(key, m, [&] {
      JsonArchive sub;
      fn(sub);
      return std::optional<Json>(sub.take());
    });
  }
  template <class S>
  void map(const std::string& key, S& s, const Meta& m) {
    map_with(key, m, [&](auto& sub) { visit(sub, s); });
  }
  template <class S>
  void optional_map(const std::string& key, std::optional<S>& v, const Meta& m) {
    if (v) return map(key, *v, m);
    selected_ = -1;
    flush(key);
  }
  template <class S, class F>
  void list(const std::string& key, std::vector<S>& v, const Meta& m, F&& fn) {
    put(key, m, [&] {
      Json::Array items;
      for (S& s : v) {
        JsonArchive sub;
        fn(sub, s);
        items.push_back(sub.take());
      }
      return std::optional<Json>(Json(std::move(items)));
    });
  }
  template <class S>
  void list(const std::string& key, std::vector<S>& v, const Meta& m) {
    list(key, v, m, [](auto& sub, S& s) { visit(sub, s); });
  }

  Json take() {
    flush("");
    return Json(std::move(object_));
  }

 private:
  template <class F>
  void put(const std::string& key, const Meta& m, F&& value) {
    const int selected = std::exchange(selected_, -1);
    if (selected != 0 && m.in_json) {
      std::optional<Json> j = m.shown ? m.shown() : value();
      if (j) {
        if (m.after_key.empty())
          object_.emplace_back(key, std::move(*j));
        else
          deferred_.push_back({m.after_key, {key, std::move(*j)}});
      }
    }
    flush(key);
  }
  void flush(const std::string& after) {
    for (auto it = deferred_.begin(); it != deferred_.end();) {
      if (after.empty() || it->first == after) {
        object_.push_back(std::move(it->second));
        it = deferred_.erase(it);
      } else {
        ++it;
      }
    }
  }
  Json::Object object_;
  std::vector<std::pair<std::string, std::pair<std::string, Json>>> deferred_;
  int selected_ = -1;  // -1: no selects() pending; 0 / 1: the next key is (not) the spec's alternative
};

}  // namespace cosim::app::scene_detail
