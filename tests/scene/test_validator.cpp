// Scene errors (src/scene/validator.cpp and the checks of the readers): every error
// class with its exact file:line:column and key path.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "src/scene/parser.hpp"
#include "tests/scene/scene_test_scenes.hpp"
#include "tests/support/run_command.hpp"

namespace fs = std::filesystem;
using namespace cosim::app;
using namespace cosim::app::scene_test;

// ---- error classes, each with its exact location ------------------------------------

TEST(SceneParserErrors, WhatIsFileLineColumnKeyMessage) {
  const SceneError e = parse_error("simulation:\n  end_time_s: 1\n  dt_scale: 1.5\n");
  EXPECT_EQ(std::string(e.what()), "scene.yaml:3:13: simulation.dt_scale: " + e.message());
}

TEST(SceneParserErrors, YamlSyntaxError) {
  const SceneError e = parse_error("simulation:\n  end_time_s: 1\n   dt_scale: 0.5\n");
  EXPECT_EQ(e.line(), 3);
  EXPECT_EQ(e.column(), 12);
  EXPECT_EQ(e.key_path(), "");
  EXPECT_TRUE(contains(e.message(), "YAML syntax error")) << e.what();
  const SceneError flow = parse_error("simulation:\n  gravity: [0, 1\n");
  EXPECT_GE(flow.line(), 2) << flow.what();
  EXPECT_TRUE(contains(flow.message(), "YAML syntax error")) << flow.what();
}

TEST(SceneParserErrors, UnknownTopLevelKeySuggestsSimulation) {
  const SceneError e = parse_error("simulaton:\n  end_time_s: 1\n");
  EXPECT_AT(e, 1, 1, "simulaton");
  EXPECT_TRUE(contains(e.message(), "unknown key 'simulaton'")) << e.what();
  EXPECT_TRUE(contains(e.message(), "did you mean 'simulation'?")) << e.what();
}

TEST(SceneParserErrors, UnknownNestedKeySuggestsMuStatic) {
  const SceneError e = parse_error(box_scene("contacts:\n  - pair: [a, b]\n    mu_statc: 0.5\n"));
  EXPECT_AT(e, 7, 5, "contacts.0.mu_statc");
  EXPECT_TRUE(contains(e.message(), "did you mean 'mu_static'?")) << e.what();
  EXPECT_TRUE(contains(e.message(), "allowed here: name, pair, mu_static")) << e.what();
}

TEST(SceneParserErrors, UnknownKeyWithoutCloseMatchListsAllowed) {
  const SceneError e = parse_error("simulation:\n  end_time_s: 1\n  zzzzzz: 2\n");
  EXPECT_AT(e, 3, 3, "simulation.zzzzzz");
  EXPECT_FALSE(contains(e.message(), "did you mean")) << e.what();
  EXPECT_TRUE(contains(e.message(), "allowed here: end_time_s, dt_scale")) << e.what();
}

TEST(SceneParserErrors, DuplicateKey) {
  const SceneError e = parse_error("simulation:\n  end_time_s: 1\n  end_time_s: 2\n");
  EXPECT_AT(e, 3, 3, "simulation.end_time_s");
  EXPECT_TRUE(contains(e.message(), "duplicate key")) << e.what();
}

TEST(SceneParserErrors, MissingRequiredKey) {
  const SceneError e = parse_error("description: x\nsimulation:\n  dt_scale: 0.5\n");
  EXPECT_AT(e, 2, 1, "simulation.end_time_s");
  EXPECT_TRUE(contains(e.message(), "missing required key 'end_time_s'")) << e.what();
  const SceneError top = parse_error("description: x\n");
  EXPECT_AT(top, 1, 1, "simulation");
  const SceneError empty = parse_error("");
  EXPECT_AT(empty, 1, 1, "simulation");
  // In a list entry: reported at the entry.
  const SceneError name = parse_error(std::string(kMinimal) + "rigid_bodies:\n  - shape: {plane: {}}\n");
  EXPECT_AT(name, 4, 5, "rigid_bodies.0.name");
}

