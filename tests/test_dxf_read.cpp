// The DXF reader, the drawing model's moves and merges, and the cut loops of a drawing: our own
// blanks read back, hand-written LINE/ARC soup, units, bad files, the vendors' flat patterns.

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include "cad/load_sheet.hpp"
#include "export/blanks.hpp"
#include "export/countersinks.hpp"
#include "export/cut_loops.hpp"
#include "export/dxf.hpp"
#include "export/dxf_read.hpp"
#include "export/orient.hpp"
#include "flatten/flatten.hpp"
#include "sheet/sheet.hpp"
#include "support.hpp"

using namespace blankflat;
namespace fs = std::filesystem;
using Eigen::Vector2d;

namespace {

constexpr double kPi = std::numbers::pi;

// The blanks of a sample part as flatten makes them, with bend lines and countersinks.
std::vector<Blank> sample_blanks(const std::string& file) {
  const CadSheet part = load_sheet(test::samples_dir() / file);
  const std::vector<Sheet> sheets = prepare_sheets(part.mesh);
  REQUIRE(sheets.size() == 1);
  FlattenOptions options;
  options.thickness = part.thickness > 0.0 ? part.thickness : 1.0;  // a surface has none
  const FlatResult flat = flatten(sheets[0].mesh, options);
  const auto uv = orient_blanks(sheets[0].mesh, flat.uv);
  std::vector<Blank> blanks = extract_blanks(sheets[0].mesh, uv);
  locate_bend_lines(blanks, sheets[0].mesh, uv, part.bends);
  locate_countersinks(blanks, sheets[0].mesh, uv, part.countersinks);
  return blanks;
}

DxfRead read_text(const std::string& text, const std::string& name = "drawing.dxf") {
  std::istringstream in(text);
  return blankflat::read_dxf(in, name);
}

// The entities on the layer named `layer`.
std::vector<const DrawingEntity*> on_layer(const Drawing& d, const std::string& layer) {
  std::vector<const DrawingEntity*> out;
  for (const DrawingEntity& e : d.entities) {
    if (d.layers.at(static_cast<size_t>(e.layer)).name == layer) out.push_back(&e);
  }
  return out;
}

bool same_contour(const Contour& a, const Contour& b) {
  if (a.is_circle || b.is_circle) {
    return a.is_circle == b.is_circle && (a.centre - b.centre).norm() <= 1e-9 &&
           std::abs(a.radius - b.radius) <= 1e-9;
  }
  if (a.closed != b.closed || a.points.size() != b.points.size() ||
      a.bulges.size() != b.bulges.size())
    return false;
  for (size_t i = 0; i < a.points.size(); ++i) {
    if ((a.points[i] - b.points[i]).cwiseAbs().maxCoeff() > 1e-9) return false;
  }
  for (size_t i = 0; i < a.bulges.size(); ++i) {
    if (std::abs(a.bulges[i] - b.bulges[i]) > 1e-9) return false;
  }
  return true;
}

// Writes DXF groups the way other programs do: CRLF line ends, codes right-aligned with
// trailing spaces on some.
class DxfText {
 public:
  DxfText& g(int code, const std::string& value) {
    text_ += (code % 2 == 0 ? std::to_string(code) + "  " : "  " + std::to_string(code)) + "\r\n" +
             value + "\r\n";
    return *this;
  }
  DxfText& g(int code, double value) {
    std::ostringstream s;
    s.precision(17);
    s << value;
    return g(code, s.str());
  }
  DxfText& line(const Vector2d& a, const Vector2d& b, const std::string& layer,
                const std::string& linetype = "") {
    g(0, "LINE").g(8, layer);
    if (!linetype.empty()) g(6, linetype);
    return g(10, a.x()).g(20, a.y()).g(30, 0.0).g(11, b.x()).g(21, b.y()).g(31, 0.0);
  }
  DxfText& arc(const Vector2d& c, double r, double from_deg, double to_deg,
               const std::string& layer) {
    return g(0, "ARC").g(8, layer).g(10, c.x()).g(20, c.y()).g(40, r).g(50, from_deg).g(51, to_deg);
  }
  const std::string& str() const { return text_; }

