#include "part_options.hpp"

#include <fmt/core.h>

#include <cmath>
#include <cstdint>
#include <sstream>

#include "cad/k_factor.hpp"
#include "core/error.hpp"
#include "export/layers.hpp"
#include "forming/material.hpp"
#include "option_words.hpp"

namespace blankflat::app {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr const char* kPartGroup = "Part options";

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

}  // namespace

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

const CLI::Validator kPositive = number(0.0, false, INFINITY, "> 0");
const CLI::Validator kNonNegative = number(0.0, true, INFINITY, ">= 0");

void add_part_options(CLI::App* command, PartOptions& o, RawPartOptions& raw) {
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
      ->check(CLI::IsMember(words_of(kSideWords)));
  add("--forms", raw.forms,
      "formed features standing inside one flat face (embosses, beads): stretch them flat into "
      "their foot, or outline them (left out of the blank, formed after cutting); either way "
      "their foot is drawn on layer FORMS")
      ->check(CLI::IsMember(words_of(kFormsWords)));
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
      ->check(CLI::IsMember(words_of(kHolesWords)));
  add("--gap-tolerance", o.sheet.gap_tolerance, "cracks narrower than this are stitched, mm")
      ->check(kNonNegative);
  add("--cut-edges", raw.cut_edges, "CAD edges to cut a closed sheet open along (e.g. 4,9)");
  // Flattening
  add("--method", raw.method,
      "flattening method: blankflat's default, the paper's own choices, or onestep: the blank of "
      "a drawn part by one-step inverse forming (needs --material)")
      ->check(CLI::IsMember(words_of(kMethodWords)));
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
      ->check(CLI::IsMember(words_of(kDxfVersionWords), CLI::ignore_case));
  add("--orient", raw.orient,
      "blank rotation: min-rect (long side on X), keep (as the flattening laid it, unrotated), or "
      "direction")
      ->check(CLI::IsMember(words_of(kOrientWords)));
  add("--rolling-direction", raw.rolling_direction,
      "3D direction X Y Z (or X,Y,Z) laid along X (implies --orient direction)")
      ->expected(3)
      ->delimiter(',');
  add("--gap", o.orient.gap, "space between blanks of one part, mm")->check(kNonNegative);
  add("--bend-lines", raw.bend_lines,
      "bend lines to draw: one centre line per bend (layers BEND_UP, BEND_DOWN), the "
      "two tangent lines (BEND_TANGENT), both, or none")
      ->check(CLI::IsMember(words_of(kBendLinesWords)));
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

void finish_part_options(PartOptions& o, const RawPartOptions& raw) {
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
  o.cad.side = value_of(kSideWords, raw.side);
  o.cad.forms = value_of(kFormsWords, raw.forms);
  o.sheet.holes = value_of(kHolesWords, raw.holes);
  o.flatten.method = value_of(kMethodWords, raw.method);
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
  o.dxf.version = value_of(kDxfVersionWords, raw.dxf_version);
  o.dxf.content.bend_lines = value_of(kBendLinesWords, raw.bend_lines);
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
  o.orient.orientation = value_of(kOrientWords, raw.orient);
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

// The part options in effect, however they were spelt, as JSON: every field that can change a
// part's outputs (or whether it is refused), with enums as their numbers. Objects sort their
// keys and numbers print as the shortest text that reads back the same, so the dump is
// canonical.
json resolved_options(const PartOptions& o) {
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
std::string options_fingerprint(const PartOptions& options, const std::string& version) {
  std::string text = "blankflat " + version;
  text += ";";
  text += resolved_options(options).dump();
  std::uint64_t hash = 1469598103934665603ull;  // FNV-1a
  for (unsigned char c : text) hash = (hash ^ c) * 1099511628211ull;
  return fmt::format("{:016x}", hash);
}

}  // namespace blankflat::app