TEST(SceneParserErrors, WrongTypeStringWhereNumber) {
  const SceneError e = parse_error("simulation:\n  end_time_s: fast\n");
  EXPECT_AT(e, 2, 15, "simulation.end_time_s");
  EXPECT_TRUE(contains(e.message(), "expected a number (s), got 'fast'")) << e.what();
  const SceneError quoted = parse_error("simulation:\n  end_time_s: \"1\"\n");
  EXPECT_AT(quoted, 2, 15, "simulation.end_time_s");
  EXPECT_TRUE(contains(quoted.message(), "quoted string")) << quoted.what();
  const SceneError integer = parse_error("simulation:\n  end_time_s: 1\n  threads: 2.5\n");
  EXPECT_AT(integer, 3, 12, "simulation.threads");
  EXPECT_TRUE(contains(integer.message(), "expected an integer")) << integer.what();
  const SceneError boolean = parse_error("simulation:\n  end_time_s: 1\n  global_step_estimate: maybe\n");
  EXPECT_AT(boolean, 3, 25, "simulation.global_step_estimate");
  const SceneError map = parse_error("simulation: 3\n");
  EXPECT_AT(map, 1, 13, "simulation");
  EXPECT_TRUE(contains(map.message(), "expected a map")) << map.what();
}

TEST(SceneParserErrors, ListOfWrongLength) {
  const SceneError e = parse_error("simulation:\n  end_time_s: 1\n  gravity: [0, -9.81]\n");
  EXPECT_AT(e, 3, 12, "simulation.gravity");
  EXPECT_TRUE(contains(e.message(), "expected a list of 3 numbers, got a list of 2")) << e.what();
  const SceneError element = parse_error("simulation:\n  end_time_s: 1\n  gravity: [0, down, 0]\n");
  EXPECT_AT(element, 3, 16, "simulation.gravity.1");
  const SceneError pair = parse_error(box_scene("contacts:\n  - pair: [a]\n"));
  EXPECT_AT(pair, 6, 11, "contacts.0.pair");
}

TEST(SceneParserErrors, OutOfRangeNamesRangeAndUnit) {
  const SceneError e = parse_error("simulation:\n  end_time_s: 1\n  dt_scale: 1.5\n");
  EXPECT_AT(e, 3, 13, "simulation.dt_scale");
  EXPECT_TRUE(contains(e.message(), "must be in (0, 1], got 1.5")) << e.what();
  const SceneError unit = parse_error("simulation:\n  end_time_s: -2\n");
  EXPECT_AT(unit, 2, 15, "simulation.end_time_s");
  EXPECT_TRUE(contains(unit.message(), "must be > 0 s, got -2 s")) << unit.what();
  const SceneError nu = parse_error(box_scene("    material: {nu: 0.5}\n"));
  EXPECT_AT(nu, 5, 20, "fe_bodies.0.material.nu");
  EXPECT_TRUE(contains(nu.message(), "in (-1, 0.5)")) << nu.what();
  const SceneError divisions = parse_error(
      "simulation: {end_time_s: 1}\nfe_bodies:\n  - name: a\n    mesh: {box: {lengths_m: [1, 1, 1], divisions: [1, 0, "
      "1]}}\n");
  EXPECT_AT(divisions, 4, 55, "fe_bodies.0.mesh.box.divisions.1");
}

TEST(SceneParserErrors, UnknownEnumValueListsAllowed) {
  const SceneError e = parse_error(box_scene("  - name: f\n    mesh: {finger: {model: SM-X}}\n"));
  EXPECT_AT(e, 6, 28, "fe_bodies.1.mesh.finger.model");
  EXPECT_TRUE(contains(e.message(), "unknown value 'SM-X'")) << e.what();
  EXPECT_TRUE(contains(e.message(), "allowed: SM-A, SM-B, SM-C, DM")) << e.what();
  const SceneError c = parse_error(box_scene("  - name: f\n    mesh: {finger: {model: sm-b}}\n"));
  EXPECT_TRUE(contains(c.message(), "did you mean 'SM-B'?")) << c.what();
}