 private:
  std::string text_;
};

// A 100 x 50 plate with corners rounded r 5 drawn as separate LINEs and ARCs (some lines
// reversed, one side given twice, one corner an open LWPOLYLINE), a Ø20 hole, a bend line in
// CENTER, a dashed line, a loose line touching a corner, a text and a SPLINE; in `units`.
std::string soup_dxf(int insunits) {
  DxfText d;
  d.g(0, "SECTION")
      .g(2, "HEADER")
      .g(9, "$ACADVER")
      .g(1, "AC1009")
      .g(9, "$INSUNITS")
      .g(70, std::to_string(insunits));
  d.g(0, "ENDSEC");
  d.g(0, "SECTION").g(2, "TABLES").g(0, "TABLE").g(2, "LAYER").g(70, "2");
  d.g(0, "LAYER").g(2, "CUT").g(70, "0").g(62, "-1").g(6, "CONTINUOUS");
  d.g(0, "LAYER").g(2, "HIDDEN_LINES").g(70, "0").g(62, "3").g(6, "HIDDEN2");
  d.g(0, "ENDTAB").g(0, "ENDSEC");
  d.g(0, "SECTION").g(2, "ENTITIES");
  d.line({5, 0}, {95, 0}, "CUT");
  d.arc({95, 5}, 5, 270, 0, "CUT");
  d.line({100, 45}, {100, 5}, "CUT");  // reversed
  d.arc({95, 45}, 5, 0, 90, "CUT");
  d.line({5, 50}, {95, 50}, "CUT");  // reversed
  d.arc({5, 45}, 5, 90, 180, "CUT");
  d.line({0, 45}, {0, 5}, "CUT");
  // The last corner as an open polyline of one arc, from (0, 5) to (5, 0): a quarter turn
  // counter-clockwise about (5, 5), bulge tan(90° / 4).
  d.g(0, "LWPOLYLINE").g(8, "CUT").g(90, "2").g(70, "0");
  d.g(10, 0.0).g(20, 5.0).g(42, std::tan(kPi / 8)).g(10, 5.0).g(20, 0.0);
  d.line({95, 0}, {5, 0}, "CUT");  // the bottom side again, reversed
  d.g(0, "CIRCLE").g(8, "CUT").g(10, 50.0).g(20, 25.0).g(40, 10.0);
  d.line({20, 0}, {20, 50}, "CUT", "CENTER");
  d.line({30, 0}, {30, 50}, "HIDDEN_LINES");
  d.line({100, 5}, {110, 5}, "CUT");  // a loose end
  d.g(0, "TEXT").g(8, "NOTES").g(10, 10.0).g(20, -10.0).g(40, 2.5).g(1, "PLATE");
  d.g(0, "SPLINE").g(8, "CUT").g(70, "8");
  d.g(0, "ENDSEC").g(0, "EOF");
  return d.str();
}

}  // namespace

