// blankflat: the command line. It parses options, calls the stages and reports; the work is
// in the libraries (cad, mesh, flatten, export) and in pipeline.cpp / batch.cpp.

#include <fmt/core.h>
#include <signal.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <new>
#include <nlohmann/json.hpp>

#include "assembly.hpp"
#include "batch.hpp"
#include "cad/isolated_read.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/memory_policy.hpp"
#include "forming/material.hpp"
#include "info_text.hpp"
#include "mesh/file_kinds.hpp"
#include "nest_command.hpp"
#include "numerics/openmp_regions.hpp"
#include "pipeline.hpp"

namespace {

namespace fs = std::filesystem;
using namespace blankflat;
using nlohmann::json;

constexpr const char* kPartGroup = "Part options";
constexpr const char* kVersion = BLANKFLAT_VERSION;

// Exit codes (documented in --help and the README).
constexpr int kExitOk = 0;
constexpr int kExitFailed = 1;
constexpr int kExitUsage = 2;
constexpr int kExitInterrupted = 130;  // 128 + SIGINT, as shells report a Ctrl-C

// Ctrl-C or SIGTERM during flatten or info: stop at once, leaving no partial file (outputs are
// written under temporary names; the one being written is removed). A reader process dies
// with this one.
extern "C" void stop_at_once(int) {
  if (const char* temporary = temporary_in_progress()) unlink(temporary);
  constexpr char kMessage[] = "blankflat: interrupted\n";
  [[maybe_unused]] const ssize_t n = write(STDERR_FILENO, kMessage, sizeof kMessage - 1);
  _exit(kExitInterrupted);
}

void stop_at_once_on_interrupt() {
  struct sigaction action {};
  action.sa_handler = stop_at_once;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

std::vector<int> parse_index_list(const std::string& text, const char* option) {
  std::vector<int> indices;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    try {
      const size_t dash = item.find('-', 1);
      if (dash == std::string::npos) {
        indices.push_back(std::stoi(item));
      } else {
        const int first = std::stoi(item.substr(0, dash));
        const int last = std::stoi(item.substr(dash + 1));
        if (last < first) throw std::invalid_argument("descending range");
        for (int i = first; i <= last; ++i) indices.push_back(i);
      }
    } catch (const std::logic_error&) {
      throw Error(fmt::format("{} '{}' is not a list of indices: write e.g. 0,2,5-7", option, text),
                  ErrorCode::bad_option);
    }
  }
  return indices;
}

// A number check whose message names the range as the help does, and never prints the
// largest double: "> 0", ">= 0", "in [0, 0.499]".
CLI::Validator number(double lowest, bool lowest_allowed, double highest,
                      const std::string& range) {
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        double value = 0.0;
        size_t used = 0;
        try {
          value = std::stod(text, &used);
        } catch (const std::logic_error&) {
          used = 0;
        }
        if (used == 0 || used != text.size()) return "'" + text + "' is not a number";
        const bool low_ok = lowest_allowed ? value >= lowest : value > lowest;
        return low_ok && value <= highest
                   ? std::string()
                   : "'" + text + "' is out of range: give a number " + range;
      },
      range);
}
// An output folder: made when missing, never a file that is there.
const CLI::Validator kOutputFolder(
    [](std::string& text) -> std::string {
      std::error_code ec;
      if (!fs::exists(text, ec) || fs::is_directory(text, ec)) return "";
      return "'" + text + "' is a file, not a folder: give a folder for the outputs (it is made " +
             "when missing)";
    },
    "FOLDER", "output folder");

const CLI::Validator kPositive = number(0.0, false, INFINITY, "> 0");
const CLI::Validator kNonNegative = number(0.0, true, INFINITY, ">= 0");

// Raw text of the options whose parsing needs more than CLI11's converters.
struct RawPartOptions {
  std::string thickness = "auto";
  std::string faces;
  std::string bodies;
  std::string cut_edges;
  std::string method = "default";
  std::string material;
  std::string holes = "auto";
  std::string dxf_version = "R2000";
  std::string orient = "min-rect";
  std::string side = "neutral";
  std::string forms = "stretch";
  std::string k_factor;
  std::string k_factor_table;
  std::vector<double> rolling_direction;
  std::string bend_lines = "center";
  std::string layers = "blankflat";
  bool exact_corners = false;
};

