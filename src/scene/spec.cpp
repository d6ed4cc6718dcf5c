// The spec's own functions: enum names (from the name tables beside each enum) and the
// effective values of the `auto` choices.
#include "src/scene/spec.hpp"

#include <cmath>
#include <numbers>

namespace cosim::app {

const char* to_string(ElementChoice choice) { return name_of(kElementChoiceNames, choice); }
const char* to_string(TetFormulationChoice choice) { return name_of(kTetFormulationChoiceNames, choice); }
const char* to_string(LoadSpec::Shape shape) { return name_of(LoadSpec::kShapeNames, shape); }
const char* to_string(RigidBodyType type) { return name_of(kRigidBodyTypeNames, type); }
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

Vec3d LoadSpec::force_at(double t) const {
  const Shape history = effective_shape();
  const double tau = t - start_s;
  double g = 0.0;
  if (tau >= 0.0) {
    const double T = duration_s;
    switch (history) {
      case Shape::Auto:  // effective_shape() never gives Auto
      case Shape::Constant: g = (T <= 0.0 || tau <= T) ? 1.0 : 0.0; break;
      case Shape::HalfSine: g = tau <= T ? std::sin(std::numbers::pi * tau / T) : 0.0; break;
      case Shape::Ramp: g = (T <= 0.0 || tau >= T) ? 1.0 : tau / T; break;
    }
  }
  double amplitude = 1.0;  // force per unit of `vector`
  if (impulse) amplitude = history == Shape::HalfSine ? std::numbers::pi / (2.0 * duration_s) : 1.0 / duration_s;
  return {vector[0] * amplitude * g, vector[1] * amplitude * g, vector[2] * amplitude * g};
}

}  // namespace cosim::app