TEST_CASE("blanks written as DXF read back to the same contours, layers and styles", "[dxf-read]") {
  const fs::path dir = test::scratch_dir("dxf-read-roundtrip");
  // What the parts hold between them, so that each kind is read back at least once.
  int arcs = 0, circles = 0, bends = 0, marks = 0;
  for (const char* file : {"bspline_panel.step", "tray_round_corner.step", "bracket_z.step",
                           "strip_countersunk.step"}) {
    const std::vector<Blank> blanks = sample_blanks(file);
    for (const DxfVersion version : {DxfVersion::r2000, DxfVersion::r12}) {
      INFO(file << (version == DxfVersion::r12 ? " R12" : " R2000"));
      DxfOptions options;
      options.version = version;
      options.notes = true;
      options.part_name = "strip";
      options.content.bend_labels = true;
      options.content.bend_lines = BendLineStyle::both;
      options.content.center_marks = true;
      const fs::path path = dir / "part.dxf";
      write_dxf(path, blanks, options);
      const DxfRead read = blankflat::read_dxf(path);
      const Drawing& d = read.drawing;
      CHECK(read.skipped.empty());

      const LayerSet layers = blankflat_layers();
      for (const auto& [role, style] : {std::pair{LayerRole::outline, LineStyle::continuous},
                                        {LayerRole::holes, LineStyle::continuous},
                                        {LayerRole::bend_up, LineStyle::center},
                                        {LayerRole::bend_tangent, LineStyle::dashed},
                                        {LayerRole::countersinks, LineStyle::dashed}}) {
        const int layer = find_layer(d, layers[role].name);
        REQUIRE(layer >= 0);
        CHECK(d.layers[layer].colour == layers[role].colour);
        CHECK(d.layers[layer].style == style);
      }

      size_t holes = 0, bend_pieces = 0, countersinks = 0;
      for (const Blank& blank : blanks) {
        holes += blank.holes.size();
        countersinks += blank.countersinks.size();
        for (const BendLine& bend : blank.bend_lines) bend_pieces += drawn_pieces(bend).size();
        arcs += static_cast<int>(std::count_if(blank.outer.bulges.begin(), blank.outer.bulges.end(),
                                               [](double b) { return b != 0.0; }));
        circles += static_cast<int>(std::count_if(blank.holes.begin(), blank.holes.end(),
                                                  [](const Contour& c) { return c.is_circle; }));
      }
      bends += static_cast<int>(bend_pieces);
      marks += static_cast<int>(countersinks);
      const auto outlines = on_layer(d, "OUTLINE");
      const auto hole_entities = on_layer(d, "HOLES");
      REQUIRE(outlines.size() == blanks.size());
      REQUIRE(hole_entities.size() == holes);
      size_t h = 0;
      for (size_t b = 0; b < blanks.size(); ++b) {
        CHECK(same_contour(outlines[b]->curve, blanks[b].outer));
        for (const Contour& hole : blanks[b].holes)
          CHECK(same_contour(hole_entities[h++]->curve, hole));
      }
      for (const char* layer : {"BEND_UP", "BEND_DOWN"}) {
        for (const DrawingEntity* e : on_layer(d, layer)) {
          CHECK(e->kind == DrawingEntity::Kind::line);
          CHECK(e->style == LineStyle::center);
          --bend_pieces;
        }
      }
      CHECK(bend_pieces == 0);
      size_t dashed_circles = 0;
      for (const DrawingEntity* e : on_layer(d, "COUNTERSINK")) {
        if (e->kind == DrawingEntity::Kind::curve && e->curve.is_circle) {
          CHECK(e->style == LineStyle::dashed);
          ++dashed_circles;
        }
      }
      CHECK(dashed_circles == countersinks);
      const auto notes = on_layer(d, "NOTES");
      REQUIRE(notes.size() >= 2);
      CHECK(notes[0]->kind == DrawingEntity::Kind::text);
      CHECK(notes[0]->text == "strip");

      // The cut: the outlines and holes, not the centre marks' crosses or the dashed marks.
      const std::vector<CutLoop> loops = cut_loops(d, 1e-6);
      CHECK(loops.size() == blanks.size() + holes);
    }
  }
  CHECK(arcs > 0);
  CHECK(circles > 0);
  CHECK(bends > 0);
  CHECK(marks > 0);
}

TEST_CASE("LINE and ARC soup chains into its plate and hole, CRLF and all", "[dxf-read]") {
  const DxfRead read = read_text(soup_dxf(4));
  const Drawing& d = read.drawing;
  CHECK(read.skipped == std::vector<std::string>{"1 SPLINE"});
  const int cut = find_layer(d, "cut");
  REQUIRE(cut >= 0);
  CHECK(d.layers[cut].colour == 1);  // switched off, colour kept
  CHECK(d.layers[static_cast<size_t>(find_layer(d, "HIDDEN_LINES"))].style == LineStyle::dashed);
  const int notes = find_layer(d, "NOTES");  // not in the table
  REQUIRE(notes >= 0);
  CHECK(d.layers[notes].colour == 7);
  const DrawingEntity& text = d.entities.back();
  CHECK(text.kind == DrawingEntity::Kind::text);
  CHECK(text.text == "PLATE");
  CHECK(text.at == Vector2d(10.0, -10.0));

  const std::vector<CutLoop> loops = cut_loops(d, 1e-6);
  REQUIRE(loops.size() == 2);
  const CutLoop& plate = loops[0];
  CHECK(plate.entities.size() == 8);
  CHECK(plate.layer == cut);
  CHECK(std::abs(signed_area(plate.contour)) ==
        Approx(100.0 * 50.0 - (4.0 - kPi) * 25.0).epsilon(1e-12));
  CHECK(length(plate.contour) == Approx(2 * 90 + 2 * 40 + 2 * kPi * 5).epsilon(1e-12));
  const CutLoop& hole = loops[1];
  CHECK(hole.contour.is_circle);
  CHECK(std::abs(signed_area(hole.contour)) == Approx(kPi * 100.0).epsilon(1e-12));
  // The same loops whatever order the file gives the pieces in.
  Drawing shuffled = d;
  std::reverse(shuffled.entities.begin(), shuffled.entities.end());
  const std::vector<CutLoop> again = cut_loops(shuffled, 1e-6);
  REQUIRE(again.size() == 2);
  CHECK(std::abs(signed_area(again[1].contour)) == Approx(std::abs(signed_area(plate.contour))));
  // Ends apart by more than the tolerance chain into nothing: each piece has a loose end in turn.
  Drawing gap = d;
  gap.entities[6].curve.points[0].x() += 1e-3;
  CHECK(cut_loops(gap, 1e-4).size() == 1);
  CHECK(cut_loops(gap, 2e-3).size() == 2);
}

