// `cosim modal`: natural frequencies and mode kinds (bending / torsion / elongation)
// of a clamped rubber part, with exactly the discretisation the explicit solver
// integrates (one-point hexes with FB hourglass control, constant-strain or
// nodal-pressure tets, lumped mass), so that its frequencies are the ones an explicit
// run shows (fe/modal.hpp). Like the paper's modal study of its 8-inch finger
// (Block Lanczos on 10-node tets), but on the simulation's own mesh.
//
//   cosim modal --mesh FILE | --box lx,ly,lz,nx,ny,nz | --finger L,a,b,n,m
//               --E Pa --nu - --rho kg/m3 --fix "x<=0.0" [--modes 10]
//               [--material neo-hookean|linear-elastic]
//               [--element-formulation nodal-pressure|constant-strain] [--hourglass 1.0]
//               [--axis x|y|z] [--json]
//   cosim modal --scene SCENE [--set key=value ...] [--body NAME] [--modes 10] ...
//               (the body exactly as `cosim run` builds it: mesh, element choice,
//               material, hourglass control, fixed nodes, symmetry planes, attached
//               nodes, point masses, mass scaling)
//   either form: [--export-inp DECK.inp [--inp-hex-type C3D8R|C3D8I|C3D8]
//               [--inp-mass lumped|consistent]] writes a CalculiX *FREQUENCY deck of
//               the same body (src/io/calculix.hpp) for tools/ccx_modal_check.sh
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "fe/error.hpp"
#include "fe/mesh_generators.hpp"
#include "fe/mesh_io.hpp"
#include "fe/modal.hpp"
#include "fe/model.hpp"
#include "src/io/calculix.hpp"
#include "src/cli/commands.hpp"
#include "src/common/json.hpp"
#include "src/model/scene_body.hpp"
#include "src/scene/parser.hpp"
#include "src/run/scene_runtime.hpp"

