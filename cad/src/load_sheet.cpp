#include "cad/load_sheet.hpp"

#include <BRepBuilderAPI_Sewing.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_DataMapOfShapeInteger.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS.hxx>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "mesh/clean.hpp"
#include "mesh/topology.hpp"
#include "occt_read.hpp"
#include "occt_shapes.hpp"
#include "occt_sheet_solid.hpp"
#include "occt_weld.hpp"
#include "sheet_mesh_ops.hpp"

namespace blankflat {

namespace fs = std::filesystem;
using namespace cad_detail;

namespace {

void check_options(const CadOptions& o) {
  const auto fail = [](const std::string& what) {
    throw Error("invalid CAD option: " + what, ErrorCode::bad_option);
  };
  if (!(o.sewing_tolerance > 0.0)) fail("the sewing tolerance must be > 0 mm");
  if (!(o.chordal_deflection > 0.0)) fail("the chordal deflection must be > 0 mm");
  if (!(o.relative_deflection >= 0.0)) fail("the relative deflection must be >= 0");
  if (!(o.angular_deflection > 0.0 && o.angular_deflection < M_PI))
    fail("the angular deflection must lie in (0, pi) rad");
  if (!(o.thickness >= 0.0)) fail("the thickness must be >= 0 mm (0 detects it)");
  if (std::isnan(o.max_edge_length)) fail("the maximum edge length must be a number");
  check_k_factor_rule(o.k_factor);
}

std::string mm(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4g mm", x);
  return text;
}

// The thickness to develop solid `index` with: the measured one, unless the user gave one,
// which must then agree with it.
double checked_thickness(const std::string& name, int index, double measured, double given) {
  if (given == 0.0) return measured;
  if (std::abs(given - measured) > std::max(0.02 * measured, 1e-3)) {
    throw Error(name + ": solid " + std::to_string(index) + " is " + mm(measured) +
                    " thick (measured between its sides), "
                    "but the thickness given is " +
                    mm(given) + "; leave the thickness out or give the measured one",
                ErrorCode::bad_option);
  }
  return given;
}

// A length of the part that bad bounding boxes (untrimmed surfaces) cannot inflate.
double size_of(const std::vector<TopoDS_Face>& faces, const std::vector<TopoDS_Shape>& solids) {
  double area = 0.0;
  for (const TopoDS_Face& face : faces) area += face_area(face);
  for (const TopoDS_Shape& solid : solids) {
    for (TopExp_Explorer ex(solid, TopAbs_FACE); ex.More(); ex.Next())
      area += 0.5 * face_area(TopoDS::Face(ex.Current()));
  }
  return std::sqrt(area);
}

std::string plural(int n, const char* word) {
  return std::to_string(n) + " " + word + (n == 1 ? "" : "s");
}

void report(const Development& development, std::vector<std::string>& warnings) {
  if (development.freeform > 0) {
    warnings.push_back(
        plural(development.freeform, "curved face") +
        " of a sheet-metal solid are neither cylinders nor cones: they develop as the meshed side, "
        "not on the neutral layer");
  }
  if (development.walls > 0) {
    warnings.push_back(
        plural(development.walls, "face") +
        " picked from a sheet-metal solid lie across its thickness (its edge or a hole's side), "
        "not on one of its sides: they are developed as plain surfaces joined to the blank");
  }
  if (development.sharp > 0) {
    warnings.push_back(
        plural(development.sharp, "sharp edge") +
        " without a bend radius on either side developed as sharp corners: the blank length there "
        "leaves out their bend allowance");
  }
}

}  // namespace

CadSheet load_sheet(const fs::path& path, const CadOptions& options) {
  check_options(options);
  OcctSession session(options.verbose);
  const auto started = std::chrono::steady_clock::now();
  ReadShape read = read_shape(path);
  const auto was_read = std::chrono::steady_clock::now();
  const std::string name = path.string();
  CadSheet sheet;
  sheet.read_seconds = std::chrono::duration<double>(was_read - started).count();
  sheet.warnings = read.warnings;
  sheet.thickness = options.thickness;

  guarded(path, "building the sheet mesh", [&] {
    const TopTools_IndexedMapOfShape all_faces = face_map(read.shape);
    sheet.cad_faces = all_faces.Extent();
    const TagOf tag_of = [&all_faces](const TopoDS_Face& face) {
      return all_faces.FindIndex(face) - 1;
    };
    TopTools_IndexedMapOfShape all_edges;  // numbers the edges as describe() lists them
    TopExp::MapShapes(read.shape, TopAbs_EDGE, all_edges);
    const EdgeNumber file_number = [&all_edges](const TopoDS_Edge& edge) {
      const int index = all_edges.FindIndex(edge);
      return index > 0 ? index : -1;
    };

    std::vector<TopoDS_Face> loose, picked;
    std::vector<TopoDS_Shape> solids;
    for (const Body& body : bodies_of(read.shape)) {
      if (body.kind == "solid") {
        solids.push_back(body.shape);
        continue;
      }
      for (TopExp_Explorer ex(body.shape, TopAbs_FACE); ex.More(); ex.Next())
        loose.push_back(TopoDS::Face(ex.Current()));
    }
    for (const int i : options.faces) {
      if (i < 0 || i >= all_faces.Extent()) {
        throw Error(name + ": there is no face " + std::to_string(i) +
                        "; the file has faces 0 to " + std::to_string(all_faces.Extent() - 1) +
                        " (see blankflat info)",
                    ErrorCode::bad_option);
      }
    }
    // Every face named is no choice at all: the part develops as without --faces.
    const std::set<int> named(options.faces.begin(), options.faces.end());
    if (!named.empty() && static_cast<int>(named.size()) < all_faces.Extent()) {
      for (const int i : named) picked.push_back(TopoDS::Face(all_faces.FindKey(i + 1)));
      loose = picked;
    }

    const double size = picked.empty() ? size_of(loose, solids) : size_of(picked, {});
    const double deflection =
        std::max(options.chordal_deflection, options.relative_deflection * size);
    sheet.chordal_deflection = deflection;
    sheet.max_edge_length =
        options.max_edge_length == 0.0 ? size / 40.0 : std::max(options.max_edge_length, 0.0);
    const Refinement refinement{sheet.max_edge_length, deflection, options.angular_deflection};
    int skipped_total = 0;
    std::map<double, int> thicknesses;
    Development loose_development;
    std::vector<TopoDS_Face> developed;  // loose faces a sheet solid's development covers
    for (size_t s = 0; s < solids.size(); ++s) {
      std::vector<TopoDS_Face> own;  // picked faces of this solid, as oriented in it
      if (!picked.empty()) {
        for (TopExp_Explorer ex(solids[s], TopAbs_FACE); ex.More(); ex.Next()) {
          const TopoDS_Face& face = TopoDS::Face(ex.Current());
          const bool wanted = std::any_of(picked.begin(), picked.end(),
                                          [&](const TopoDS_Face& f) { return f.IsSame(face); });
          const bool seen = std::any_of(own.begin(), own.end(),
                                        [&](const TopoDS_Face& f) { return f.IsSame(face); });
          if (wanted && !seen) own.push_back(face);
        }
        if (own.empty()) continue;
      }
      mesh_shape(solids[s], deflection, options.angular_deflection);
      const SheetSolid analysis = analyse_sheet_solid(solids[s]);
      if (!analysis.sheet) {
        if (!picked.empty()) continue;  // its faces are plain surfaces
        throw Error(name + ": solid " + std::to_string(s + 1) +
                        " is not a sheet of constant thickness (" + analysis.note +
                        "); blankflat develops surfaces and sheet-metal solids, so export "
                        "the sheet's surface or pick its faces",
                    ErrorCode::not_a_sheet);
      }
      const double t =
          checked_thickness(name, static_cast<int>(s) + 1, analysis.thickness, options.thickness);
      ++thicknesses[std::round(t * 1e6) / 1e6];
      sheet.thickness = t;
      const std::vector<TopoDS_Face> faces =
          picked.empty() ? side_faces(analysis, options.side) : own;
      const Development development =
          develop_side(analysis, t, faces, options.side, options.k_factor, tag_of);
      report(development, sheet.warnings);
      sheet.bends.insert(sheet.bends.end(), development.bends.begin(), development.bends.end());
      if (!picked.empty()) {
        // Meshed with the other picked faces, sewn to them.
        loose_development.charts.insert(loose_development.charts.end(), development.charts.begin(),
                                        development.charts.end());
        loose_development.strips.insert(loose_development.strips.end(), development.strips.begin(),
                                        development.strips.end());
        developed.insert(developed.end(), own.begin(), own.end());
        continue;
      }
      std::vector<int> tags;
      for (const TopoDS_Face& face : faces) tags.push_back(tag_of(face));
      std::vector<int> skipped;
      TriMesh part = weld_faces(faces, tags, file_number, refinement, &skipped, sheet.warnings);
      open_creases(part, development.strips, t);
      // The faces come with the solid's outward normals. A drawing shows the mesh's front, and
      // it shows every solid from its inner side (the inside of a tray: its flanges bend up).
      if (!faces.empty() && !analysis.side_a.empty() &&
          faces.front().IsSame(analysis.side_a.front())) {
        part.F.col(1).swap(part.F.col(2));
      }
      part.charts.insert(part.charts.end(), development.charts.begin(), development.charts.end());
      skipped_total += static_cast<int>(skipped.size());
      append_mesh(sheet.mesh, part);
      sheet.faces_used += static_cast<int>(faces.size() - skipped.size());
      ++sheet.solids;
    }
    if (thicknesses.size() > 1)
      sheet.warnings.push_back(
          "the sheet-metal solids differ in thickness; the last one is reported");
    const bool solid_sheet = !thicknesses.empty();
    if (!solid_sheet && options.k_factor.source != KFactorRule::Source::none) {
      sheet.warnings.push_back(
          "the K-factor changes nothing here: a surface develops as it is, bends at their own "
          "radius; develop the sheet-metal solid to put each bend on its neutral layer");
    }

    if (!loose.empty()) {
      std::vector<TopoDS_Face> surfaces;
      for (const TopoDS_Face& face : loose) {
        if (std::none_of(developed.begin(), developed.end(),
                         [&](const TopoDS_Face& f) { return f.IsSame(face); })) {
          surfaces.push_back(face);
        }
      }
      std::string folded;  // the faces whose surface folds back over itself
      int folds = 0;
      for (const TopoDS_Face& face : surfaces) {
        if (!surface_folds(face)) continue;
        folded += (folds++ == 0 ? "" : ", ") + std::to_string(tag_of(face));
      }
      if (folds > 0) {
        throw Error(name + ": the surface of face" + (folds > 1 ? "s " : " ") + folded +
                        " folds back over itself (its normal turns right round between "
                        "neighbouring points), so no blank of it is right; leave it out with "
                        "--faces ('blankflat info' lists the faces), or repair it in the CAD "
                        "system",
                    ErrorCode::folded);
      }
      const Development own = develop_surfaces(surfaces, tag_of);
      loose_development.charts.insert(loose_development.charts.end(), own.charts.begin(),
                                      own.charts.end());
      BRepBuilderAPI_Sewing sewing(options.sewing_tolerance);
      for (const TopoDS_Face& face : loose) sewing.Add(face);
      sewing.Perform();
      const TopoDS_Shape sewn = sewing.SewedShape();
      TopTools_DataMapOfShapeInteger tag_of_sewn, number_of_sewn;
      for (const TopoDS_Face& face : loose) {
        tag_of_sewn.Bind(sewing.IsModified(face) ? sewing.Modified(face) : face, tag_of(face));
        for (TopExp_Explorer ex(face, TopAbs_EDGE); ex.More(); ex.Next()) {
          const TopoDS_Shape sewn_edge = sewing.IsModifiedSubShape(ex.Current())
                                             ? sewing.ModifiedSubShape(ex.Current())
                                             : ex.Current();
          // Two file edges sewn into one: the lower number stands for both.
          const int number = all_edges.FindIndex(ex.Current());
          if (!number_of_sewn.IsBound(sewn_edge) || number < number_of_sewn.Find(sewn_edge)) {
            number_of_sewn.Bind(sewn_edge, number);
          }
        }
      }
      // Meshed in smooth pieces: each piece keeps its face's tag and its edges' numbers.
      const SmoothPieces smooth = split_at_creases(sewn);
      TopTools_DataMapOfShapeInteger number_of_piece, owner_of_piece;
      for (TopTools_DataMapOfShapeInteger::Iterator it(number_of_sewn); it.More(); it.Next()) {
        for (const TopoDS_Shape& piece : pieces_of(smooth, it.Key(), TopAbs_EDGE)) {
          if (!number_of_piece.IsBound(piece) || it.Value() < number_of_piece.Find(piece))
            number_of_piece.Bind(piece, it.Value());
        }
      }
      const EdgeNumber sewn_number = [&number_of_piece](const TopoDS_Edge& edge) {
        return number_of_piece.IsBound(edge) ? number_of_piece.Find(edge) : -1;
      };
      const TopTools_IndexedMapOfShape sewn_faces = face_map(sewn);
      std::vector<int> tag_of_owner;  // by sewn face
      for (int i = 1; i <= sewn_faces.Extent(); ++i) {
        tag_of_owner.push_back(tag_of_sewn.IsBound(sewn_faces(i)) ? tag_of_sewn.Find(sewn_faces(i))
                                                                  : kNoFaceTag);
        for (const TopoDS_Shape& piece : pieces_of(smooth, sewn_faces(i), TopAbs_FACE)) {
          if (!owner_of_piece.IsBound(piece)) owner_of_piece.Bind(piece, i - 1);
        }
      }
      std::vector<TopoDS_Face> faces;
      std::vector<int> tags, owner;  // owner: the sewn face a piece is of
      TopTools_IndexedMapOfShape seen;
      for (TopExp_Explorer ex(smooth.shape, TopAbs_FACE); ex.More(); ex.Next()) {
        if (seen.Contains(ex.Current())) continue;
        seen.Add(ex.Current());
        faces.push_back(TopoDS::Face(ex.Current()));
        owner.push_back(owner_of_piece.IsBound(ex.Current()) ? owner_of_piece.Find(ex.Current())
                                                             : -1);
        tags.push_back(owner.back() >= 0 ? tag_of_owner[owner.back()] : kNoFaceTag);
      }
      mesh_shape(smooth.shape, deflection, options.angular_deflection);
      std::vector<int> skipped;
      TriMesh part = weld_faces(faces, tags, sewn_number, refinement, &skipped, sheet.warnings);
      // Counted by sewn faces: one is left out when none of its pieces has triangles.
      std::vector<char> piece_meshed(faces.size(), 1);
      for (const int i : skipped) piece_meshed[static_cast<size_t>(i)] = 0;
      std::set<int> meshed;
      for (size_t i = 0; i < faces.size(); ++i) {
        if (piece_meshed[i]) meshed.insert(owner[i]);
      }
      open_creases(part, loose_development.strips, sheet.thickness);
      part.charts.insert(part.charts.end(), loose_development.charts.begin(),
                         loose_development.charts.end());
      meshed.erase(-1);
      skipped_total += static_cast<int>(tag_of_owner.size() - meshed.size());
      append_mesh(sheet.mesh, part);
      sheet.faces_used += static_cast<int>(meshed.size());
    }
    if (skipped_total > 0) {
      sheet.warnings.push_back(plural(skipped_total, "face") +
                               " could not be tessellated (invalid geometry) and were left out");
    }
  });

  if (sheet.mesh.triangle_count() == 0) {
    throw Error(name +
                    ": none of its faces could be tessellated (invalid or degenerate surfaces); "
                    "repair the part in the CAD system and export it again",
                ErrorCode::damaged_file);
  }
  sheet.folded_points = strongly_curved_vertices(sheet.mesh);
  if (const int curved = sheet.folded_points; curved > 0) {
    sheet.warnings.push_back(
        plural(curved, "point") +
        " inside the mesh have triangles whose angles add up to far from "
        "360 degrees (a tessellation folded over itself, or a cone's apex): the blank is distorted "
        "around them; try another --deflection or --max-edge");
  }
  bool orientable = true;
  orient_consistently(sheet.mesh, &orientable);
  if (!orientable)
    sheet.warnings.push_back(
        "the sheet is not orientable (a Moebius-like band); triangle orientation is not "
        "consistent");
  remove_unused_vertices(sheet.mesh);
  sheet.tessellate_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - was_read).count();
  return sheet;
}

}  // namespace blankflat