void add_part_options(CLI::App* command, app::PartOptions& o, RawPartOptions& raw) {
  auto add = [&](const std::string& name, auto& value, const std::string& help) {
    return command->add_option(name, value, help)->capture_default_str()->group(kPartGroup);
  };
  // Reading and tessellation
  add("--faces", raw.faces,
      "CAD faces to use, by the index 'blankflat info' lists (e.g. 0,2,5-7); default all");
  add("--bodies", raw.bodies,
      "bodies to use, by the index 'blankflat info' lists (e.g. 1,3,5-7) or by product name "
      "(e.g. \"Angle bracket\",Channel); all-sheets (the default): every sheet-metal body and "
      "surface, the solids that are no sheet metal left out");
  add("--deflection", o.cad.chordal_deflection, "chordal deflection of the tessellation, mm")
      ->check(kPositive);
  add("--angular-deflection", o.cad.angular_deflection,
      "angular deflection of the tessellation, radians")
      ->check(kPositive);
  add("--max-edge", o.cad.max_edge_length,
      "longest triangle edge, mm (0: 1/40 of the part's size, and no points inside faces that "
      "develop exactly; <0: off)");
  add("--sewing-tolerance", o.cad.sewing_tolerance,
      "faces closer than this are sewn into one sheet, mm")
      ->check(kPositive);
  add("--thickness", raw.thickness, "sheet thickness in mm, or auto (detected on solids)");
  add("--k-factor", raw.k_factor,
      "K-factor: the neutral layer lies K*t from the inside of each bend (default 0.5), or din6935 "
      "(DIN's k = 0.65 + 0.5 log10(R/t) below R/t 5, else 1, in units of t/2: K = k/2)");
  add("--k-factor-table", raw.k_factor_table,
      "CSV file of rows r_over_t,K: each bend's K, linear between rows");
  add("--side", raw.side, "surface of a sheet-metal solid to develop")
      ->check(CLI::IsMember({"neutral", "inner", "outer"}));
  add("--forms", raw.forms,
      "formed features standing inside one flat face (embosses, beads): stretch them flat into "
      "their foot, or outline them (left out of the blank, formed after cutting); either way "
      "their foot is drawn on layer FORMS")
      ->check(CLI::IsMember({"stretch", "outline"}));
  add("--max-triangles", o.max_triangles, "refuse parts that tessellate into more triangles")
      ->check(kPositive);
  add("--max-strain", o.max_strain_percent,
      "refuse parts whose flat pattern strains the sheet by more than this rms, "
      "percent (0: no limit)")
      ->check(kNonNegative);
  add("--read-timeout", o.reading.timeout_seconds,
      "seconds a STEP/IGES file may take to read and tessellate (0: none)")
      ->check(kNonNegative);
  // Sheet preparation
  add("--holes", raw.holes,
      "fill holes for the solve (pierced after forming), keep them open, or auto: keep them in "
      "a sheet-metal solid, fill them in a surface")
      ->check(CLI::IsMember({"auto", "fill", "keep"}));
  add("--gap-tolerance", o.sheet.gap_tolerance, "cracks narrower than this are stitched, mm")
      ->check(kNonNegative);
  add("--cut-edges", raw.cut_edges, "CAD edges to cut a closed sheet open along (e.g. 4,9)");
  // Flattening
  add("--method", raw.method,
      "flattening method: blankflat's default, the paper's own choices, or onestep: the blank of "
      "a drawn part by one-step inverse forming (needs --material)")
      ->check(CLI::IsMember({"default", "paper", "onestep"}));
  add("--material", raw.material,
      "--method onestep: the sheet's grade (DC04, DC06, HC340LA, DP600, AA5182-O, AA6016-T4, "
      "1.4301) or a material card FILE.json");
  add("--restraint", o.flatten.restraint,
      "--method onestep: draw-in restraint of a blank holder on the part's free edges, N/mm")
      ->check(kNonNegative);
  add("--flc-margin", o.forming_limits.margin,
      "--method onestep: the marginal zone lies this far (major true strain) below the forming "
      "limit curve")
      ->check(number(0.0, true, 0.5, "in [0, 0.5]"));
  add("--poisson", o.flatten.poisson, "Poisson ratio")
      ->check(number(0.0, true, 0.499, "in [0, 0.499]"));
  add("--youngs-modulus", o.flatten.youngs_modulus, "Young's modulus E, N/mm^2")->check(kPositive);
  add("--relaxation", o.flatten.relaxation,
      "relaxation factor omega of each release step, in (0, 1] (<0: the method's: 1, or 0.7 "
      "with --method paper)")
      ->check(CLI::Validator(
          [](std::string& text) -> std::string {
            std::string copy = text;
            const std::string not_a_number = number(-INFINITY, false, INFINITY, "")(copy);
            if (!not_a_number.empty()) return not_a_number;
            const double value = std::stod(text);
            return value < 0.0 || (value > 0.0 && value <= 1.0)
                       ? std::string()
                       : "must be in (0, 1], or < 0 for the method's";
          },
          "", "relaxation"));
  add("--displacement-tolerance", o.flatten.displacement_tolerance,
      "convergence: displacement norm, mm (<0: method's)");
  add("--force-tolerance", o.flatten.force_tolerance,
      "convergence: internal force norm, N (<0: method's)");
  add("--max-iterations", o.flatten.max_iterations, "cap on the release's iterations")
      ->check(kPositive);
  // Output
  add("--tolerance", o.contours.tolerance, "chordal tolerance of the written contours, mm")
      ->check(kPositive);
  add("--dxf-version", raw.dxf_version, "DXF flavour: R2000 (LWPOLYLINE) or R12 (POLYLINE)")
      ->check(CLI::IsMember({"R2000", "R12"}, CLI::ignore_case));
  add("--orient", raw.orient,
      "blank rotation: min-rect (long side on X), keep (as the flattening laid it, unrotated), or "
      "direction")
      ->check(CLI::IsMember({"min-rect", "keep", "direction"}));
  add("--rolling-direction", raw.rolling_direction,
      "3D direction X Y Z (or X,Y,Z) laid along X (implies --orient direction)")
      ->expected(3)
      ->delimiter(',');
  add("--gap", o.orient.gap, "space between blanks of one part, mm")->check(kNonNegative);
  add("--bend-lines", raw.bend_lines,
      "bend lines to draw: one centre line per bend (layers BEND_UP, BEND_DOWN), the "
      "two tangent lines (BEND_TANGENT), both, or none")
      ->check(CLI::IsMember({"center", "tangent", "both", "none"}));
  std::string roles;
  for (int r = 0; r < kLayerRoles; ++r)
    roles += std::string(r == 0 ? "" : ", ") + role_name(static_cast<LayerRole>(r));
  add("--layers", raw.layers,
      "DXF layer names: blankflat, inventor (IV_OUTER_PROFILE, IV_BEND, ...), or a JSON file "
      "mapping roles (" +
          roles + ") to names or {\"name\", \"color\"}");
  add("--density", o.density,
      "material density in kg/m^3 for the cut list's mass (e.g. 7850 for steel; 0: no mass)")
      ->check(kNonNegative);
  command
      ->add_flag("--notes", o.dxf.notes,
                 "add part name, thickness and area on DXF layer NOTES, and a label "
                 "per bend (e.g. UP 90° R2.5) on BEND_NOTES")
      ->group(kPartGroup);
  command
      ->add_flag("--face-lines", o.dxf.content.face_lines,
                 "also draw CAD face boundaries that are not bends, "
                 "on layer FACE_LINES")
      ->group(kPartGroup);
  command
      ->add_flag("--center-marks", o.dxf.content.center_marks,
                 "draw a cross at each round hole's centre, on "
                 "layer CENTER_MARKS")
      ->group(kPartGroup);
  command
      ->add_flag("--exact-corners", raw.exact_corners,
                 "cut a corner where two bends meet without a relief as its exact development "
                 "(a slit between the bends' ends) instead of as the flange ends meet")
      ->group(kPartGroup);
  command->add_flag("--flat-mesh", o.flat_mesh, "also write <stem>.flat.obj and .flat.ply")
      ->group(kPartGroup);
  command
      ->add_flag("--strain-map", o.strain_map,
                 "also write <stem>.strain.svg (with --method onestep: the thinning)")
      ->group(kPartGroup);
  command
      ->add_flag("--fld", o.fld,
                 "with --method onestep: also write <stem>.fld.svg, the forming limit diagram, and "
                 "<stem>.zones.svg, the part in 3-D coloured by zone")
      ->group(kPartGroup);
}

