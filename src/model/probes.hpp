#pragma once
// A probe of a scene as built: what it reads (the spec's kind, resolved to body,
// contact pair and node indices) and the columns of its time-history series.
//   point, finger_tip  ux, uy, uz (m): mean displacement of the nodes
//   body_center        x, y, z (m): rigid pose translation or FE centre of mass
//   contact_force      normal (N), tangential (N), sticking, slipping (node counts),
//                      max_penetration (m)
//   max_stress         von_mises (Pa)
//   energies           kinetic, internal, hourglass, damping, external_work,
//                      balance_error (J), global (FE + rigid + contact): kinetic = FE
//                      kinetic + dynamic rigid mechanical energy, internal = FE
//                      internal + contact stored (penalty, stick springs), damping = FE
//                      damping + friction and contact damping dissipation,
//                      external_work = loads, gravity and drives
//   drive              commanded_angle, angle (rad), commanded_rate, rate (rad/s),
//                      motor_torque, load_torque (N m, the last step's) of a kinematic
//                      body's rotation (rigid/drive.hpp)
#include <array>
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "fe/mesh.hpp"
#include "src/scene/spec.hpp"

namespace cosim::app {

// A named quantity of a series, with its unit.
struct Column {
  std::string name;  // "ux"
  std::string unit;  // "m"
};

// One probe's values now: its columns, held without allocation (the recorders read
// them every sample, inside the run).
struct ProbeValues {
  static constexpr std::size_t kMaxColumns = 6;  // energies
  std::array<double, kMaxColumns> values{};
  std::size_t count = 0;
  std::span<const double> span() const { return {values.data(), count}; }
  double operator[](std::size_t i) const { return values[i]; }
  std::size_t size() const { return count; }
};

struct ProbeDefinition {
  ProbeKind kind = ProbeKind::Point;
  int fe_body = -1;     // Point, FingerTip, MaxStress, BodyCenter of an FE body
  int rigid_body = -1;  // BodyCenter of a rigid body
  int pair = -1;        // ContactForce: the contact's index
  std::vector<fe::Index> nodes;
  std::vector<Column> columns;
};

}  // namespace cosim::app