TEST(SceneParserErrors, AlternativesExcludeEachOther) {
  const SceneError both = parse_error(
      "simulation: {end_time_s: 1}\nfe_bodies:\n  - name: a\n    mesh:\n      finger: {}\n      ellipsoid: "
      "{semi_axes_m: [1, 1, 1]}\n");
  EXPECT_AT(both, 6, 7, "fe_bodies.0.mesh.ellipsoid");
  EXPECT_TRUE(contains(both.message(), "give only one of box, finger, ellipsoid, file")) << both.what();
  const SceneError none = parse_error("simulation: {end_time_s: 1}\nfe_bodies:\n  - name: a\n    mesh: {}\n");
  EXPECT_AT(none, 4, 5, "fe_bodies.0.mesh");
  EXPECT_TRUE(contains(none.message(), "give one of box, finger, ellipsoid, file")) << none.what();
  const SceneError rotation =
      parse_error(box_scene("    placement: {euler_deg: [0, 0, 0], rotation: {axis: [0, 0, 1], angle_deg: 3}}\n"));
  EXPECT_AT(rotation, 5, 39, "fe_bodies.0.placement.rotation");
}

TEST(SceneParserErrors, CrossReferences) {
  const SceneError contact =
      parse_error(box_scene("contacts:\n  - pair: [a, drun]\nrigid_bodies:\n  - {name: drum, shape: {plane: {}}}\n"));
  EXPECT_AT(contact, 6, 15, "contacts.0.pair.1");
  EXPECT_TRUE(contains(contact.message(), "no body named 'drun' (did you mean 'drum'?)")) << contact.what();
  const SceneError duplicate = parse_error(box_scene("rigid_bodies:\n  - {name: a, shape: {plane: {}}}\n"));
  EXPECT_AT(duplicate, 6, 12, "rigid_bodies.0.name");
  EXPECT_TRUE(contains(duplicate.message(), "duplicate body name 'a'")) << duplicate.what();
  const SceneError attach = parse_error(box_scene("    attach_to: {body: drum, node_set: xmin}\n"));
  EXPECT_AT(attach, 5, 23, "fe_bodies.0.attach_to.body");
  const SceneError mu = parse_error(
      box_scene("rigid_bodies:\n  - {name: g, shape: {plane: {}}}\ncontacts:\n  - {pair: [a, g], mu_static: 0.2}\n"));
  EXPECT_AT(mu, 8, 5, "contacts.0.mu_dynamic");
  EXPECT_TRUE(contains(mu.message(), "must be <= mu_static (0.2), got 0.3")) << mu.what();
  const SceneError fields = parse_error(box_scene("output: {fields: {bodies: [b]}}\n"));
  EXPECT_AT(fields, 5, 28, "output.fields.bodies.0");
}

