#include "pipeline.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <chrono>
#include <fstream>

#include "assembly.hpp"
#include "core/error.hpp"
#include "export/bend_corners.hpp"
#include "export/bend_lines.hpp"
#include "export/countersinks.hpp"
#include "export/flat_mesh.hpp"
#include "export/fld.hpp"
#include "export/forms.hpp"
#include "export/html.hpp"
#include "export/report.hpp"
#include "export/svg.hpp"
#include "mesh/file_kinds.hpp"
#include "mesh/io.hpp"
#include "option_words.hpp"

namespace blankflat::app {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

struct LoadedPart {
  double read_seconds = 0.0, tessellate_seconds = 0.0;
  TriMesh mesh;
  double thickness = 0.0;  ///< 0: a surface given none
  std::vector<SheetBend> bends;
  std::vector<Countersink> countersinks;
  std::vector<FormFeature> forms;
  std::vector<std::array<int, 2>> sewn_edges;  ///< CadSheet::sewn_edges
  int solids = 0;  ///< sheet-metal solids developed (their thickness is measured or confirmed)
  int folded_points = 0;  ///< where the tessellation folded over itself (CadSheet::folded_points)
  std::vector<std::string> warnings;
};

// Runs a stage that does not know the file, naming the file in its errors: the user needs to
// know which part failed. The readers name the file themselves.
template <class Stage>
auto naming_the_file(const fs::path& input, Stage&& stage) {
  try {
    return stage();
  } catch (const Error& e) {
    std::string message = input.string();
    message += ": ";
    message += e.what();
    throw Error(message, e.code());
  }
}

LoadedPart load_mesh_part(const fs::path& input, const PartOptions& options) {
  LoadedPart part;
  const auto started = std::chrono::steady_clock::now();
  TriMesh read = read_mesh(input);
  CleanResult cleaned =
      naming_the_file(input, [&] { return clean_mesh(std::move(read), options.clean); });
  part.mesh = std::move(cleaned.mesh);
  part.thickness = options.cad.thickness;
  if (cleaned.report.welded_vertices > 0 || cleaned.report.removed_triangles() > 0) {
    part.warnings.push_back("mesh cleaned: " + std::to_string(cleaned.report.welded_vertices) +
                            " vertices welded, " +
                            std::to_string(cleaned.report.removed_triangles()) +
                            " degenerate or duplicate triangles removed");
  }
  part.read_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return part;
}

LoadedPart loaded_of(CadSheet&& sheet) {
  LoadedPart part;
  part.mesh = std::move(sheet.mesh);
  part.thickness = sheet.thickness;
  part.bends = std::move(sheet.bends);
  part.countersinks = std::move(sheet.countersinks);
  part.forms = std::move(sheet.forms);
  part.sewn_edges = std::move(sheet.sewn_edges);
  part.solids = sheet.solids;
  part.read_seconds = sheet.read_seconds;
  part.tessellate_seconds = sheet.tessellate_seconds;
  part.folded_points = sheet.folded_points;
  part.warnings = std::move(sheet.warnings);
  return part;
}

// The flattened sheets as one mesh with one result: export and the figures see every blank of
// the part at once.
struct FlatPart {
  TriMesh mesh;
  FlatResult result;
};

void append_sheet(FlatPart& part, const TriMesh& sheet, const FlatResult& result) {
  const Eigen::Index vertex_offset = part.mesh.V.rows();
  append_mesh(part.mesh, sheet);
  part.result.uv.conservativeResize(vertex_offset + result.uv.rows(), 2);
  part.result.uv.bottomRows(result.uv.rows()) = result.uv;
  const auto append = [](std::vector<double>& to, const std::vector<double>& from) {
    to.insert(to.end(), from.begin(), from.end());
  };
  append(part.result.thickness, result.thickness);
  append(part.result.major_strain, result.major_strain);
  append(part.result.minor_strain, result.minor_strain);
}

// How the blank was made, so that a report alone says it.
// `holes`: how the holes were handled in the end (never automatic).
json settings_json(const PartOptions& options, const LoadedPart& part, HoleHandling holes) {
  const KFactorRule& rule = options.cad.k_factor;
  const char* source = rule.source == KFactorRule::Source::value     ? "value"
                       : rule.source == KFactorRule::Source::din6935 ? "din6935"
                       : rule.source == KFactorRule::Source::table   ? "table"
                                                                     : "default";
  const char* thickness =
      part.solids > 0 ? (options.cad.thickness > 0 ? "given, confirmed on the solid" : "measured")
      : part.thickness > 0 ? "given"
                           : "none";
  const FlattenMethod method = options.flatten.method;
  const Orientation orientation = options.orient.orientation;
  return {
      {"method", word_of(kMethodWords, method)},
      {"material",
       method == FlattenMethod::onestep ? json(options.flatten.material.name) : json(nullptr)},
      {"k_factor_source", source},
      {"k_factor", rule.source == KFactorRule::Source::value  ? json(rule.value)
                   : rule.source == KFactorRule::Source::none ? json(0.5)
                                                              : json(nullptr)},
      {"side", word_of(kSideWords, options.cad.side)},
      {"forms", word_of(kFormsWords, options.cad.forms)},
      {"thickness_source", thickness},
      {"holes", holes == HoleHandling::keep ? "kept" : "filled"},
      {"density_kg_m3", options.density > 0 ? json(options.density) : json(nullptr)},
      {"bend_lines", word_of(kBendLinesWords, options.dxf.content.bend_lines)},
      {"outline_layer", options.dxf.layers[LayerRole::outline].name},
      {"orientation", word_of(kOrientWords, orientation)},
      {"rolling_direction", orientation == Orientation::direction
                                ? json{options.orient.direction.x(), options.orient.direction.y(),
                                       options.orient.direction.z()}
                                : json(nullptr)},
      {"tolerance_mm", options.contours.tolerance}};
}

}  // namespace