TEST_CASE("DXFs that ezdxf writes, R12 and R2000, read as it drew them", "[dxf-read]") {
  const fs::path dir = test::scratch_dir("dxf-read-ezdxf");
  // In cm: a 10 x 5 rectangle with one side an arc of bulge 0.5, a hole r 1, a half disc of an
  // ARC and a LINE, a bend line on a CENTER layer, a text, and a block reference or a SPLINE.
  const std::string script = R"(
import sys, ezdxf
for version in ("R12", "R2000"):
    doc = ezdxf.new(version)
    doc.header["$INSUNITS"] = 5
    doc.layers.add("CUT", color=1)
    doc.layers.add("BEND", color=3, linetype="CENTER")
    msp = doc.modelspace()
    pts = [(0, 0, 0), (10, 0, 0.5), (10, 5, 0), (0, 5, 0)]
    if version == "R12":
        msp.add_polyline2d(pts, format="xyb", close=True, dxfattribs={"layer": "CUT"})
        doc.blocks.new("MARK").add_line((0, 0), (1, 1))
        msp.add_blockref("MARK", (0, 0))
    else:
        msp.add_lwpolyline(pts, format="xyb", close=True, dxfattribs={"layer": "CUT"})
        msp.add_spline([(0, 0), (1, 1), (2, 0), (3, 1)])
    msp.add_circle((3, 2.5), 1, dxfattribs={"layer": "CUT"})
    msp.add_line((5, 0), (5, 5), dxfattribs={"layer": "BEND"})
    msp.add_arc((20, 0), 2, 0, 180, dxfattribs={"layer": "CUT"})
    msp.add_line((18, 0), (22, 0), dxfattribs={"layer": "CUT"})
    msp.add_text("HELLO", dxfattribs={"layer": "TXT", "height": 0.5}).set_placement((1, 1))
    doc.saveas(sys.argv[1] + "/" + version + ".dxf")
)";
  std::ofstream(dir / "write.py") << script;
  std::string output;
  REQUIRE(test::run(test::python() + " " + test::quoted(dir / "write.py") + " " + test::quoted(dir),
                    &output) == 0);
  const double theta = 4.0 * std::atan(0.5), r = 5.0 * 1.25 / 2.0;  // the bulged side's arc
  for (const char* version : {"R12", "R2000"}) {
    INFO(version << ": " << output);
    const DxfRead read = blankflat::read_dxf(dir / (std::string(version) + ".dxf"));
    CHECK(read.skipped ==
          std::vector<std::string>{version == std::string("R12") ? "1 INSERT" : "1 SPLINE"});
    // R12 has no $INSUNITS, so ezdxf leaves it out there: the drawing is taken as in mm.
    const double unit = version == std::string("R12") ? 1.0 : 10.0;
    const Drawing& d = read.drawing;
    CHECK(d.layers[find_layer(d, "CUT")].colour == 1);
    CHECK(d.layers[find_layer(d, "BEND")].style == LineStyle::center);
    const std::vector<CutLoop> loops = cut_loops(d, 1e-6);
    REQUIRE(loops.size() == 3);
    CHECK(signed_area(loops[0].contour) ==
          Approx(unit * unit * (50.0 + 0.5 * r * r * (theta - std::sin(theta)))).epsilon(1e-12));
    CHECK(loops[1].contour.is_circle);
    CHECK(loops[1].contour.radius == Approx(unit));
    CHECK(std::abs(signed_area(loops[2].contour)) ==
          Approx(unit * unit * 2.0 * kPi).epsilon(1e-12));
    const DrawingEntity& text = d.entities.back();
    CHECK(text.text == "HELLO");
    CHECK(text.at.isApprox(Vector2d(unit, unit)));
    CHECK(text.height == Approx(0.5 * unit));
  }
}