namespace cosim::app {
namespace {

using fe::Index;
using fe::InvalidParameter;

std::string num(double v, int digits = 10) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

// A whole-string finite number, or nullopt-like failure reported by the caller.
bool parse_number(std::string_view item, double& value) {
  item = trim(item);
  if (item.size() > 1 && item.front() == '+') item.remove_prefix(1);  // from_chars takes no '+'
  const auto [end, ec] = std::from_chars(item.data(), item.data() + item.size(), value);
  return !item.empty() && ec == std::errc() && end == item.data() + item.size() && std::isfinite(value);
}

// "v1,v2,...": exactly `count` numbers; the last `integers` of them must be whole
// numbers >= 1 (element divisions), the others finite and > 0 (lengths in m).
std::vector<double> parse_list(const std::string& text, const std::string& flag, std::size_t count,
                               std::size_t integers, const std::string& expected) {
  std::vector<double> out;
  std::string_view rest(text);
  while (true) {
    const auto comma = rest.find(',');
    const std::string_view item = trim(rest.substr(0, comma));
    double v = 0.0;
    if (!parse_number(item, v))
      throw InvalidParameter(flag, "'" + std::string(item) + "' in '" + text + "' is not a number (expected " +
                                       expected + ")");
    out.push_back(v);
    if (comma == std::string_view::npos) break;
    rest.remove_prefix(comma + 1);
  }
  if (out.size() != count)
    throw InvalidParameter(flag, "expected " + std::to_string(count) + " values (" + expected + "), got " +
                                     std::to_string(out.size()) + " in '" + text + "'");
  for (std::size_t k = 0; k < count; ++k) {
    const bool integer = k >= count - integers;
    if (integer && (out[k] < 1.0 || out[k] != std::floor(out[k]) || out[k] > 1e6))
      throw InvalidParameter(flag, "element divisions must be whole numbers >= 1, got " + num(out[k]) + " in '" +
                                       text + "' (expected " + expected + ")");
    if (!integer && !(out[k] > 0.0))
      throw InvalidParameter(flag, "lengths must be > 0 m, got " + num(out[k]) + " in '" + text + "' (expected " +
                                       expected + ")");
  }
  return out;
}

// ---------------------------------------------------------------- --fix predicates

// One term of --fix: coordinate `axis` compared with `value`.
struct Condition {
  int axis = 0;            // 0 x, 1 y, 2 z
  std::string op;          // <=, >=, ==, <, >
  double value = 0.0;      // m
};

const char* kFixSyntax = "expected terms like x<=0.0, x>=0.114, y==0, z<-0.01 joined by && or ,";

// Splits "x<=0 && y>=0.01, z==0" into terms at "&&" and ",", and each term into
// axis, comparison and number.
std::vector<Condition> parse_fix(const std::string& text) {
  std::vector<std::string_view> terms;
  std::string_view rest(text);
  while (true) {
    const std::size_t amp = rest.find("&&"), comma = rest.find(',');
    const std::size_t cut = std::min(amp, comma);
    terms.push_back(trim(rest.substr(0, cut)));
    if (cut == std::string_view::npos) break;
    rest.remove_prefix(cut + (cut == amp ? 2 : 1));
  }
  std::vector<Condition> out;
  for (std::string_view term : terms) {
    const std::string quoted = "'" + std::string(term) + "' in --fix '" + text + "'";
    if (term.empty()) throw InvalidParameter("--fix", "empty term in '" + text + "' (" + kFixSyntax + ")");
    Condition c;
    const char a = term.front();
    if (a == 'x' || a == 'X') c.axis = 0;
    else if (a == 'y' || a == 'Y') c.axis = 1;
    else if (a == 'z' || a == 'Z') c.axis = 2;
    else throw InvalidParameter("--fix", quoted + " does not start with a coordinate x, y or z (" + kFixSyntax + ")");
    std::string_view r = trim(term.substr(1));
    for (const char* op : {"<=", ">=", "==", "<", ">", "="})
      if (r.substr(0, std::string_view(op).size()) == op) {
        c.op = std::string_view(op) == "=" ? "==" : op;
        r.remove_prefix(std::string_view(op).size());
        break;
      }
    if (c.op.empty())
      throw InvalidParameter("--fix", quoted + " has no comparison <=, >=, ==, < or > (" + kFixSyntax + ")");
    if (!parse_number(r, c.value))
      throw InvalidParameter("--fix", quoted + ": '" + std::string(trim(r)) + "' is not a number (" + kFixSyntax + ")");
    out.push_back(c);
  }
  return out;
}

// Nodes satisfying every condition. Comparisons allow a tolerance of 1e-9 of the mesh
// size, so that "x<=0.0" or "x==0.114" catch nodes whose coordinates carry rounding
// (a mesh written by another tool, 0.1 + 0.014 != 0.114 in binary).
std::vector<Index> select_nodes(const fe::Mesh& mesh, const std::vector<Condition>& conditions) {
  const auto box = mesh.bounding_box();
  const double size = std::max({box[3] - box[0], box[4] - box[1], box[5] - box[2]});
  const double tol = 1e-9 * size;
  std::vector<Index> out;
  for (Index i = 0; i < mesh.num_nodes(); ++i) {
    const double p[3] = {mesh.x[i], mesh.y[i], mesh.z[i]};
    bool ok = true;
    for (const Condition& c : conditions) {
      const double v = p[c.axis];
      if (c.op == "<=") ok = v <= c.value + tol;
      else if (c.op == ">=") ok = v >= c.value - tol;
      else if (c.op == "==") ok = std::abs(v - c.value) <= tol;
      else if (c.op == "<") ok = v < c.value - tol;
      else ok = v > c.value + tol;
      if (!ok) break;
    }
    if (ok) out.push_back(i);
  }
  return out;
}

// ---------------------------------------------------------------- command

struct Options {
  std::string mesh, box, finger, fix, material = "neo-hookean", formulation = "nodal-pressure", axis;
  double E = 0.0, nu = 0.0, rho = 0.0, hourglass = 1.0;
  int modes = 10;
  bool json = false;
  std::string scene, body;
  std::vector<std::string> overrides;
  std::string export_inp, inp_hex_type = "C3D8R", inp_mass = "lumped";
  CLI::Option *mesh_opt = nullptr, *box_opt = nullptr, *finger_opt = nullptr, *E_opt = nullptr, *nu_opt = nullptr,
              *rho_opt = nullptr, *fix_opt = nullptr, *scene_opt = nullptr, *body_opt = nullptr, *set_opt = nullptr;
  std::vector<CLI::Option*> body_flags;  // --material, --element-formulation, --hourglass
};

// The mesh from exactly one of --mesh, --box, --finger, and a description of it.
fe::Mesh build_mesh(const Options& o, std::string& source) {
  const int given = (o.mesh_opt->count() > 0) + (o.box_opt->count() > 0) + (o.finger_opt->count() > 0);
  if (given != 1)
    throw InvalidParameter("--mesh", given == 0 ? "give the body: --mesh FILE (.msh, .inp), --box or --finger"
                                                : "give only one of --mesh, --box and --finger");
  if (o.mesh_opt->count()) {
    source = o.mesh;
    return fe::read_mesh(o.mesh);
  }
  // Generator parameter errors name the generator's field ("lx", "rib_width"); the
  // user typed --box / --finger, so name that.
  auto generated = [](const std::string& flag, auto make) {
    try {
      return make();
    } catch (const InvalidParameter& e) {
      throw InvalidParameter(flag, e.what());
    }
  };
  if (o.box_opt->count()) {
    const auto v = parse_list(o.box, "--box", 6, 3, "lx,ly,lz,nx,ny,nz: box sizes in m and element divisions");
    fe::BoxMeshSpec spec;
    spec.lx = v[0];
    spec.ly = v[1];
    spec.lz = v[2];
    spec.nx = static_cast<int>(v[3]);
    spec.ny = static_cast<int>(v[4]);
    spec.nz = static_cast<int>(v[5]);
    source = "box " + num(v[0], 6) + " x " + num(v[1], 6) + " x " + num(v[2], 6) + " m from the origin, " +
             num(v[3]) + " x " + num(v[4]) + " x " + num(v[5]) + " hex8";
    return generated("--box", [&] { return fe::make_box_mesh(spec); });
  }
  const auto v = parse_list(o.finger, "--finger", 5, 2,
                            "L,a,b,n,m: length, section semi-axes in y and z in m, section and length divisions");
  fe::FingerMeshSpec spec{v[0], v[1], v[2], static_cast<int>(v[3]), static_cast<int>(v[4])};
  source = "finger L = " + num(v[0], 6) + " m along x from x = 0, semi-axes " + num(v[1], 6) + " (y), " +
           num(v[2], 6) + " (z) m, " + num(v[3]) + " x " + num(v[3]) + " x " + num(v[4]) + " hex8";
  return generated("--finger", [&] { return fe::make_finger_mesh(spec); });
}

fe::MaterialParameters material_from(const Options& o) {
  for (const CLI::Option* opt : {o.E_opt, o.nu_opt, o.rho_opt})
    if (!opt->count()) throw InvalidParameter(opt->get_name(), "required (material of the body, SI units)");
  fe::MaterialParameters m;
  try {
    m.model = fe::parse_material_model(o.material);
  } catch (const InvalidParameter&) {
    throw InvalidParameter("--material", "unknown model '" + o.material + "' (expected neo-hookean or linear-elastic)");
  }
  m.youngs_modulus = o.E;
  m.poisson_ratio = o.nu;
  m.density = o.rho;
  try {
    m.validate("material");
  } catch (const InvalidParameter& e) {
    // validate() names material.E / .nu / .rho; the user typed --E / --nu / --rho.
    const std::string& p = e.parameter();
    const std::string flag = "--" + p.substr(p.find('.') + 1);
    const std::string what = e.what();
    throw InvalidParameter(flag, what.substr(what.find(": ") + 2));
  }
  return m;
}

// The body to analyse: a model built here from the flags, or one FE body of a scene
// as SceneRuntime builds it for `cosim run` (the runtime owns that model).
struct ModalBody {
  std::unique_ptr<fe::Model> own;
  std::unique_ptr<SceneRuntime> scene;
  const fe::Model* model = nullptr;
  std::string source;  // what the body is, for the human table
  std::string fix;     // which nodes are constrained
  std::string name;    // the scene body's name ("" for the flag forms)
};

ModalBody body_from_flags(const Options& o) {
  for (const CLI::Option* opt : {o.set_opt, o.body_opt})
    if (opt->count()) throw InvalidParameter(opt->get_name(), "only with --scene");
  if (!o.fix_opt->count())
    throw InvalidParameter("--fix", std::string("required: the clamped nodes, ") + kFixSyntax);
  const std::vector<Condition> conditions = parse_fix(o.fix);  // syntax first: cheap
  const fe::MaterialParameters material = material_from(o);
  fe::TetFormulation formulation;
  try {
    formulation = fe::parse_tet_formulation(o.formulation);
  } catch (const InvalidParameter&) {
    throw InvalidParameter("--element-formulation",
                           "unknown formulation '" + o.formulation + "' (expected nodal-pressure or constant-strain)");
  }
  if (!std::isfinite(o.hourglass) || o.hourglass < 0.0)
    throw InvalidParameter("--hourglass", "stiffness coefficient must be finite and >= 0, got " + num(o.hourglass));

  ModalBody body;
  fe::Mesh mesh = build_mesh(o, body.source);
  bool has_tet = false;
  for (const fe::ElementBlock& b : mesh.blocks) has_tet |= b.type == fe::ElementType::Tet4;
  if (has_tet && formulation == fe::TetFormulation::NodalPressure &&
      material.model == fe::MaterialModel::LinearElastic)
    throw InvalidParameter("--element-formulation",
                           "nodal-pressure tets need --material neo-hookean (use constant-strain for linear-elastic)");
  const std::vector<Index> fixed = select_nodes(mesh, conditions);
  if (fixed.empty()) {
    const auto b = mesh.bounding_box();
    throw InvalidParameter("--fix", "'" + o.fix + "' selects no node (mesh bounding box x " + num(b[0], 6) + ".." +
                                        num(b[3], 6) + ", y " + num(b[1], 6) + ".." + num(b[4], 6) + ", z " +
                                        num(b[2], 6) + ".." + num(b[5], 6) + " m)");
  }
  fe::BlockSettings block;
  block.material = material;
  block.tet_formulation = formulation;
  block.hourglass.stiffness = o.hourglass;
  fe::ModelOptions options;
  options.global_step_estimate = false;  // no time stepping here
  body.own = std::make_unique<fe::Model>(std::move(mesh), std::vector<fe::BlockSettings>{block}, options);
  body.own->fix_nodes(fixed);
  body.own->initialize();
  body.model = body.own.get();
  body.fix = o.fix;
  return body;
}

ModalBody body_from_scene(const Options& o) {
  // The scene is the whole description of the body; a flag beside it would be
  // silently overridden or would silently override, so it is refused.
  std::vector<const CLI::Option*> conflicting = {o.mesh_opt, o.box_opt, o.finger_opt, o.E_opt,
                                                 o.nu_opt,   o.rho_opt, o.fix_opt};
  conflicting.insert(conflicting.end(), o.body_flags.begin(), o.body_flags.end());
  for (const CLI::Option* opt : conflicting)
    if (opt->count())
      throw InvalidParameter(opt->get_name(), "not with --scene: the scene gives the body's mesh, material and "
                                              "constraints (change them with --set fe_bodies.N.KEY=VALUE)");
  const SceneSpec spec = load_scene(o.scene, o.overrides);
  const int index = select_fe_body(spec, o.body, o.scene);
  ModalBody body;
  body.scene = std::make_unique<SceneRuntime>(spec);
  body.model = &body.scene->fe_model(index);
  const FeBodySpec& b = spec.fe_bodies[static_cast<std::size_t>(index)];
  body.name = b.name;
  body.source = "scene " + o.scene + ", body " + b.name + " (" + to_string(b.mesh.kind) + " mesh)";
  for (const NodeSelector& s : b.constraints.fixed) body.fix += (body.fix.empty() ? "" : ", ") + s.text;
  if (!b.constraints.symmetry_planes.empty())
    body.fix += (body.fix.empty() ? "" : ", ") + std::to_string(b.constraints.symmetry_planes.size()) +
                " symmetry plane(s)";
  if (b.attach_to) body.fix += (body.fix.empty() ? "" : ", ") + ("attached to " + b.attach_to->body);
  return body;
}

// Writes the CalculiX deck of --export-inp; errors name that flag.
void export_deck(const Options& o, const fe::Model& model, CalculixDeckOptions deck) {
  try {
    const std::string mesh_file = write_calculix_frequency_deck(model, o.export_inp, deck);
    if (!o.json) std::printf("wrote     %s (CalculiX *FREQUENCY deck) and %s\n", o.export_inp.c_str(), mesh_file.c_str());
  } catch (const fe::Error& e) {
    throw InvalidParameter("--export-inp", e.what());
  }
}

void run(const Options& o) {
  if (o.modes < 1) throw InvalidParameter("--modes", "must be >= 1, got " + std::to_string(o.modes));
  fe::ModalOptions modal;
  if (!o.axis.empty()) {
    if (o.axis == "x" || o.axis == "X") modal.axis = fe::Vec3::UnitX();
    else if (o.axis == "y" || o.axis == "Y") modal.axis = fe::Vec3::UnitY();
    else if (o.axis == "z" || o.axis == "Z") modal.axis = fe::Vec3::UnitZ();
    else throw InvalidParameter("--axis", "expected x, y or z, got '" + o.axis + "'");
  }
  CalculixDeckOptions deck;
  deck.modes = o.modes;
  deck.hex_type = o.inp_hex_type;
  if (deck.hex_type != "C3D8R" && deck.hex_type != "C3D8I" && deck.hex_type != "C3D8")
    throw InvalidParameter("--inp-hex-type", "expected C3D8R, C3D8I or C3D8, got '" + o.inp_hex_type + "'");
  try {
    deck.mass = parse_calculix_mass(o.inp_mass);
  } catch (const InvalidParameter&) {
    throw InvalidParameter("--inp-mass", "expected lumped or consistent, got '" + o.inp_mass + "'");
  }

  const ModalBody body = o.scene_opt->count() ? body_from_scene(o) : body_from_flags(o);
  const fe::Model& model = *body.model;
  const fe::Mesh& mesh = model.mesh();
  bool has_hex = false, has_tet = false;
  for (const fe::ElementBlock& b : mesh.blocks) (b.type == fe::ElementType::Hex8 ? has_hex : has_tet) = true;
  const fe::BlockSettings& block = model.block_settings().front();
  long fixed_nodes = 0;
  for (Index i = 0; i < model.num_nodes(); ++i) fixed_nodes += model.is_prescribed(i) || model.fixed_mask()[i] != 0;

  fe::ModalResult r;
  try {
    r = fe::compute_modes(model, o.modes, modal);
  } catch (const InvalidParameter& e) {
    if (e.parameter() != "count") throw;
    const std::string what = e.what();
    throw InvalidParameter("--modes", what.substr(what.find(": ") + 2));
  }
  if (!o.export_inp.empty()) export_deck(o, model, deck);

  const Index nodes = mesh.num_nodes(), elements = mesh.num_elements();
  const std::string element_type = has_hex && has_tet ? "mixed" : has_hex ? "hex8" : "tet4";
  const fe::MaterialParameters& material = block.material;
  if (o.json) {
    Json j = Json::object();
    j.set("frequencies_hz", Json::array_of(r.frequencies_hz));
    Json::Array kinds, directions;
    for (std::size_t k = 0; k < r.kinds.size(); ++k) {
      kinds.emplace_back(fe::to_string(r.kinds[k]));
      const fe::Vec3& d = r.measures[k].bending_direction;
      directions.push_back(r.kinds[k] == fe::ModeKind::Bending ? Json(Json::Array{d.x(), d.y(), d.z()}) : Json());
    }
    j.set("kinds", Json(std::move(kinds)));
    j.set("angular_frequencies", Json::array_of(r.angular_frequencies));
    j.set("bending_directions", Json(std::move(directions)));
    j.set("nodes", nodes);
    j.set("elements", elements);
    j.set("fixed_nodes", fixed_nodes);
    j.set("free_dofs", static_cast<long>(r.free_dofs));
    j.set("element_type", element_type);
    j.set("tet_formulation", has_tet ? Json(fe::to_string(block.tet_formulation)) : Json());
    j.set("material", fe::to_string(material.model));
    j.set("E", material.youngs_modulus);
    j.set("nu", material.poisson_ratio);
    j.set("rho", material.density);
    j.set("mass", model.total_mass());
    j.set("axis", Json(Json::Array{r.axis.x(), r.axis.y(), r.axis.z()}));
    j.set("rigid_modes", r.rigid_modes);
    j.set("body", body.name.empty() ? Json() : Json(body.name));
    j.set("export_inp", o.export_inp.empty() ? Json() : Json(o.export_inp));
    std::printf("%s\n", j.dump().c_str());
    return;
  }
  std::printf("mesh      %s (%d nodes, %d %s elements)\n", body.source.c_str(), static_cast<int>(nodes),
              static_cast<int>(elements), element_type.c_str());
  std::printf("material  %s, E = %s Pa, nu = %s, rho = %s kg/m^3; mass %s kg\n", fe::to_string(material.model),
              num(material.youngs_modulus, 6).c_str(), num(material.poisson_ratio, 6).c_str(),
              num(material.density, 6).c_str(), num(model.total_mass(), 6).c_str());
  std::printf("fixed     %ld nodes (%s), %ld free DOFs; long axis (%.3f, %.3f, %.3f)\n", fixed_nodes,
              body.fix.empty() ? "none" : body.fix.c_str(), static_cast<long>(r.free_dofs), r.axis.x(), r.axis.y(),
              r.axis.z());
  std::printf("%4s %14s %14s  %-10s %s\n", "mode", "f (Hz)", "w (rad/s)", "kind", "bending direction");
  for (std::size_t k = 0; k < r.kinds.size(); ++k) {
    const fe::Vec3& d = r.measures[k].bending_direction;
    char dir[64] = "";
    if (r.kinds[k] == fe::ModeKind::Bending) std::snprintf(dir, sizeof dir, "(%.3f, %.3f, %.3f)", d.x(), d.y(), d.z());
    std::printf("%4zu %14.6g %14.6g  %-10s %s\n", k + 1, r.frequencies_hz[k], r.angular_frequencies[k],
                fe::to_string(r.kinds[k]), dir);
  }
}

}  // namespace

void register_modal_command(CLI::App& app) {
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "modal",
      "Natural frequencies and mode kinds (bending, torsion, elongation) of a clamped body, with the "
      "explicit solver's own elements and lumped mass (shift-invert Lanczos).");
  cmd->footer(
      "Units: SI (m, Pa, kg/m^3); output f in Hz, w in rad/s. The body is one of\n"
      "  --mesh FILE                 Gmsh 4.1 .msh or Abaqus/CalculiX .inp (hex8, tet4)\n"
      "  --box lx,ly,lz,nx,ny,nz     box [0,lx] x [0,ly] x [0,lz] of nx x ny x nz hexes\n"
      "  --finger L,a,b,n,m          finger along +x from x = 0, elliptical section with\n"
      "                              semi-axes a (y) and b (z), n x n x m hexes\n"
      "--fix selects the clamped nodes (all three components fixed) by coordinates: terms\n"
      "x<=0.0, x>=0.114, y==0, z<-0.01 joined by && or , (tolerance 1e-9 of the mesh size).\n"
      "Or --scene SCENE [--set k=v ...] [--body NAME]: an FE body of a scene file exactly as\n"
      "`cosim run` builds it (mesh, elements, material, hourglass, fixed, symmetry and attached\n"
      "nodes, point masses); --body may be left out when the scene has one FE body.\n"
      "--export-inp DECK.inp writes a CalculiX *FREQUENCY deck of the same body (and\n"
      "DECK_mesh.inp); --inp-mass lumped gives ccx our diagonal mass as MASS elements,\n"
      "consistent its own; tools/ccx_modal_check.sh runs ccx and compares.\n"
      "The stiffness is the tangent at the undeformed state (Neo-Hookean and linear elastic\n"
      "coincide there); --hourglass scales the hexes' FB hourglass stiffness as in the explicit\n"
      "runs. Kinds come from slicing the body along its long axis (--axis to override).\n"
      "Examples:\n"
      "  cosim modal --box 0.1,0.01,0.01,40,4,4 --E 6.1e6 --nu 0.49 --rho 1000 --fix \"x<=0\" --modes 8\n"
      "  cosim modal --finger 0.114,0.0076,0.012,5,29 --E 6.1e6 --nu 0.49 --rho 1000 --fix \"x==0\" --json\n"
      "  cosim modal --scene scenes/finger_modal_8in.yaml --body finger --modes 10");
  o->mesh_opt = cmd->add_option("--mesh", o->mesh, "Mesh file (.msh Gmsh 4.1 ASCII, .inp Abaqus/CalculiX)");
  o->box_opt = cmd->add_option("--box", o->box, "Generated box lx,ly,lz,nx,ny,nz (m, divisions)");
  o->finger_opt = cmd->add_option("--finger", o->finger, "Generated finger L,a,b,n,m (m, divisions)");
  o->E_opt = cmd->add_option("--E", o->E, "Young's modulus in Pa (> 0)");
  o->nu_opt = cmd->add_option("--nu", o->nu, "Poisson's ratio (-1 < nu < 0.5)");
  o->rho_opt = cmd->add_option("--rho", o->rho, "Density in kg/m^3 (> 0)");
  o->fix_opt = cmd->add_option("--fix", o->fix, "Clamped nodes, e.g. \"x<=0.0\" or \"x==0 && y>=0\"");
  cmd->add_option("--modes", o->modes, "Number of modes (default 10)");
  o->body_flags.push_back(cmd->add_option("--material", o->material, "neo-hookean (default) or linear-elastic"));
  o->body_flags.push_back(cmd->add_option("--element-formulation", o->formulation,
                                          "Tets: nodal-pressure (default, Bonet & Burton) or constant-strain"));
  o->body_flags.push_back(
      cmd->add_option("--hourglass", o->hourglass, "Hex hourglass stiffness coefficient (default 1.0, >= 0)"));
  o->scene_opt = cmd->add_option("--scene", o->scene, "Scene file (YAML): analyse one of its FE bodies");
  o->set_opt = cmd->add_option("--set", o->overrides, "With --scene: override a scene key, dotted.key=value (repeatable)")
                   ->allow_extra_args(false);
  o->body_opt = cmd->add_option("--body", o->body, "With --scene: the FE body's name (default: the only one)");
  cmd->add_option("--export-inp", o->export_inp, "Also write a CalculiX *FREQUENCY deck of the body (.inp)");
  cmd->add_option("--inp-hex-type", o->inp_hex_type, "Hex element type in the deck: C3D8R (default), C3D8I, C3D8");
  cmd->add_option("--inp-mass", o->inp_mass, "Mass in the deck: lumped (default, ours) or consistent (ccx's)");
  cmd->add_option("--axis", o->axis, "Long axis for the mode kinds: x, y or z (default: from the node cloud)");
  cmd->add_flag("--json", o->json, "Print only JSON on stdout");
  cmd->callback([o] { run(*o); });
}

}  // namespace cosim::app