TEST(SceneParserErrors, ProbeKinds) {
  const SceneError key = parse_error(box_scene("probes:\n  - {name: e, kind: energies, body: a}\n"));
  EXPECT_AT(key, 6, 37, "probes.0.body");
  EXPECT_TRUE(contains(key.message(),
                       "applies to point, finger_tip, body_center, max_stress and drive probes only (this one is "
                       "energies)"))
      << key.what();
  const SceneError nodes =
      parse_error(box_scene("probes:\n  - {name: m, kind: max_stress, body: a, node_set: xmin}\n"));
  EXPECT_AT(nodes, 6, 52, "probes.0.node_set");
  EXPECT_TRUE(contains(nodes.message(), "applies to point and finger_tip probes only (this one is max_stress)"))
      << nodes.what();
  const SceneError both =
      parse_error(box_scene("probes:\n  - {name: p, kind: point, body: a, node_set: xmin, nearest_to_m: [0, 0, 0]}\n"));
  EXPECT_TRUE(contains(both.message(), "exclude each other: give only one of node_set, nearest_to_m")) << both.what();
  const SceneError body = parse_error(box_scene("probes:\n  - {name: s, kind: max_stress}\n"));
  EXPECT_AT(body, 6, 5, "probes.0.body");
  EXPECT_TRUE(contains(body.message(),
                       "missing required key 'body' for point, finger_tip, body_center, max_stress and drive "
                       "probes (this one is max_stress)"))
      << body.what();
  const SceneError point = parse_error(box_scene("probes:\n  - {name: p, kind: point, body: a}\n"));
  EXPECT_AT(point, 6, 5, "probes.0");
  const SceneError pair = parse_error(box_scene("probes:\n  - {name: c, kind: contact_force, pair: [a, a]}\n"));
  EXPECT_AT(pair, 6, 42, "probes.0.pair");
  EXPECT_TRUE(contains(pair.message(), "no contacts entry")) << pair.what();
  const SceneError dup =
      parse_error(box_scene("probes:\n  - {name: e, kind: energies}\n  - {name: e, kind: energies}\n"));
  EXPECT_AT(dup, 7, 12, "probes.1.name");
}

TEST(SceneParserErrors, RigidBodyTypes) {
  const SceneError mass =
      parse_error(std::string(kMinimal) +
                  "rigid_bodies:\n  - name: b\n    type: dynamic\n    shape: {box: {half_extents_m: [1, 1, 1]}}\n");
  EXPECT_AT(mass, 4, 5, "rigid_bodies.0.mass_kg");
  const SceneError stat =
      parse_error(std::string(kMinimal) +
                  "rigid_bodies:\n  - name: b\n    mass_kg: 2\n    shape: {box: {half_extents_m: [1, 1, 1]}}\n");
  EXPECT_AT(stat, 5, 14, "rigid_bodies.0.mass_kg");
  const SceneError motion = parse_error(std::string(kMinimal) +
                                        "rigid_bodies:\n  - name: b\n    shape: {plane: {}}\n    motion:\n      "
                                        "translation: {profile: {levels: [[0, 1]]}}\n");
  EXPECT_AT(motion, 7, 7, "rigid_bodies.0.motion");
  EXPECT_TRUE(contains(motion.message(), "applies to kinematic bodies only (this one is static)")) << motion.what();
}

// Keys that only some entries take are stated once, in their visit: the schema's docs
// and one_of groups come from there.
TEST(SceneSchema, OnlyForAndAlternativesComeFromTheVisits) {
  auto entry = [](const std::string& path) -> const SchemaEntry& {
    for (const SchemaEntry& e : scene_schema())
      if (e.path == path) return e;
    throw std::logic_error("no schema entry " + path);
  };
  EXPECT_EQ(entry("rigid_bodies[].mass_kg").only_for, "dynamic bodies");
  EXPECT_EQ(entry("rigid_bodies[].mass_kg").required_for, "dynamic bodies");
  EXPECT_EQ(entry("rigid_bodies[].motion").only_for, "kinematic bodies");
  EXPECT_EQ(entry("contacts[].sample_spacing_m").only_for, "rigid-rigid pairs");
  EXPECT_EQ(entry("fe_bodies[].mesh").one_of, (std::vector<std::string>{"box", "finger", "ellipsoid", "file"}));
  EXPECT_TRUE(entry("fe_bodies[].mesh").one_of_required);
  EXPECT_EQ(entry("fe_bodies[].placement").one_of, (std::vector<std::string>{"rotation", "euler_deg", "rotations"}));
  EXPECT_FALSE(entry("fe_bodies[].placement").one_of_required);
  EXPECT_EQ(entry("fe_bodies[].loads").one_of, (std::vector<std::string>{"force_N", "impulse_N_s"}));
  EXPECT_EQ(entry("probes").one_of, (std::vector<std::string>{"node_set", "nearest_to_m"}));
  EXPECT_FALSE(entry("probes").one_of_required);
  // A motion may translate and rotate at once: marks(), not alternatives.
  EXPECT_TRUE(entry("rigid_bodies[].motion").one_of.empty());
  EXPECT_TRUE(contains(scene_schema_markdown(), "velocity of the body origin; dynamic bodies only")) << "docs";
}

