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
#include "src/commands.hpp"
#include "src/json.hpp"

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
  CLI::Option *mesh_opt = nullptr, *box_opt = nullptr, *finger_opt = nullptr, *E_opt = nullptr, *nu_opt = nullptr,
              *rho_opt = nullptr, *fix_opt = nullptr;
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

void run(const Options& o) {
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
  if (o.modes < 1) throw InvalidParameter("--modes", "must be >= 1, got " + std::to_string(o.modes));
  fe::ModalOptions modal;
  if (!o.axis.empty()) {
    if (o.axis == "x" || o.axis == "X") modal.axis = fe::Vec3::UnitX();
    else if (o.axis == "y" || o.axis == "Y") modal.axis = fe::Vec3::UnitY();
    else if (o.axis == "z" || o.axis == "Z") modal.axis = fe::Vec3::UnitZ();
    else throw InvalidParameter("--axis", "expected x, y or z, got '" + o.axis + "'");
  }

  std::string source;
  fe::Mesh mesh = build_mesh(o, source);
  bool has_hex = false, has_tet = false;
  for (const fe::ElementBlock& b : mesh.blocks) (b.type == fe::ElementType::Hex8 ? has_hex : has_tet) = true;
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
  const Index nodes = mesh.num_nodes(), elements = mesh.num_elements();

  fe::BlockSettings block;
  block.material = material;
  block.tet_formulation = formulation;
  block.hourglass.stiffness = o.hourglass;
  fe::ModelOptions options;
  options.global_step_estimate = false;  // no time stepping here
  fe::Model model(std::move(mesh), {block}, options);
  model.fix_nodes(fixed);
  model.initialize();
  fe::ModalResult r;
  try {
    r = fe::compute_modes(model, o.modes, modal);
  } catch (const InvalidParameter& e) {
    if (e.parameter() != "count") throw;
    const std::string what = e.what();
    throw InvalidParameter("--modes", what.substr(what.find(": ") + 2));
  }

  const std::string element_type = has_hex && has_tet ? "mixed" : has_hex ? "hex8" : "tet4";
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
    j.set("fixed_nodes", static_cast<long>(fixed.size()));
    j.set("free_dofs", static_cast<long>(r.free_dofs));
    j.set("element_type", element_type);
    j.set("tet_formulation", has_tet ? Json(fe::to_string(formulation)) : Json());
    j.set("material", fe::to_string(material.model));
    j.set("mass", model.total_mass());
    j.set("axis", Json(Json::Array{r.axis.x(), r.axis.y(), r.axis.z()}));
    j.set("rigid_modes", r.rigid_modes);
    std::printf("%s\n", j.dump().c_str());
    return;
  }
  std::printf("mesh      %s (%d nodes, %d %s elements)\n", source.c_str(), static_cast<int>(nodes),
              static_cast<int>(elements), element_type.c_str());
  std::printf("material  %s, E = %s Pa, nu = %s, rho = %s kg/m^3; mass %s kg\n", fe::to_string(material.model),
              num(material.youngs_modulus, 6).c_str(), num(material.poisson_ratio, 6).c_str(),
              num(material.density, 6).c_str(), num(model.total_mass(), 6).c_str());
  std::printf("fixed     %zu nodes (%s), %ld free DOFs; long axis (%.3f, %.3f, %.3f)\n", fixed.size(), o.fix.c_str(),
              static_cast<long>(r.free_dofs), r.axis.x(), r.axis.y(), r.axis.z());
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
      "The stiffness is the tangent at the undeformed state (Neo-Hookean and linear elastic\n"
      "coincide there); --hourglass scales the hexes' FB hourglass stiffness as in the explicit\n"
      "runs. Kinds come from slicing the body along its long axis (--axis to override).\n"
      "Examples:\n"
      "  cosim modal --box 0.1,0.01,0.01,40,4,4 --E 6.1e6 --nu 0.49 --rho 1000 --fix \"x<=0\" --modes 8\n"
      "  cosim modal --finger 0.114,0.0076,0.012,5,29 --E 6.1e6 --nu 0.49 --rho 1000 --fix \"x==0\" --json");
  o->mesh_opt = cmd->add_option("--mesh", o->mesh, "Mesh file (.msh Gmsh 4.1 ASCII, .inp Abaqus/CalculiX)");
  o->box_opt = cmd->add_option("--box", o->box, "Generated box lx,ly,lz,nx,ny,nz (m, divisions)");
  o->finger_opt = cmd->add_option("--finger", o->finger, "Generated finger L,a,b,n,m (m, divisions)");
  o->E_opt = cmd->add_option("--E", o->E, "Young's modulus in Pa (> 0)");
  o->nu_opt = cmd->add_option("--nu", o->nu, "Poisson's ratio (-1 < nu < 0.5)");
  o->rho_opt = cmd->add_option("--rho", o->rho, "Density in kg/m^3 (> 0)");
  o->fix_opt = cmd->add_option("--fix", o->fix, "Clamped nodes, e.g. \"x<=0.0\" or \"x==0 && y>=0\"");
  cmd->add_option("--modes", o->modes, "Number of modes (default 10)");
  cmd->add_option("--material", o->material, "neo-hookean (default) or linear-elastic");
  cmd->add_option("--element-formulation", o->formulation,
                  "Tets: nodal-pressure (default, Bonet & Burton) or constant-strain");
  cmd->add_option("--hourglass", o->hourglass, "Hex hourglass stiffness coefficient (default 1.0, >= 0)");
  cmd->add_option("--axis", o->axis, "Long axis for the mode kinds: x, y or z (default: from the node cloud)");
  cmd->add_flag("--json", o->json, "Print only JSON on stdout");
  cmd->callback([o] { run(*o); });
}

}  // namespace cosim::app
