// Contours, orientation and DXF output, checked against analytic figures of flat test parts and
// read back through ezdxf, an independent DXF reader.

#include <catch2/catch.hpp>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "export/bend_corners.hpp"
#include "export/bend_lines.hpp"
#include "export/blanks.hpp"
#include "export/dxf.hpp"
#include "export/fit.hpp"
#include "export/orient.hpp"
#include "support.hpp"
#include "test_export_parts.hpp"

using namespace blankflat;
using namespace blankflat::test;
using Catch::Matchers::Contains;
using Eigen::Vector2d;

namespace {

double blank_area(const Blank& b) {
  double a = signed_area(b.outer);
  for (const Contour& h : b.holes) a += signed_area(h);
  return a;
}

int arcs_in(const Contour& c) {
  return static_cast<int>(
      std::count_if(c.bulges.begin(), c.bulges.end(), [](double b) { return b != 0.0; }));
}

// A pie slice of radius r and opening `angle`, its arc in `segments` untagged edges.
FlatPart pie(double r, double angle, int segments) {
  Loop loop;
  loop.corner(Vector2d::Zero(), -1);
  loop.arc(Vector2d::Zero(), r, -angle / 2.0, angle / 2.0, segments, -1);
  loop.corner(r * Vector2d(std::cos(angle / 2.0), std::sin(angle / 2.0)), -1);
  FlatPart part;
  add_flat_part(part, loop, {}, {}, kNoFaceTag);
  return part;
}

// The open contour of a fitted run over `points`.
Contour fitted_contour(const std::vector<Vector2d>& points, const FittedRun& run) {
  Contour c;
  c.closed = false;
  for (size_t s = 0; s + 1 < run.breaks.size(); ++s) {
    c.points.push_back(points[run.breaks[s]]);
    c.bulges.push_back(run.bulges[s]);
  }
  c.points.push_back(points.back());
  return c;
}

// Largest distance of an input point from the fitted curve, through a fine tessellation.
double worst_distance(const std::vector<Vector2d>& points, const FittedRun& run, double tolerance) {
  const std::vector<Vector2d> fine = tessellate(fitted_contour(points, run), tolerance / 100.0);
  double worst = 0.0;
  for (const Vector2d& p : points) {
    double d = INFINITY;
    for (size_t i = 0; i + 1 < fine.size(); ++i) {
      const Vector2d ab = fine[i + 1] - fine[i];
      const double t = std::clamp((p - fine[i]).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
      d = std::min(d, (p - fine[i] - t * ab).norm());
    }
    worst = std::max(worst, d);
  }
  return worst;
}

}  // namespace

TEST_CASE("plate contours are exact lines, arcs and a circle", "[export][contours]") {
  const Plate plate;
  const FlatPart part = plate.make();
  const std::vector<Blank> blanks = extract_blanks(part.mesh, part.uv);
  REQUIRE(blanks.size() == 1);
  const Blank& b = blanks[0];
  REQUIRE(b.holes.size() == 2);
  CHECK(b.warnings.empty());
  CHECK(b.face_lines.empty());  // one CAD face: no face boundaries inside
  // 4 corner arcs and 4 straight sides, each one segment.
  CHECK(b.outer.segment_count() == 8);
  CHECK(arcs_in(b.outer) == 4);
  CHECK(signed_area(b.outer) > 0.0);
  CHECK(blank_area(b) == Approx(plate.area()).epsilon(1e-9));
  CHECK(length(b.outer) == Approx(plate.outer_length()).epsilon(1e-9));
  int circles = 0;
  for (const Contour& h : b.holes) {
    CHECK(signed_area(h) < 0.0);
    if (h.is_circle) {
      ++circles;
      CHECK(h.radius == Approx(plate.rh).epsilon(1e-9));
      CHECK((h.centre - plate.hole).norm() < 1e-9);
    } else {
      CHECK(h.segment_count() == 4);  // slot: two half circles, two lines
      CHECK(arcs_in(h) == 2);
      CHECK(length(h) == Approx(plate.slot_length()).epsilon(1e-9));
    }
  }
  CHECK(circles == 1);
}

TEST_CASE("a 1000-segment arc is reduced to one arc", "[export][contours]") {
  const double angle = 2.0 * kPi / 3.0;
  const FlatPart part = pie(50.0, angle, 1000);
  const std::vector<Blank> blanks = extract_blanks(part.mesh, part.uv);
  REQUIRE(blanks.size() == 1);
  const Contour& outer = blanks[0].outer;
  CHECK(outer.segment_count() == 3);
  REQUIRE(arcs_in(outer) == 1);
  const double bulge =
      *std::find_if(outer.bulges.begin(), outer.bulges.end(), [](double x) { return x != 0.0; });
  CHECK(bulge == Approx(std::tan(angle / 4.0)).epsilon(1e-6));
  CHECK(signed_area(outer) == Approx(0.5 * angle * 50.0 * 50.0).epsilon(1e-6));
}

TEST_CASE("arc fitting keeps every point within the tolerance", "[export][fit]") {
  // A quarter ellipse is no arc: the fit must split it, and stay within tolerance everywhere.
  std::vector<Vector2d> points;
  for (int k = 0; k <= 400; ++k) {
    const double t = kPi / 2.0 * k / 400.0;
    points.emplace_back(60.0 * std::cos(t), 30.0 * std::sin(t));
  }
  for (const double tol : {0.1, 0.01, 0.001}) {
    FitOptions options;
    options.tolerance = tol;
    const FittedRun run = fit_lines_and_arcs(points, options);
    REQUIRE(run.breaks.front() == 0);
    REQUIRE(run.breaks.back() == 400);
    CHECK(run.bulges.size() > 1);
    CHECK(run.bulges.size() < 100);
    CHECK(worst_distance(points, run, tol) <= tol * 1.02);
  }
}

TEST_CASE("an arc that hardly leaves its chord is written as lines, and true arcs stay arcs",
          "[export][fit]") {
  const double tol = 0.01;
  auto on_arc = [](double r, double from, double to, int n,
                   const std::function<double(double)>& off) {
    std::vector<Vector2d> p;
    for (int k = 0; k <= n; ++k) {
      const double s = static_cast<double>(k) / n;
      const double a = from + (to - from) * s;
      p.push_back((r + off(s)) * Vector2d(std::cos(a), std::sin(a)));
    }
    return p;
  };
  const auto exact = [](double) { return 0.0; };
  // Sagitta of each arc of a fitted run.
  auto sagittas = [](const std::vector<Vector2d>& points, const FittedRun& run) {
    std::vector<double> out;
    for (size_t s = 0; s < run.bulges.size(); ++s) {
      const double chord = (points[run.breaks[s + 1]] - points[run.breaks[s]]).norm();
      if (run.bulges[s] != 0.0) out.push_back(0.5 * chord * std::abs(run.bulges[s]));
    }
    return out;
  };
  const bool midpoints = GENERATE(false, true);
  FitOptions options;
  options.tolerance = tol;
  options.check_midpoints = midpoints;

  // 17 mm of a 5 m radius (sagitta 7 um) in three chords, the middle points 4 um off it either
  // way, as a tessellated freeform edge has them: no line holds all four points within 10 um
  // (10.4 um), an arc of the 5 m radius does, but CAM controllers may refuse it. Two lines hold
  // them too (9.2 um).
  const double big = 5000.0, half = std::asin(8.5 / big);
  const std::vector<Vector2d> coarse =
      on_arc(big, -half, half, 3, [](double s) { return 0.0046 * std::sin(2.0 * kPi * s); });
  REQUIRE(deviation_from_chord(coarse) > tol);
  const FittedRun lines = fit_lines_and_arcs(coarse, options);
  INFO("breaks " << Catch::Detail::stringify(lines.breaks) << ", bulges "
                 << Catch::Detail::stringify(lines.bulges));
  CHECK(lines.bulges == std::vector<double>{0.0, 0.0});
  CHECK(worst_distance(coarse, lines, tol) <= tol * 1.02);

  // The same, finely sampled with an S-shaped wobble of 6 um: arcs only where they bulge by
  // more than the tolerance (the fit used to write one arc of 5 m radius for all 17 mm).
  const std::vector<Vector2d> fine =
      on_arc(big, -half, half, 68, [](double s) { return 0.006 * std::sin(2.0 * kPi * s); });
  const FittedRun wobbly = fit_lines_and_arcs(fine, options);
  for (const double s : sagittas(fine, wobbly)) CHECK(s > tol);
  CHECK(wobbly.bulges.size() <= 4);
  CHECK(worst_distance(fine, wobbly, tol) <= tol * 1.02);

  // The 5 m radius over 300 mm bulges by 2.25 mm: that is an arc, and one.
  const double wide = std::asin(150.0 / big);
  const std::vector<Vector2d> long_arc = on_arc(big, -wide, wide, 300, exact);
  const FittedRun one = fit_lines_and_arcs(long_arc, options);
  REQUIRE(one.bulges.size() == 1);
  CHECK(one.bulges[0] == Approx(std::tan(wide / 2.0)).epsilon(1e-6));
  CHECK(worst_distance(long_arc, one, tol) <= tol * 1.02);

  // An R5 fillet, a quarter circle in 24 chords, and one of 10 degrees (sagitta 19 um).
  for (const double sweep : {kPi / 2.0, 10.0 * kPi / 180.0}) {
    const std::vector<Vector2d> fillet = on_arc(5.0, 0.0, sweep, 24, exact);
    const FittedRun arc = fit_lines_and_arcs(fillet, options);
    REQUIRE(arc.bulges.size() == 1);
    CHECK(arc.bulges[0] == Approx(std::tan(sweep / 4.0)).epsilon(1e-9));
    CHECK(worst_distance(fillet, arc, tol) <= tol * 1.02);
  }

  // An R50 fillet in 0.47 mm chords with a ripple of 4 um every four chords (0, +4, 0, -4 um):
  // a stretch of four chords bulges by 9 um, too flat for an arc and, with the ripple, too
  // wobbly for a line (10.7 um). Longer stretches are arcs again: the fillet is still one arc,
  // not a row of short lines.
  const int n = 166;
  const std::vector<Vector2d> rippled = on_arc(50.0, 0.0, kPi / 2.0, n, [&](double s) {
    return 0.004 * std::array{0.0, 1.0, 0.0, -1.0}[static_cast<size_t>(std::lround(n * s)) % 4];
  });
  const FittedRun r50 = fit_lines_and_arcs(rippled, options);
  INFO("R50: breaks " << Catch::Detail::stringify(r50.breaks));
  CHECK(r50.bulges.size() <= 2);
  CHECK(std::all_of(r50.bulges.begin(), r50.bulges.end(), [](double b) { return b != 0.0; }));
  CHECK(worst_distance(rippled, r50, tol) <= tol * 1.02);
}

TEST_CASE("a nearly straight arc is no excuse to skip a corner", "[export][fit]") {
  // The run of a notched grid's outline found by fuzz_contours (regression-area-loss): a
  // straight stretch, a 10 mm step down and a rise to the end. Gauss-Newton drives the arc from
  // the first to the last point towards a straight one; measured as |q - c| - r, with c and r
  // some 1e17 mm, every point of the run was "on" that circle and the step's 100 mm^2 were cut off.
  const std::vector<Vector2d> points = {{-4.248, 35.752}, {5.752, 35.752},  {15.752, 35.752},
                                        {25.752, 35.752}, {35.752, 35.752}, {35.752, 25.752},
                                        {45.752, 25.752}, {53.888, 44.212}};
  FitOptions options;
  options.check_midpoints = true;
  const FittedRun run = fit_lines_and_arcs(points, options);
  CHECK(run.breaks == std::vector<int>{0, 4, 5, 6, 7});
  CHECK(run.bulges == std::vector<double>{0.0, 0.0, 0.0, 0.0});
}

TEST_CASE("a straight CAD edge stays one line even when the flat edge wiggles within tolerance",
          "[export][contours]") {
  Loop loop;
  std::vector<CadCurve> curves = {line_curve(1), line_curve(2), line_curve(3)};
  // Bottom side: 50 points wobbling by 4 um around y = 0.
  for (int k = 0; k < 50; ++k) loop.corner(Vector2d(2.0 * k, k % 2 == 0 ? 0.0 : 0.004), 0);
  loop.corner(Vector2d(100.0, 0.0), 1);
  loop.corner(Vector2d(0.0, 50.0), 2);
  FlatPart part;
  add_flat_part(part, loop, {}, curves);
  const std::vector<Blank> blanks = extract_blanks(part.mesh, part.uv);
  CHECK(blanks[0].outer.segment_count() == 3);
  CHECK(arcs_in(blanks[0].outer) == 0);
  CHECK(blanks[0].warnings.empty());

  // Bent by 0.5 mm, the same edge is no longer straight: it is kept as a curve, with a warning.
  for (int k = 1; k < 50; ++k) part.uv(k, 1) = 0.5 * std::sin(kPi * k / 50.0);
  const std::vector<Blank> bent = extract_blanks(part.mesh, part.uv);
  CHECK(bent[0].outer.segment_count() > 3);
  REQUIRE(bent[0].warnings.size() == 1);
  CHECK_THAT(bent[0].warnings[0], Contains("straight CAD edge 1"));
}

TEST_CASE("filler triangles are dropped, so a filled hole is a hole again", "[export][contours]") {
  const Plate plate;
  FlatPart part = plate.make();
  // Fill the round hole with a fan of filler triangles around a new centre vertex.
  const Eigen::Index centre = part.mesh.V.rows();
  part.mesh.V.conservativeResize(centre + 1, 3);
  part.mesh.V.row(centre) << plate.hole.x(), plate.hole.y(), 0.0;
  part.uv.conservativeResize(centre + 1, 2);
  part.uv.row(centre) = plate.hole.transpose();
  std::vector<int> ring;
  for (Eigen::Index v = 0; v < centre; ++v) {
    if (std::abs((part.uv.row(v).transpose() - plate.hole).norm() - plate.rh) < 1e-9)
      ring.push_back(static_cast<int>(v));
  }
  std::sort(ring.begin(), ring.end());  // Loop::arc made them in counter-clockwise order
  const Eigen::Index f0 = part.mesh.F.rows();
  part.mesh.F.conservativeResize(f0 + static_cast<Eigen::Index>(ring.size()), 3);
  part.mesh.face_tags.conservativeResize(part.mesh.F.rows());
  for (size_t i = 0; i < ring.size(); ++i) {
    part.mesh.F.row(f0 + static_cast<Eigen::Index>(i)) << static_cast<int>(centre), ring[i],
        ring[(i + 1) % ring.size()];
    part.mesh.face_tags(f0 + static_cast<Eigen::Index>(i)) = kFillerTag;
  }
  const std::vector<Blank> blanks = extract_blanks(part.mesh, part.uv);
  REQUIRE(blanks.size() == 1);
  CHECK(blanks[0].holes.size() == 2);
  CHECK(blank_area(blanks[0]) == Approx(plate.area()).epsilon(1e-9));
}

TEST_CASE("a flat pattern that overlaps itself is refused", "[export][contours]") {
  // A helical ramp: 400 degrees around, 10 mm wide. Laid flat it overlaps its own start.
  FlatPart part;
  const int n = 200;
  const double turn = 400.0 * kPi / 180.0;
  part.mesh.V.resize(2 * (n + 1), 3);
  part.uv.resize(2 * (n + 1), 2);
  for (int k = 0; k <= n; ++k) {
    const double a = turn * k / n;
    for (int side = 0; side < 2; ++side) {
      const double r = side == 0 ? 40.0 : 50.0;
      part.mesh.V.row(2 * k + side) << r * std::cos(a), r * std::sin(a), 30.0 * a;
      part.uv.row(2 * k + side) << r * std::cos(a), r * std::sin(a);
    }
  }
  part.mesh.F.resize(2 * n, 3);
  for (int k = 0; k < n; ++k) {
    part.mesh.F.row(2 * k) << 2 * k, 2 * k + 1, 2 * k + 3;
    part.mesh.F.row(2 * k + 1) << 2 * k, 2 * k + 3, 2 * k + 2;
  }
  part.mesh.face_tags = Eigen::VectorXi::Zero(2 * n);
  try {
    extract_blanks(part.mesh, part.uv);
    FAIL("an overlapping flat pattern was accepted");
  } catch (const Error& e) {
    CHECK_THAT(e.what(), Contains("crosses itself"));
  }

  // A hole moved across the outline.
  const Plate plate;
  FlatPart moved_hole = plate.make();
  for (Eigen::Index v = 0; v < moved_hole.uv.rows(); ++v) {
    if (std::abs((moved_hole.uv.row(v).transpose() - plate.hole).norm() - plate.rh) < 1e-9)
      moved_hole.uv(v, 0) -= 25.0;
  }
  CHECK_THROWS_AS(extract_blanks(moved_hole.mesh, moved_hole.uv), Error);
}

TEST_CASE("blanks are turned to their minimum rectangle, long side on X", "[export][orient]") {
  const Plate plate;
  const FlatPart part = plate.make();
  for (const double angle : {0.0, 0.65, kPi / 2.0, 2.5}) {
    const UV turned = orient_blanks(part.mesh, moved(part.uv, angle, Vector2d(-300.0, 77.0)));
    const Vector2d lo = turned.colwise().minCoeff().transpose();
    const Vector2d hi = turned.colwise().maxCoeff().transpose();
    CHECK(lo.norm() < 1e-9);
    CHECK(hi.x() == Approx(plate.w).epsilon(1e-9));
    CHECK(hi.y() == Approx(plate.h).epsilon(1e-9));
    // A rigid motion: every distance stays.
    CHECK((turned.row(5) - turned.row(40)).norm() ==
          Approx((part.uv.row(5) - part.uv.row(40)).norm()));
  }
  const MinRectangle rect = min_area_rectangle({{0, 0}, {3, 4}, {-4, 3}, {-1, 7}, {1, 3}});
  CHECK(rect.width == Approx(5.0));
  CHECK(rect.height == Approx(5.0));
}

TEST_CASE("a 3D direction is aligned with X through the flat map", "[export][orient]") {
  const Plate plate;
  FlatPart part = plate.make();
  // Put the plate in a tilted plane in 3D; its flat pattern is the xy layout turned by 0.4 rad.
  const Eigen::Matrix3d frame =
      (Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized())).toRotationMatrix();
  const UV xy = part.uv;
  for (Eigen::Index v = 0; v < part.mesh.V.rows(); ++v) {
    part.mesh.V.row(v) = (frame * Eigen::Vector3d(xy(v, 0), xy(v, 1), 0.0)).transpose();
  }
  OrientOptions options;
  options.orientation = Orientation::direction;
  options.direction = frame * Eigen::Vector3d(0.0, 1.0, 0.0);  // the plate's own y axis
  const UV out = orient_blanks(part.mesh, moved(xy, 0.4, Vector2d(5.0, 5.0)), options);
  // The plate's y axis now runs along +X: xy (x, y) -> (y, -x) up to a shift.
  for (const Eigen::Index v : {Eigen::Index(3), Eigen::Index(50), Eigen::Index(90)}) {
    const Vector2d d_in = (xy.row(v) - xy.row(0)).transpose();
    const Vector2d d_out = (out.row(v) - out.row(0)).transpose();
    CHECK((d_out - Vector2d(d_in.y(), -d_in.x())).norm() < 1e-9);
  }
  options.direction = frame * Eigen::Vector3d(0.0, 0.0, 1.0);  // the plate's normal
  CHECK_THROWS_AS(orient_blanks(part.mesh, xy, options), Error);
}