TEST_CASE("$INSUNITS scales a drawing to millimetres", "[dxf-read]") {
  const Drawing inch = read_text(soup_dxf(1)).drawing;
  const std::vector<CutLoop> loops = cut_loops(inch, 1e-6);
  REQUIRE(loops.size() == 2);
  CHECK(std::abs(signed_area(loops[0].contour)) ==
        Approx((100.0 * 50.0 - (4.0 - kPi) * 25.0) * 25.4 * 25.4).epsilon(1e-12));
  CHECK(loops[1].contour.radius == Approx(254.0).epsilon(1e-15));
  CHECK(loops[1].contour.centre.isApprox(Vector2d(50.0 * 25.4, 25.0 * 25.4)));
  CHECK(inch.entities.back().height == Approx(2.5 * 25.4));
  const Drawing unitless = read_text(soup_dxf(0)).drawing;
  CHECK(cut_loops(unitless, 1e-6)[1].contour.radius == 10.0);
}

TEST_CASE("a drawing moved by quarter turns lands exactly, by other turns keeps its lengths",
          "[dxf-read]") {
  Drawing d;
  d.layers = {{"CUT", 1, LineStyle::continuous}, {"NOTES", 2, LineStyle::continuous}};
  DrawingEntity line;
  line.kind = DrawingEntity::Kind::line;
  // Far from the axes and near them: a turn by rounded sines would move the small coordinate.
  line.curve.points = {{1.3, 2.7}, {1e-3, 700.0}};
  line.curve.bulges = {0.0};
  line.curve.closed = false;
  DrawingEntity arc;
  arc.curve.points = {{0.1, 0.2}, {3.3, -1.7}, {-600.0, 2e-4}};
  arc.curve.bulges = {0.4, -0.25, 0.0};
  DrawingEntity circle;
  circle.curve = circle_contour({7.7, -2.2}, 1.5, false);
  DrawingEntity text;
  text.kind = DrawingEntity::Kind::text;
  text.layer = 1;
  text.at = {0.3, 0.6};
  text.angle_deg = 30.0;
  text.height = 2.5;
  d.entities = {line, arc, circle, text};

  const Vector2d offset(100.1, -33.3);
  for (const double turn : {90.0, 450.0, -270.0}) {
    const Drawing m = moved(d, turn, offset);
    for (size_t e = 0; e < 3; ++e) {
      const Contour& before = d.entities[e].curve;
      const Contour& after = m.entities[e].curve;
      for (size_t i = 0; i < before.points.size(); ++i) {
        CHECK(after.points[i].x() == -before.points[i].y() + offset.x());
        CHECK(after.points[i].y() == before.points[i].x() + offset.y());
      }
      CHECK(after.bulges == before.bulges);
    }
    CHECK(m.entities[2].curve.centre == Vector2d(2.2 + offset.x(), 7.7 + offset.y()));
    CHECK(m.entities[3].at == Vector2d(-0.6 + offset.x(), 0.3 + offset.y()));
    CHECK(m.entities[3].angle_deg == 120.0);
  }
  const Drawing half = moved(d, 180.0, Vector2d::Zero());
  CHECK(half.entities[0].curve.points[0] == Vector2d(-1.3, -2.7));

  const Drawing m = moved(d, 30.0, offset);
  for (size_t e = 0; e < 3; ++e) {
    CHECK(length(m.entities[e].curve) == Approx(length(d.entities[e].curve)).epsilon(1e-13));
    CHECK(signed_area(m.entities[e].curve) ==
          Approx(signed_area(d.entities[e].curve)).epsilon(1e-12));
  }
  CHECK(m.entities[2].curve.radius == 1.5);
  CHECK((m.entities[2].curve.centre - m.entities[2].curve.points[0]).norm() == Approx(1.5));
  CHECK(m.entities[3].angle_deg == Approx(60.0));

  Drawing other;
  other.layers = {{"marks", 3, LineStyle::dashed}, {"notes", 5, LineStyle::center}};
  DrawingEntity mark = line;
  mark.layer = 0;
  DrawingEntity note = text;
  note.layer = 1;
  other.entities = {note, mark};
  Drawing merged = d;
  append(merged, other);
  REQUIRE(merged.layers.size() == 3);
  CHECK(merged.layers[1].name == "NOTES");
  CHECK(merged.layers[1].colour == 2);  // the first's
  CHECK(merged.layers[2].name == "marks");
  CHECK(merged.layers[2].style == LineStyle::dashed);
  REQUIRE(merged.entities.size() == 6);
  CHECK(merged.entities[4].layer == 1);
  CHECK(merged.entities[5].layer == 2);
}

