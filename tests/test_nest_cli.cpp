// `blankflat nest` driven as a user drives it: flatten's outputs and DXF files in, sheets out,
// each sheet read back with ezdxf (tests/nest_check.py) and set against the parts' own DXFs.

#include <fmt/format.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>

#include "support.hpp"

namespace fs = std::filesystem;
using blankflat::test::quoted;
using blankflat::test::run;
using nlohmann::json;

namespace {

std::string exe() { return quoted(blankflat::test::blankflat_exe()); }

json read_json(const fs::path& path) {
  std::ifstream in(path);
  REQUIRE(in);
  return json::parse(in);
}

// What tests/nest_check.py finds on the sheets of a nest.
json check_nest(const fs::path& nest_json) {
  std::string output;
  const fs::path script = blankflat::test::samples_dir().parent_path() / "tests" / "nest_check.py";
  REQUIRE(run(blankflat::test::python() + " " + quoted(script) + " " + quoted(nest_json) + " 2>&1",
              &output) == 0);
  INFO(output);
  return json::parse(output);
}

// A DXF holding closed LWPOLYLINEs (rectangles: x, y, width, height) on layer OUTLINE.
fs::path rectangles_dxf(const fs::path& dir, const std::string& name,
                        const std::vector<std::array<double, 4>>& boxes) {
  const fs::path path = dir / name;
  std::ofstream out(path);
  out << "0\nSECTION\n2\nENTITIES\n";
  for (const auto& [x, y, w, h] : boxes) {
    out << "0\nLWPOLYLINE\n100\nAcDbEntity\n8\nOUTLINE\n100\nAcDbPolyline\n90\n4\n70\n1\n";
    for (const auto& [px, py] :
         std::vector<std::pair<double, double>>{{x, y}, {x + w, y}, {x + w, y + h}, {x, y + h}})
      out << fmt::format("10\n{}\n20\n{}\n", px, py);
  }
  out << "0\nENDSEC\n0\nEOF\n";
  return path;
}

fs::path flattened(const fs::path& part, const fs::path& outdir, const std::string& options = "") {
  REQUIRE(run(exe() + " -q flatten " + quoted(part) + " -o " + quoted(outdir) + " " + options) ==
          0);
  return outdir / (part.stem().string() + ".dxf");
}

int placements(const json& nest) {
  int n = 0;
  for (const json& g : nest["groups"]) n += static_cast<int>(g["placements"].size());
  return n;
}

}  // namespace

TEST_CASE("nest: real blanks on sheets keep every layer, each contour where nest.json says",
          "[cli][nest]") {
  const auto cad = blankflat::test::cad_data_dir();
  if (!cad) return;
  const fs::path dir = blankflat::test::scratch_dir("nest_real");
  const fs::path parts = dir / "parts";
  flattened(blankflat::test::samples_dir() / "bracket_z.step", parts);
  flattened(*cad / "mightyzap_ir-mb03-a_bracket.step", parts);
  flattened(*cad / "mightyzap_ir-mb03-b_bracket.step", parts);
  std::string output;
  const int code = run(exe() + " nest " + quoted(parts) + " -o " + quoted(dir / "sheets") +
                           " --sheet 500x300 --quantity 3 --bend-lines --time-limit 4 2>&1",
                       &output);
  INFO(output);
  REQUIRE(code == 0);
  const json nest = read_json(dir / "sheets" / "nest.json");
  CHECK(placements(nest) == 9);  // three parts, one blank each, three times
  const json check = check_nest(dir / "sheets" / "nest.json");
  INFO(check.dump(1));
  CHECK(check["checked"].get<int>() > 9 * 4);
  CHECK(check["matched"] == check["checked"]);
  // Every layer the parts' outlines, holes and bend lines use is on the sheets, with the
  // sheet's own outline and the parts' names.
  std::vector<std::string> sheet_layers = check["sheet_layers"];
  for (const std::string& layer : check["part_layers"].get<std::vector<std::string>>())
    CHECK(std::find(sheet_layers.begin(), sheet_layers.end(), layer) != sheet_layers.end());
  CHECK(std::find(sheet_layers.begin(), sheet_layers.end(), "SHEET") != sheet_layers.end());
  CHECK(std::find(sheet_layers.begin(), sheet_layers.end(), "BEND_UP") != sheet_layers.end());
  const std::vector<std::string> texts = check["sheet_texts"];
  CHECK(std::count(texts.begin(), texts.end(), "bracket_z") == 3);
  for (const json& outlines : check["sheet_outlines"]) {
    REQUIRE(outlines.size() == 1);
    double lo_x = INFINITY, hi_x = -INFINITY, lo_y = INFINITY, hi_y = -INFINITY;
    for (const json& p : outlines[0]) {
      lo_x = std::min(lo_x, p[0].get<double>()), hi_x = std::max(hi_x, p[0].get<double>());
      lo_y = std::min(lo_y, p[1].get<double>()), hi_y = std::max(hi_y, p[1].get<double>());
    }
    CHECK(hi_x - lo_x == Approx(500.0));
    CHECK(hi_y - lo_y == Approx(300.0));
  }
  // One group: the three parts are all 2 mm sheet.
  REQUIRE(nest["groups"].size() >= 1);
  for (const json& g : nest["groups"]) {
    CHECK(fs::exists(dir / "sheets" / g["picture"].get<std::string>()));
    for (const json& s : g["sheets"]) {
      CHECK(s["utilisation_percent"].get<double>() > 0.0);
      CHECK(s["utilisation_percent"].get<double>() <= 100.0);
    }
  }
  CHECK(fs::exists(dir / "sheets" / "nest.html"));
  // LibreCAD, a second reader, draws each sheet as ezdxf reads it.
  const fs::path raster =
      blankflat::test::samples_dir().parent_path() / "tests" / "librecad_raster.py";
  for (const json& g : nest["groups"])
    for (const json& s : g["sheets"]) {
      const fs::path sheet = dir / "sheets" / s["file"].get<std::string>();
      std::string said;
      REQUIRE(run(blankflat::test::python() + " " + quoted(raster) + " " + quoted(sheet) + " " +
                      quoted(dir / "raster"),
                  &said) == 0);
      INFO(sheet << "\n" << said);
      CHECK(json::parse(said)["ok"] == true);
    }
}