TEST_CASE("keep leaves one blank as solved, and a mirrored one is turned face up",
          "[export][orient]") {
  const Plate plate;
  const FlatPart part = plate.make();
  OrientOptions keep;
  keep.orientation = Orientation::keep;
  const UV shifted = moved(part.uv, 0.3, Vector2d(12.0, -4.0));
  CHECK((orient_blanks(part.mesh, shifted, keep) - shifted).norm() < 1e-12);
  UV mirrored = part.uv;
  mirrored.col(0) *= -1.0;
  CHECK_THROWS_AS(extract_blanks(part.mesh, mirrored), Error);
  CHECK((orient_blanks(part.mesh, mirrored, keep) - part.uv).norm() < 1e-12);
}

TEST_CASE("several blanks are laid out in a row without overlap", "[export][orient]") {
  const Plate plate;
  FlatPart two = plate.make();
  const FlatPart pie_part = pie(40.0, kPi / 2.0, 50);
  Loop l;
  for (Eigen::Index v = 0; v < pie_part.uv.rows(); ++v)
    l.corner(pie_part.uv.row(v).transpose(), -1);
  add_flat_part(two, l, {}, {}, 1);  // a second sheet on top of the first
  OrientOptions options;
  options.gap = 7.5;
  const UV laid = orient_blanks(two.mesh, two.uv, options);
  const std::vector<Blank> blanks = extract_blanks(two.mesh, laid);
  REQUIRE(blanks.size() == 2);
  const auto [lo0, hi0] = bounding_box(blanks[0].outer);
  const auto [lo1, hi1] = bounding_box(blanks[1].outer);
  CHECK(lo0.norm() < 1e-9);
  CHECK(lo1.y() == Approx(0.0).margin(1e-9));
  CHECK(lo1.x() - hi0.x() == Approx(7.5).epsilon(1e-9));
}

