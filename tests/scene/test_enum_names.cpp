// Name tables (src/scene/enum_names.hpp): every table round-trips value -> name ->
// value, names are unique, the schema offers exactly the table's names, and an
// unknown name is an error listing the allowed ones (never a silent default).
#include <gtest/gtest.h>

#include <set>
#include <stdexcept>
#include <string>

#include "fe/error.hpp"
#include "src/scene/parser.hpp"

using namespace cosim::app;

namespace {

template <class Enum, std::size_t N>
void expect_round_trip(const NameTable<Enum, N>& table) {
  std::set<std::string> names;
  for (const auto& entry : table) {
    EXPECT_TRUE(names.insert(entry.name).second) << "duplicate name " << entry.name;
    EXPECT_EQ(parse_enum(table, entry.name), entry.value) << entry.name;
    EXPECT_STREQ(name_of(table, entry.value), entry.name);
  }
  EXPECT_THROW(parse_enum(table, "no-such-name"), std::invalid_argument);
}

const SchemaEntry& entry(const std::string& path) {
  for (const SchemaEntry& e : scene_schema())
    if (e.path == path) return e;
  throw std::logic_error("no schema entry " + path);
}

}  // namespace

TEST(SceneEnumNames, EveryTableRoundTrips) {
  expect_round_trip(kFingerModelNames);
  expect_round_trip(MeshSourceSpec::kKindNames);
  expect_round_trip(kElementChoiceNames);
  expect_round_trip(kTetFormulationChoiceNames);
  expect_round_trip(kMaterialModelNames);
  expect_round_trip(kAxisNames);
  expect_round_trip(LoadSpec::kShapeNames);
  expect_round_trip(RigidShapeSpec::kKindNames);
  expect_round_trip(kRigidBodyTypeNames);
  expect_round_trip(kProfileKindNames);
  expect_round_trip(kDofNames);
  expect_round_trip(kProbeKindNames);
  expect_round_trip(kFieldFormatNames);
  // to_string() is the table's name.
  EXPECT_STREQ(to_string(ProbeKind::MaxStress), "max_stress");
  EXPECT_STREQ(to_string(LoadSpec::Shape::HalfSine), "half_sine");
  EXPECT_STREQ(to_string(FingerModel::Dm), "DM");
  // The engine's own names agree with the scene's tables.
  for (const auto& e : kMaterialModelNames) EXPECT_STREQ(cosim::fe::to_string(e.value), e.name);
  for (const auto& e : kProfileKindNames) EXPECT_STREQ(cosim::rigid::to_string(e.value), e.name);
  for (const auto& e : kHourglassFormNames) EXPECT_STREQ(cosim::fe::to_string(e.value), e.name);
  expect_round_trip(kHourglassFormNames);
  expect_round_trip(kFrictionConventionNames);
}

TEST(SceneEnumNames, SchemaOffersTheTablesNames) {
  EXPECT_EQ(entry("probes[].kind").enum_values, names_of(kProbeKindNames));
  EXPECT_EQ(entry("rigid_bodies[].type").enum_values, names_of(kRigidBodyTypeNames));
  EXPECT_EQ(entry("fe_bodies[].mesh.finger.model").enum_values, names_of(kFingerModelNames));
  EXPECT_EQ(entry("fe_bodies[].loads[].shape").enum_values, names_of(LoadSpec::kShapeNames));
  EXPECT_EQ(entry("output.fields.format").enum_values, names_of(kFieldFormatNames));
  EXPECT_EQ(entry("fe_bodies[].mesh").one_of, names_of(MeshSourceSpec::kKindNames));
  EXPECT_EQ(entry("rigid_bodies[].shape").one_of, names_of(RigidShapeSpec::kKindNames));
}

TEST(SceneEnumNames, UnknownNameListsTheAllowedOnes) {
  try {
    parse_enum(kProbeKindNames, "body_centre");
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "unknown value 'body_centre' (did you mean 'body_center'?); allowed: point, finger_tip, "
                 "body_center, contact_force, max_stress, energies, drive");
  }
  // In a scene file: a SceneError at the value, listing the values.
  const std::string scene =
      "simulation: {end_time_s: 1}\n"
      "probes:\n"
      "  - {name: e, kind: energy}\n";
  try {
    parse_scene(scene, "scene.yaml");
    FAIL() << "no error";
  } catch (const SceneError& e) {
    EXPECT_EQ(e.line(), 3);
    EXPECT_EQ(e.key_path(), "probes.0.kind");
    EXPECT_EQ(e.message(),
              "unknown value 'energy'; allowed: point, finger_tip, body_center, contact_force, max_stress, "
              "energies, drive");
  }
  // Finger models on the command line: case-insensitive, unknown ones refused.
  EXPECT_EQ(parse_finger_model("sm-b"), FingerModel::SmB);
  EXPECT_THROW(parse_finger_model("SM-X"), cosim::fe::InvalidParameter);
}