TEST_CASE(
    "nest: a DXF's copies on a coil strip turn only as allowed, and a rerun leaves no "
    "stale sheet",
    "[cli][nest]") {
  const fs::path dir = blankflat::test::scratch_dir("nest_strip");
  const fs::path dxf = flattened(blankflat::test::samples_dir() / "bracket_z.step", dir / "parts");
  std::string output;
  REQUIRE(run(exe() + " -q nest " + quoted(dxf) + " -o " + quoted(dir / "out") +
                  " --strip 400 --quantity 5 --rotations 0,180 --spacing 3 --margin 4 "
                  "--time-limit 2 2>&1",
              &output) == 0);
  json nest = read_json(dir / "out" / "nest.json");
  REQUIRE(nest["groups"].size() == 1);
  const json& g = nest["groups"][0];
  CHECK(g["placements"].size() == 5);
  for (const json& p : g["placements"]) {
    const double r = p["rotation_deg"];
    CHECK((r == 0.0 || r == 180.0));
  }
  REQUIRE(g["sheets"].size() == 1);
  CHECK(g["sheets"][0]["width_mm"] == 400.0);
  CHECK(g["sheets"][0]["length_mm"].get<double>() >=
        g["sheets"][0]["used_length_mm"].get<double>() + 4.0);
  const json check = check_nest(dir / "out" / "nest.json");
  CHECK(check["matched"] == check["checked"]);

  // Sheets: many of them, then one; the others go.
  REQUIRE(run(exe() + " -q nest " + quoted(dxf) + " -o " + quoted(dir / "out") +
                  " --sheet 200x150 --quantity 6 --time-limit 1 2>&1",
              &output) == 0);
  nest = read_json(dir / "out" / "nest.json");
  const std::string folder = nest["groups"][0]["folder"];
  const size_t many = nest["groups"][0]["sheets"].size();
  REQUIRE(many > 1);
  CHECK(fs::exists(dir / "out" / folder / fmt::format("sheet-{}.dxf", many)));
  REQUIRE(run(exe() + " -q nest " + quoted(dxf) + " -o " + quoted(dir / "out") +
                  " --sheet 200x150 --quantity 1 --time-limit 1 2>&1",
              &output) == 0);
  CHECK(fs::exists(dir / "out" / folder / "sheet-1.dxf"));
  CHECK_FALSE(fs::exists(dir / "out" / folder / "sheet-2.dxf"));
  CHECK_FALSE(fs::exists(dir / "out" / folder / fmt::format("sheet-{}.dxf", many)));
}