void finish_part_options(app::PartOptions& o, const RawPartOptions& raw) {
  if (raw.thickness != "auto") {
    try {
      o.cad.thickness = std::stod(raw.thickness);
    } catch (const std::logic_error&) {
      o.cad.thickness = -1.0;
    }
    if (!(o.cad.thickness > 0)) {
      throw Error(
          "--thickness '" + raw.thickness + "' is not a thickness: give millimetres (> 0) or auto",
          ErrorCode::bad_option);
    }
  }
  if (!raw.faces.empty()) o.cad.faces = parse_index_list(raw.faces, "--faces");
  if (!raw.bodies.empty() && raw.bodies != "all-sheets") {
    // Indices and ranges, or product names: whatever does not read as an index is a name.
    std::stringstream in(raw.bodies);
    for (std::string item; std::getline(in, item, ',');) {
      if (!item.empty() && item.find_first_not_of("0123456789-") == std::string::npos) {
        const std::vector<int> indices = parse_index_list(item, "--bodies");
        o.cad.bodies.insert(o.cad.bodies.end(), indices.begin(), indices.end());
      } else if (!item.empty()) {
        o.cad.products.push_back(item);
      }
    }
  }
  if (!raw.k_factor.empty() && !raw.k_factor_table.empty()) {
    throw Error("give --k-factor or --k-factor-table, not both", ErrorCode::bad_option);
  }
  if (raw.k_factor == "din6935") {
    o.cad.k_factor.source = KFactorRule::Source::din6935;
  } else if (!raw.k_factor.empty()) {
    o.cad.k_factor.source = KFactorRule::Source::value;
    try {
      o.cad.k_factor.value = std::stod(raw.k_factor);
    } catch (const std::logic_error&) {
      o.cad.k_factor.value = -1.0;
    }
    if (!(o.cad.k_factor.value > 0 && o.cad.k_factor.value <= 1)) {
      throw Error(
          "--k-factor '" + raw.k_factor + "' is not a K-factor: give a number in (0, 1] or din6935",
          ErrorCode::bad_option);
    }
  }
  if (!raw.k_factor_table.empty()) {
    o.cad.k_factor.source = KFactorRule::Source::table;
    o.cad.k_factor.table = read_k_factor_table(raw.k_factor_table);
  }
  if (!raw.cut_edges.empty()) o.sheet.cut_edges = parse_index_list(raw.cut_edges, "--cut-edges");
  o.cad.refuse_closed_surfaces = o.sheet.cut_edges.empty();  // nothing will cut one open
  o.cad.side = raw.side == "inner"   ? SolidSide::inner
               : raw.side == "outer" ? SolidSide::outer
                                     : SolidSide::neutral;
  o.cad.forms = raw.forms == "outline" ? FormHandling::outline : FormHandling::stretch;
  o.sheet.holes = raw.holes == "keep"   ? HoleHandling::keep
                  : raw.holes == "fill" ? HoleHandling::fill
                                        : HoleHandling::automatic;
  o.flatten.method = raw.method == "paper"     ? FlattenMethod::paper
                     : raw.method == "onestep" ? FlattenMethod::onestep
                                               : FlattenMethod::standard;
  if (o.flatten.method == FlattenMethod::onestep && raw.material.empty())
    throw Error(
        "--method onestep needs the sheet's grade: give --material (DC04, DP600, ...) or "
        "--material FILE.json",
        ErrorCode::bad_option);
  // A drawn part's model gives no thickness before forming, and its strains and forces scale
  // with it: asked for here, so that nothing is read in vain.
  if (o.flatten.method == FlattenMethod::onestep && raw.thickness == "auto")
    throw Error(
        "--method onestep needs the sheet's thickness before forming: give --thickness "
        "in mm",
        ErrorCode::bad_option);
  if (!raw.material.empty()) o.flatten.material = material_by_name_or_card(raw.material);
  o.dxf.version =
      (raw.dxf_version == "R12" || raw.dxf_version == "r12") ? DxfVersion::r12 : DxfVersion::r2000;
  const std::string& lines = raw.bend_lines;
  o.dxf.content.bend_lines = lines == "tangent" ? BendLineStyle::tangent
                             : lines == "both"  ? BendLineStyle::both
                             : lines == "none"  ? BendLineStyle::none
                                                : BendLineStyle::center;
  o.dxf.content.bend_labels = o.dxf.notes;
  o.contours.close_bend_corners = !raw.exact_corners;
  o.dxf.layers = layer_set(raw.layers);
  if (o.dxf.version == DxfVersion::r12) {
    // R12 names are plain ASCII: its readers take an escape in a name for the name itself.
    for (const Layer& layer : o.dxf.layers.layers) {
      if (std::any_of(layer.name.begin(), layer.name.end(),
                      [](char c) { return static_cast<unsigned char>(c) >= 0x80; })) {
        throw Error("the layer name '" + layer.name +
                        "' is not ASCII, which DXF R12 cannot hold: give an ASCII name or "
                        "--dxf-version R2000",
                    ErrorCode::bad_option);
      }
    }
  }
  o.orient.orientation = raw.orient == "keep" ? Orientation::keep : Orientation::min_rectangle;
  if (raw.orient == "direction" || !raw.rolling_direction.empty()) {
    if (raw.rolling_direction.size() != 3) {
      throw Error("--orient direction needs --rolling-direction X Y Z", ErrorCode::bad_option);
    }
    const auto& d = raw.rolling_direction;
    if (!(std::isfinite(d[0]) && std::isfinite(d[1]) && std::isfinite(d[2])) ||
        d[0] * d[0] + d[1] * d[1] + d[2] * d[2] == 0.0) {
      throw Error("--rolling-direction must be a direction: three finite numbers, not all 0",
                  ErrorCode::bad_option);
    }
    o.orient.orientation = Orientation::direction;
    o.orient.direction = {raw.rolling_direction[0], raw.rolling_direction[1],
                          raw.rolling_direction[2]};
  }
}

