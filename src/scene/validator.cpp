// Validation of a scene's YAML tree against the schema table: unknown and duplicate
// keys, missing required keys, types, ranges, enum values, file extensions, and the
// "exactly one of" / "at most one of" groups of a map.
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <limits>
#include <set>

#include "src/common/text.hpp"
#include "src/scene/schema_index.hpp"
#include "src/scene/selectors.hpp"
#include "src/scene/yaml_tree.hpp"

namespace cosim::app::scene_detail {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

class Validator {
 public:
  explicit Validator(Context& ctx) : ctx_(ctx), schema_(schema()) {}

  void root(const YAML::Node& node) {
    if (node.IsDefined() && !node.IsNull() && !node.IsMap())
      ctx_.fail_at("", {1, 1}, "a scene is a map of keys (" + join(schema_.keys("")) + "), got " + describe(node));
    ctx_.record("", {1, 1});
    map(node, "", "", {1, 1}, nullptr);
  }

 private:
  static Location where_of(const YAML::Node& value, Location key_location) {
    if (!value.IsDefined() || value.IsNull()) return key_location;
    const Location l = location_of(value.Mark());
    return l.line > 0 ? l : key_location;
  }

  // `where`: location to report keys missing from this map at (its key, or itself).
  void map(const YAML::Node& node, const std::string& pattern, const std::string& path, Location where,
           const SchemaEntry* self) {
    const std::vector<std::string>& allowed = schema_.keys(pattern);
    std::set<std::string> seen;
    std::vector<std::string> chosen;  // present members of the one_of group
    if (node.IsDefined() && node.IsMap()) {
      for (auto it = node.begin(); it != node.end(); ++it) {
        const YAML::Node key = it->first;
        const YAML::Node item = it->second;
        const Location key_location = location_of(key.Mark());
        if (!key.IsScalar()) ctx_.fail_at(path, key_location, "keys must be plain names, got " + describe(key));
        const std::string k = key.Scalar();
        const std::string child_path = join_pattern(path, k);
        if (!seen.insert(k).second) ctx_.fail_at(child_path, key_location, "duplicate key '" + k + "'");
        const SchemaEntry* e = schema_.find(join_pattern(pattern, k));
        if (!e) {
          const std::string guess = did_you_mean(k, allowed);
          std::string msg = "unknown key '" + k + "'";
          if (!guess.empty()) msg += " (did you mean '" + guess + "'?)";
          msg += allowed.empty() ? "; this map takes no keys" : "; allowed here: " + join(allowed);
          ctx_.fail_at(child_path, key_location, msg);
        }
        if (self && std::find(self->one_of.begin(), self->one_of.end(), k) != self->one_of.end()) {
          if (!chosen.empty())
            ctx_.fail_at(
                child_path, key_location,
                "'" + chosen.front() + "' and '" + k + "' exclude each other: give only one of " + join(self->one_of));
          chosen.push_back(k);
        }
        value(item, *e, child_path, key_location);
      }
    }
    for (const std::string& k : allowed) {
      const SchemaEntry& e = schema_.at(join_pattern(pattern, k));
      if (e.required && !seen.count(k))
        ctx_.fail_at(join_pattern(path, k), where, "missing required key '" + k + "' (" + e.doc + ")");
    }
    if (self && self->one_of_required && chosen.empty()) ctx_.fail_at(path, where, "give one of " + join(self->one_of));
  }

  void number_checks(const YAML::Node& n, const SchemaEntry& e, const std::string& path, Location where, bool integer) {
    ctx_.record(path, where);
    if (integer) {
      const auto v = as_integer(n);
      if (!v) ctx_.fail_at(path, where, "expected an integer, got " + describe(n));
      if (!in_range(e, static_cast<double>(*v)))
        ctx_.fail_at(path, where,
                     "out of range: must be " + range_phrase(e) + ", got " + with_unit(n.Scalar(), e.unit));
      return;
    }
    const auto v = as_number(n);
    if (!v) {
      ctx_.fail_at(path, where,
                   "expected a number" + (e.unit.empty() || e.unit == "-" ? std::string() : " (" + e.unit + ")") +
                       ", got " + describe(n));
    }
    if (!in_range(e, *v)) {
      ctx_.fail_at(
          path, where,
          "out of range: must be " + with_unit(range_phrase(e), e.unit) + ", got " + with_unit(n.Scalar(), e.unit));
    }
  }

  void sequence_of(const YAML::Node& n, const std::string& path, Location where, std::size_t length,
                   const std::string& what) {
    if (!n.IsSequence())
      ctx_.fail_at(path, where,
                   "expected " + (length ? "a list of " + std::to_string(length) + " " : std::string("a list of ")) +
                       what + ", got " + describe(n));
    if (length && n.size() != length)
      ctx_.fail_at(
          path, where,
          "expected a list of " + std::to_string(length) + " " + what + ", got a list of " + std::to_string(n.size()));
  }

  void name_checks(const YAML::Node& n, const std::string& path, Location where) {
    ctx_.record(path, where);
    if (!n.IsScalar() || n.Scalar().empty() || !is_name(n.Scalar()))
      ctx_.fail_at(path, where, "expected a name (letters, digits, '_' and '-'), got " + describe(n));
  }

  void selector_checks(const YAML::Node& n, const std::string& path, Location where) {
    ctx_.record(path, where);
    if (!n.IsScalar()) ctx_.fail_at(path, where, "expected a node set name or a predicate, got " + describe(n));
    try {
      parse_node_selector(n.Scalar());
    } catch (const std::invalid_argument& ex) {
      ctx_.fail_at(path, where, ex.what());
    }
  }