TEST_CASE("nest: bend lines across the grain, the grain along the sheet", "[cli][nest]") {
  const fs::path dir = blankflat::test::scratch_dir("nest_grain");
  // Rolled along X: the blank's X is the rolling direction; its bends come from the report.
  const fs::path dxf = flattened(blankflat::test::samples_dir() / "bracket_z.step", dir / "parts",
                                 "--orient direction --rolling-direction 1 0 0");
  const json report = read_json(dir / "parts" / "bracket_z.json");
  std::vector<double> bends;
  for (const json& b : report["bends"]) {
    if (b["line"].is_null()) continue;
    const double dx = b["line"][1][0].get<double>() - b["line"][0][0].get<double>();
    const double dy = b["line"][1][1].get<double>() - b["line"][0][1].get<double>();
    bends.push_back(std::atan2(dy, dx) * 180.0 / std::numbers::pi);
  }
  REQUIRE(bends.size() == 2);
  std::string output;
  REQUIRE(run(exe() + " -q nest " + quoted(dir / "parts") + " -o " + quoted(dir / "across") +
                  " --sheet 600x400 --quantity 4 --rotations 15 --bend-across-grain "
                  "--bend-tolerance 10 --time-limit 2 2>&1",
              &output) == 0);
  json nest = read_json(dir / "across" / "nest.json");
  CHECK(nest["warnings"].empty());
  for (const json& p : nest["groups"][0]["placements"])
    for (double b : bends) {
      const double a =
          std::fmod(std::fmod(b + p["rotation_deg"].get<double>(), 180.0) + 180.0, 180.0);
      CHECK(std::abs(a - 90.0) <= 10.0 + 1e-9);
    }
  REQUIRE(run(exe() + " -q nest " + quoted(dir / "parts") + " -o " + quoted(dir / "along") +
                  " --sheet 600x400 --quantity 4 --grain --time-limit 1 2>&1",
              &output) == 0);
  nest = read_json(dir / "along" / "nest.json");
  for (const json& p : nest["groups"][0]["placements"]) {
    const double r = p["rotation_deg"];
    CHECK((r == 0.0 || r == 180.0));
  }
  // A blank laid by its smallest rectangle has no known rolling direction: said so.
  flattened(blankflat::test::samples_dir() / "bracket_z.step", dir / "unrolled");
  REQUIRE(run(exe() + " -q nest " + quoted(dir / "unrolled") + " -o " + quoted(dir / "unknown") +
                  " --sheet 600x400 --grain --time-limit 1 2>&1",
              &output) == 0);
  nest = read_json(dir / "unknown" / "nest.json");
  REQUIRE(nest["warnings"].size() == 1);
  CHECK_THAT(nest["warnings"][0].get<std::string>(),
             Catch::Contains("rolling direction is not known"));
}

TEST_CASE("nest: small blanks go into a large blank's hole, unless told not to", "[cli][nest]") {
  const fs::path dir = blankflat::test::scratch_dir("nest_holes");
  // A 200 x 200 frame with a 150 x 150 hole, and 40 x 40 squares: four fit in the hole.
  const fs::path frame = rectangles_dxf(dir, "frame.dxf", {{0, 0, 200, 200}, {25, 25, 150, 150}});
  const fs::path square = rectangles_dxf(dir, "square.dxf", {{0, 0, 40, 40}});
  const std::string common = " --sheet 220x220 --margin 5 --spacing 2 --time-limit 1 2>&1";
  std::string output;
  REQUIRE(run(exe() + " -q nest " + quoted(frame) + " " + quoted(square) + " -o " +
                  quoted(dir / "in") + " --quantity 4" + common,
              &output) == 0);
  json nest = read_json(dir / "in" / "nest.json");
  // A frame fills a sheet but for its hole: four sheets, each square in a frame's hole.
  CHECK(nest["groups"][0]["sheets"].size() == 4);
  CHECK(placements(nest) == 8);
  const json check = check_nest(dir / "in" / "nest.json");
  CHECK(check["matched"] == check["checked"]);
  REQUIRE(run(exe() + " -q nest " + quoted(frame) + " " + quoted(square) + " -o " +
                  quoted(dir / "out") + " --quantity 1 --no-in-holes" + common,
              &output) == 0);
  nest = read_json(dir / "out" / "nest.json");
  CHECK(nest["groups"][0]["sheets"].size() == 2);
}