namespace {

// Flattens every sheet and gathers them into one mesh with one result.
FlatPart flatten_sheets(const std::vector<Sheet>& sheets, const LoadedPart& loaded,
                        const PartOptions& options,
                        const std::function<void(const std::string&)>& tell) {
  FlatPart flat;
  flat.result.converged = true;
  FlattenOptions flatten_options = options.flatten;
  // Uniform, the thickness never changes the shape of the paper's blank; a drawn blank's
  // restraint acts against the sheet's strength, which the thickness scales.
  if (loaded.thickness > 0) flatten_options.thickness = loaded.thickness;
  if (flatten_options.method == FlattenMethod::onestep && !(loaded.thickness > 0))
    throw Error(
        "--method onestep needs the sheet's thickness before forming, and this surface gives none: "
        "give it with --thickness",
        ErrorCode::bad_option);
  for (size_t i = 0; i < sheets.size(); ++i) {
    tell(fmt::format("flattening sheet {} ({} of {})", i, i + 1, sheets.size()));
    const FlatResult result = flatten(sheets[i].mesh, flatten_options);
    if (flatten_options.method == FlattenMethod::onestep && !result.converged)
      throw Error(fmt::format("the one-step forming solve of sheet {} found no equilibrium in {} "
                              "iterations, so no blank of it is right: the part may not be "
                              "drawable in one step; check the material and --restraint",
                              i, result.iterations),
                  ErrorCode::not_credible);
    append_sheet(flat, sheets[i].mesh, result);
    flat.result.iterations = std::max(flat.result.iterations, result.iterations);
    flat.result.converged = flat.result.converged && result.converged;
    flat.result.initial_seconds += result.initial_seconds;
    flat.result.fem_seconds += result.fem_seconds;
  }
  flat.mesh.charts = loaded.mesh.charts;  // face tags are the part's, in every sheet
  return flat;
}

// The credibility gate: refuses a flat pattern strained beyond --max-strain.
void check_credible(const Distortion& strain, const LoadedPart& loaded,
                    const PartOptions& options) {
  // A drawn blank is strained by design: its forming figures say what the sheet can take.
  if (options.flatten.method == FlattenMethod::onestep) return;
  if (!(options.max_strain_percent > 0) || strain.strain_rms_percent <= options.max_strain_percent)
    return;
  const std::string figures = fmt::format(
      "the flat pattern strains the sheet by {:.1f} % rms (worst {:.1f} %), beyond "
      "--max-strain {:g} %: ",
      strain.strain_rms_percent, strain.strain_max_percent, options.max_strain_percent);
  // A folded tessellation, not the surface, may be what cannot lie flat.
  if (loaded.folded_points > 0) {
    throw Error(
        figures +
            fmt::format(
                "the surface's tessellation folds over itself at {} points, so no blank of it is "
                "right; try another --deflection or --max-edge, or repair the surface in the CAD "
                "system (its parameter lines may cross)",
                loaded.folded_points),
        ErrorCode::not_credible);
  }
  throw Error(figures +
                  "this surface does not lie flat, so no blank of it is right; a drawn or "
                  "stretched part develops with --method onestep --material GRADE (its blank "
                  "holds the part's material), or develop a smaller region with --faces",
              ErrorCode::not_credible);
}

// Every bend the report lists has its line in the blank, or a warning that says why not.
void warn_of_undrawn_bends(const std::vector<Blank>& blanks, LoadedPart& loaded) {
  std::vector<char> drawn(loaded.bends.size(), 0);
  for (const Blank& blank : blanks) {
    for (const BendLine& line : blank.bend_lines) {
      for (const int b : line.bends) drawn[static_cast<size_t>(b)] = 1;
    }
  }
  for (size_t b = 0; b < loaded.bends.size(); ++b) {
    if (drawn[b]) continue;
    const SheetBend& bend = loaded.bends[b];
    loaded.warnings.push_back(fmt::format(
        "the bend of face {} ({:.4g} degrees, R {:.4g} mm) has no line in the blank: its flat "
        "triangles give no line inside a blank's outline; mark it by hand",
        bend.face, bend.angle_deg, bend.inner_radius));
  }
}

// Writes the part's files into outdir, the report last: its presence tells a batch rerun
// that the part is complete. A failure removes what was written, so no partial set is left.
void write_outputs(const std::string& stem, const fs::path& outdir, const LoadedPart& loaded,
                   const FlatPart& flat, const std::vector<Blank>& blanks, json& report,
                   const PartOptions& options,
                   std::chrono::steady_clock::time_point export_started) {
  std::error_code ec;
  fs::create_directories(outdir, ec);
  if (ec)
    throw Error("cannot create the output folder '" + outdir.string() + "': " + ec.message(),
                ErrorCode::write_failed);
  std::vector<fs::path> written;
  PartFiles files;  // what the part page links to
  try {
    DxfOptions dxf = options.dxf;
    dxf.part_name = stem;
    dxf.thickness = loaded.thickness;
    SvgOptions svg{.margin = 1.0, .title = stem, .content = options.dxf.content};
    svg.content.bend_labels = true;  // a picture is read by people: always say what each bend is
    // Each output under its name (kPartOutputs), which the part page links to; a path to
    // write it to, remembered for the clean-up.
    const auto as = [&](std::string PartFiles::*file) {
      files.*file = stem + part_output(file).suffix;
      return fs::path(written.emplace_back(outdir / files.*file));
    };
    write_dxf(as(&PartFiles::dxf), blanks, dxf);
    write_svg(as(&PartFiles::svg), blanks, svg);
    const bool formed = !flat.result.thickness.empty();  // a one-step blank
    if (options.strain_map) {
      // A drawn blank's map shows the forming's thinning, from its own strains.
      Distortion shown = flat.result.distortion;
      if (formed) {
        shown.eps1 = Eigen::Map<const Eigen::VectorXd>(flat.result.major_strain.data(),
                                                       flat.mesh.triangle_count());
        shown.eps2 = Eigen::Map<const Eigen::VectorXd>(flat.result.minor_strain.data(),
                                                       flat.mesh.triangle_count());
        for (int t = 0; t < flat.mesh.triangle_count(); ++t)
          if (is_filler(flat.mesh, t)) shown.eps1[t] = shown.eps2[t] = NAN;
      }
      write_strain_svg(as(&PartFiles::strain_svg), flat.mesh, flat.result.uv, shown,
                       {.quantity = formed ? StrainQuantity::thinning : StrainQuantity::strain,
                        .margin = 1.0,
                        .scale_percent = 0.0,
                        .title = stem + (formed ? " thinning" : " strain")});
    }
    if (options.fld && formed) {
      const FormedStrains strains =
          formed_strains(flat.mesh, flat.result.major_strain, flat.result.minor_strain);
      const FormingLimitCurve curve = forming_limit_curve(
          options.forming_limits, options.flatten.material.hardening, loaded.thickness);
      write_fld_svg(as(&PartFiles::fld_svg), strains, curve, options.forming_limits,
                    {.title = stem + " forming limit diagram"});
      write_zone_view_svg(as(&PartFiles::zones_svg), flat.mesh, strains, curve,
                          options.forming_limits, {.title = stem + " forming zones"});
    }
    if (options.flat_mesh) {
      write_flat_obj(as(&PartFiles::flat_obj), flat.mesh, flat.result.uv);
      write_flat_ply(as(&PartFiles::flat_ply), flat.mesh, flat.result.uv,
                     {.thickness = formed ? &flat.result.thickness : nullptr});
    }
    report["timings"]["export_seconds"] =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - export_started).count();
    const fs::path report_path = as(&PartFiles::json);  // named now for the page, written last
    if (options.html_page) write_part_page(as(&PartFiles::html), report, files);
    write_report(report_path, report);
  } catch (...) {
    for (const fs::path& path : written) fs::remove(path, ec);
    throw;
  }
  remove_part_outputs(outdir, stem, written);
}

