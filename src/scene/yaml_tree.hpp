#pragma once
// Internal to src/scene: the YAML tree of a scene file and where its nodes are. Scalar
// readers, the error context that turns a dotted key path into FILE:LINE:COL (or the
// --set argument that made the node), and the steps parse_scene() runs on the tree.
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "src/scene/parameters.hpp"
#include "src/scene/scene_error.hpp"
#include "src/scene/spec.hpp"

namespace cosim::app::scene_detail {

// ---- scalars -----------------------------------------------------------------------
// A plain (unquoted) scalar: "1" is a number, "'1'" is the text "1".
bool is_plain_scalar(const YAML::Node& n);
std::optional<double> as_number(const YAML::Node& n);
std::optional<long long> as_integer(const YAML::Node& n);
std::optional<bool> as_bool(const YAML::Node& n);
// How a message shows a value: "nothing (null)", "a list of 2", "a map", "'text'", "1.5".
std::string describe(const YAML::Node& n);
// An identifier [A-Za-z0-9_-]+ (body, probe, node set names).
bool is_name(const std::string& s);

// ---- where a node is ---------------------------------------------------------------
struct OverrideRecord {
  std::string path;  // concrete dotted path of the set key ("fe_bodies.0.damping.alpha")
  std::string arg;   // the --set argument as given
};

struct Location {
  int line = 0, column = 0;  // 1-based, 0 = unknown
};
Location location_of(const YAML::Mark& m);

class Context {
 public:
  Context(std::string file, std::vector<OverrideRecord> overrides)
      : file_(std::move(file)), overrides_(std::move(overrides)) {}

  const std::string& file() const { return file_; }
  void record(const std::string& path, Location where) { locations_[path] = where; }
  // The last override that set `path` or an ancestor of it.
  const OverrideRecord* origin(const std::string& path) const;
  // A SceneError at `where`, or naming the --set argument the node came from.
  [[noreturn]] void fail_at(const std::string& path, Location where, const std::string& message) const;
  // The same at the location of `path`, or of its nearest recorded ancestor (a key left out).
  [[noreturn]] void fail(const std::string& path, const std::string& message) const;

 private:
  std::string file_;
  std::vector<OverrideRecord> overrides_;
  std::map<std::string, Location> locations_;
};

// ---- resource limits -------------------------------------------------------------------
// A scene tree is walked several times (parameters, validation, reading); YAML aliases
// share nodes, so a few lines of nested aliases ("billion laughs") expand to an
// exponential number of nodes in those walks. The tree is counted once with its
// aliases expanded, stopping at the limit: more than kMaxSceneNodes nodes or nesting
// deeper than kMaxSceneDepth is a SceneError at the node where the limit was crossed.
// A real scene has a few thousand nodes and a depth below 10.
inline constexpr long kMaxSceneNodes = 100'000;
inline constexpr int kMaxSceneDepth = 64;
// `what` names where the tree came from in the message ("the scene", "--set ...").
void check_tree_limits(const YAML::Node& root, const std::string& file, const std::string& what);

// ---- the steps of parse_scene() ------------------------------------------------------
// Parameters (src/scene/scene_parameters.cpp): takes the `parameters` map out of the
// tree and declares its entries (`where` receives each one's location); applies the
// --set arguments naming a parameter and returns the others; substitutes ${...}.
SceneParameters take_parameters(YAML::Node& root, const std::string& file, std::map<std::string, Location>& where);
std::vector<std::string> set_parameters(SceneParameters& params, const std::vector<std::string>& overrides,
                                        const std::string& file);
void substitute_parameters(YAML::Node node, const SceneParameters& params, const std::string& file,
                           const std::string& path);
// Applies one --set argument to the tree (src/scene/overrides.cpp); returns the records
// used to attribute errors (one per entry a LIST[NAME] key matched).
std::vector<OverrideRecord> apply_override(YAML::Node& root, const std::string& arg, const std::string& file);
// Checks the tree against the schema (src/scene/validator.cpp).
void validate_tree(Context& ctx, const YAML::Node& root);
// Reads a validated tree into a spec through the visit functions (src/scene/visit.hpp),
// with their cross-field and cross-reference checks (src/scene/read_scene.cpp); relative
// paths are resolved against `base_dir`.
SceneSpec read_scene(const Context& ctx, const std::filesystem::path& base_dir, const YAML::Node& root);

}  // namespace cosim::app::scene_detail