TEST_CASE("DXF R2000 and R12 read back through ezdxf to the same contours", "[export][dxf]") {
  const DxfVersion version = GENERATE(DxfVersion::r2000, DxfVersion::r12);
  const bool r2000 = version == DxfVersion::r2000;
  const Plate plate;
  FlatPart two = plate.make();
  // A second blank, made of two faces, for a face line.
  Loop l;
  for (const Vector2d& p :
       {Vector2d(200, 0), Vector2d(260, 0), Vector2d(260, 30), Vector2d(200, 30)})
    l.corner(p, -1);
  add_flat_part(two, l, {}, {}, 5);
  {
    const Eigen::Index t = two.mesh.F.rows() - 1;  // one of its two triangles onto another face
    two.mesh.face_tags(t) = 6;
  }
  const std::vector<Blank> blanks = extract_blanks(two.mesh, two.uv);
  REQUIRE(blanks.size() == 2);
  REQUIRE(blanks[1].face_lines.size() == 1);
  CHECK(blanks[1].face_lines[0].face_a == 5);
  CHECK(blanks[1].face_lines[0].face_b == 6);

  DxfOptions options;
  options.version = version;
  options.notes = true;
  options.part_name = "Halter f\xc3\xbcr Test";
  options.thickness = 1.5;
  options.content.face_lines = true;
  const auto dir = scratch_dir(r2000 ? "export-dxf-r2000" : "export-dxf-r12");
  write_dxf(dir / "part.dxf", blanks, options);
  const nlohmann::json dxf = read_dxf(dir / "part.dxf");
  INFO(dxf.dump(1));
  CHECK(dxf["version"] == (r2000 ? "AC1015" : "AC1009"));
  CHECK(dxf["recover_errors"] == 0);
  CHECK(dxf["audit_errors"] == 0);
  CHECK(dxf["audit_fixes"] == 0);
  CHECK(dxf["insunits"] == 4);
  CHECK(dxf["measurement"] == 1);
  for (const char* layer : {"OUTLINE", "HOLES", "FACE_LINES", "NOTES"}) {
    CHECK(std::count(dxf["layers"].begin(), dxf["layers"].end(), layer) == 1);
  }
  int outlines = 0, holes = 0, circles = 0, face_lines = 0, texts = 0;
  double outline_area = 0.0, hole_area = 0.0, outline_length = 0.0, hole_length = 0.0;
  for (const auto& e : dxf["entities"]) {
    CHECK(e["layer"] != "0");
    CHECK(e["type"] != "SPLINE");
    if (e["type"] == "TEXT") {
      ++texts;
      CHECK(e["layer"] == "NOTES");
      continue;
    }
    CHECK(e["type"] == (e["type"] == "CIRCLE" ? "CIRCLE" : r2000 ? "LWPOLYLINE" : "POLYLINE"));
    const double area = std::abs(e["area"].get<double>());
    const double len = e["length"].get<double>();
    if (e["layer"] == "OUTLINE") {
      ++outlines;
      CHECK(e["closed"] == true);
      if (outlines == 1) {
        outline_area += area;
        outline_length += len;
      }
    } else if (e["layer"] == "HOLES") {
      ++holes;
      CHECK(e["closed"] == true);
      hole_area += area;
      hole_length += len;
      if (e["type"] == "CIRCLE") {
        ++circles;
        CHECK(e["radius"].get<double>() == Approx(plate.rh).epsilon(1e-9));
      }
    } else if (e["layer"] == "FACE_LINES") {
      ++face_lines;
      CHECK(e["closed"] == false);
      CHECK(len == Approx(std::hypot(60.0, 30.0)).epsilon(1e-9));
    }
  }
  CHECK(outlines == 2);
  CHECK(holes == 2);
  CHECK(circles == 1);
  CHECK(face_lines == 1);
  CHECK(texts == 6);
  // ezdxf flattens arcs to 0.5 um chords, so its areas and lengths sit a little inside.
  const double tol = 0.01;
  CHECK(outline_area - hole_area ==
        Approx(plate.area())
            .margin(tol * (plate.outer_length() + plate.hole_length() + plate.slot_length())));
  CHECK(outline_length == Approx(plate.outer_length()).margin(tol));
  CHECK(hole_length == Approx(plate.hole_length() + plate.slot_length()).margin(tol));
  CHECK(dxf["extmin"][0].get<double>() == Approx(0.0).margin(1e-9));
  CHECK(dxf["extmax"][0].get<double>() == Approx(260.0));
  CHECK(dxf["extmax"][1].get<double>() == Approx(plate.h));
}