TEST(SceneParserErrors, ProfileChecks) {
  const std::string head = std::string(kMinimal) +
                           "rigid_bodies:\n  - name: b\n    shape: {plane: {}}\n    type: kinematic\n    motion:\n     "
                           " translation:\n        profile:\n";
  // Line 10 onwards.
  const SceneError a_max = parse_error(head + "          kind: trapezoidal\n          levels: [[0, 1]]\n");
  EXPECT_AT(a_max, 10, 11, "rigid_bodies.0.motion.translation.profile.a_max");
  EXPECT_TRUE(contains(a_max.message(), "> 0 for a trapezoidal")) << a_max.what();
  const SceneError overlap =
      parse_error(head + "          kind: trapezoidal\n          a_max: 1\n          levels: [[0, 1], [0.5, 0]]\n");
  EXPECT_AT(overlap, 12, 29, "rigid_bodies.0.motion.translation.profile.levels.1.0");
  const SceneError order = parse_error(head + "          levels: [[1, 1], [0.5, 0]]\n");
  EXPECT_AT(order, 10, 29, "rigid_bodies.0.motion.translation.profile.levels.1.0");
  EXPECT_TRUE(contains(order.message(), "increase strictly")) << order.what();
  const SceneError rpm = parse_error(std::string(kMinimal) +
                                     "rigid_bodies:\n  - name: b\n    shape: {plane: {}}\n    type: kinematic\n    "
                                     "motion:\n      rotation:\n        profile: {kind: step}\n");
  EXPECT_AT(rpm, 9, 9, "rigid_bodies.0.motion.rotation.profile");
  EXPECT_TRUE(contains(rpm.message(), "give one of levels_rpm, levels_rad_s")) << rpm.what();
  const SceneError axis =
      parse_error(std::string(kMinimal) +
                  "rigid_bodies:\n  - name: b\n    shape: {plane: {}}\n    type: kinematic\n    motion:\n      "
                  "rotation:\n        axis: [0, 0, 0]\n        profile: {levels_rad_s: [[0, 1]]}\n");
  EXPECT_AT(axis, 9, 15, "rigid_bodies.0.motion.rotation.axis");
  EXPECT_TRUE(contains(axis.message(), "zero vector")) << axis.what();
}

TEST(SceneParserErrors, NodeSelectors) {
  const SceneError e = parse_error(box_scene("    constraints: {fixed: [\"x<=\"]}\n"));
  EXPECT_AT(e, 5, 27, "fe_bodies.0.constraints.fixed.0");
  const SceneError axis = parse_error(box_scene("    constraints: {fixed: [\"w<0\"]}\n"));
  EXPECT_TRUE(contains(axis.message(), "must be x, y or z")) << axis.what();
  const SceneError name = parse_error(box_scene("    constraints: {fixed: [\"two words\"]}\n"));
  EXPECT_TRUE(contains(name.message(), "neither a node set name")) << name.what();
}