// Refuses to write over the outputs of another input of the same stem (a.igs after a.step):
// one would silently replace the other.
void refuse_other_part(const fs::path& input, const fs::path& outdir) {
  const std::string stem = input.stem().string();
  // A single part's report, or an assembly's beside its parts' files.
  for (const fs::path& report_path : {outdir / (stem + ".json"), outdir / stem / kAssemblyReport}) {
    std::error_code ec;
    if (!fs::exists(report_path, ec)) continue;
    std::string earlier;
    try {
      std::ifstream in(report_path);
      earlier = json::parse(in).value("input", "");
    } catch (const json::exception&) {
      continue;  // not a report of ours that can be read: nothing to keep apart
    }
    if (earlier.empty() || fs::path(earlier).filename() == input.filename()) continue;
    throw Error("'" + outdir.string() + "' already holds the blank of '" + earlier +
                    "', whose outputs have the same names as those of '" + input.string() +
                    "': write it into another folder with -o, or remove those files",
                ErrorCode::bad_option);
  }
}

// Every stage after reading, on the part as read.
json develop_part(const fs::path& input, const std::string& stem, LoadedPart& loaded,
                  const fs::path& outdir, const PartOptions& options, const json& part,
                  const std::function<void(const std::string&)>& tell) {
  if (loaded.mesh.triangle_count() > options.max_triangles) {
    throw Error("'" + input.string() + "' tessellates into " +
                    std::to_string(loaded.mesh.triangle_count()) +
                    " triangles, more than --max-triangles " +
                    std::to_string(options.max_triangles) +
                    ": coarsen with --deflection / --max-edge or raise --max-triangles",
                ErrorCode::too_large);
  }
  using Clock = std::chrono::steady_clock;
  const auto seconds_since = [](Clock::time_point start) {
    return std::chrono::duration<double>(Clock::now() - start).count();
  };
  // A sheet-metal solid's charts give its rest shapes exactly, so its holes need no filler.
  SheetOptions sheet_options = options.sheet;
  // A cut edge named by a file edge that was sewn into another goes by that one's number.
  for (int& edge : sheet_options.cut_edges) {
    for (const auto& [number, standing] : loaded.sewn_edges) {
      if (edge == number) edge = standing;
    }
  }
  if (sheet_options.holes == HoleHandling::automatic)
    sheet_options.holes = loaded.solids > 0 ? HoleHandling::keep : HoleHandling::fill;
  double prepare_seconds = 0.0, flatten_seconds = 0.0;
  SheetReport sheet_report;
  FlatPart flat;
  std::vector<Blank> blanks;
  auto started = Clock::now();
  const auto develop = [&] {
    tell("preparing sheets");
    started = Clock::now();
    sheet_report = {};
    const std::vector<Sheet> sheets = prepare_sheets(loaded.mesh, sheet_options, &sheet_report);
    prepare_seconds += seconds_since(started);
    started = Clock::now();
    flat = flatten_sheets(sheets, loaded, options, tell);
    flatten_seconds += seconds_since(started);
    started = Clock::now();
    tell("writing the blank");
    flat.result.uv = orient_blanks(flat.mesh, flat.result.uv, options.orient);
    blanks = extract_blanks(flat.mesh, flat.result.uv, options.contours);
    flat.result.distortion = measure_distortion(flat.mesh, flat.result.uv);
    if (sheet_report.holes_filled > 0) check_credible(flat.result.distortion, loaded, options);
  };
  try {
    develop();
  } catch (const Error& e) {
    // Filler on a coarse mesh can bulge past its hole's rim and cross the blank's own contours,
    // or fold so that the layout starts again from a circle and comes out crushed; the open
    // holes need no filler, and their blank is as right.
    const bool filler_failed = e.code() == ErrorCode::folded || e.code() == ErrorCode::not_credible;
    if (!filler_failed || sheet_report.holes_filled == 0) throw;
    loaded.warnings.push_back(
        "the filler of a hole crossed the blank's contours or strained it beyond --max-strain, so "
        "the part was developed with its holes open (as --holes keep)");
    sheet_options.holes = HoleHandling::keep;
    develop();
  }
  locate_bend_lines(blanks, flat.mesh, flat.result.uv, loaded.bends);
  if (options.contours.close_bend_corners) {
    for (Blank& blank : blanks) close_bend_corners(blank, options.contours.tolerance);
  }
  warn_of_undrawn_bends(blanks, loaded);
  for (const int c : locate_countersinks(blanks, flat.mesh, flat.result.uv, loaded.countersinks)) {
    const Countersink& countersink = loaded.countersinks[static_cast<size_t>(c)];
    loaded.warnings.push_back(fmt::format(
        "the {} of face {} (cut Ø{:.4g}) has no mark in the blank: its hole was not found there; "
        "mark it by hand",
        countersink.angle_deg > 0 ? "countersink" : "counterbore", countersink.face,
        countersink.cut_diameter));
  }
  for (const int f :
       locate_forms(blanks, flat.mesh, flat.result.uv, loaded.forms, options.contours.tolerance)) {
    const FormFeature& form = loaded.forms[static_cast<size_t>(f)];
    loaded.warnings.push_back(fmt::format(
        "the formed feature on face {} near ({:.1f}, {:.1f}, {:.1f}) mm has no mark in the blank: "
        "its foot was not found there; mark it by hand",
        form.base, form.centre.x(), form.centre.y(), form.centre.z()));
  }
  check_credible(flat.result.distortion, loaded, options);
  ReportInfo info{.input = input.string(),
                  .warnings = loaded.warnings,
                  .tolerance = options.contours.tolerance,
                  .bends = loaded.bends,
                  .countersinks = loaded.countersinks,
                  .forms = loaded.forms,
                  .thickness = loaded.thickness,
                  .density = options.density};
  json report = make_report(flat.mesh, flat.result, blanks, info);
  if (options.flatten.method == FlattenMethod::onestep)
    report["forming"] =
        forming_report(flat.mesh, flat.result, loaded.thickness, options.flatten.material,
                       options.flatten.restraint, options.forming_limits);
  report["options_fingerprint"] = options.options_fingerprint;
  if (!part.is_null()) report["part"] = part;
  report["sheet"] = {
      {"thickness_mm", loaded.thickness > 0 ? json(loaded.thickness) : json(nullptr)},
      {"sheets", sheet_report.sheets},
      {"holes", sheet_report.holes},
      {"seams", sheet_report.seams},
      {"gaps_closed", sheet_report.gaps_closed},
      {"stitched_vertices", sheet_report.stitched_vertices},
      {"degenerate_triangles", sheet_report.degenerate_triangles}};
  report["settings"] = settings_json(options, loaded, sheet_options.holes);
  report["sketch"] = sketch_json(sketch_blanks(blanks));
  report["timings"] = {{"read_seconds", loaded.read_seconds},
                       {"tessellate_seconds", loaded.tessellate_seconds},
                       {"prepare_seconds", prepare_seconds},
                       {"flatten_seconds", flatten_seconds},
                       {"export_seconds", 0.0}};  // set as the files are written
  write_outputs(stem, outdir, loaded, flat, blanks, report, options, started);
  return report;
}

}  // namespace

