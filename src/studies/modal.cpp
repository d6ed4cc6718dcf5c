#include "src/studies/modal.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "fe/error.hpp"
#include "fe/mesh_io.hpp"
#include "src/common/text.hpp"
#include "src/model/node_selection.hpp"
#include "src/model/scene_body.hpp"
#include "src/run/scene_runtime.hpp"
#include "src/scene/parser.hpp"
#include "src/scene/selectors.hpp"
#include "src/studies/study_input.hpp"

namespace cosim::app {

using fe::Index;
using fe::InvalidParameter;

namespace {

std::string num(double v, int digits = 10) { return format_number(v, digits); }

// The body to analyse: a model built here from the options, or one FE body of a scene
// as SceneRuntime builds it for `cosim run` (the runtime owns that model).
struct ModalBody {
  std::unique_ptr<fe::Model> own;
  std::unique_ptr<SceneRuntime> scene;
  const fe::Model* model = nullptr;
  std::string source, fix, name;
};

// The mesh from exactly one of mesh, box, finger, and a description of it.
fe::Mesh build_mesh(const ModalStudyOptions& o, std::string& source) {
  const int given = !o.mesh.empty() + o.box.has_value() + o.finger.has_value();
  if (given != 1)
    throw InvalidStudyInput("mesh", given == 0 ? "give the body: a mesh file (.msh, .inp), a box or a finger"
                                               : "give only one of mesh, box and finger");
  if (!o.mesh.empty()) {
    source = o.mesh;
    return fe::read_mesh(o.mesh);
  }
  // Generator parameter errors name the generator's field ("lx", "rib_width"); the
  // input is the whole box / finger, so name that.
  auto generated = [](const std::string& input, auto make) {
    try {
      return make();
    } catch (const InvalidParameter& e) {
      throw InvalidStudyInput(input, e.what());
    }
  };
  if (o.box) {
    const fe::BoxMeshSpec& b = *o.box;
    source = "box " + num(b.lx, 6) + " x " + num(b.ly, 6) + " x " + num(b.lz, 6) + " m from the origin, " + num(b.nx) +
             " x " + num(b.ny) + " x " + num(b.nz) + " hex8";
    return generated("box", [&] { return fe::make_box_mesh(b); });
  }
  const fe::FingerMeshSpec& f = *o.finger;
  source = "finger L = " + num(f.length, 6) + " m along x from x = 0, semi-axes " + num(f.semi_axis_y, 6) + " (y), " +
           num(f.semi_axis_z, 6) + " (z) m, " + num(f.divisions_section) + " x " + num(f.divisions_section) + " x " +
           num(f.divisions_length) + " hex8";
  return generated("finger", [&] { return fe::make_finger_mesh(f); });
}

fe::MaterialParameters material_from(const ModalStudyOptions& o) {
  fe::MaterialParameters m;
  try {
    m.model = fe::parse_material_model(o.material);
  } catch (const InvalidParameter&) {
    throw InvalidStudyInput("material", "unknown model '" + o.material + "' (expected neo-hookean or linear-elastic)");
  }
  m.youngs_modulus = o.E;
  m.poisson_ratio = o.nu;
  m.density = o.rho;
  try {
    m.validate("material");
  } catch (const InvalidParameter& e) {
    // validate() names material.E / .nu / .rho; the inputs are E / nu / rho.
    const std::string& p = e.parameter();
    throw_as_input(e, p.substr(p.find('.') + 1));
  }
  // E and rho in range can still give a bar wave speed sqrt(E / rho) outside double
  // precision (E = 1e308, rho = 1e-300: inf), which the model meets as a stable step
  // of 0; refused here by the inputs that carry it.
  const double c = std::sqrt(o.E / o.rho);
  if (!(std::isnormal(c) && c > 0.0))
    throw InvalidStudyInput("E", "E = " + num(o.E) + " Pa and rho = " + num(o.rho) + " kg/m^3 give a wave speed " +
                                     num(c) + " m/s, outside double precision; use values nearer 1 in SI units");
  return m;
}

ModalBody body_from_mesh(const ModalStudyOptions& o) {
  if (o.fix.empty()) throw InvalidStudyInput("fix", std::string("required: the clamped nodes, ") + kNodeSelectorSyntax);
  const NodeSelector clamped = parse_fix_selector(o.fix);  // syntax first: cheap
  const fe::MaterialParameters material = material_from(o);
  fe::TetFormulation formulation;
  try {
    formulation = fe::parse_tet_formulation(o.element_formulation);
  } catch (const InvalidParameter&) {
    throw InvalidStudyInput("element_formulation", "unknown formulation '" + o.element_formulation +
                                                       "' (expected nodal-pressure or constant-strain)");
  }
  if (!std::isfinite(o.hourglass) || o.hourglass < 0.0)
    throw InvalidStudyInput("hourglass", "stiffness coefficient must be finite and >= 0, got " + num(o.hourglass));

  ModalBody body;
  fe::Mesh mesh = build_mesh(o, body.source);
  bool has_tet = false;
  for (const fe::ElementBlock& b : mesh.blocks) has_tet |= b.type == fe::ElementType::Tet4;
  if (has_tet && formulation == fe::TetFormulation::NodalPressure && material.model == fe::MaterialModel::LinearElastic)
    throw InvalidStudyInput(
        "element_formulation",
        "nodal-pressure tets need the neo-hookean material (use constant-strain for linear-elastic)");
  const std::vector<Index> fixed = select_nodes(mesh, clamped);
  if (fixed.empty()) {
    const auto b = mesh.bounding_box();
    throw InvalidStudyInput("fix", "'" + o.fix + "' selects no node (mesh bounding box x " + num(b[0], 6) + ".." +
                                       num(b[3], 6) + ", y " + num(b[1], 6) + ".." + num(b[4], 6) + ", z " +
                                       num(b[2], 6) + ".." + num(b[5], 6) + " m)");
  }
  fe::BlockSettings block;
  block.material = material;
  block.tet_formulation = formulation;
  block.hourglass.stiffness = o.hourglass;
  fe::ModelOptions options;
  options.global_step_estimate = false;  // no time stepping here
  // A mesh that reads or generates but cannot make a model (elements of zero volume:
  // a box of 1e-300 m) is an error of the input that gave the mesh.
  const std::string mesh_input = !o.mesh.empty() ? "mesh" : o.box ? "box" : "finger";
  try {
    body.own = std::make_unique<fe::Model>(std::move(mesh), std::vector<fe::BlockSettings>{block}, options);
    body.own->fix_nodes(fixed);
    body.own->initialize();
  } catch (const InvalidParameter& e) {
    if (e.parameter() != "mesh") throw;
    throw InvalidStudyInput(mesh_input, e.what());
  } catch (const fe::Error& e) {
    throw InvalidStudyInput(mesh_input, e.what());
  }
  body.model = body.own.get();
  body.fix = o.fix;
  return body;
}

ModalBody body_from_scene(const ModalStudyOptions& o) {
  const SceneSpec spec = load_scene(o.scene, o.overrides);
  int index = 0;
  try {
    index = select_fe_body(spec, o.body, o.scene, "body");
  } catch (const InvalidParameter& e) {
    throw_as_input(e, "body");
  }
  ModalBody body;
  body.scene = std::make_unique<SceneRuntime>(spec);
  body.model = &body.scene->fe_model(index);
  const FeBodySpec& b = spec.fe_bodies[static_cast<std::size_t>(index)];
  // The tangent stiffness and lumped mass know nothing of a rigid cluster's constraint.
  if (!body.model->rigid_clusters().empty())
    throw InvalidStudyInput("scene", "FE body " + b.name +
                                         " has a point mass with offset_m or inertia_kg_m2 (a rigid cluster), which "
                                         "the modal study does not take; set them to 0 for the equal split");
  body.name = b.name;
  body.source = "scene " + o.scene + ", body " + b.name + " (" + to_string(b.mesh.kind) + " mesh)";
  for (const NodeSelector& s : b.constraints.fixed) body.fix += (body.fix.empty() ? "" : ", ") + s.text;
  if (!b.constraints.symmetry_planes.empty())
    body.fix +=
        (body.fix.empty() ? "" : ", ") + std::to_string(b.constraints.symmetry_planes.size()) + " symmetry plane(s)";
  if (b.attach_to) body.fix += (body.fix.empty() ? "" : ", ") + ("attached to " + b.attach_to->body);
  return body;
}

}  // namespace

NodeSelector parse_fix_selector(const std::string& text, const std::string& input) {
  try {
    return parse_node_selector(text);
  } catch (const std::invalid_argument& e) {
    throw InvalidStudyInput(input, e.what());
  }
}

// Comparisons allow a tolerance of 1e-9 of the mesh size, so that "x<=0.0" or
// "x==0.114" catch nodes whose coordinates carry rounding (a mesh written by another
// tool, 0.1 + 0.014 != 0.114 in binary).
std::vector<Index> select_nodes(const fe::Mesh& mesh, const NodeSelector& selector, const std::string& input) {
  const auto box = mesh.bounding_box();
  const double size = std::max({box[3] - box[0], box[4] - box[1], box[5] - box[2]});
  try {
    return evaluate_node_selector(mesh, {mesh.x, mesh.y, mesh.z}, selector, 1e-9 * size);
  } catch (const std::invalid_argument& e) {
    throw InvalidStudyInput(input, e.what());
  }
}

ModalStudyResult run_modal_study(const ModalStudyOptions& o) {
  if (o.modes < 1) throw InvalidStudyInput("modes", "must be >= 1, got " + std::to_string(o.modes));
  fe::ModalOptions modal;
  if (!o.axis.empty()) {
    if (o.axis == "x" || o.axis == "X")
      modal.axis = fe::Vec3::UnitX();
    else if (o.axis == "y" || o.axis == "Y")
      modal.axis = fe::Vec3::UnitY();
    else if (o.axis == "z" || o.axis == "Z")
      modal.axis = fe::Vec3::UnitZ();
    else
      throw InvalidStudyInput("axis", "expected x, y or z, got '" + o.axis + "'");
  }
  CalculixDeckOptions deck;
  deck.modes = o.modes;
  deck.hex_type = o.inp_hex_type;
  if (deck.hex_type != "C3D8R" && deck.hex_type != "C3D8I" && deck.hex_type != "C3D8")
    throw InvalidStudyInput("inp_hex_type", "expected C3D8R, C3D8I or C3D8, got '" + o.inp_hex_type + "'");
  try {
    deck.mass = parse_calculix_mass(o.inp_mass);
  } catch (const InvalidParameter&) {
    throw InvalidStudyInput("inp_mass", "expected lumped or consistent, got '" + o.inp_mass + "'");
  }

  const ModalBody body = o.scene.empty() ? body_from_mesh(o) : body_from_scene(o);
  const fe::Model& model = *body.model;
  const fe::Mesh& mesh = model.mesh();
  bool has_hex = false, has_tet = false;
  for (const fe::ElementBlock& b : mesh.blocks) (b.type == fe::ElementType::Hex8 ? has_hex : has_tet) = true;
  const fe::BlockSettings& block = model.block_settings().front();

  ModalStudyResult r;
  for (Index i = 0; i < model.num_nodes(); ++i) r.fixed_nodes += model.is_prescribed(i) || model.fixed_mask()[i] != 0;
  try {
    r.modes = fe::compute_modes(model, o.modes, modal);
  } catch (const InvalidParameter& e) {
    if (e.parameter() != "count") throw;
    throw_as_input(e, "modes");
  }
  // A frequency out of double range (a material or mesh size near its limits) is
  // refused, not printed as inf or nan.
  for (std::size_t m = 0; m < r.modes.frequencies_hz.size(); ++m)
    if (!std::isfinite(r.modes.frequencies_hz[m]) || !std::isfinite(r.modes.angular_frequencies[m]))
      throw StudyError("mode " + std::to_string(m + 1) + " has frequency " + num(r.modes.frequencies_hz[m]) +
                       " Hz, outside double precision (check the material's E and rho and the mesh size)");
  if (!o.export_inp.empty()) {
    try {
      r.exported_mesh = write_calculix_frequency_deck(model, o.export_inp, deck);
    } catch (const fe::Error& e) {
      throw InvalidStudyInput("export_inp", e.what());
    }
  }
  r.nodes = mesh.num_nodes();
  r.elements = mesh.num_elements();
  r.element_type = has_hex && has_tet ? "mixed" : has_hex ? "hex8" : "tet4";
  if (has_tet) r.tet_formulation = block.tet_formulation;
  r.material = block.material;
  r.mass = model.total_mass();
  r.body = body.name;
  r.source = body.source;
  r.fix = body.fix;
  return r;
}

}  // namespace cosim::app
