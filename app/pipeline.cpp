#include "app/pipeline.hpp"

#include <algorithm>
#include <cctype>

#include "mesh/error.hpp"
#include "mesh/io.hpp"

namespace blankflat::app {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

struct LoadedPart {
  TriMesh mesh;
  double thickness = 1.0;
  std::vector<std::string> warnings;
};

LoadedPart load_part(const fs::path& input, const PartOptions& options) {
  LoadedPart part;
  if (is_mesh_file(input)) {
    CleanResult cleaned = clean_mesh(read_mesh(input), options.clean);
    part.mesh = std::move(cleaned.mesh);
    part.thickness = options.cad.thickness > 0 ? options.cad.thickness : options.flatten.thickness;
    if (cleaned.report.welded_vertices > 0 || cleaned.report.removed_triangles() > 0) {
      part.warnings.push_back("mesh cleaned: " + std::to_string(cleaned.report.welded_vertices) +
                              " vertices welded, " + std::to_string(cleaned.report.removed_triangles()) +
                              " degenerate or duplicate triangles removed");
    }
    return part;
  }
  CadSheet sheet = load_sheet(input, options.cad);
  part.mesh = std::move(sheet.mesh);
  part.thickness = sheet.thickness > 0 ? sheet.thickness : options.flatten.thickness;
  part.warnings = std::move(sheet.warnings);
  return part;
}

// The flattened sheets as one mesh with one uv array: export and the figures see every blank
// of the part at once.
struct FlatPart {
  TriMesh mesh;
  Eigen::Matrix<double, Eigen::Dynamic, 2> uv;
  int iterations = 0;
  bool converged = true;
  double initial_seconds = 0.0;
  double fem_seconds = 0.0;
};

void append_sheet(FlatPart& part, const TriMesh& sheet, const Eigen::Matrix<double, Eigen::Dynamic, 2>& uv) {
  const int vertex_offset = part.mesh.vertex_count();
  const int face_offset = part.mesh.triangle_count();
  const int curve_offset = static_cast<int>(part.mesh.curves.size());
  part.mesh.V.conservativeResize(vertex_offset + sheet.vertex_count(), 3);
  part.mesh.V.bottomRows(sheet.vertex_count()) = sheet.V;
  part.uv.conservativeResize(vertex_offset + sheet.vertex_count(), 2);
  part.uv.bottomRows(sheet.vertex_count()) = uv;
  part.mesh.F.conservativeResize(face_offset + sheet.triangle_count(), 3);
  part.mesh.F.bottomRows(sheet.triangle_count()) = sheet.F.array() + vertex_offset;
  part.mesh.face_tags.conservativeResize(face_offset + sheet.triangle_count());
  part.mesh.face_tags.tail(sheet.triangle_count()) = sheet.face_tags;
  part.mesh.curves.insert(part.mesh.curves.end(), sheet.curves.begin(), sheet.curves.end());
  for (const EdgeTag& tag : sheet.edge_tags) {
    part.mesh.edge_tags.push_back({tag.a + vertex_offset, tag.b + vertex_offset, tag.curve + curve_offset});
  }
}

}  // namespace

bool is_mesh_file(const fs::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext == ".obj" || ext == ".off" || ext == ".stl" || ext == ".ply";
}

json flatten_part(const fs::path& input, const fs::path& outdir, const PartOptions& options,
                  const std::function<void(const std::string&)>& status) {
  auto tell = [&](const std::string& what) {
    if (status) status(what);
  };
  tell("reading");
  LoadedPart loaded = load_part(input, options);
  if (loaded.mesh.triangle_count() > options.max_triangles) {
    throw Error("'" + input.string() + "' tessellates into " + std::to_string(loaded.mesh.triangle_count()) +
                " triangles, more than --max-triangles " + std::to_string(options.max_triangles) +
                ": coarsen with --deflection / --max-edge or raise --max-triangles");
  }

  tell("preparing sheets");
  SheetReport sheet_report;
  const std::vector<Sheet> sheets = prepare_sheets(loaded.mesh, options.sheet, &sheet_report);

  FlatPart flat;
  FlattenOptions flatten_options = options.flatten;
  flatten_options.thickness = loaded.thickness;
  for (size_t i = 0; i < sheets.size(); ++i) {
    tell("flattening sheet " + std::to_string(i + 1) + " of " + std::to_string(sheets.size()));
    const FlatResult result = flatten(sheets[i].mesh, flatten_options);
    append_sheet(flat, sheets[i].mesh, result.uv);
    flat.iterations = std::max(flat.iterations, result.iterations);
    flat.converged = flat.converged && result.converged;
    flat.initial_seconds += result.initial_seconds;
    flat.fem_seconds += result.fem_seconds;
    if (!result.converged) {
      loaded.warnings.push_back("sheet " + std::to_string(i + 1) + " did not reach equilibrium in " +
                                std::to_string(result.iterations) + " iterations: raise --max-iterations");
    }
  }

  tell("writing the blank");
  flat.uv = orient_blanks(flat.mesh, flat.uv, options.orient);
  const std::vector<Blank> blanks = extract_blanks(flat.mesh, flat.uv, options.contours);
  const Distortion distortion = measure_distortion(flat.mesh, flat.uv);

  fs::create_directories(outdir);
  const std::string stem = input.stem().string();
  DxfOptions dxf = options.dxf;
  dxf.part_name = stem;
  dxf.thickness = loaded.thickness;
  write_dxf(outdir / (stem + ".dxf"), blanks, dxf);
  json report;
  return report;
}

}  // namespace blankflat::app