// --shard K/N, with 1 <= K <= N.
void parse_shard(const std::string& text, int& k, int& n) {
  char slash = 0;
  std::stringstream in(text);
  if (!(in >> k >> slash >> n) || slash != '/' || !in.eof()) {
    throw Error("--shard '" + text + "' is not K/N: write e.g. --shard 2/4", ErrorCode::bad_option);
  }
  if (n < 1 || k < 1 || k > n) {
    throw Error("--shard " + text + " is out of range: use K/N with 1 <= K <= N",
                ErrorCode::bad_option);
  }
}

// The part options in effect, however they were spelt, as JSON: every field that can change a
// part's outputs (or whether it is refused), with enums as their numbers. Objects sort their
// keys and numbers print as the shortest text that reads back the same, so the dump is
// canonical.
json resolved_options(const app::PartOptions& o) {
  const auto code = [](auto value) { return static_cast<int>(value); };
  const CadOptions& cad = o.cad;
  const FlattenOptions& flat = o.flatten;
  const DrawingContent& content = o.dxf.content;
  json layers = json::array();
  for (const Layer& layer : o.dxf.layers.layers)
    layers.push_back({{"name", layer.name}, {"colour", layer.colour}});
  // Left out: cad.verbose (OpenCASCADE's messages only); cad.refuse_closed_surfaces (follows
  // sheet.cut_edges); o.reading, a time and memory limit
  // (a part within it comes out the same, one stopped by it is always redone); flatten.parallel
  // (the result does not depend on it) and flatten.progress (a callback); dxf.part_name and
  // dxf.thickness (each part's own, set as it is written); html_page (a batch looks for the page
  // itself, and nothing else depends on it); options_fingerprint (this).
  return {{"cad",
           {{"faces", cad.faces},
            {"bodies", cad.bodies},
            {"products", cad.products},
            {"sewing_tolerance", cad.sewing_tolerance},
            {"chordal_deflection", cad.chordal_deflection},
            {"relative_deflection", cad.relative_deflection},
            {"angular_deflection", cad.angular_deflection},
            {"max_edge_length", cad.max_edge_length},
            // K 0.5 given is the default rule: the same K for every bend.
            {"k_factor",
             {{"source", code(cad.k_factor.source == KFactorRule::Source::value &&
                                      cad.k_factor.value == KFactorRule{}.value
                                  ? KFactorRule::Source::none
                                  : cad.k_factor.source)},
              {"value", cad.k_factor.value},
              {"table", cad.k_factor.table}}},
            {"thickness", cad.thickness},
            {"side", code(cad.side)},
            {"forms", code(cad.forms)}}},
          {"clean",
           {{"weld_tolerance", o.clean.weld_tolerance},
            {"degenerate_height", o.clean.degenerate_height},
            {"remove_duplicates", o.clean.remove_duplicates},
            {"remove_unreferenced", o.clean.remove_unreferenced}}},
          {"sheet",
           {{"holes", code(o.sheet.holes)},
            {"gap_tolerance", o.sheet.gap_tolerance},
            {"min_loop_length", o.sheet.min_loop_length},
            {"hole_curvature", o.sheet.hole_curvature},
            {"cut_edges", o.sheet.cut_edges}}},
          {"flatten",
           {{"method", code(flat.method)},
            {"constraint", code(flat.constraint)},
            {"youngs_modulus", flat.youngs_modulus},
            {"poisson", flat.poisson},
            {"thickness", flat.thickness},
            {"filler_stiffness", flat.filler_stiffness},
            {"relaxation", flat.relaxation},
            {"displacement_tolerance", flat.displacement_tolerance},
            {"force_tolerance", flat.force_tolerance},
            {"max_iterations", flat.max_iterations},
            {"use_cholmod", flat.use_cholmod},
            {"material",
             {{"name", flat.material.name},
              {"youngs_modulus", flat.material.youngs_modulus},
              {"poisson", flat.material.poisson},
              {"strength", flat.material.strength},
              {"prestrain", flat.material.prestrain},
              {"hardening", flat.material.hardening},
              {"r", {flat.material.r0, flat.material.r45, flat.material.r90}}}},
            {"restraint", flat.restraint}}},
          {"forming_limits",
           {{"flc0", o.forming_limits.flc0},
            {"right_slope", o.forming_limits.right_slope},
            {"right_end_minor", o.forming_limits.right_end_minor},
            {"margin", o.forming_limits.margin},
            {"insufficient_stretch", o.forming_limits.insufficient_stretch}}},
          {"orient",
           {{"orientation", code(o.orient.orientation)},
            {"direction", {o.orient.direction.x(), o.orient.direction.y(), o.orient.direction.z()}},
            {"gap", o.orient.gap}}},
          {"contours",
           {{"tolerance", o.contours.tolerance},
            {"fit_arcs", o.contours.fit_arcs},
            {"fit_circles", o.contours.fit_circles},
            {"face_lines", o.contours.face_lines},
            {"close_bend_corners", o.contours.close_bend_corners}}},
          {"dxf",
           {{"version", code(o.dxf.version)},
            {"notes", o.dxf.notes},
            {"content",
             {{"bend_lines", code(content.bend_lines)},
              {"bend_labels", content.bend_labels},
              {"face_lines", content.face_lines},
              {"center_marks", content.center_marks}}},
            {"layers", layers}}},
          {"flat_mesh", o.flat_mesh},
          {"strain_map", o.strain_map},
          {"fld", o.fld},
          {"density", o.density},
          {"max_triangles", o.max_triangles},
          {"max_strain_percent", o.max_strain_percent}};
}