TEST_CASE("a drawing written and read again is the same drawing", "[dxf-read]") {
  const Drawing soup = read_text(soup_dxf(4)).drawing;
  for (const DxfVersion version : {DxfVersion::r2000, DxfVersion::r12}) {
    std::ostringstream out;
    write_dxf(out, moved(soup, 90.0, {5.0, 5.0}), version);
    const Drawing again = read_text(out.str()).drawing;
    REQUIRE(again.entities.size() == soup.entities.size());
    CHECK(find_layer(again, "0") == 0);  // added first: the soup has no layer 0
    for (size_t e = 0; e < soup.entities.size(); ++e) {
      CHECK(again.layers[again.entities[e].layer].name == soup.layers[soup.entities[e].layer].name);
      CHECK(again.entities[e].style == soup.entities[e].style);
    }
    const std::vector<CutLoop> loops = cut_loops(again, 1e-6);
    REQUIRE(loops.size() == 2);
    CHECK(std::abs(signed_area(loops[0].contour)) ==
          Approx(100.0 * 50.0 - (4.0 - kPi) * 25.0).epsilon(1e-12));
    CHECK(loops[1].contour.centre.isApprox(Vector2d(-20.0, 55.0)));
  }
}

TEST_CASE("a file that is no readable DXF is refused with its name", "[dxf-read]") {
  const fs::path dir = test::scratch_dir("dxf-read-bad");
  const auto refused = [&](const std::string& name, const std::string& content,
                           const std::string& says) {
    const fs::path path = dir / name;
    std::ofstream(path, std::ios::binary) << content;
    const Error e = test::error_of([&] { blankflat::read_dxf(path); });
    INFO(e.what());
    CHECK(e.code() == ErrorCode::unreadable);
    CHECK(std::string(e.what()).find(path.string()) != std::string::npos);
    CHECK(std::string(e.what()).find(says) != std::string::npos);
  };
  const Error missing = test::error_of([&] { blankflat::read_dxf(dir / "missing.dxf"); });
  CHECK(missing.code() == ErrorCode::unreadable);
  CHECK(std::string(missing.what()).find("missing.dxf does not exist") != std::string::npos);
  refused("empty.dxf", "", "is empty");
  refused("binary.dxf", std::string("AutoCAD Binary DXF\r\n\x1a\0", 22), "binary DXF");
  const std::string soup = soup_dxf(4);
  refused("cut_mid_line.dxf", soup.substr(0, soup.size() / 2), "line ");
  refused("cut_after_code.dxf", soup.substr(0, soup.find("ENTITIES") + 10) + "  0\r\n",
          "cut short");
  refused("cut_at_group.dxf", soup.substr(0, soup.find("CIRCLE") - 5), "cut short");
  std::string letters = soup;
  letters.replace(letters.find("\r\n5\r\n"), 5, "\r\nfive\r\n");
  refused("letters.dxf", letters, "needs a number, not 'five'");
  refused("no_entities.dxf", "  0\nSECTION\n  2\nHEADER\n  0\nENDSEC\n  0\nEOF\n",
          "no ENTITIES section");
  refused("text.dxf", "hello\nworld\n", "'hello' is no group code");
}

TEST_CASE("the vendors' flat patterns read into cut loops as ezdxf measures them",
          "[dxf-read][real]") {
  const auto cad = test::cad_data_dir();
  if (!cad) return;
  const fs::path dir = cad->parent_path() / "sheet_metal";
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const fs::path path = entry.path();
    if (path.string().find(".flat.dxf") == std::string::npos) continue;
    ++files;
    INFO(path.filename());
    const DxfRead read = blankflat::read_dxf(path);
    CHECK(read.skipped.empty());
    const std::vector<CutLoop> loops = cut_loops(read.drawing, 0.01);
    REQUIRE(!loops.empty());
    double largest = 0.0;
    int circles = 0;
    for (const CutLoop& loop : loops) {
      largest = std::max(largest, std::abs(signed_area(loop.contour)));
      circles += loop.contour.is_circle ? 1 : 0;
    }
    CHECK(std::isfinite(largest));
    CHECK(largest > 0.0);
    std::string out;
    REQUIRE(test::run(
                test::python() + " " +
                    test::quoted(test::samples_dir().parent_path() / "tests" / "compare_flat.py") +
                    " " + test::quoted(path) + " " + test::quoted(path),
                &out) == 0);
    const nlohmann::json ezdxf = nlohmann::json::parse(out);
    CHECK(largest == Approx(ezdxf["outline_area"][0].get<double>()).epsilon(1e-4));
    CHECK(circles == static_cast<int>(ezdxf["circles"][0].size()));
  }
  CHECK(files == 4);
}