  void value(const YAML::Node& n, const SchemaEntry& e, const std::string& path, Location key_location) {
    const Location where = where_of(n, key_location);
    ctx_.record(path, where);
    const bool null = !n.IsDefined() || n.IsNull();
    switch (e.type) {
      case SchemaType::Map:
        if (!null && !n.IsMap()) ctx_.fail_at(path, where, "expected a map, got " + describe(n));
        map(n, e.path, path, key_location, &e);
        return;
      case SchemaType::MapList:
        if (null) return;
        sequence_of(n, path, where, 0, "maps");
        for (std::size_t i = 0; i < n.size(); ++i) {
          const YAML::Node item = n[i];
          const std::string item_path = path + "." + std::to_string(i);
          const Location item_where = where_of(item, where);
          ctx_.record(item_path, item_where);
          if (!item.IsMap()) ctx_.fail_at(item_path, item_where, "expected a map, got " + describe(item));
          // A list's one_of group applies to each of its entries.
          map(item, e.path + "[]", item_path, item_where, e.one_of.empty() ? nullptr : &e);
        }
        return;
      case SchemaType::Number:
      case SchemaType::Integer: number_checks(n, e, path, where, e.type == SchemaType::Integer); return;
      case SchemaType::Bool:
        if (!as_bool(n)) ctx_.fail_at(path, where, "expected true or false, got " + describe(n));
        return;
      case SchemaType::String:
        if (!n.IsScalar()) ctx_.fail_at(path, where, "expected a string, got " + describe(n));
        return;
      case SchemaType::Name: name_checks(n, path, where); return;
      case SchemaType::Enum: {
        if (!n.IsScalar()) ctx_.fail_at(path, where, "expected one of " + join(e.enum_values) + ", got " + describe(n));
        const std::string& v = n.Scalar();
        if (std::find(e.enum_values.begin(), e.enum_values.end(), v) == e.enum_values.end()) {
          const std::string guess = did_you_mean(v, e.enum_values);
          ctx_.fail_at(path, where,
                       "unknown value '" + v + "'" + (guess.empty() ? "" : " (did you mean '" + guess + "'?)") +
                           "; allowed: " + join(e.enum_values));
        }
        return;
      }
      case SchemaType::Vec3:
      case SchemaType::IntVec3: {
        const bool integer = e.type == SchemaType::IntVec3;
        sequence_of(n, path, where, 3, integer ? "integers" : "numbers");
        bool all_zero = true;
        for (std::size_t i = 0; i < 3; ++i) {
          const YAML::Node c = n[i];
          const std::string cp = path + "." + std::to_string(i);
          number_checks(c, e, cp, where_of(c, where), integer);
          if (as_number(c).value_or(0.0) != 0.0) all_zero = false;
        }
        if (e.nonzero && all_zero) ctx_.fail_at(path, where, "must not be the zero vector");
        return;
      }
      case SchemaType::NameList:
        if (null) return;
        sequence_of(n, path, where, 0, "names");
        for (std::size_t i = 0; i < n.size(); ++i)
          name_checks(n[i], path + "." + std::to_string(i), where_of(n[i], where));
        return;
      case SchemaType::NamePair:
        sequence_of(n, path, where, 2, "names");
        for (std::size_t i = 0; i < 2; ++i) name_checks(n[i], path + "." + std::to_string(i), where_of(n[i], where));
        return;
      case SchemaType::SelectorList:
        if (null) return;
        sequence_of(n, path, where, 0, "node selectors");
        for (std::size_t i = 0; i < n.size(); ++i)
          selector_checks(n[i], path + "." + std::to_string(i), where_of(n[i], where));
        return;
      case SchemaType::NodeSelector: selector_checks(n, path, where); return;
      case SchemaType::Levels: {
        sequence_of(n, path, where, 0, "[t_s, value] pairs");
        if (n.size() == 0) ctx_.fail_at(path, where, "expected at least one [t_s, value] level");
        double previous = -kInf;
        for (std::size_t i = 0; i < n.size(); ++i) {
          const YAML::Node level = n[i];
          const std::string lp = path + "." + std::to_string(i);
          const Location lw = where_of(level, where);
          ctx_.record(lp, lw);
          sequence_of(level, lp, lw, 2, "numbers [t_s, value]");
          SchemaEntry time_entry;
          time_entry.unit = "s";
          time_entry.has_min = true;
          time_entry.min = 0.0;
          number_checks(level[0], time_entry, lp + ".0", where_of(level[0], lw), false);
          SchemaEntry value_entry;
          number_checks(level[1], value_entry, lp + ".1", where_of(level[1], lw), false);
          const double t = *as_number(level[0]);
          if (!(t > previous))
            ctx_.fail_at(lp + ".0", where_of(level[0], lw),
                         "level times must increase strictly: " + format_number(t) + " s after " +
                             format_number(previous) + " s");
          previous = t;
        }
        return;
      }
      case SchemaType::Path: {
        if (!n.IsScalar()) ctx_.fail_at(path, where, "expected a file path, got " + describe(n));
        const std::string& v = n.Scalar();
        if (v.empty()) {
          if (e.required) ctx_.fail_at(path, where, "expected a file path, got an empty string");
          return;
        }
        std::string ext = std::filesystem::path(v).extension().string();
        for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
        if (!e.extensions.empty() && std::find(e.extensions.begin(), e.extensions.end(), ext) == e.extensions.end())
          ctx_.fail_at(
              path, where,
              "unsupported file type '" + (ext.empty() ? v : ext) + "'; expected " + join(e.extensions, " or "));
        return;
      }
    }
  }

  Context& ctx_;
  const Schema& schema_;
};

}  // namespace

void validate_tree(Context& ctx, const YAML::Node& root) { Validator(ctx).root(root); }

}  // namespace cosim::app::scene_detail