namespace {

// A corner of a blank between two bend zones 5 mm wide, as a part without a relief develops:
// the front flange (below y = -5) ends at x = -e, the left one (left of x = -5) at y = -e, and
// each bend's developed end runs straight from its flange's end to the base's corner, the
// origin, where the two meet in a slit.
Blank slit_corner(double e) {
  const double w = 5.0, f = 20.0;
  Blank blank;
  blank.outer.points = {{-e, -w - f}, {100, -w - f}, {100, 100}, {-w - f, 100},
                        {-w - f, -e}, {-w, -e},      {0, 0},     {-e, -w}};
  blank.outer.bulges.assign(blank.outer.points.size(), 0.0);
  BendLine front, left;
  front.start = {100, -w / 2};
  front.end = {-e / 2, -w / 2};  // where the centre line meets the developed end
  left.start = {-w / 2, 100};
  left.end = {-w / 2, -e / 2};
  front.width = left.width = w;
  blank.bend_lines = {front, left};
  return blank;
}

}  // namespace

TEST_CASE("a closed corner between two bends is cut as the flange ends meet, a relief is kept",
          "[export][corners]") {
  Blank blank = slit_corner(2.0);
  const double before = signed_area(blank.outer);
  close_bend_corners(blank, 0.01);
  CHECK(blank.closed_corners == 1);
  // The slit B (-5, -2), tip (0, 0), A (-2, -5) becomes the corner (-2, -2) where the flange
  // ends' lines meet: a kite of diagonals 2 sqrt 2 and 3 sqrt 2 is filled, 6 mm^2.
  const std::vector<Vector2d> expected = {{-2, -25},  {100, -25}, {100, 100},
                                          {-25, 100}, {-25, -2},  {-2, -2}};
  REQUIRE(blank.outer.points.size() == expected.size());
  for (size_t i = 0; i < expected.size(); ++i) {
    // the same cycle, wherever it starts
    const auto at =
        std::find_if(blank.outer.points.begin(), blank.outer.points.end(),
                     [&](const Vector2d& p) { return (p - expected[0]).norm() < 1e-9; });
    REQUIRE(at != blank.outer.points.end());
    const size_t k = (static_cast<size_t>(at - blank.outer.points.begin()) + i) % expected.size();
    CHECK((blank.outer.points[k] - expected[i]).norm() < 1e-9);
  }
  CHECK(signed_area(blank.outer) - before == Approx(6.0).epsilon(1e-12));
  // Each bend line now reaches its flange's end line.
  CHECK((blank.bend_lines[0].end - Vector2d(-2, -2.5)).norm() < 1e-9);
  CHECK((blank.bend_lines[1].end - Vector2d(-2.5, -2)).norm() < 1e-9);

  // An open corner, whose outline already runs along the flange ends to the corner (their
  // ends flush with the base's sides), is kept: the flange ends' lines meet at the tip itself.
  Blank relief = slit_corner(0.0);
  const Contour kept = relief.outer;
  close_bend_corners(relief, 0.01);
  CHECK(relief.closed_corners == 0);
  CHECK(relief.outer.points == kept.points);

  // Without bend lines nothing is a bend corner.
  Blank plain = slit_corner(2.0);
  plain.bend_lines.clear();
  close_bend_corners(plain, 0.01);
  CHECK(plain.closed_corners == 0);
  CHECK(plain.outer.points.size() == 8);
}

