// The schema table (built by the visit functions, src/scene/visit.hpp): its
// documentation, its consistency, the JSON round trip, and the spec
// (src/scene/spec.hpp): every default the table documents is the default-constructed
// spec's value as the JSON writer prints it (the schema archive formats the member
// initialiser; this checks that formatting against the JSON archive).
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "src/scene/parser.hpp"
#include "tests/scene/scene_test_scenes.hpp"
#include "tests/support/run_command.hpp"

using namespace cosim::app;
using namespace cosim::app::scene_test;

namespace {

// A spec of default-constructed parts, with one entry in each list so that every
// list entry's keys are printed. Only what has no default is set (names, the mesh
// and shape sizes, the pair).
SceneSpec default_spec() {
  SceneSpec s;
  FeBodySpec body;
  body.name = "a";
  body.constraints.symmetry_planes.emplace_back();
  body.point_masses.emplace_back();
  body.material.prony.emplace_back();  // a Prony term prints its keys
  body.loads.emplace_back();
  body.loads.back().duration_s = 0.0;
  body.attach_to = AttachSpec{"r", NodeSelector{}};
  body.constraints.release.emplace_back();
  body.constraints.elastic.emplace_back();
  s.fe_bodies.push_back(body);
  s.simulation.gravity_history = HistorySpec{};
  // One body for each generator with defaults.
  for (const MeshSourceSpec::Kind kind : {MeshSourceSpec::Kind::Finger, MeshSourceSpec::Kind::Ellipsoid}) {
    FeBodySpec generated;
    generated.name = to_string(kind);
    generated.mesh.kind = kind;
    s.fe_bodies.push_back(generated);
  }
  for (const char* name : {"r", "d"}) {
    RigidBodySpec rigid;
    rigid.name = name;
    s.rigid_bodies.push_back(rigid);
  }
  // A dynamic body prints its dynamic keys; a kinematic one its motion.
  s.rigid_bodies[1].type = RigidBodyType::Dynamic;
  RigidBodySpec moving;
  moving.name = "k";
  moving.type = RigidBodyType::Kinematic;
  MotionSpec motion;
  motion.has_translation = motion.has_rotation = true;
  motion.rotation_drive = DriveSpec{};  // a drive block prints its keys
  moving.motion = motion;
  s.rigid_bodies.push_back(moving);
  ContactSpec contact;
  contact.pair = {"r", "d"};  // rigid-rigid: prints the rigid-rigid keys too
  s.contacts.push_back(contact);
  ProbeSpec probe;
  probe.name = "p";
  probe.sensor = SensorSpec{};  // prints its keys
  probe.sensor->frame = CaptureFrameSpec{};
  s.probes.push_back(probe);
  s.analysis.lift = LiftAnalysisSpec{};
  s.analysis.rest = RestAnalysisSpec{};
  return s;
}

// The JSON node at a schema pattern ("fe_bodies[].material.E") in the first list entry
// that has it; undefined when the writer leaves the key out.
// (Recursive: assigning to a yaml-cpp node handle writes through to the tree.)
YAML::Node at(const YAML::Node& node, const std::vector<std::string>& parts, std::size_t i) {
  if (i == parts.size()) return node;
  std::string part = parts[i];
  const bool list = part.size() > 2 && part.compare(part.size() - 2, 2, "[]") == 0;
  if (list) part.resize(part.size() - 2);
  if (!node.IsMap() || !node[part].IsDefined()) return YAML::Node(YAML::NodeType::Undefined);
  const YAML::Node child = node[part];
  if (!list) return at(child, parts, i + 1);
  if (child.IsSequence())
    for (std::size_t k = 0; k < child.size(); ++k)
      if (const YAML::Node found = at(child[k], parts, i + 1); found.IsDefined()) return found;
  return YAML::Node(YAML::NodeType::Undefined);
}
YAML::Node at(const YAML::Node& root, const std::string& pattern) { return at(root, split(pattern, '.'), 0); }

bool same_value(const YAML::Node& a, const YAML::Node& b) {
  if (a.IsSequence() || b.IsSequence()) {
    if (!a.IsSequence() || !b.IsSequence() || a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
      if (!same_value(a[i], b[i])) return false;
    return true;
  }
  if (a.IsMap() || b.IsMap()) return a.IsMap() && b.IsMap() && a.size() == 0 && b.size() == 0;
  if (!a.IsScalar() || !b.IsScalar()) return false;
  const auto x = parse_number(a.Scalar()), y = parse_number(b.Scalar());
  if (x && y) return *x == *y;
  return a.Scalar() == b.Scalar();
}

}  // namespace

TEST(SceneSchema, EveryDefaultIsTheSpecsInitialiser) {
  const YAML::Node json = YAML::Load(scene_to_json(default_spec()).dump());
  // Keys the JSON writer leaves out at their default ("none"), or that are not spec
  // fields; maps ("{}": the defaults of their keys) and lists of maps ("[]") have no
  // value of their own.
  const std::set<std::string> not_printed = {"fe_bodies[].when", "rigid_bodies[].when", "contacts[].when",
                                             "probes[].when", "rigid_bodies[].sampled_half"};
  // `auto` choices: the JSON writer prints the value that runs (effective_*()).
  const std::set<std::string> effective = {"fe_bodies[].element", "fe_bodies[].tet_formulation",
                                           "fe_bodies[].loads[].shape"};
  int checked = 0;
  for (const SchemaEntry& e : scene_schema()) {
    if (e.default_value.empty() || e.type == SchemaType::Map || e.type == SchemaType::MapList) continue;
    if (not_printed.count(e.path) || effective.count(e.path)) continue;
    const YAML::Node printed = at(json, e.path);
    // A key only some entries take (only_for) is printed only where it is taken.
    if (!e.only_for.empty() && !printed.IsDefined()) continue;
    ASSERT_TRUE(printed.IsDefined()) << e.path << ": the JSON writer does not print it";
    EXPECT_TRUE(same_value(YAML::Load(e.default_value), printed))
        << e.path << ": schema default " << e.default_value << ", spec initialiser " << YAML::Dump(printed);
    ++checked;
  }
  EXPECT_GT(checked, 60);

  const FeBodySpec body;
  EXPECT_EQ(body.element, ElementChoice::Auto);
  EXPECT_EQ(body.tet_formulation, TetFormulationChoice::Auto);
  EXPECT_EQ(LoadSpec{}.shape, LoadSpec::Shape::Auto);
  EXPECT_EQ(RigidBodySpec{}.sampled_half_axis, -1);  // "none"
  for (const SchemaEntry& e : scene_schema()) {
    if (effective.count(e.path)) {
      EXPECT_EQ(e.default_value, "auto") << e.path;
    }
  }
}

TEST(SceneSchema, MarkdownListsEveryKey) {
  const std::string md = scene_schema_markdown();
  EXPECT_EQ(md.rfind("| key | type | unit | default | range / values | required | description |", 0), 0u);
  std::size_t rows = 0;
  for (const SchemaEntry& e : scene_schema()) {
    EXPECT_TRUE(contains(md, "| `" + e.path + "` |")) << e.path;
    ++rows;
  }
  std::size_t lines = 0;
  for (char c : md) lines += c == '\n';
  EXPECT_EQ(lines, rows + 2);
  EXPECT_TRUE(contains(md, "| `simulation.dt_scale` | number | - | `0.9` | (0, 1] |  |")) << md;
  EXPECT_TRUE(contains(md, "`SM-A` \\| `SM-B` \\| `SM-C` \\| `DM`")) << md;
  EXPECT_TRUE(contains(md, "| `simulation.end_time_s` | number | s |  | > 0 | yes |")) << md;
  EXPECT_TRUE(contains(md, "| `fe_bodies[].mesh.finger.divisions_section` | integer | - | model's recipe |")) << md;
}

TEST(SceneSchema, EntriesAreConsistent) {
  std::set<std::string> paths;
  for (const SchemaEntry& e : scene_schema()) {
    EXPECT_TRUE(paths.insert(e.path).second) << "duplicate " << e.path;
    EXPECT_FALSE(e.doc.empty()) << e.path;
    // Parents come first.
    const std::size_t dot = e.path.rfind('.');
    if (dot != std::string::npos) {
      std::string parent = e.path.substr(0, dot);
      if (parent.size() > 2 && parent.compare(parent.size() - 2, 2, "[]") == 0) parent.resize(parent.size() - 2);
      EXPECT_TRUE(paths.count(parent)) << e.path;
    }
    if (e.required) {
      EXPECT_TRUE(e.default_value.empty()) << e.path << ": required with a default";
    }
    if (e.type == SchemaType::Enum) {
      EXPECT_FALSE(e.enum_values.empty()) << e.path;
      if (!e.default_value.empty()) {
        EXPECT_NE(std::find(e.enum_values.begin(), e.enum_values.end(), e.default_value), e.enum_values.end())
            << e.path;
      }
    }
    if ((e.type == SchemaType::Number || e.type == SchemaType::Integer) && !e.default_value.empty()) {
      const double v = std::stod(e.default_value);
      if (e.has_min) {
        EXPECT_TRUE(e.min_open ? v > e.min : v >= e.min) << e.path;
      }
      if (e.has_max) {
        EXPECT_TRUE(e.max_open ? v < e.max : v <= e.max) << e.path;
      }
    }
  }
}

TEST(SceneSchema, JsonRoundTrip) {
  const SceneSpec s = parse_scene(kScene, "scene.yaml");
  const std::string json = scene_to_json(s).dump();
  const SceneSpec back = parse_scene(json, "scene.json");
  EXPECT_EQ(scene_to_json(back).dump(), json);
  EXPECT_NEAR(back.rigid_bodies[0].motion->rotation.levels[0].value, s.rigid_bodies[0].motion->rotation.levels[0].value,
              1e-9);
}

TEST(SceneSchema, ReadmeHasTheCurrentTable) {
  std::ifstream in(std::string(COSIM_TEST_DATA) + "/../../README.md");
  ASSERT_TRUE(in) << "README.md not found";
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_TRUE(contains(text.str(), scene_schema_markdown()))
      << "README.md's scene file reference differs from `cosim scene-schema`; paste its output there";
}
