#include "cad/load_sheet.hpp"

#include <BRepAdaptor_Surface.hxx>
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
#include "occt_countersinks.hpp"
#include "occt_read.hpp"
#include "occt_shapes.hpp"
#include "occt_sheet_solid.hpp"
#include "occt_weld.hpp"
#include "sheet_of_shape.hpp"
#include "welded_mesh_ops.hpp"

namespace blankflat {

namespace fs = std::filesystem;
using namespace cad_detail;

void cad_detail::check_bodies(const std::string& name, const CadOptions& options, int bodies) {
  if (!options.bodies.empty() && !options.faces.empty())
    throw Error(name + ": give --faces or --bodies, not both", ErrorCode::bad_option);
  for (const int b : options.bodies) {
    if (b < 0 || b >= bodies) {
      throw Error(name + ": there is no body " + std::to_string(b) + "; the file has bodies 0 to " +
                      std::to_string(bodies - 1) + " (see blankflat info)",
                  ErrorCode::bad_option);
    }
  }
}

void cad_detail::refuse_named_body(const std::string& name, int body, const std::string& note) {
  throw Error(name + ": body " + std::to_string(body) + " is not a sheet of constant thickness (" +
                  note +
                  "); --bodies names it, so leave it out there (blankflat info tells what each "
                  "body is)",
              ErrorCode::not_a_sheet);
}

std::vector<std::string> cad_detail::file_warnings(const ReadShape& read) {
  std::vector<std::string> warnings = read.warnings;
  // A unit the file does not name may be wrong by a factor of 25.4: the user must know.
  if (read.file_unit.find("assumed") != std::string::npos)
    warnings.push_back("the length unit is " + read.file_unit + "; check the blank's size");
  return warnings;
}

void cad_detail::check_cad_options(const CadOptions& o) {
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

namespace {

std::string mm(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4g mm", x);
  return text;
}

// The thickness to develop solid `index` with: the measured one, unless the user gave one,
// which must then agree with it.
double checked_thickness(const std::string& name, int index, double measured, double given) {
  if (given == 0.0) return measured;
  if (std::abs(given - measured) > thickness_tolerance(measured)) {
    throw Error(name + ": solid " + std::to_string(index) + " is " + mm(measured) +
                    " thick (measured between its sides), "
                    "but the thickness given is " +
                    mm(given) + "; leave the thickness out or give the measured one",
                ErrorCode::bad_option);
  }
  return given;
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
  if (!development.features.empty()) {
    std::string where;
    const size_t shown = std::min<size_t>(development.features.size(), 4);
    for (size_t i = 0; i < shown; ++i) where += (i == 0 ? "" : "; ") + development.features[i];
    if (shown < development.features.size())
      where += "; and " + std::to_string(development.features.size() - shown) + " more";
    const std::string outline =
        development.islands == 0
            ? ""
            : "; --forms outline leaves the " + plural(development.islands, "feature") +
                  " standing inside one flat face out of the blank instead, to be formed after "
                  "cutting";
    warnings.push_back(plural(static_cast<int>(development.features.size()), "face") +
                       " of formed features (embosses, drawn corners, bosses) cannot lie flat: "
                       "they are flattened with the strain they need, and the developable faces "
                       "round them keep their size (see --strain-map)" +
                       outline + ": " + where);
  }
  if (development.sharp > 0) {
    warnings.push_back(
        plural(development.sharp, "sharp edge") +
        " without a bend radius on either side developed as sharp corners: the blank length there "
        "leaves out their bend allowance");
  }
}

}  // namespace

namespace {

// What every step of load_sheet shares: the file's numbering of faces and edges, how fine to
// mesh, and the sheet as it grows.
struct Loading {
  const std::string& name;
  const CadOptions& options;
  const TopTools_IndexedMapOfShape& all_faces;
  const TopTools_IndexedMapOfShape& all_edges;  // numbers the edges as describe() lists them
  TagOf tag_of;
  EdgeNumber file_number;
  CadSheet& sheet;
  Refinement refinement{};
  double deflection = 0.0;
  int skipped = 0;                           // faces that could not be tessellated
  std::map<double, int> thicknesses{};       // of the sheet-metal solids developed
  std::vector<std::string> not_sheets{};     // "solid 2 (why not)": the solids left out
  Development loose_development{};           // the picked faces' charts and crease strips
  std::vector<TopoDS_Face> developed{};      // picked faces a sheet solid's development covers
  const AnalysedSolids* analysed = nullptr;  // solids analysed already, by body index
  const ProductMap* products = nullptr;      // the file's products, to name solids by
};

struct FaceChoice {
  std::vector<TopoDS_Face> loose;    // faces meshed as surfaces: the loose ones, or the picked
  std::vector<TopoDS_Face> picked;   // the faces --faces names, when it leaves some out
  std::vector<TopoDS_Shape> solids;  // developed as sheet metal, or searched for picked faces
  std::vector<int> solid_bodies;     // each solid's body index, as info lists the bodies
};

// A length of the part that bad bounding boxes (untrimmed surfaces) cannot inflate. A solid's
// area is its analysis's, when it has one: a panel's many-holed planes take long to integrate.
double size_of(const std::vector<TopoDS_Face>& faces, const FaceChoice& choice,
               const AnalysedSolids& analysed) {
  double area = 0.0;
  for (const TopoDS_Face& face : faces) area += face_area(face);
  for (size_t s = 0; s < choice.solids.size(); ++s) {
    const auto known = analysed.find(choice.solid_bodies[s]);
    if (known != analysed.end()) {
      area += 0.5 * known->second.area_total;
      continue;
    }
    for (TopExp_Explorer ex(choice.solids[s], TopAbs_FACE); ex.More(); ex.Next())
      area += 0.5 * face_area(TopoDS::Face(ex.Current()));
  }
  return std::sqrt(area);
}

FaceChoice choose_faces(const TopoDS_Shape& shape, const Loading& at) {
  FaceChoice choice;
  const std::vector<Body> bodies = bodies_of(shape);
  const std::set<int> wanted(at.options.bodies.begin(), at.options.bodies.end());
  check_bodies(at.name, at.options, static_cast<int>(bodies.size()));
  for (size_t b = 0; b < bodies.size(); ++b) {
    const Body& body = bodies[b];
    if (!wanted.empty() && !wanted.count(static_cast<int>(b))) continue;
    if (body.kind == "solid") {
      choice.solids.push_back(body.shape);
      choice.solid_bodies.push_back(static_cast<int>(b));
      continue;
    }
    for (TopExp_Explorer ex(body.shape, TopAbs_FACE); ex.More(); ex.Next())
      choice.loose.push_back(TopoDS::Face(ex.Current()));
  }
  const int count = at.all_faces.Extent();
  for (const int i : at.options.faces) {
    if (i < 0 || i >= count) {
      throw Error(at.name + ": there is no face " + std::to_string(i) +
                      "; the file has faces 0 to " + std::to_string(count - 1) +
                      " (see blankflat info)",
                  ErrorCode::bad_option);
    }
  }
  // Every face named is no choice at all: the part develops as without --faces.
  const std::set<int> named(at.options.faces.begin(), at.options.faces.end());
  if (!named.empty() && static_cast<int>(named.size()) < count) {
    for (const int i : named) choice.picked.push_back(TopoDS::Face(at.all_faces.FindKey(i + 1)));
    choice.loose = choice.picked;
  }
  return choice;
}

bool contains(const std::vector<TopoDS_Face>& faces, const TopoDS_Face& face) {
  return std::any_of(faces.begin(), faces.end(),
                     [&](const TopoDS_Face& f) { return f.IsSame(face); });
}

// True when every face rests in its exact development, a plane or a face that `charts` develops
// as a cylinder or cone: the flat shape of their triangles is then exact whatever their size, so
// the blank comes from the nodes on the CAD edges alone and interior points only cost time.
bool rests_exactly(const std::vector<TopoDS_Face>& faces, const std::vector<int>& tags,
                   const std::vector<FaceChart>& charts) {
  std::set<int> developed;
  for (const FaceChart& chart : charts) {
    if (chart.kind == FaceChart::Kind::cylinder || chart.kind == FaceChart::Kind::cone)
      developed.insert(chart.face);
  }
  for (size_t i = 0; i < faces.size(); ++i) {
    if (!developed.count(tags[i]) &&
        BRepAdaptor_Surface(faces[i], false).GetType() != GeomAbs_Plane)
      return false;
  }
  return true;
}

// The faces welded into one mesh, its creases opened and its charts in: with only their edges'
// nodes when the part leaves the edge length to blankflat and every face rests exactly, unless
// the mesh then does not rest flat (the faces close round a vertex, as an unrelieved corner) or
// has pieces to stitch; refined otherwise, as the strain spreads over the triangles.
TriMesh weld_sheet(const Loading& at, const std::vector<TopoDS_Face>& faces,
                   const std::vector<int>& tags, const EdgeNumber& number_of,
                   const Development& development, double thickness, std::vector<int>& skipped) {
  Refinement refinement = at.refinement;
  refinement.interior =
      at.options.max_edge_length != 0.0 || !rests_exactly(faces, tags, development.charts);
  while (true) {
    std::vector<std::string> said;
    TriMesh part = weld_faces(faces, tags, number_of, refinement, &skipped, said);
    open_creases(part, development.strips, thickness);
    part.charts.insert(part.charts.end(), development.charts.begin(), development.charts.end());
    if (refinement.interior ||
        (rests_flat(part) && !boundaries_touch(part, at.options.sewing_tolerance))) {
      at.sheet.warnings.insert(at.sheet.warnings.end(), said.begin(), said.end());
      return part;
    }
    refinement.interior = true;
  }
}

// The picked faces of `solid`, as oriented in it, each once.
std::vector<TopoDS_Face> picked_in(const TopoDS_Shape& solid,
                                   const std::vector<TopoDS_Face>& picked) {
  std::vector<TopoDS_Face> own;
  for (TopExp_Explorer ex(solid, TopAbs_FACE); ex.More(); ex.Next()) {
    const TopoDS_Face& face = TopoDS::Face(ex.Current());
    if (contains(picked, face) && !contains(own, face)) own.push_back(face);
  }
  return own;
}

// Records in the sheet the formed features that stand inside one flat face of `faces` (one
// side of `analysis`); with --forms outline, leaves their faces out of `faces`, `meshed` (the
// faces to mesh, one per face) and `tags` alike.
void record_forms(Loading& at, const SheetSolid& analysis, std::vector<TopoDS_Face>& faces,
                  std::vector<TopoDS_Face>& meshed, std::vector<int>& tags) {
  const bool outline = at.options.forms == FormHandling::outline;
  std::vector<TopoDS_Face> left_out;
  for (FormIsland& island : formed_features(analysis, faces).islands) {
    measure_island(island, analysis.size);
    FormFeature form;
    form.base = at.tag_of(island.base);
    for (const TopoDS_Face& face : island.faces) form.faces.push_back(at.tag_of(face));
    for (const TopoDS_Edge& edge : island.foot) form.foot_edges.push_back(at.file_number(edge));
    form.centre = {island.centre.X(), island.centre.Y(), island.centre.Z()};
    form.height = island.height;
    // A drawing shows a solid from its inner side: a base on that side faces whoever looks.
    form.up = island.outward == contains(analysis.side_b, island.base);
    form.meshed = !outline;
    at.sheet.forms.push_back(form);
    left_out.insert(left_out.end(), island.faces.begin(), island.faces.end());
  }
  if (!outline) return;
  for (size_t i = faces.size(); i-- > 0;) {
    if (!contains(left_out, faces[i])) continue;
    const auto at_i = static_cast<std::ptrdiff_t>(i);
    faces.erase(faces.begin() + at_i);
    meshed.erase(meshed.begin() + at_i);
    tags.erase(tags.begin() + at_i);
  }
}

// Develops sheet-metal solid `number` (its body index, as info lists the bodies) on its neutral
// layer: meshes its chosen side, or, when faces are picked, hands its charts to the picked faces'
// mesh.
void develop_solid(Loading& at, const TopoDS_Shape& solid, int number,
                   const std::vector<TopoDS_Face>& picked) {
  const std::vector<TopoDS_Face> own =
      picked.empty() ? std::vector<TopoDS_Face>{} : picked_in(solid, picked);
  if (!picked.empty() && own.empty()) return;
  const auto known = at.analysed->find(number);
  const SheetSolid analysis =
      known != at.analysed->end() ? known->second : analyse_sheet_solid(solid);
  if (!analysis.sheet) {
    if (!picked.empty()) return;  // its faces are plain surfaces
    if (!at.options.bodies.empty()) refuse_named_body(at.name, number, analysis.note);
    // Hardware, machined and printed parts share files with the sheet metal: left out.
    const int product = at.products->find(solid).first;
    const std::string named =
        product < 0 || at.products->products[static_cast<size_t>(product)].name.empty()
            ? ""
            : " \"" + at.products->products[static_cast<size_t>(product)].name + "\"";
    at.not_sheets.push_back("solid " + std::to_string(number) + named + " (" + analysis.note + ")");
    return;
  }
  CadSheet& sheet = at.sheet;
  const double t = checked_thickness(at.name, number, analysis.thickness, at.options.thickness);
  ++at.thicknesses[std::round(t * 1e6) / 1e6];
  sheet.thickness = t;
  std::vector<TopoDS_Face> faces = picked.empty() ? side_faces(analysis, at.options.side) : own;
  std::vector<int> tags;
  for (const TopoDS_Face& face : faces) tags.push_back(at.tag_of(face));
  // A laser cuts a countersunk hole at its narrowest section; the cone is a second operation.
  NarrowedHoles narrowed;
  if (picked.empty()) {
    narrowed = cut_holes_at_narrowest(solid, analysis, faces, tags);
    // Extruded holes' collars are formed after cutting: they are no part of the blank.
    for (size_t i = faces.size(); i-- > 0;) {
      if (!contains(narrowed.collars, faces[i])) continue;
      const auto at_i = static_cast<std::ptrdiff_t>(i);
      faces.erase(faces.begin() + at_i);
      narrowed.faces.erase(narrowed.faces.begin() + at_i);
      tags.erase(tags.begin() + at_i);
    }
  }
  if (picked.empty()) record_forms(at, analysis, faces, narrowed.faces, tags);
  const Development development =
      develop_side(analysis, t, faces, at.options.side, at.options.k_factor, at.tag_of);
  report(development, sheet.warnings);
  sheet.bends.insert(sheet.bends.end(), development.bends.begin(), development.bends.end());
  if (!picked.empty()) {
    // Meshed with the other picked faces, sewn to them.
    Development& loose = at.loose_development;
    loose.charts.insert(loose.charts.end(), development.charts.begin(), development.charts.end());
    loose.strips.insert(loose.strips.end(), development.strips.begin(), development.strips.end());
    at.developed.insert(at.developed.end(), own.begin(), own.end());
    return;
  }
  sheet.countersinks.insert(sheet.countersinks.end(), narrowed.countersinks.begin(),
                            narrowed.countersinks.end());
  sheet.warnings.insert(sheet.warnings.end(), narrowed.warnings.begin(), narrowed.warnings.end());
  mesh_shape(compound_of(narrowed.faces), at.deflection, at.options.angular_deflection);
  std::vector<int> skipped;
  TriMesh part = weld_sheet(at, narrowed.faces, tags, at.file_number, development, t, skipped);
  // The faces come with the solid's outward normals. A drawing shows the mesh's front, and
  // it shows every solid from its inner side (the inside of a tray: its flanges bend up).
  if (!faces.empty() && contains(analysis.side_a, faces.front())) {
    part.F.col(1).swap(part.F.col(2));
  }
  at.skipped += static_cast<int>(skipped.size());
  append_mesh(sheet.mesh, part);
  sheet.faces_used += static_cast<int>(faces.size() - skipped.size());
  ++sheet.solids;
}

// Refuses the faces whose surface folds back over itself, naming them.
void refuse_folded(const std::vector<TopoDS_Face>& surfaces, const Loading& at) {
  std::string folded;
  int folds = 0;
  for (const TopoDS_Face& face : surfaces) {
    if (!surface_folds(face)) continue;
    folded += (folds++ == 0 ? "" : ", ") + std::to_string(at.tag_of(face));
  }
  if (folds > 0) {
    throw Error(at.name + ": the surface of face" + (folds > 1 ? "s " : " ") + folded +
                    " folds back over itself (its normal turns right round between "
                    "neighbouring points), so no blank of it is right; leave it out with "
                    "--faces ('blankflat info' lists the faces), or repair it in the CAD "
                    "system",
                ErrorCode::folded);
  }
}

// The loose faces sewn, with each sewn face's tag and each sewn edge's file number (two file
// edges sewn into one: the lower number stands for both).
struct Sewn {
  TopoDS_Shape shape;
  TopTools_DataMapOfShapeInteger tag_of, number_of;
};

Sewn sew(const std::vector<TopoDS_Face>& loose, const Loading& at) {
  BRepBuilderAPI_Sewing sewing(at.options.sewing_tolerance);
  for (const TopoDS_Face& face : loose) sewing.Add(face);
  sewing.Perform();
  Sewn sewn;
  sewn.shape = sewing.SewedShape();
  for (const TopoDS_Face& face : loose) {
    sewn.tag_of.Bind(sewing.IsModified(face) ? sewing.Modified(face) : face, at.tag_of(face));
    for (TopExp_Explorer ex(face, TopAbs_EDGE); ex.More(); ex.Next()) {
      const TopoDS_Shape sewn_edge = sewing.IsModifiedSubShape(ex.Current())
                                         ? sewing.ModifiedSubShape(ex.Current())
                                         : ex.Current();
      const int number = at.all_edges.FindIndex(ex.Current()) - 1;
      if (!sewn.number_of.IsBound(sewn_edge) || number < sewn.number_of.Find(sewn_edge)) {
        sewn.number_of.Bind(sewn_edge, number);
      }
    }
  }
  // Every file edge that now goes by another's number, so --cut-edges may name either.
  std::set<std::array<int, 2>> sewn_into;
  for (const TopoDS_Face& face : loose) {
    for (TopExp_Explorer ex(face, TopAbs_EDGE); ex.More(); ex.Next()) {
      const TopoDS_Shape sewn_edge = sewing.IsModifiedSubShape(ex.Current())
                                         ? sewing.ModifiedSubShape(ex.Current())
                                         : ex.Current();
      const int number = at.all_edges.FindIndex(ex.Current()) - 1;
      const int standing = sewn.number_of.Find(sewn_edge);
      if (number != standing) sewn_into.insert({number, standing});
    }
  }
  at.sheet.sewn_edges.assign(sewn_into.begin(), sewn_into.end());
  return sewn;
}

// The smooth pieces of the sewn faces, as weld_faces takes them: each keeps its face's tag and
// its edges' numbers, and knows the sewn face it is of.
struct Pieces {
  SmoothPieces smooth;
  std::vector<TopoDS_Face> faces;
  std::vector<int> tags, owner;  // owner: the sewn face a piece is of, -1 when none
  int sewn_faces = 0;
  TopTools_DataMapOfShapeInteger number_of;  // edge pieces' file numbers
};

Pieces pieces_of_sewn(const Sewn& sewn) {
  Pieces out;
  out.smooth = split_at_creases(sewn.shape);
  for (TopTools_DataMapOfShapeInteger::Iterator it(sewn.number_of); it.More(); it.Next()) {
    for (const TopoDS_Shape& piece : pieces_of(out.smooth, it.Key(), TopAbs_EDGE)) {
      if (!out.number_of.IsBound(piece) || it.Value() < out.number_of.Find(piece))
        out.number_of.Bind(piece, it.Value());
    }
  }
  const TopTools_IndexedMapOfShape sewn_faces = face_map(sewn.shape);
  out.sewn_faces = sewn_faces.Extent();
  std::vector<int> tag_of_owner;  // by sewn face
  TopTools_DataMapOfShapeInteger owner_of_piece;
  for (int i = 1; i <= sewn_faces.Extent(); ++i) {
    tag_of_owner.push_back(sewn.tag_of.IsBound(sewn_faces(i)) ? sewn.tag_of.Find(sewn_faces(i))
                                                              : kNoFaceTag);
    for (const TopoDS_Shape& piece : pieces_of(out.smooth, sewn_faces(i), TopAbs_FACE)) {
      if (!owner_of_piece.IsBound(piece)) owner_of_piece.Bind(piece, i - 1);
    }
  }
  TopTools_IndexedMapOfShape seen;
  for (TopExp_Explorer ex(out.smooth.shape, TopAbs_FACE); ex.More(); ex.Next()) {
    if (seen.Contains(ex.Current())) continue;
    seen.Add(ex.Current());
    out.faces.push_back(TopoDS::Face(ex.Current()));
    out.owner.push_back(owner_of_piece.IsBound(ex.Current()) ? owner_of_piece.Find(ex.Current())
                                                             : -1);
    out.tags.push_back(out.owner.back() >= 0 ? tag_of_owner[out.owner.back()] : kNoFaceTag);
  }
  return out;
}

// Meshes the loose (or picked) faces as one sewn surface, split into smooth pieces.
void mesh_loose_faces(Loading& at, const std::vector<TopoDS_Face>& loose) {
  std::vector<TopoDS_Face> surfaces;
  for (const TopoDS_Face& face : loose) {
    if (!contains(at.developed, face)) surfaces.push_back(face);
  }
  refuse_folded(surfaces, at);
  const Development own = develop_surfaces(surfaces, at.tag_of);
  Development& development = at.loose_development;
  development.charts.insert(development.charts.end(), own.charts.begin(), own.charts.end());
  const Sewn sewn = sew(loose, at);
  if (at.options.refuse_closed_surfaces && free_edge_count(sewn.shape) == 0)
    throw Error(at.name + ": its " + plural(static_cast<int>(loose.size()), "face") +
                    " sew into a closed surface with no boundary, so it has no flat blank: "
                    "select only the faces to develop (one side of the sheet) with --faces, or "
                    "give CAD edges to cut it open along with --cut-edges ('blankflat info' "
                    "lists the edges by index)",
                ErrorCode::closed_surface);
  const Pieces pieces = pieces_of_sewn(sewn);
  const EdgeNumber number_of = [&pieces](const TopoDS_Edge& edge) {
    return pieces.number_of.IsBound(edge) ? pieces.number_of.Find(edge) : -1;
  };
  mesh_shape(pieces.smooth.shape, at.deflection, at.options.angular_deflection);
  CadSheet& sheet = at.sheet;
  std::vector<int> skipped;
  TriMesh part =
      weld_sheet(at, pieces.faces, pieces.tags, number_of, development, sheet.thickness, skipped);
  // Counted by sewn faces: one is left out when none of its pieces has triangles.
  std::vector<char> piece_meshed(pieces.faces.size(), 1);
  for (const int i : skipped) piece_meshed[static_cast<size_t>(i)] = 0;
  std::set<int> meshed;
  for (size_t i = 0; i < pieces.faces.size(); ++i) {
    if (piece_meshed[i]) meshed.insert(pieces.owner[i]);
  }
  meshed.erase(-1);
  at.skipped += pieces.sewn_faces - static_cast<int>(meshed.size());
  append_mesh(sheet.mesh, part);
  sheet.faces_used += static_cast<int>(meshed.size());
}

// Builds the sheet mesh of the shape read: sheet-metal solids developed, loose or picked faces
// sewn and meshed.
void build_sheet_mesh(const ReadShape& read, const std::string& name, const CadOptions& options,
                      const AnalysedSolids& analysed, CadSheet& sheet) {
  const TopoDS_Shape& shape = read.shape;
  const TopTools_IndexedMapOfShape all_faces = face_map(shape);
  TopTools_IndexedMapOfShape all_edges;
  TopExp::MapShapes(shape, TopAbs_EDGE, all_edges);
  Loading at{
      .name = name,
      .options = options,
      .all_faces = all_faces,
      .all_edges = all_edges,
      .tag_of = [&all_faces](const TopoDS_Face& face) { return all_faces.FindIndex(face) - 1; },
      .file_number =
          [&all_edges](const TopoDS_Edge& edge) {
            return all_edges.FindIndex(edge) - 1;  // -1 for an edge not in the file
          },
      .sheet = sheet,
      .analysed = &analysed,
      .products = &read.products};
  sheet.cad_faces = all_faces.Extent();
  const FaceChoice choice = choose_faces(shape, at);
  const double size = choice.picked.empty() ? size_of(choice.loose, choice, analysed)
                                            : size_of(choice.picked, {}, analysed);
  at.deflection = std::max(options.chordal_deflection, options.relative_deflection * size);
  sheet.chordal_deflection = at.deflection;
  sheet.max_edge_length =
      options.max_edge_length == 0.0 ? size / 40.0 : std::max(options.max_edge_length, 0.0);
  at.refinement = {sheet.max_edge_length, at.deflection, options.angular_deflection};
  std::vector<TopoDS_Face> loose = choice.loose;
  for (size_t s = 0; s < choice.solids.size(); ++s) {
    const TopoDS_Shape& solid = choice.solids[s];
    const int number = choice.solid_bodies[s];
    if (choice.picked.empty()) {
      develop_solid(at, solid, number, {});
      continue;
    }
    // Every face of a solid picked (one body of an assembly): it develops as a solid.
    const std::vector<TopoDS_Face> own = picked_in(solid, choice.picked);
    if (!own.empty() && static_cast<int>(own.size()) == face_map(solid).Extent()) {
      std::erase_if(loose, [&](const TopoDS_Face& face) { return contains(own, face); });
      develop_solid(at, solid, number, {});
    } else {
      develop_solid(at, solid, number, choice.picked);
    }
  }
  if (!at.not_sheets.empty()) {
    constexpr size_t kShown = 6;  // the rest are in blankflat info
    std::string which;
    for (size_t i = 0; i < std::min(kShown, at.not_sheets.size()); ++i)
      which += (i == 0 ? "" : "; ") + at.not_sheets[i];
    if (at.not_sheets.size() > kShown)
      which += "; and " + std::to_string(at.not_sheets.size() - kShown) + " more (blankflat info)";
    if (at.thicknesses.empty() && loose.empty()) {
      std::string what = at.not_sheets.front();  // "solid 0 "name" (why)"
      if (at.not_sheets.size() == 1) {
        what.insert(what.find(" ("), " is not a sheet of constant thickness");
      } else {
        what = "none of its " + std::to_string(at.not_sheets.size()) +
               " solids is a sheet of constant thickness: " + which;
      }
      throw Error(name + ": " + what +
                      "; blankflat develops surfaces and sheet-metal solids, so export the "
                      "sheet's surface or pick its faces",
                  ErrorCode::not_a_sheet);
    }
    sheet.warnings.push_back(plural(static_cast<int>(at.not_sheets.size()), "solid") +
                             " not sheet metal (hardware, machined or printed parts) were left "
                             "out: " +
                             which);
  }
  if (at.thicknesses.size() > 1)
    sheet.warnings.push_back(
        "the sheet-metal solids differ in thickness; the last one is reported");
  if (at.thicknesses.empty() && options.k_factor.source != KFactorRule::Source::none) {
    sheet.warnings.push_back(
        "the K-factor changes nothing here: a surface develops as it is, bends at their own "
        "radius; develop the sheet-metal solid to put each bend on its neutral layer");
  }
  if (!loose.empty()) mesh_loose_faces(at, loose);
  if (at.skipped > 0) {
    sheet.warnings.push_back(plural(at.skipped, "face") +
                             " could not be tessellated (invalid geometry) and were left out");
  }
}

// The checks and clean-up of the whole sheet mesh once every part of it is in.
void finish_sheet(const std::string& name, CadSheet& sheet) {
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
}

}  // namespace

CadSheet cad_detail::sheet_of_shape(const ReadShape& read, const fs::path& path,
                                    const CadOptions& options, const AnalysedSolids& analysed) {
  const std::string name = path.string();
  CadSheet sheet;
  sheet.warnings = file_warnings(read);
  sheet.thickness = options.thickness;
  guarded(path, "building the sheet mesh",
          [&] { build_sheet_mesh(read, name, options, analysed, sheet); });
  finish_sheet(name, sheet);
  return sheet;
}

ReadFile cad_detail::read_file(const fs::path& path, const CadOptions& given) {
  check_cad_options(given);
  const auto started = std::chrono::steady_clock::now();
  ReadFile file;
  file.read = read_shape(path);
  file.options = guarded(path, "finding the products",
                         [&] { return with_named_bodies(file.read, path.string(), given); });
  file.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return file;
}

CadSheet load_sheet(const fs::path& path, const CadOptions& options) {
  OcctSession session(options.verbose);
  const ReadFile file = read_file(path, options);
  const auto was_read = std::chrono::steady_clock::now();
  CadSheet sheet = sheet_of_shape(file.read, path, file.options);
  sheet.read_seconds = file.seconds;
  sheet.tessellate_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - was_read).count();
  return sheet;
}

}  // namespace blankflat