// Identifies the part options in effect, so a batch rerun with other options redoes parts and
// one with the same options spelt otherwise does not.
std::string options_fingerprint(const app::PartOptions& options) {
  std::string text = std::string("blankflat ") + kVersion;
  text += ";";
  text += resolved_options(options).dump();
  std::uint64_t hash = 1469598103934665603ull;  // FNV-1a
  for (unsigned char c : text) hash = (hash ^ c) * 1099511628211ull;
  return fmt::format("{:016x}", hash);
}

// The options given to `command`, as typed, for people reading a batch's index: "-j 2
// --k-factor 0.33". The inputs and the output folder are left out.
std::string given_options(CLI::App* command) {
  std::string text;
  for (const CLI::Option* option : command->get_options()) {
    if (option->count() == 0 || option->get_positional() || option->get_name() == "--output")
      continue;
    const std::string name = option->get_name(false, true);
    text += (text.empty() ? "" : " ") + name.substr(0, name.find(','));
    if (option->get_expected_max() != 0) {  // a flag tells by its name alone
      for (const std::string& result : option->results()) text += " " + result;
    }
  }
  return text;
}

std::string one_line(std::string text) {
  for (char& c : text) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return text;
}

void print_part_line(const fs::path& input, const fs::path& outdir, const json& report) {
  const json& blank = report["blank"];
  const json& distortion = report["distortion"];
  const auto counted = [](int n, const char* one, const char* many) {
    return fmt::format("{} {}", n, n == 1 ? one : many);
  };
  fmt::print(
      "{}: {}, {}, area {:.2f} mm2, strain rms {:.4f} % max {:.4f} %, {} -> {}\n",
      input.filename().string(), counted(blank.value("outer_contours", 0), "blank", "blanks"),
      counted(blank.value("inner_contours", 0), "hole", "holes"), blank.value("area_mm2", 0.0),
      distortion.value("strain_rms_percent", 0.0), distortion.value("strain_max_percent", 0.0),
      counted(report["flatten"].value("iterations", 0), "iteration", "iterations"),
      (outdir / (input.stem().string() + ".dxf")).string());
  for (const auto& warning : report.value("warnings", json::array())) {
    fmt::print(stderr, "warning: {}: {}\n", input.filename().string(), warning.get<std::string>());
  }
}

