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
//
// The study is src/studies/modal.hpp; this file declares the flags, parses the
// --box / --finger lists, fills the study's options and prints text or JSON.
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "fe/error.hpp"
#include "fe/modal.hpp"
#include "src/cli/commands.hpp"
#include "src/cli/study_flags.hpp"
#include "src/common/json.hpp"
#include "src/common/text.hpp"
#include "src/scene/selectors.hpp"
#include "src/studies/modal.hpp"

namespace cosim::app {
namespace {

using fe::InvalidParameter;

std::string num(double v, int digits = 10) { return format_number(v, digits); }

// "v1,v2,...": exactly `count` numbers; the last `integers` of them must be whole
// numbers >= 1 (element divisions), the others finite and > 0 (lengths in m).
std::vector<double> parse_list(const std::string& text, const std::string& flag, std::size_t count,
                               std::size_t integers, const std::string& expected) {
  std::vector<double> out;
  for (const std::string& item : split(text, ',')) {
    const std::optional<double> v = parse_number(item);
    if (!v)
      throw InvalidParameter(flag,
                             "'" + trim(item) + "' in '" + text + "' is not a number (expected " + expected + ")");
    out.push_back(*v);
  }
  if (out.size() != count)
    throw InvalidParameter(flag, "expected " + std::to_string(count) + " values (" + expected + "), got " +
                                     std::to_string(out.size()) + " in '" + text + "'");
  for (std::size_t k = 0; k < count; ++k) {
    const bool integer = k >= count - integers;
    if (integer && (out[k] < 1.0 || out[k] != std::floor(out[k]) || out[k] > 1e6))
      throw InvalidParameter(flag, "element divisions must be whole numbers >= 1, got " + num(out[k]) + " in '" + text +
                                       "' (expected " + expected + ")");
    if (!integer && !(out[k] > 0.0))
      throw InvalidParameter(
          flag, "lengths must be > 0 m, got " + num(out[k]) + " in '" + text + "' (expected " + expected + ")");
  }
  return out;
}

struct Options {
  ModalStudyOptions study;
  std::string box, finger;
  bool json = false;
  CLI::Option *mesh_opt = nullptr, *box_opt = nullptr, *finger_opt = nullptr, *E_opt = nullptr, *nu_opt = nullptr,
              *rho_opt = nullptr, *fix_opt = nullptr, *scene_opt = nullptr, *body_opt = nullptr, *set_opt = nullptr;
  std::vector<CLI::Option*> body_flags;  // --material, --element-formulation, --hourglass
};

// The study's options from the flags; flags that do not fit the chosen form are refused.
ModalStudyOptions study_options(const Options& o) {
  ModalStudyOptions s = o.study;
  if (o.scene_opt->count()) {
    // The scene is the whole description of the body; a flag beside it would be
    // silently overridden or would silently override, so it is refused.
    std::vector<const CLI::Option*> conflicting = {o.mesh_opt, o.box_opt, o.finger_opt, o.E_opt,
                                                   o.nu_opt,   o.rho_opt, o.fix_opt};
    conflicting.insert(conflicting.end(), o.body_flags.begin(), o.body_flags.end());
    for (const CLI::Option* opt : conflicting)
      if (opt->count())
        throw InvalidParameter(opt->get_name(),
                               "not with --scene: the scene gives the body's mesh, material and "
                               "constraints (change them with --set fe_bodies.N.KEY=VALUE)");
    return s;
  }
  for (const CLI::Option* opt : {o.set_opt, o.body_opt})
    if (opt->count()) throw InvalidParameter(opt->get_name(), "only with --scene");
  const int given = (o.mesh_opt->count() > 0) + (o.box_opt->count() > 0) + (o.finger_opt->count() > 0);
  if (given != 1)
    throw InvalidParameter("--mesh", given == 0 ? "give the body: --mesh FILE (.msh, .inp), --box or --finger"
                                                : "give only one of --mesh, --box and --finger");
  if (!o.fix_opt->count())
    throw InvalidParameter("--fix", std::string("required: the clamped nodes, ") + kNodeSelectorSyntax);
  with_flag_names([&] { return parse_fix_selector(s.fix); });  // syntax first: cheap
  for (const CLI::Option* opt : {o.E_opt, o.nu_opt, o.rho_opt})
    if (!opt->count()) throw InvalidParameter(opt->get_name(), "required (material of the body, SI units)");
  if (o.box_opt->count()) {
    const auto v = parse_list(o.box, "--box", 6, 3, "lx,ly,lz,nx,ny,nz: box sizes in m and element divisions");
    fe::BoxMeshSpec box;
    box.lx = v[0];
    box.ly = v[1];
    box.lz = v[2];
    box.nx = static_cast<int>(v[3]);
    box.ny = static_cast<int>(v[4]);
    box.nz = static_cast<int>(v[5]);
    s.box = box;
  }
  if (o.finger_opt->count()) {
    const auto v = parse_list(o.finger, "--finger", 5, 2,
                              "L,a,b,n,m: length, section semi-axes in y and z in m, section and length divisions");
    s.finger = fe::FingerMeshSpec{v[0], v[1], v[2], static_cast<int>(v[3]), static_cast<int>(v[4])};
  }
  return s;
}

void print_json(const ModalStudyResult& r, const std::string& export_inp) {
  const fe::ModalResult& m = r.modes;
  Json j = Json::object();
  j.set("frequencies_hz", Json::array_of(m.frequencies_hz));
  Json::Array kinds, directions;
  for (std::size_t k = 0; k < m.kinds.size(); ++k) {
    kinds.emplace_back(fe::to_string(m.kinds[k]));
    const fe::Vec3& d = m.measures[k].bending_direction;
    directions.push_back(m.kinds[k] == fe::ModeKind::Bending ? Json(Json::Array{d.x(), d.y(), d.z()}) : Json());
  }
  j.set("kinds", Json(std::move(kinds)));
  j.set("angular_frequencies", Json::array_of(m.angular_frequencies));
  j.set("bending_directions", Json(std::move(directions)));
  j.set("nodes", r.nodes);
  j.set("elements", r.elements);
  j.set("fixed_nodes", r.fixed_nodes);
  j.set("free_dofs", static_cast<long>(m.free_dofs));
  j.set("element_type", r.element_type);
  j.set("tet_formulation", r.tet_formulation ? Json(fe::to_string(*r.tet_formulation)) : Json());
  j.set("material", fe::to_string(r.material.model));
  j.set("E", r.material.small_strain_youngs_modulus());
  j.set("nu", r.material.poisson_ratio);
  j.set("rho", r.material.density);
  j.set("mass", r.mass);
  j.set("axis", Json(Json::Array{m.axis.x(), m.axis.y(), m.axis.z()}));
  j.set("rigid_modes", m.rigid_modes);
  j.set("body", r.body.empty() ? Json() : Json(r.body));
  j.set("export_inp", export_inp.empty() ? Json() : Json(export_inp));
  std::printf("%s\n", j.dump().c_str());
}

void print_table(const ModalStudyResult& r) {
  const fe::ModalResult& m = r.modes;
  const fe::MaterialParameters& material = r.material;
  std::printf("mesh      %s (%d nodes, %d %s elements)\n", r.source.c_str(), static_cast<int>(r.nodes),
              static_cast<int>(r.elements), r.element_type.c_str());
  std::printf("material  %s, E = %s Pa, nu = %s, rho = %s kg/m^3; mass %s kg\n", fe::to_string(material.model),
              num(material.small_strain_youngs_modulus(), 6).c_str(),
              num(material.small_strain_poisson_ratio(), 6).c_str(), num(material.density, 6).c_str(),
              num(r.mass, 6).c_str());
  std::printf("fixed     %ld nodes (%s), %ld free DOFs; long axis (%.3f, %.3f, %.3f)\n", r.fixed_nodes,
              r.fix.empty() ? "none" : r.fix.c_str(), static_cast<long>(m.free_dofs), m.axis.x(), m.axis.y(),
              m.axis.z());
  std::printf("%4s %14s %14s  %-10s %s\n", "mode", "f (Hz)", "w (rad/s)", "kind", "bending direction");
  for (std::size_t k = 0; k < m.kinds.size(); ++k) {
    const fe::Vec3& d = m.measures[k].bending_direction;
    char dir[64] = "";
    if (m.kinds[k] == fe::ModeKind::Bending) std::snprintf(dir, sizeof dir, "(%.3f, %.3f, %.3f)", d.x(), d.y(), d.z());
    std::printf("%4zu %14.6g %14.6g  %-10s %s\n", k + 1, m.frequencies_hz[k], m.angular_frequencies[k],
                fe::to_string(m.kinds[k]), dir);
  }
}

void run(const Options& o) {
  const ModalStudyOptions options = study_options(o);
  const ModalStudyResult r = with_flag_names([&] { return run_modal_study(options); });
  if (!options.export_inp.empty() && !o.json)
    std::printf("wrote     %s (CalculiX *FREQUENCY deck) and %s\n", options.export_inp.c_str(),
                r.exported_mesh.c_str());
  if (o.json)
    print_json(r, options.export_inp);
  else
    print_table(r);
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
  o->mesh_opt = cmd->add_option("--mesh", o->study.mesh, "Mesh file (.msh Gmsh 4.1 ASCII, .inp Abaqus/CalculiX)");
  o->box_opt = cmd->add_option("--box", o->box, "Generated box lx,ly,lz,nx,ny,nz (m, divisions)");
  o->finger_opt = cmd->add_option("--finger", o->finger, "Generated finger L,a,b,n,m (m, divisions)");
  o->E_opt = cmd->add_option("--E", o->study.E, "Young's modulus in Pa (> 0)");
  o->nu_opt = cmd->add_option("--nu", o->study.nu, "Poisson's ratio (-1 < nu < 0.5)");
  o->rho_opt = cmd->add_option("--rho", o->study.rho, "Density in kg/m^3 (> 0)");
  o->fix_opt = cmd->add_option("--fix", o->study.fix, "Clamped nodes, e.g. \"x<=0.0\" or \"x==0 && y>=0\"");
  cmd->add_option("--modes", o->study.modes, "Number of modes (default 10)");
  o->body_flags.push_back(cmd->add_option("--material", o->study.material, "neo-hookean (default) or linear-elastic"));
  o->body_flags.push_back(cmd->add_option("--element-formulation", o->study.element_formulation,
                                          "Tets: nodal-pressure (default, Bonet & Burton) or constant-strain"));
  o->body_flags.push_back(
      cmd->add_option("--hourglass", o->study.hourglass, "Hex hourglass stiffness coefficient (default 1.0, >= 0)"));
  o->scene_opt = cmd->add_option("--scene", o->study.scene, "Scene file (YAML): analyse one of its FE bodies");
  o->set_opt =
      cmd->add_option("--set", o->study.overrides, "With --scene: override a scene key, dotted.key=value (repeatable)")
          ->allow_extra_args(false);
  o->body_opt = cmd->add_option("--body", o->study.body, "With --scene: the FE body's name (default: the only one)");
  cmd->add_option("--export-inp", o->study.export_inp, "Also write a CalculiX *FREQUENCY deck of the body (.inp)");
  cmd->add_option("--inp-hex-type", o->study.inp_hex_type,
                  "Hex element type in the deck: C3D8R (default), C3D8I, C3D8");
  cmd->add_option("--inp-mass", o->study.inp_mass, "Mass in the deck: lumped (default, ours) or consistent (ccx's)");
  cmd->add_option("--axis", o->study.axis, "Long axis for the mode kinds: x, y or z (default: from the node cloud)");
  cmd->add_flag("--json", o->json, "Print only JSON on stdout");
  cmd->callback([o] { run(*o); });
}

}  // namespace cosim::app