// A Mooney-Rivlin material takes C10, C01, K (C10 and K required) and refuses E and nu.
TEST(SceneParserErrors, MooneyRivlinKeys) {
  const std::string mr = "    material: {model: mooney-rivlin, C10: 3.0e5, C01: 1.0e5, K: 1.0e8}\n";
  const SceneSpec ok = parse_scene(box_scene(mr), "scene.yaml");
  EXPECT_EQ(ok.fe_bodies[0].material.model, cosim::fe::MaterialModel::MooneyRivlin);
  EXPECT_DOUBLE_EQ(ok.fe_bodies[0].material.mooney_c10, 3e5);
  EXPECT_DOUBLE_EQ(ok.fe_bodies[0].material.shear_modulus(), 8e5);
  const SceneError e = parse_error(box_scene("    material: {model: mooney-rivlin, C10: 3.0e5, K: 1.0e8, E: 1e6}\n"));
  EXPECT_TRUE(contains(e.message(),
                       "applies to neo-hookean and linear-elastic materials only (this one is "
                       "mooney-rivlin)"))
      << e.what();
  const SceneError k = parse_error(box_scene("    material: {model: mooney-rivlin, C10: 3.0e5}\n"));
  EXPECT_TRUE(contains(k.message(), "missing required key 'K' for mooney-rivlin materials")) << k.what();
  const SceneError c = parse_error(box_scene("    material: {C10: 3.0e5}\n"));
  EXPECT_TRUE(contains(c.message(), "applies to mooney-rivlin materials only (this one is neo-hookean)")) << c.what();
}

// A Prony series: {g, tau_s} terms (both required), sum g < 1, hyperelastic laws only;
// the frequency range needs its band once zeta > 0.
TEST(SceneParserErrors, PronySeriesAndFrequencyRangeKeys) {
  const SceneSpec ok = parse_scene(
      box_scene("    material: {prony: [{g: 0.2, tau_s: 0.01}, {g: 0.1, tau_s: 1, volumetric: true}]}\n"), "scene.yaml");
  ASSERT_EQ(ok.fe_bodies[0].material.prony.size(), 2u);
  EXPECT_DOUBLE_EQ(ok.fe_bodies[0].material.prony[1].tau, 1.0);
  EXPECT_TRUE(ok.fe_bodies[0].material.prony[1].volumetric);
  const SceneError sum = parse_error(box_scene("    material: {prony: [{g: 0.6, tau_s: 0.01}, {g: 0.5, tau_s: 1}]}\n"));
  EXPECT_TRUE(contains(sum.message(), "must sum to < 1")) << sum.what();
  EXPECT_TRUE(contains(sum.what(), "fe_bodies.0.material.prony")) << sum.what();
  const SceneError tau = parse_error(box_scene("    material: {prony: [{g: 0.2}]}\n"));
  EXPECT_TRUE(contains(tau.message(), "tau_s")) << tau.what();
  const SceneError negative = parse_error(box_scene("    material: {prony: [{g: -0.2, tau_s: 1}]}\n"));
  EXPECT_TRUE(contains(negative.what(), "prony.0.g")) << negative.what();
  const SceneError linear =
      parse_error(box_scene("    material: {model: linear-elastic, prony: [{g: 0.2, tau_s: 1}]}\n"));
  EXPECT_TRUE(contains(linear.message(), "applies to neo-hookean and mooney-rivlin materials only")) << linear.what();

  const SceneSpec fr =
      parse_scene(box_scene("    damping: {frequency_range: {zeta: 0.05, f_low_hz: 2, f_high_hz: 40}}\n"), "scene.yaml");
  EXPECT_DOUBLE_EQ(fr.fe_bodies[0].frequency_range.zeta, 0.05);
  const SceneError band = parse_error(box_scene("    damping: {frequency_range: {zeta: 0.05, f_low_hz: 2}}\n"));
  EXPECT_TRUE(contains(band.message(), "f_high_hz")) << band.what();
  const SceneError order =
      parse_error(box_scene("    damping: {frequency_range: {zeta: 0.05, f_low_hz: 20, f_high_hz: 10}}\n"));
  EXPECT_TRUE(contains(order.message(), "must be above f_low_hz")) << order.what();
  const SceneError big = parse_error(box_scene("    damping: {frequency_range: {zeta: 0.5, f_low_hz: 2, f_high_hz: 4}}\n"));
  EXPECT_TRUE(contains(big.what(), "zeta")) << big.what();
}