// One line per part of an assembly, and one for the bodies left out; true when every part has
// its blank.
bool print_assembly_lines(const fs::path& input, const fs::path& outdir, const json& report,
                          bool quiet) {
  const json& assembly = report["assembly"];
  const fs::path folder = outdir / input.stem();
  bool all = true;
  for (const json& part : assembly["parts"]) {
    const std::string name = part["name"].get<std::string>();
    const int quantity = part["quantity"].get<int>();
    if (part["status"] == "ok") {
      if (!quiet)
        fmt::print("{}: {} x{} -> {}\n", input.filename().string(), name, quantity,
                   (folder / (name + ".dxf")).string());
      continue;
    }
    all = false;
    fmt::print(stderr, "blankflat: {}: {} x{} has no blank: {}\n", input.filename().string(), name,
               quantity, one_line(part["error"].get<std::string>()));
  }
  if (!quiet) {
    int skipped = 0;
    for (const json& body : assembly["skipped"]) skipped += static_cast<int>(body["bodies"].size());
    fmt::print("{}: {} parts, {} bodies not sheet metal left out; cut list {}\n",
               input.filename().string(), assembly["parts"].size(), skipped,
               (folder / app::kCutListCsv).string());
  }
  for (const auto& warning : report.value("warnings", json::array())) {
    fmt::print(stderr, "warning: {}: {}\n", input.filename().string(), warning.get<std::string>());
  }
  return all;
}

}  // namespace