TEST_CASE("nest: bad input gets one clear line and writes nothing", "[cli][nest]") {
  const fs::path dir = blankflat::test::scratch_dir("nest_bad");
  const fs::path square = rectangles_dxf(dir, "square.dxf", {{0, 0, 100, 50}});
  const fs::path long_one = rectangles_dxf(dir, "long.dxf", {{0, 0, 1000, 20}});
  struct Case {
    std::string args, says;
    int code;
  };
  const fs::path open = dir / "open.dxf";
  std::ofstream(open) << "0\nSECTION\n2\nENTITIES\n0\nLINE\n8\nOUTLINE\n10\n0\n20\n0\n11\n10\n"
                         "21\n0\n0\nENDSEC\n0\nEOF\n";
  const fs::path empty_folder = dir / "nothing";
  fs::create_directories(empty_folder);
  const std::vector<Case> cases = {
      {quoted(square) + " --sheet 0x100", "above 0", 2},
      {quoted(square) + " --sheet=-5x100", "above 0", 2},
      {quoted(square) + " --sheet 100", "LENGTHxWIDTH", 2},
      {quoted(square) + " --quantity 0", "quantity", 2},
      {quoted(square) + " --sheet 300x200 --spacing 400", "spacing", 2},
      {quoted(square) + " --sheet 300x200 --margin 100", "margin", 2},
      {quoted(square) + " --rotations 400", "--rotations", 2},
      {quoted(square) + " --strip 300 --sheet 300x200", "not both", 2},
      {quoted(open), "no closed outline", 1},
      {quoted(dir / "missing.dxf"), "no such file", 1},
      {quoted(empty_folder), "no blanks found", 1},
      {quoted(blankflat::test::samples_dir() / "bracket_z.step"), "flatten", 1},
  };
  for (const Case& c : cases) {
    const fs::path out = dir / "out";
    fs::remove_all(out);
    std::string output;
    const int code =
        run(exe() + " nest " + c.args + " -o " + quoted(out) + " --time-limit 1 2>&1", &output);
    INFO(c.args << "\n" << output);
    CHECK(code == c.code);
    CHECK_THAT(output, Catch::Contains(c.says));
    CHECK(std::count(output.begin(), output.end(), '\n') == 1);
    CHECK_FALSE(fs::exists(out));
  }
  // An output "folder" that is a file is refused before anything is read.
  {
    std::string output;
    CHECK(run(exe() + " nest " + quoted(square) + " -o " + quoted(square) + " 2>&1", &output) == 2);
    CHECK_THAT(output, Catch::Contains("is a file, not a folder"));
  }
  // A blank larger than every sheet is named on one line; the rest is nested.
  std::string output;
  const int code = run(exe() + " -q nest " + quoted(square) + " " + quoted(long_one) + " -o " +
                           quoted(dir / "some") + " --sheet 300x200 --time-limit 1 2>&1",
                       &output);
  INFO(output);
  CHECK(code == 1);
  CHECK(std::count(output.begin(), output.end(), '\n') == 1);
  CHECK_THAT(output, Catch::Contains("long") && Catch::Contains("larger than every sheet"));
  const json nest = read_json(dir / "some" / "nest.json");
  CHECK(placements(nest) == 1);
  CHECK(nest["groups"][0]["unplaced"].size() == 1);
}

TEST_CASE("nest: a terminal sees the sheets and the utilisation as the nest improves",
          "[cli][nest]") {
  const fs::path dir = blankflat::test::scratch_dir("nest_terminal");
  const fs::path a = rectangles_dxf(dir, "a.dxf", {{0, 0, 120, 70}});
  const fs::path b = rectangles_dxf(dir, "b.dxf", {{0, 0, 50, 30}});
  // script(1) gives the program a terminal; what it draws there comes back in the output.
  const std::string command = exe() + " nest " + quoted(a) + " " + quoted(b) + " -o " +
                              quoted(dir / "out") + " --sheet 300x200 --quantity 6 --time-limit 1";
  std::string output;
  REQUIRE(run("script -qec \"" + command + "\" /dev/null", &output) == 0);
  INFO(output);
  CHECK_THAT(output, Catch::Contains("\r") && Catch::Contains("sheet") && Catch::Contains(" %"));
  // Without a terminal the progress is not drawn.
  REQUIRE(run(command + " 2>&1", &output) == 0);
  CHECK(output.find('\r') == std::string::npos);
}