json develop_sheet(const fs::path& input, const std::string& stem, CadSheet sheet,
                   const fs::path& outdir, const PartOptions& options, const json& part,
                   const std::function<void(const std::string&)>& status) {
  const auto tell = [&](const std::string& what) {
    if (status) status(what);
  };
  LoadedPart loaded = loaded_of(std::move(sheet));
  return naming_the_file(
      input, [&] { return develop_part(input, stem, loaded, outdir, options, part, tell); });
}

json part_json(const CadPart& part) {
  json out = {{"name", part.name}, {"quantity", part.quantity}, {"bodies", part.bodies}};
  const auto add = [&](const char* key, const std::string& value) {
    out[key] = value.empty() ? json(nullptr) : json(value);
  };
  add("product", part.product);
  add("material", part.material);
  add("colour", part.colour);
  out["mirrored"] = part.mirrored;
  return out;
}

json flatten_part(const fs::path& input, const fs::path& outdir, const PartOptions& options,
                  const std::function<void(const std::string&)>& status) {
  const auto tell = [&](const std::string& what) {
    if (status) status(what);
  };
  refuse_other_part(input, outdir);
  const std::string stem = input.stem().string();
  try {
    tell("reading");
    if (is_mesh_file(input)) {
      LoadedPart loaded = load_mesh_part(input, options);
      return naming_the_file(
          input, [&] { return develop_part(input, stem, loaded, outdir, options, nullptr, tell); });
    }
    CadParts parts = load_parts_isolated(input, options.cad, options.reading);
    if (parts.assembly) {
      remove_part_outputs(outdir, stem);  // of an earlier run that found one part
      return flatten_assembly(input, parts, outdir, options, status);
    }
    remove_assembly_outputs(outdir / stem, {});
    CadPart& part = parts.parts.front();
    return develop_sheet(input, stem, std::move(part.sheet), outdir, options, part_json(part),
                         status);
  } catch (...) {
    // A part that fails leaves no outputs: a shop collecting *.dxf must not cut an old blank.
    remove_part_outputs(outdir, stem);
    remove_assembly_outputs(outdir / stem, {});
    throw;
  }
}

void remove_part_outputs(const fs::path& outdir, const std::string& stem,
                         const std::vector<fs::path>& keep) {
  std::error_code ec;
  for (const PartOutput& output : kPartOutputs) {
    const fs::path path = outdir / (stem + output.suffix);
    if (std::find(keep.begin(), keep.end(), path) == keep.end()) fs::remove(path, ec);
  }
}

}  // namespace blankflat::app
