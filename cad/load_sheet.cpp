#include "cad/load_sheet.hpp"

#include <BRepBuilderAPI_Sewing.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_DataMapOfShapeInteger.hxx>
#include <TopoDS.hxx>

#include <cmath>
#include <map>

#include "cad/occt_read.hpp"
#include "cad/occt_shapes.hpp"
#include "cad/occt_sheet_solid.hpp"
#include "cad/occt_weld.hpp"
#include "cad/sheet_mesh_ops.hpp"

namespace blankflat {

namespace fs = std::filesystem;
using namespace cad_detail;

namespace {

void check_options(const CadOptions& o) {
  const auto fail = [](const std::string& what) { throw Error("invalid CAD option: " + what); };
  if (!(o.sewing_tolerance > 0.0)) fail("the sewing tolerance must be > 0 mm");
  if (!(o.chordal_deflection > 0.0)) fail("the chordal deflection must be > 0 mm");
  if (!(o.relative_deflection >= 0.0)) fail("the relative deflection must be >= 0");
  if (!(o.angular_deflection > 0.0 && o.angular_deflection < M_PI)) fail("the angular deflection must lie in (0, pi) rad");
  if (!(o.k_factor > 0.0 && o.k_factor <= 1.0)) fail("the K-factor must lie in (0, 1]");
  if (!(o.thickness >= 0.0)) fail("the thickness must be >= 0 mm (0 detects it)");
  if (std::isnan(o.max_edge_length)) fail("the maximum edge length must be a number");
}

// A length of the part that bad bounding boxes (untrimmed surfaces) cannot inflate.
double size_of(const std::vector<TopoDS_Face>& faces, const std::vector<TopoDS_Shape>& solids) {
  double area = 0.0;
  for (const TopoDS_Face& face : faces) area += face_area(face);
  for (const TopoDS_Shape& solid : solids) {
    for (TopExp_Explorer ex(solid, TopAbs_FACE); ex.More(); ex.Next()) area += 0.5 * face_area(TopoDS::Face(ex.Current()));
  }
  return std::sqrt(area);
}

std::string plural(int n, const char* word) { return std::to_string(n) + " " + word + (n == 1 ? "" : "s"); }

}  // namespace

CadSheet load_sheet(const fs::path& path, const CadOptions& options) {
  check_options(options);
  OcctSession session(options.verbose);
  ReadShape read = read_shape(path);
  const std::string name = path.string();
  CadSheet sheet;
  sheet.warnings = read.warnings;
  sheet.thickness = options.thickness;

  guarded(path, "building the sheet mesh", [&] {
    const TopTools_IndexedMapOfShape all_faces = face_map(read.shape);
    sheet.cad_faces = all_faces.Extent();
    const auto tag_of = [&all_faces](const TopoDS_Shape& face) { return all_faces.FindIndex(face) - 1; };

    std::vector<TopoDS_Face> loose;
    std::vector<TopoDS_Shape> solids;
    if (!options.faces.empty()) {
      for (const int i : options.faces) {
        if (i < 0 || i >= all_faces.Extent()) {
          throw Error(name + ": there is no face " + std::to_string(i) + "; the file has faces 0 to " +
                      std::to_string(all_faces.Extent() - 1) + " (see blankflat info)");
        }
        loose.push_back(TopoDS::Face(all_faces.FindKey(i + 1)));
      }
    } else {
      for (const Body& body : bodies_of(read.shape)) {
        if (body.kind == "solid") {
          solids.push_back(body.shape);
          continue;
        }
        for (TopExp_Explorer ex(body.shape, TopAbs_FACE); ex.More(); ex.Next()) loose.push_back(TopoDS::Face(ex.Current()));
      }
    }

    const double size = size_of(loose, solids);
    const double deflection = std::max(options.chordal_deflection, options.relative_deflection * size);
    sheet.chordal_deflection = deflection;
    sheet.max_edge_length = options.max_edge_length == 0.0 ? size / 40.0 : std::max(options.max_edge_length, 0.0);
    const Refinement refinement{sheet.max_edge_length, deflection, options.angular_deflection};
    int skipped_total = 0;
    std::map<double, int> thicknesses;
    for (size_t s = 0; s < solids.size(); ++s) {
      mesh_shape(solids[s], deflection, options.angular_deflection);
      const SheetSolid analysis = analyse_sheet_solid(solids[s], options.thickness);
      if (!analysis.sheet) {
        throw Error(name + ": solid " + std::to_string(s + 1) + " is not a sheet of constant thickness (" +
                    analysis.note + "); blankflat develops surfaces and sheet-metal solids, so export "
                    "the sheet's surface or pick its faces");
      }
      const SideChoice choice = choose_side(analysis, options.side, options.k_factor);
      std::vector<int> tags;
      for (const TopoDS_Face& face : choice.faces) tags.push_back(tag_of(face));
      int skipped = 0;
      const TriMesh part = weld_faces(choice.faces, tags, refinement, choice.node_map ? &choice.node_map : nullptr, &skipped, sheet.warnings);
      skipped_total += skipped;
      append(sheet.mesh, part);
      sheet.faces_used += static_cast<int>(choice.faces.size()) - skipped;
      ++thicknesses[std::round(analysis.thickness * 1e6) / 1e6];
      if (options.thickness == 0.0) sheet.thickness = analysis.thickness;
      if (choice.adjusted_bends > 0) {
        sheet.warnings.push_back(plural(choice.adjusted_bends, "bend") +
                                 " turning the other way got a profile of neutral-layer length (the K-factor is not 0.5)");
      }
      if (choice.approximate_bends > 0) {
        sheet.warnings.push_back(plural(choice.approximate_bends, "bend") +
                                 " turning the other way could not be shortened to the neutral length (K-factor below 0.5 "
                                 "with bends in both directions): their developed length is approximate");
      }
      if (choice.sharp_bends > 0) {
        sheet.warnings.push_back(plural(choice.sharp_bends, "sharp edge") +
                                 " (bends without inner radius on both sides) developed as sharp corners of the "
                                 "neutral layer: the blank length there is approximate");
      }
      ++sheet.solids;
    }
    if (thicknesses.size() > 1) sheet.warnings.push_back("the sheet-metal solids differ in thickness; the last one is reported");

    if (!loose.empty()) {
      BRepBuilderAPI_Sewing sewing(options.sewing_tolerance);
      for (const TopoDS_Face& face : loose) sewing.Add(face);
      sewing.Perform();
      const TopoDS_Shape sewn = sewing.SewedShape();
      TopTools_DataMapOfShapeInteger tag_of_sewn;
      for (const TopoDS_Face& face : loose) {
        tag_of_sewn.Bind(sewing.IsModified(face) ? sewing.Modified(face) : face, tag_of(face));
      }
      std::vector<TopoDS_Face> faces;
      std::vector<int> tags;
      TopTools_IndexedMapOfShape seen;
      for (TopExp_Explorer ex(sewn, TopAbs_FACE); ex.More(); ex.Next()) {
        if (seen.Contains(ex.Current())) continue;
        seen.Add(ex.Current());
        faces.push_back(TopoDS::Face(ex.Current()));
        tags.push_back(tag_of_sewn.IsBound(ex.Current()) ? tag_of_sewn.Find(ex.Current()) : kNoFaceTag);
      }
      mesh_shape(sewn, deflection, options.angular_deflection);
      int skipped = 0;
      const TriMesh part = weld_faces(faces, tags, refinement, nullptr, &skipped, sheet.warnings);
      skipped_total += skipped;
      append(sheet.mesh, part);
      sheet.faces_used += static_cast<int>(faces.size()) - skipped;
    }
    if (skipped_total > 0) {
      sheet.warnings.push_back(plural(skipped_total, "face") + " could not be tessellated (invalid geometry) and were left out");
    }
  });

  if (sheet.mesh.triangle_count() == 0) {
    throw Error(name + ": none of its faces could be tessellated (invalid or degenerate surfaces); "
                "repair the part in the CAD system and export it again");
  }
  bool orientable = true;
  orient_consistently(sheet.mesh, &orientable);
  if (!orientable) sheet.warnings.push_back("the sheet is not orientable (a Moebius-like band); triangle orientation is not consistent");
  remove_unused_vertices(sheet.mesh);
  return sheet;
}

}  // namespace blankflat
