// The spec's own functions: enum names (from the name tables beside each enum) and the
// effective values of the `auto` choices.
#include "src/scene/spec.hpp"

#include <cmath>
#include <limits>
#include <numbers>

namespace cosim::app {

const char* to_string(ElementChoice choice) { return name_of(kElementChoiceNames, choice); }
const char* to_string(TetFormulationChoice choice) { return name_of(kTetFormulationChoiceNames, choice); }
const char* to_string(LoadSpec::Shape shape) { return name_of(LoadSpec::kShapeNames, shape); }
const char* to_string(RigidBodyType type) { return name_of(kRigidBodyTypeNames, type); }
rigid::DriveSpec DriveSpec::to_rigid() const {
  rigid::DriveSpec d;
  d.model = model;
  d.time_constant = tau_s;
  d.inertia = inertia_kg_m2;
  d.kp = kp_N_m_s_rad;
  d.ki = ki_N_m_rad;
  d.effort_limit = torque_limit_N_m > 0.0 ? torque_limit_N_m : std::numeric_limits<double>::infinity();
  return d;
}

const char* to_string(ProbeKind kind) { return name_of(kProbeKindNames, kind); }
const char* to_string(FieldFormat format) { return name_of(kFieldFormatNames, format); }
const char* to_string(MeshSourceSpec::Kind kind) { return name_of(MeshSourceSpec::kKindNames, kind); }
const char* to_string(RigidShapeSpec::Kind kind) { return name_of(RigidShapeSpec::kKindNames, kind); }

ElementChoice effective_element(const FeBodySpec& body) {
  if (body.element != ElementChoice::Auto || body.mesh.kind == MeshSourceSpec::Kind::File) return body.element;
  const bool sm_c = body.mesh.kind == MeshSourceSpec::Kind::Finger && body.mesh.finger.model == FingerModel::SmC;
  return sm_c ? ElementChoice::Tet4 : ElementChoice::Hex8;
}

fe::TetFormulation effective_tet_formulation(const FeBodySpec& body) {
  switch (body.tet_formulation) {
    case TetFormulationChoice::ConstantStrain: return fe::TetFormulation::ConstantStrain;
    case TetFormulationChoice::NodalPressure: return fe::TetFormulation::NodalPressure;
    case TetFormulationChoice::Auto: break;
  }
  return body.material.model != fe::MaterialModel::LinearElastic ? fe::TetFormulation::NodalPressure
                                                                 : fe::TetFormulation::ConstantStrain;
}

std::optional<NodeSelector> ProbeSpec::effective_node_set() const {
  if (node_set || nearest_to_m || kind != ProbeKind::FingerTip) return node_set;
  return NodeSelector::of_set("tip_center");
}

LoadSpec::Shape LoadSpec::effective_shape() const {
  if (shape != Shape::Auto) return shape;
  return impulse ? Shape::HalfSine : Shape::Constant;
}

namespace {
std::vector<fe::HistoryPoint> history_points(const std::vector<rigid::ProfileLevel>& table) {
  std::vector<fe::HistoryPoint> points;
  points.reserve(table.size());
  for (const rigid::ProfileLevel& level : table) points.push_back({level.t_start, level.value});
  return points;
}
}  // namespace

fe::TimeHistory HistorySpec::history() const { return {shape, start_s, duration_s, history_points(table)}; }

fe::TimeHistory LoadSpec::history() const {
  fe::HistoryShape runs = fe::HistoryShape::Constant;
  switch (effective_shape()) {
    case Shape::Auto:  // effective_shape() never gives Auto
    case Shape::Constant: runs = fe::HistoryShape::Constant; break;
    case Shape::HalfSine: runs = fe::HistoryShape::HalfSine; break;
    case Shape::Ramp: runs = fe::HistoryShape::Ramp; break;
    case Shape::Cosine: runs = fe::HistoryShape::Cosine; break;
    case Shape::Tabulated: runs = fe::HistoryShape::Tabulated; break;
  }
  return {runs, start_s, duration_s, history_points(table)};
}

// An impulse over the closed-form shapes keeps its closed-form amplitude (pi / 2T, 1 / T),
// the value runs always had.
double LoadSpec::amplitude() const {
  if (!impulse) return 1.0;
  switch (effective_shape()) {
    case Shape::HalfSine: return std::numbers::pi / (2.0 * duration_s);
    case Shape::Auto:
    case Shape::Constant: return 1.0 / duration_s;
    default: return 1.0 / history().integral();
  }
}

Vec3d LoadSpec::force_at(double t) const {
  const double g = history().at(t), a = amplitude();
  return {vector[0] * a * g, vector[1] * a * g, vector[2] * a * g};
}

}  // namespace cosim::app