TEST_CASE("a bend label lies beside its line, inside the blank, whichever way the line runs",
          "[export][labels]") {
  // A 100 x 60 plate with one bend 2 mm wide across its middle, its line running down or up,
  // left or right. A drawing program sets a text's top a quarter turn counter-clockwise from
  // its reading direction; the label's box so drawn must stay on the plate and off the bend.
  for (const auto& [from, to] : {std::pair{Vector2d(50, 60), Vector2d(50, 0)},
                                 {Vector2d(50, 0), Vector2d(50, 60)},
                                 {Vector2d(100, 30), Vector2d(0, 30)},
                                 {Vector2d(0, 30), Vector2d(100, 30)}}) {
    INFO(from.transpose() << " to " << to.transpose());
    Blank blank;
    blank.outer.points = {{0, 0}, {100, 0}, {100, 60}, {0, 60}};
    blank.outer.bulges.assign(4, 0.0);
    BendLine line;
    line.start = from;
    line.end = to;
    line.width = 2.0;
    line.label = "UP 90° R2";
    blank.bend_lines = {line};
    const auto places = place_bend_labels(blank);
    REQUIRE(places.size() == 1);
    REQUIRE(places[0]);
    const LabelPlace& place = *places[0];
    const double angle = place.angle_deg * M_PI / 180.0;
    const Vector2d u(std::cos(angle), std::sin(angle)), v(-u.y(), u.x());
    const double half = 0.3 * place.height * 9;  // 9 characters, 0.6 of the height each
    const Vector2d across = Vector2d(-(to - from).y(), (to - from).x()).normalized();
    for (const Vector2d& corner : {Vector2d(place.at - half * u), Vector2d(place.at + half * u),
                                   Vector2d(place.at - half * u + place.height * v),
                                   Vector2d(place.at + half * u + place.height * v)}) {
      INFO(corner.transpose());
      CHECK(corner.x() >= 0.0);
      CHECK(corner.x() <= 100.0);
      CHECK(corner.y() >= 0.0);
      CHECK(corner.y() <= 60.0);
      CHECK(std::abs((corner - from).dot(across)) >= 1.0);  // off the bend zone
    }
  }
}