int main(int argc, char** argv) {
  blankflat::keep_freed_memory();
  blankflat::numerics::run_openmp_regions_serially();
  CLI::App cli{
      "blankflat: flat blanks (DXF, SVG) from 3D sheet parts (STEP, IGES, OBJ, OFF, STL, PLY).\n"
      "Exit codes: 0 all ok, 1 the part (or some batch part) failed, 2 bad command line, 130 "
      "interrupted (Ctrl-C).",
      "blankflat"};
  cli.footer(
      "Examples:\n"
      "  blankflat flatten part.step -o out/                 out/part.dxf, part.svg, part.json\n"
      "  blankflat flatten bracket.step -o out/ --k-factor 0.44 --notes\n"
      "  blankflat flatten frame.step -o out/                an assembly: out/frame/<product>.*,\n"
      "                                                      out/frame/cutlist.csv\n"
      "  blankflat info part.step                            products, bodies, faces, thickness\n"
      "  blankflat batch parts/ @list.txt -o out/ -j 4       every part, with a summary\n"
      "  blankflat summary out/                              merge the shards' summaries\n"
      "  blankflat nest out/ -o sheets/ --sheet 3000x1500    the blanks nested onto sheets\n"
      "Each command's options: blankflat COMMAND --help");
  cli.set_version_flag("--version", kVersion);
  cli.require_subcommand(1);
  cli.fallthrough();  // -q and -v work after the subcommand too
  bool quiet = false;
  bool verbose = false;
  cli.add_flag("-q,--quiet", quiet, "print errors only");
  cli.add_flag(
      "-v,--verbose", verbose,
      "tell each stage, and let OpenCASCADE print its messages (it has some for damaged files)");

  app::PartOptions part;
  RawPartOptions raw;

  CLI::App* flatten_cmd =
      cli.add_subcommand("flatten",
                         "flatten one part into OUTDIR/<stem>.dxf, .svg, .json (an assembly: a "
                         "blank per product in OUTDIR/<stem>/)");
  std::string input;
  fs::path outdir = "out";
  flatten_cmd->add_option("INPUT", input, "STEP, IGES or mesh file")->required();
  flatten_cmd->add_option("-o,--output", outdir, "output folder")
      ->capture_default_str()
      ->check(kOutputFolder);
  flatten_cmd->add_flag("--html", part.html_page,
                        "also write <stem>.html, a page with the drawing, strains, bends, "
                        "cut list, warnings and links to the files");
  add_part_options(flatten_cmd, part, raw);

  CLI::App* info_cmd = cli.add_subcommand("info", "describe what a STEP or IGES file holds");
  bool info_json = false;
  info_cmd->add_option("INPUT", input, "STEP or IGES file")->required();
  info_cmd->add_flag("--json", info_json, "print JSON instead of text");
  info_cmd
      ->add_option("--read-timeout", part.reading.timeout_seconds,
                   "seconds the file may take to read (0: none)")
      ->capture_default_str()
      ->check(kNonNegative);

  CLI::App* batch_cmd =
      cli.add_subcommand("batch", "flatten many parts, each in its own worker process");
  std::vector<std::string> inputs;
  app::BatchOptions batch;
  std::string shard;
  batch_cmd->add_option("INPUT", inputs, "files, folders (searched for STEP/IGES) or @list.txt")
      ->required();
  batch_cmd->add_option("-o,--output", batch.outdir, "output folder")
      ->required()
      ->check(kOutputFolder);
  batch_cmd->add_option("-j,--jobs", batch.jobs, "worker processes (default: number of cores)")
      ->check(kNonNegative);
  batch_cmd->add_option("--shard", shard,
                        "only the K-th of N slices of the sorted parts, K/N with 1 <= K <= N");
  batch_cmd
      ->add_option("--timeout", batch.timeout_seconds,
                   "seconds per part before it is stopped (0: none)")
      ->check(kNonNegative);
  batch_cmd
      ->add_option("--max-memory", batch.max_memory_mb,
                   "MB of address space per worker (0: memory / jobs)")
      ->check(kNonNegative);
  batch_cmd->add_flag("--force", batch.force,
                      "redo parts whose outputs are up to date, and refused parts");
  batch_cmd->add_flag("--retry-failed", batch.retry_failed,
                      "redo parts an earlier run refused (crashes, timeouts "
                      "and out-of-memory failures are always redone)");
  bool no_html = false;
  batch_cmd->add_flag("--no-html", no_html, "write no index.html and no part pages (<stem>.html)");
  add_part_options(batch_cmd, part, raw);

  CLI::App* summary_cmd = cli.add_subcommand("summary", "merge the summaries of batch shards");
  std::vector<fs::path> folders;
  fs::path summary_out;
  summary_cmd->add_option("FOLDER", folders, "batch output folders holding summary*.json")
      ->required();
  summary_cmd
      ->add_option("-o,--output", summary_out,
                   "where summary.json/.csv/.txt and index.html go (default: first FOLDER)")
      ->check(kOutputFolder);
  summary_cmd->add_flag("--no-html", no_html, "write no index.html");

  app::NestCommand nest;
  CLI::App* nest_cmd = app::add_nest_command(cli, nest);

  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return cli.exit(e);  // --help, --version
    fmt::print(stderr, "blankflat: {} (see --help)\n", one_line(e.what()));
    return kExitUsage;
  }

  // A batch restarts once for all its workers, which inherit the setting.
  if (*batch_cmd || (*flatten_cmd && blankflat::is_large_file(input)))
    blankflat::use_transparent_huge_pages(argv);

  try {
    // batch handles these itself: it stops its workers and writes the summary of what finished.
    if (!*batch_cmd) stop_at_once_on_interrupt();
    if (*info_cmd) {
      if (is_mesh_file(input)) {
        fmt::print(stderr,
                   "blankflat: info describes STEP and IGES files, and '{}' is a mesh: flatten it "
                   "directly\n",
                   input);
        return kExitUsage;
      }
      const CadInfo info = describe_isolated(input, verbose, part.reading);
      if (info_json) {
        json out = info;
        std::cout << out.dump(2) << '\n';
      } else {
        std::cout << app::info_text(info);
      }
      return kExitOk;
    }
    if (*nest_cmd) {
      try {
        return app::run_nest_command(nest, quiet);
      } catch (const Error& e) {
        if (e.code() != ErrorCode::bad_option) throw;
        fmt::print(stderr, "blankflat: {}\n", one_line(e.what()));
        return kExitUsage;  // an option's value is wrong
      }
    }
    if (*summary_cmd) {
      const fs::path where = summary_out.empty() ? folders.front() : summary_out;
      std::vector<fs::path> merged;
      std::string counts;
      const int code = app::merge_summaries(folders, where, &merged, &counts, !no_html);
      if (!quiet) {
        std::string names;
        for (const fs::path& file : merged) names += (names.empty() ? "" : ", ") + file.string();
        fmt::print("merged {}: {} -> {}\n", names, counts, (where / "summary.json").string());
      }
      return code;
    }

    int shard_k = 0, shard_n = 0;
    try {
      finish_part_options(part, raw);
      if (!shard.empty()) parse_shard(shard, shard_k, shard_n);
    } catch (const Error& e) {
      fmt::print(stderr, "blankflat: {}\n", one_line(e.what()));
      return kExitUsage;  // an option's value is wrong: nothing was read yet
    }
    part.cad.verbose = verbose;
    part.options_fingerprint = options_fingerprint(part);

    if (*flatten_cmd) {
      auto status = [&](const std::string& what) {
        if (verbose) fmt::print(stderr, "{}: {}\n", input, what);
      };
      const json report = app::flatten_part(input, outdir, part, status);
      if (report.contains("assembly"))
        return print_assembly_lines(input, outdir, report, quiet) ? kExitOk : kExitFailed;
      if (!quiet) print_part_line(input, outdir, report);
      return kExitOk;
    }

    std::vector<app::BatchPart> parts = app::collect_parts(inputs);
    if (!shard.empty()) {
      parts = app::shard_parts(parts, shard_k, shard_n);
      batch.summary_name = fmt::format("summary.shard-{}-of-{}", shard_k, shard_n);
    }
    batch.quiet = quiet;
    batch.verbose = verbose;
    batch.options_fingerprint = part.options_fingerprint;
    batch.options_text = given_options(batch_cmd);
    batch.html = !no_html;
    part.html_page = !no_html;
    const app::PartOptions& options = part;
    return app::run_batch(parts, batch,
                          [&options](const fs::path& part_input, const fs::path& part_outdir) {
                            return app::flatten_part(part_input, part_outdir, options);
                          });
  } catch (const Error& e) {
    fmt::print(stderr, "blankflat: {}\n", one_line(e.what()));
    return e.code() == ErrorCode::interrupted ? kExitInterrupted : kExitFailed;
  } catch (const std::bad_alloc&) {
    fmt::print(stderr,
               "blankflat: out of memory: coarsen the mesh with --deflection or --max-edge\n");
    return kExitFailed;
  } catch (const std::exception& e) {
    fmt::print(stderr, "blankflat: unexpected failure ({}): please report it with the input file\n",
               one_line(e.what()));
    return kExitFailed;
  }
}
