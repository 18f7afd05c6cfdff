// Sheet-metal blanks: every bend develops to theta (R + K t) at its own K, flat regions keep
// their size, and nothing strains. The truths are worked out by hand from the vendor's drawing
// of the real brackets (../shared/data/cad/mightyzap_ir-mb03_drawing.dxf) and from the sample
// generator's analytic developments (samples/expected.json), never from blankflat.

#include <algorithm>
#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <tuple>

#include "cad/describe.hpp"
#include "cad/k_factor.hpp"
#include "cad/load_sheet.hpp"
#include "core/error.hpp"
#include "export/blanks.hpp"
#include "export/orient.hpp"
#include "flatten/flatten.hpp"
#include "sheet/sheet.hpp"
#include "support.hpp"

using namespace blankflat;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

constexpr double kLength = 1e-3;  // mm: the blank's length and width
constexpr double kStrain = 1e-3;  // percent

const nlohmann::json& expected() {
  static const nlohmann::json json = [] {
    std::ifstream in(test::samples_dir() / "expected.json");
    return nlohmann::json::parse(in);
  }();
  return json;
}

struct Developed {
  double length = 0.0, width = 0.0;  // of the blank's outline, long side first
  double area = 0.0;                 // of the written contours, holes taken out
  double strain_max_percent = 0.0;
  bool converged = false;
  int holes = 0;
  // of round holes, from the outline's lower left corner
  std::vector<Eigen::Vector2d> hole_centres;
  CadSheet part;
};

Developed develop(const fs::path& path, const CadOptions& cad = {}) {
  Developed d;
  d.part = load_sheet(path, cad);
  // As the program does (HoleHandling::automatic): a solid's holes stay open.
  SheetOptions sheet_options;
  if (d.part.solids > 0) sheet_options.holes = HoleHandling::keep;
  const std::vector<Sheet> sheets = prepare_sheets(d.part.mesh, sheet_options);
  REQUIRE(sheets.size() == 1);
  const TriMesh& mesh = sheets[0].mesh;
  const FlatResult flat = flatten(mesh);
  d.converged = flat.converged;
  d.strain_max_percent = flat.distortion.strain_max_percent;
  const auto uv = orient_blanks(mesh, flat.uv);
  const std::vector<Blank> blanks = extract_blanks(mesh, uv);
  REQUIRE(blanks.size() == 1);
  const auto [low, high] = bounding_box(blanks[0].outer);
  d.length = high.x() - low.x();
  d.width = high.y() - low.y();
  d.holes = static_cast<int>(blanks[0].holes.size());
  d.area = signed_area(blanks[0].outer);
  for (const Contour& hole : blanks[0].holes) {
    d.area += signed_area(hole);  // clockwise: negative
    if (hole.is_circle) d.hole_centres.push_back(hole.centre - low);
  }
  return d;
}

CadOptions with_k(double k) {
  CadOptions o;
  o.k_factor = {KFactorRule::Source::value, k, {}};
  return o;
}

CadOptions with_side(SolidSide side) {
  CadOptions o;
  o.side = side;
  return o;
}

void check_exact(const Developed& d, double length, double width) {
  CHECK(d.converged);
  CHECK(d.length == Approx(length).margin(kLength));
  CHECK(d.width == Approx(width).margin(kLength));
  CHECK(d.strain_max_percent < kStrain);
}

// The real brackets B and C are hats of 1.5 mm sheet, 10 mm wide, with four 90 degree bends
// whose inside corners are sharp (inner radius 0, outer radius t). The drawing gives B's
// outside dimensions as flanges 10 + top 27.9 + 10 (47.9 over all) and height 19.5, and C's as
// 10 + 21.3 + 10 and 26.6. Each wall and the top lose t at each end to the corners, so the
// flat regions add up to 10 + 10 + top + 2 height - 6 t, and each bend adds (pi/2) K t.
struct Hat {
  const char* file;
  double top, height;
};
constexpr double kBracketT = 1.5;
constexpr Hat kHats[] = {{"mightyzap_ir-mb03-b_bracket.step", 27.9, 19.5},
                         {"mightyzap_ir-mb03-c_bracket.step", 21.3, 26.6}};

// ../shared/data/sheet_metal: real sheet-metal parts with their vendors' flat patterns.
std::optional<fs::path> sheet_metal_dir() {
  const auto cad = test::cad_data_dir();
  if (!cad) return std::nullopt;
  const fs::path dir = cad->parent_path() / "sheet_metal";
  REQUIRE(fs::is_directory(dir));
  return dir;
}

double hat_flats(const Hat& hat) { return 20.0 + hat.top + 2.0 * hat.height - 6.0 * kBracketT; }
constexpr double kSumThetaT = 4 * (M_PI / 2) * kBracketT;

// Runs the program on `part` into `out`; fails the test when it fails.
void flatten_into(const fs::path& part, const fs::path& out, const std::string& options) {
  std::string output;
  const int code = test::run(test::quoted(test::blankflat_exe()) + " -q flatten " +
                                 test::quoted(part) + " -o " + test::quoted(out) + " " + options,
                             &output);
  INFO(output);
  REQUIRE(code == 0);
}

// flatten_into, then the part's report.
nlohmann::json flatten_report(const fs::path& part, const fs::path& out,
                              const std::string& options) {
  flatten_into(part, out, options);
  std::ifstream in(out / (part.stem().string() + ".json"));
  return nlohmann::json::parse(in);
}

}  // namespace

TEST_CASE("real brackets B and C: the blank is exact at every K, the sides at K 0.5",
          "[sheet-metal][real]") {
  const auto dir = test::cad_data_dir();
  if (!dir) return;
  for (const Hat& hat : kHats) {
    INFO(hat.file);
    const fs::path path = *dir / hat.file;
    std::map<double, double> length;
    for (const double k : {0.33, 0.5, 0.7}) {
      INFO("K " << k);
      const Developed d = develop(path, with_k(k));
      check_exact(d, hat_flats(hat) + k * kSumThetaT, 10.0);
      length[k] = d.length;
      REQUIRE(d.part.bends.size() == 4);
      for (const SheetBend& bend : d.part.bends) CHECK(bend.k_factor == k);
    }
    // Each side has two bends on their outer radius t and two sharp inner corners: at
    // K 0.5 both are as long as the neutral layer.
    // Every bend on either side: its outer faces at K 1, its sharp corners at K 0.
    for (const SolidSide side : {SolidSide::inner, SolidSide::outer}) {
      const Developed d = develop(path, with_side(side));
      check_exact(d, hat_flats(hat) + 0.5 * kSumThetaT, 10.0);
      REQUIRE(d.part.bends.size() == 4);
      int corners = 0;
      for (const SheetBend& bend : d.part.bends) {
        corners += bend.k_factor == 0.0;
        CHECK((bend.k_factor == 0.0 || bend.k_factor == 1.0));
        CHECK(bend.shape == "sharp");  // inner radius 0, whichever side holds its outer face
        CHECK(bend.inner_radius == 0.0);
        CHECK(bend.angle_deg == Approx(90.0).margin(1e-6));
      }
      CHECK(corners == 2);
    }
    CHECK((length[0.7] - length[0.33]) / (0.7 - 0.33) == Approx(kSumThetaT).epsilon(1e-5));
  }
}

TEST_CASE("Z bracket: both bends on their own neutral radius at every K", "[sheet-metal]") {
  const nlohmann::json& e = expected().at("bracket_z.step");
  const fs::path path = test::samples_dir() / "bracket_z.step";
  const double t = e.at("thickness"), r = e.at("inner_radius"), width = e.at("width");
  for (const auto& [k, key] : {std::pair{0.3, "k0.3"}, std::pair{0.5, "k0.5"}}) {
    INFO("K " << k);
    const Developed d = develop(path, with_k(k));
    check_exact(d, e.at("flat_length").at(key), width);
    // Each end flange's hole stays in its middle: 15 mm from one end, 17.5 from the other.
    REQUIRE(d.hole_centres.size() == 2);
    std::vector<double> from_end;
    for (const Eigen::Vector2d& c : d.hole_centres) {
      from_end.push_back(std::min(c.x(), d.length - c.x()));
      CHECK(c.y() == Approx(0.5 * width).margin(kLength));
    }
    std::sort(from_end.begin(), from_end.end());
    CHECK(from_end[0] == Approx(15.0).margin(kLength));
    CHECK(from_end[1] == Approx(17.5).margin(kLength));
    CHECK(d.area == Approx(e.at(std::string("neutral_area_") + key).get<double>()).epsilon(1e-6));
    CHECK(d.part.thickness == Approx(t).margin(1e-9));
    REQUIRE(d.part.bends.size() == 2);
    for (const SheetBend& bend : d.part.bends) {
      CHECK(bend.inner_radius == Approx(r).margin(1e-9));
      CHECK(bend.angle_deg == Approx(90.0).margin(1e-9));
    }
  }
}

TEST_CASE("thickness: a surface has none, a solid its measured one, a wrong one is refused",
          "[sheet-metal]") {
  const fs::path patch = test::samples_dir() / "cylinder_patch.step";
  const CadSheet surface = load_sheet(patch);
  CHECK(surface.thickness == 0.0);
  CHECK(surface.warnings.empty());
  const CadSheet with_k_factor = load_sheet(patch, with_k(0.33));
  REQUIRE(with_k_factor.warnings.size() == 1);
  CHECK_THAT(with_k_factor.warnings[0], Contains("K-factor changes nothing"));
  CadOptions given;
  given.thickness = 3.0;
  CHECK(load_sheet(patch, given).thickness == 3.0);

  const fs::path bracket = test::samples_dir() / "bracket_z.step";
  given.thickness = 2.5;
  CHECK_THROWS_WITH(load_sheet(bracket, given),
                    Contains("is 2 mm thick") && Contains("given is 2.5 mm"));
  given.thickness = 2.0;
  const CadSheet confirmed = load_sheet(bracket, given);
  CHECK(confirmed.thickness == 2.0);
  CHECK(confirmed.warnings.empty());
}

TEST_CASE("real bracket A: faces picked from the solid keep its thickness and K",
          "[sheet-metal][real]") {
  const auto dir = test::cad_data_dir();
  if (!dir) return;
  // One 90 degree bend with a sharp inside corner; the outside dimensions are 26.5 (drawing)
  // and 11.5 (the part's size), so the flats add up to 26.5 + 11.5 - 2 t, 20 mm wide.
  const fs::path path = *dir / "mightyzap_ir-mb03-a_bracket.step";
  const double flats = 26.5 + 11.5 - 2 * kBracketT;
  for (const double k : {0.33, 0.5}) {
    INFO("K " << k);
    CadOptions o = with_k(k);
    check_exact(develop(path, o), flats + k * (M_PI / 2) * kBracketT, 20.0);
    o.faces = {5, 6};  // the two flanges' inner faces, which meet at the sharp corner
    const Developed picked = develop(path, o);
    check_exact(picked, flats + k * (M_PI / 2) * kBracketT, 20.0);
    CHECK(picked.part.thickness == Approx(kBracketT).margin(1e-6));
    REQUIRE(picked.part.bends.size() == 1);
    CHECK(picked.part.bends[0].k_factor == k);
  }
}

TEST_CASE("K-factor rules: one value, DIN 6935 in units of t/2, a table linear between rows",
          "[sheet-metal]") {
  const KFactorRule value{KFactorRule::Source::value, 0.42, {}};
  CHECK(k_factor_for(value, 7.0, 2.0) == 0.42);
  CHECK(k_factor_for(KFactorRule{}, 7.0, 2.0) == 0.5);

  // DIN 6935: k = 0.65 + 0.5 log10(R/t) below R/t 5, else 1; K = k / 2.
  const KFactorRule din{KFactorRule::Source::din6935, 0.0, {}};
  CHECK(k_factor_for(din, 2.0, 2.0) == Approx(0.325).margin(1e-12));   // log10(1) = 0
  CHECK(k_factor_for(din, 6.0, 2.0) == Approx(0.44428).margin(1e-5));  // 0.65 + 0.5 x 0.47712
  CHECK(k_factor_for(din, 4.99, 1.0) ==
        Approx(0.5 * (0.65 + 0.5 * std::log10(4.99))).margin(1e-12));
  CHECK(k_factor_for(din, 5.0, 1.0) == 0.5);                                // 1 from R/t 5 on
  CHECK(k_factor_for(din, 1.0, 10.0) == Approx(0.5 * 0.15).margin(1e-12));  // log10(0.1) = -1
  CHECK_THROWS_WITH(k_factor_for(din, 0.0, 1.5),
                    Contains("DIN 6935 gives no K-factor") && Contains("--k-factor"));

  const KFactorRule table{
      KFactorRule::Source::table, 0.0, {{{0.5, 0.3}, {1.0, 0.4}, {3.0, 0.45}, {10.0, 0.5}}}};
  CHECK(k_factor_for(table, 0.0, 1.0) == 0.3);  // held below the first row
  CHECK(k_factor_for(table, 0.75, 1.0) == Approx(0.35).margin(1e-12));
  CHECK(k_factor_for(table, 4.0, 2.0) == Approx(0.425).margin(1e-12));  // R/t 2, the second segment
  CHECK(k_factor_for(table, 5.0, 1.0) ==
        Approx(0.45 + 0.05 * 2.0 / 7.0).margin(1e-12));  // the third
  CHECK(k_factor_for(table, 30.0, 1.0) == 0.5);          // held beyond the last
}

TEST_CASE("K-factor tables are read from CSV, and wrong ones refused with the line",
          "[sheet-metal]") {
  const fs::path dir = test::scratch_dir("k-factor-tables");
  std::ofstream(dir / "shop.csv")
      << "r_over_t,k\n# air bending, steel\n0.5,0.3\n1,0.4\n\n3, 0.45\n";
  const auto rows = read_k_factor_table(dir / "shop.csv");
  REQUIRE(rows.size() == 3);
  CHECK(rows[1][0] == 1.0);
  CHECK(rows[2][1] == 0.45);
  std::ofstream(dir / "unsorted.csv") << "1,0.4\n0.5,0.3\n";
  CHECK_THROWS_WITH(read_k_factor_table(dir / "unsorted.csv"),
                    Contains("row 2") && Contains("sort the rows"));
  std::ofstream(dir / "range.csv") << "1,1.4\n";
  CHECK_THROWS_WITH(read_k_factor_table(dir / "range.csv"), Contains("k in (0, 1]"));
  std::ofstream(dir / "text.csv") << "0.5,0.3\nnot,a row\n";
  CHECK_THROWS_WITH(read_k_factor_table(dir / "text.csv"),
                    Contains("line 2") && Contains("r_over_t,k"));
  CHECK_THROWS_WITH(read_k_factor_table(dir / "missing.csv"), Contains("cannot read"));
}

TEST_CASE("the program: DIN 6935 and tables per bend, honest thickness in the report and notes",
          "[sheet-metal][cli]") {
  const fs::path out = test::scratch_dir("sheet-metal-cli");
  const auto flatten_part = [&](const fs::path& part, const std::string& options) {
    return flatten_report(part, out, options);
  };
  const auto dxf_text = [&](const fs::path& part) {
    std::ifstream in(out / (part.stem().string() + ".dxf"));
    return std::string(std::istreambuf_iterator<char>(in), {});
  };

  const fs::path patch = test::samples_dir() / "cylinder_patch.step";
  nlohmann::json report = flatten_part(patch, "--notes --k-factor 0.4");
  CHECK(report["sheet"]["thickness_mm"].is_null());
  REQUIRE(report["warnings"].size() == 1);
  CHECK_THAT(report["warnings"][0].get<std::string>(), Contains("K-factor changes nothing"));
  CHECK(dxf_text(patch).find("thickness") == std::string::npos);
  report = flatten_part(patch, "--notes --thickness 10");
  CHECK(report["sheet"]["thickness_mm"] == 10.0);
  CHECK(dxf_text(patch).find("thickness 10 mm") != std::string::npos);

  // The Z bracket's bends: inner radius 3 in 2 mm sheet, R/t 1.5.
  const fs::path z = test::samples_dir() / "bracket_z.step";
  const nlohmann::json& e = expected().at("bracket_z.step");
  const double flats = 30.0 + 25.0 + 35.0, r = e.at("inner_radius"), t = e.at("thickness");
  const double din = 0.5 * (0.65 + 0.5 * std::log10(1.5));
  report = flatten_part(z, "--k-factor din6935");
  CHECK(report["sheet"]["thickness_mm"] == t);
  REQUIRE(report["bends"].size() == 2);
  for (const auto& bend : report["bends"])
    CHECK(bend["k_factor"].get<double>() == Approx(din).margin(1e-12));
  CHECK(report["blank"]["bbox_mm"][0].get<double>() ==
        Approx(flats + M_PI * (r + din * t)).margin(kLength));

  std::ofstream(out / "shop.csv") << "r_over_t,k\n0.5,0.3\n1,0.36\n2,0.44\n";
  report = flatten_part(z, "--k-factor-table " + test::quoted(out / "shop.csv"));
  for (const auto& bend : report["bends"])
    CHECK(bend["k_factor"].get<double>() == Approx(0.40).margin(1e-12));
  CHECK(report["blank"]["bbox_mm"][0].get<double>() ==
        Approx(flats + M_PI * (r + 0.40 * t)).margin(kLength));

  std::string output;
  CHECK(test::run(test::quoted(test::blankflat_exe()) + " flatten " + test::quoted(z) + " -o " +
                      test::quoted(out) + " --k-factor 1.5",
                  &output) != 0);
  CHECK_THAT(output, Contains("not a K-factor"));
}

namespace {

// The K-factor rule that samples/expected.json names a development by.
CadOptions rule_named(const std::string& rule, const nlohmann::json& entry) {
  CadOptions o;
  if (rule == "din6935") {
    o.k_factor.source = KFactorRule::Source::din6935;
  } else if (rule == "table") {
    o.k_factor.source = KFactorRule::Source::table;
    for (const auto& row : entry.at("k_table"))
      o.k_factor.table.push_back({row[0].get<double>(), row[1].get<double>()});
  } else {
    o = with_k(std::stod(rule.substr(1)));  // "k0.33"
  }
  return o;
}

}  // namespace

TEST_CASE(
    "samples: bends both ways, odd angles, sharp corners (r 0 and r 0.002), a hem, a tray, a hole "
    "across a bend, a boss",
    "[sheet-metal]") {
  for (const char* name : {"strip_z.step", "strip_hat.step", "strip_odd_angles.step",
                           "strip_sharp.step", "strip_hem.step", "strip_hole_across_bend.step",
                           "tray.step", "strip_boss.step", "strip_r0002.step"}) {
    const nlohmann::json& e = expected().at(name);
    for (const auto& [rule, length] : e.at("flat_length").items()) {
      INFO(name << " at " << rule);
      const Developed d = develop(test::samples_dir() / name, rule_named(rule, e));
      const double width = e.contains("flat_width") ? e.at("flat_width").at(rule).get<double>()
                                                    : e.at("width").get<double>();
      check_exact(d, length.get<double>(), width);
      CHECK(d.holes == e.value("holes", 0));
    }
    // DIN 6935 has no K for an inner radius of 0, and says so.
    if (!e.at("flat_length").contains("din6935")) {
      CHECK_THROWS_WITH(load_sheet(test::samples_dir() / name, rule_named("din6935", e)),
                        Contains("DIN 6935 gives no K-factor"));
    }
  }
}

TEST_CASE("sample: a boss on the inside is a wall, and the blank is whole under it, on every side",
          "[sheet-metal]") {
  // The boss's wall meets the inner side at a concave foot, as a sharp bend's flanges do; it
  // once joined that side, which then could not lie flat (--side inner was refused).
  const nlohmann::json& e = expected().at("strip_boss.step");
  const fs::path part = test::samples_dir() / "strip_boss.step";
  const double t = e.at("thickness"), width = e.at("width");
  for (const auto& [side, length] : {std::pair{"inner", e.at("inner_length").get<double>()},
                                     {"outer", e.at("outer_length").get<double>()},
                                     {"neutral", 0.5 * (e.at("inner_length").get<double>() +
                                                        e.at("outer_length").get<double>())}}) {
    INFO(side);
    const fs::path out = test::scratch_dir(std::string("boss-") + side);
    const nlohmann::json report = flatten_report(part, out, std::string("--side ") + side);
    CHECK(report["sheet"]["thickness_mm"].get<double>() == Approx(t).margin(1e-9));
    CHECK(report["blank"]["bbox_mm"][0].get<double>() == Approx(length).margin(kLength));
    CHECK(report["blank"]["bbox_mm"][1].get<double>() == Approx(width).margin(kLength));
    CHECK(report["blank"]["inner_contours"] == 0);
    CHECK(report["bends"].size() == 1);
    CHECK(report["distortion"]["strain_rms_percent"].get<double>() < 1e-4);
  }
}

TEST_CASE("sample: a conical bend develops to its neutral cone's annular sector", "[sheet-metal]") {
  const nlohmann::json& e = expected().at("cone_bend.step");
  for (const auto& [rule, area] : e.at("flat_area").items()) {
    INFO("at " << rule);
    const Developed d = develop(test::samples_dir() / "cone_bend.step", rule_named(rule, e));
    CHECK(d.converged);
    CHECK(d.strain_max_percent < kStrain);
    CHECK(d.area == Approx(area.get<double>()).epsilon(1e-7));
  }
}

TEST_CASE("sample: a freeform panel with a flange develops through one release", "[sheet-metal]") {
  // The panel is a B-spline (it rests in its 3D shape), the bend a cylinder (in its chart).
  const nlohmann::json& flat = expected().at("panel_flange_faces.step").at("flat");
  const Developed d = develop(test::samples_dir() / "panel_flange_faces.step");
  check_exact(d, flat.at("width"), flat.at("height"));
  CHECK(d.part.mesh.charts.size() == 1);
}

namespace {

// The bent strips of samples/generate_samples.cpp as built there: flat lengths between the
// bends, each bend's angle and turn (+1 left, -1 right along the strip), one inner radius.
struct BentStrip {
  const char* file;
  double t, r, width;
  std::vector<double> flats;
  std::vector<double> angles_deg;
  std::vector<int> turns;
};
const BentStrip kStrips[] = {
    {"strip_z.step", 1.5, 2.0, 30.0, {40, 30, 50}, {90, 90}, {1, -1}},
    {"strip_hat.step", 1.0, 1.5, 30.0, {20, 25, 40, 25, 20}, {90, 90, 90, 90}, {1, -1, -1, 1}},
    {"strip_odd_angles.step", 2.0, 3.0, 30.0, {50, 40, 60}, {45, 120}, {1, -1}},
};
constexpr double kK = 0.42;
constexpr double kLine = 0.01;  // mm: a centre line on its bend's mid-line

double allowance(double angle_deg, double r, double t) {
  return angle_deg * M_PI / 180.0 * (r + kK * t);
}

Eigen::Vector2d point(const nlohmann::json& p) { return {p[0].get<double>(), p[1].get<double>()}; }

}  // namespace

TEST_CASE("bend list: count, angles, radii, directions, and centre lines on each bend's mid-line",
          "[sheet-metal][bends]") {
  const fs::path out = test::scratch_dir("sheet-metal-bends");
  for (const BentStrip& strip : kStrips) {
    INFO(strip.file);
    const nlohmann::json report =
        flatten_report(test::samples_dir() / strip.file, out, "--k-factor " + std::to_string(kK));
    const nlohmann::json& bends = report["bends"];
    const size_t n = strip.angles_deg.size();
    REQUIRE(bends.size() == n);
    CHECK(report["blank"]["bend_count"] == n);
    CHECK(report["cut_list"]["bends"] == n);
    // Where each centre line lies along the strip, from its start: the flats and bends before
    // it, and half its own developed width.
    std::vector<double> centre(n);
    double run = 0.0;
    for (size_t i = 0; i < n; ++i) {
      run += strip.flats[i];
      const double a = allowance(strip.angles_deg[i], strip.r, strip.t);
      centre[i] = run + 0.5 * a;
      run += a;
    }
    const double total = run + strip.flats.back();
    CHECK(report["blank"]["bbox_mm"][0].get<double>() == Approx(total).margin(kLength));
    // The blank may run either way along X; the report lists the lines left to right.
    const bool reversed = std::abs(point(bends[0]["line"][0]).x() - centre[0]) > 1.0;
    for (size_t i = 0; i < n; ++i) {
      const size_t k = reversed ? n - 1 - i : i;  // the strip's bend this line is
      INFO("bend " << k);
      const nlohmann::json& bend = bends[i];
      const double x = reversed ? total - centre[k] : centre[k];
      CHECK(bend["angle_deg"].get<double>() == Approx(strip.angles_deg[k]).margin(1e-6));
      CHECK(bend["inner_radius_mm"].get<double>() == Approx(strip.r).margin(1e-6));
      CHECK(bend["k_factor"].get<double>() == Approx(kK).margin(1e-12));
      CHECK(bend["shape"] == "cylinder");
      const double a = allowance(strip.angles_deg[k], strip.r, strip.t);
      CHECK(bend["allowance_mm"].get<double>() == Approx(a).margin(1e-9));
      const double setback =
          (strip.r + strip.t) * std::tan(0.5 * strip.angles_deg[k] * M_PI / 180.0);
      CHECK(bend["deduction_mm"].get<double>() == Approx(2.0 * setback - a).margin(1e-9));
      CHECK(bend["length_mm"].get<double>() == Approx(strip.width).margin(kLine));
      for (const auto& end : bend["line"]) CHECK(point(end).x() == Approx(x).margin(kLine));
      const double y0 = point(bend["line"][0]).y(), y1 = point(bend["line"][1]).y();
      CHECK(std::min(y0, y1) == Approx(0.0).margin(kLine));
      CHECK(std::max(y0, y1) == Approx(strip.width).margin(kLine));
      // Bends that turn the same way bend the same way on the drawing.
      const size_t first = reversed ? n - 1 : 0;
      CHECK((bend["direction"] == bends[0]["direction"]) == (strip.turns[k] == strip.turns[first]));
      CHECK((bend["direction"] == "up" || bend["direction"] == "down"));
    }
    // Consecutive lines are the flange between them plus half of each bend's allowance apart.
    for (size_t i = 0; i + 1 < n; ++i) {
      const size_t k = reversed ? n - 2 - i : i;
      const double spacing = strip.flats[k + 1] +
                             0.5 * allowance(strip.angles_deg[k], strip.r, strip.t) +
                             0.5 * allowance(strip.angles_deg[k + 1], strip.r, strip.t);
      CHECK(point(bends[i + 1]["line"][0]).x() - point(bends[i]["line"][0]).x() ==
            Approx(spacing).margin(2 * kLine));
    }
  }

  // The tray, seen from its inside: four flanges bent up, lines 20 mm plus half a bend in from
  // each edge of the 120 x 80 base's development.
  const nlohmann::json tray =
      flatten_report(test::samples_dir() / "tray.step", out, "--k-factor " + std::to_string(kK));
  const double a = allowance(90.0, 2.0, 1.5), inset = 20.0 + 0.5 * a;
  const double w = 120.0 + 2.0 * (20.0 + a), h = 80.0 + 2.0 * (20.0 + a);
  REQUIRE(tray["bends"].size() == 4);
  int along_x = 0;
  for (const auto& bend : tray["bends"]) {
    CHECK(bend["direction"] == "up");
    CHECK(bend["angle_deg"].get<double>() == Approx(90.0).margin(1e-6));
    CHECK(bend["inner_radius_mm"].get<double>() == Approx(2.0).margin(1e-6));
    const Eigen::Vector2d p = point(bend["line"][0]), q = point(bend["line"][1]);
    const bool horizontal = std::abs(p.y() - q.y()) < kLine;
    along_x += horizontal;
    CHECK(bend["length_mm"].get<double>() == Approx(horizontal ? 120.0 : 80.0).margin(kLine));
    const double at = horizontal ? p.y() : p.x(), size = horizontal ? h : w;
    CHECK(std::min(std::abs(at - inset), std::abs(at - (size - inset))) < kLine);
  }
  CHECK(along_x == 2);
  CHECK(tray["cut_list"]["holes"] == 2);
  CHECK(tray["cut_list"]["cutouts"] == 0);

  // A hole across a bend cuts its face in two; it is still one bend with one line.
  const nlohmann::json cut =
      flatten_report(test::samples_dir() / "strip_hole_across_bend.step", out, "");
  REQUIRE(cut["bends"].size() == 1);
  CHECK(cut["bends"][0]["faces"].size() == 2);
  CHECK(cut["bends"][0]["length_mm"].get<double>() == Approx(40.0).margin(kLine));
}

namespace {

int count_on(const nlohmann::json& dxf, const std::string& type, const std::string& layer) {
  return static_cast<int>(std::count_if(
      dxf["entities"].begin(), dxf["entities"].end(),
      [&](const nlohmann::json& e) { return e["type"] == type && e["layer"] == layer; }));
}

// The corners of a centred TEXT as ezdxf reads it: its baseline centred on `at`, turned by
// `rotation`, each character 0.6 of the height wide (narrow for a sans font, so that only a
// true overlap counts).
std::array<Eigen::Vector2d, 4> text_corners(const nlohmann::json& text) {
  const double h = text["height"].get<double>();
  const std::string s = text["text"];
  const auto characters = std::count_if(
      s.begin(), s.end(), [](char c) { return (static_cast<unsigned char>(c) & 0xC0) != 0x80; });
  const double angle = text["rotation"].get<double>() * M_PI / 180.0;
  const Eigen::Vector2d at(text["at"][0].get<double>(), text["at"][1].get<double>());
  const Eigen::Vector2d u(std::cos(angle), std::sin(angle)), v(-u.y(), u.x());
  const Eigen::Vector2d half = 0.3 * h * static_cast<double>(characters) * u;
  return {at - half, at + half, at + half + h * v, at - half + h * v};
}

// Two convex quadrilaterals (or a segment written as a, b, b, a) overlap unless one of their
// edges' normals separates them.
bool overlap(const std::array<Eigen::Vector2d, 4>& a, const std::array<Eigen::Vector2d, 4>& b) {
  for (const auto* box : {&a, &b}) {
    for (size_t i = 0; i < 4; ++i) {
      const Eigen::Vector2d edge = (*box)[(i + 1) % 4] - (*box)[i];
      if (edge.squaredNorm() == 0.0) continue;
      const Eigen::Vector2d normal(-edge.y(), edge.x());
      double lo_a = INFINITY, hi_a = -INFINITY, lo_b = INFINITY, hi_b = -INFINITY;
      for (const Eigen::Vector2d& p : a) {
        lo_a = std::min(lo_a, normal.dot(p));
        hi_a = std::max(hi_a, normal.dot(p));
      }
      for (const Eigen::Vector2d& p : b) {
        lo_b = std::min(lo_b, normal.dot(p));
        hi_b = std::max(hi_b, normal.dot(p));
      }
      if (hi_a <= lo_b || hi_b <= lo_a) return false;
    }
  }
  return true;
}

}  // namespace

TEST_CASE("every side gives every bend its line, sharp corners too, in the neutral's order",
          "[sheet-metal][bends]") {
  std::vector<fs::path> parts = {test::samples_dir() / "strip_sharp.step"};
  if (const auto dir = test::cad_data_dir()) {
    for (const Hat& hat : kHats) parts.push_back(*dir / hat.file);
  }
  for (const fs::path& part : parts) {
    INFO(part.filename());
    std::map<std::string, std::vector<std::string>> directions;
    for (const char* side : {"neutral", "inner", "outer"}) {
      INFO(side);
      const fs::path out = test::scratch_dir(std::string("sides-") + side);
      const nlohmann::json report = flatten_report(part, out, std::string("--side ") + side);
      const nlohmann::json dxf = test::read_dxf(out / (part.stem().string() + ".dxf"));
      const size_t bends = part.stem() == "strip_sharp" ? 2 : 4;
      REQUIRE(report["bends"].size() == bends);
      CHECK(report["cut_list"]["bends"] == bends);
      for (const nlohmann::json& bend : report["bends"]) {
        CHECK(!bend["line"].is_null());
        CHECK(bend["angle_deg"].get<double>() == Approx(90.0).margin(1e-6));
        directions[side].push_back(bend["direction"]);
      }
      CHECK(count_on(dxf, "LINE", "BEND_UP") + count_on(dxf, "LINE", "BEND_DOWN") ==
            static_cast<int>(bends));
      for (const auto& warning : report["warnings"])
        CHECK_THAT(warning.get<std::string>(), !Contains("sharp"));
    }
    // Seen from the same side of the sheet, the bends run the same way in the same order, left
    // to right or right to left.
    for (const char* side : {"inner", "outer"}) {
      std::vector<std::string> reversed(directions[side].rbegin(), directions[side].rend());
      CHECK((directions[side] == directions["neutral"] || reversed == directions["neutral"]));
    }
  }
}

TEST_CASE("bend labels: radii to the micrometre, readable sizes, every bend, coloured by direction",
          "[sheet-metal][bends][dxf]") {
  std::vector<fs::path> parts = {test::samples_dir() / "strip_hole_across_bend.step",
                                 test::samples_dir() / "strip_hat.step"};
  if (const auto dir = test::cad_data_dir()) {
    for (const Hat& hat : kHats) parts.push_back(*dir / hat.file);
  }
  // Real parts of 4 to 16 bends, some close together.
  if (const auto dir = sheet_metal_dir()) {
    for (const char* stem :
         {"openamr_mmp000001_front_panel", "openamr_mmp000002_back_panel",
          "openamr_mmp030001_wheel_bracket_outer", "openamr_mmp040001_center_bracket"})
      parts.push_back(*dir / (std::string(stem) + ".step"));
  }
  for (const fs::path& part : parts) {
    INFO(part.filename());
    const fs::path out = test::scratch_dir("bend-labels");
    const nlohmann::json report = flatten_report(part, out, "--notes");
    const nlohmann::json dxf = test::read_dxf(out / (part.stem().string() + ".dxf"));
    std::vector<nlohmann::json> labels;
    for (const auto& e : dxf["entities"]) {
      if (e["type"] != "TEXT" || e["layer"] != "BEND_NOTES") continue;
      labels.push_back(e);
      const std::string text = e["text"];
      INFO(text);
      CHECK(text.find("e-") == std::string::npos);  // never R8.882e-16
      // 2.5 mm where that fits beside the line; never below 2 mm on these parts (bracket C's
      // 10 mm wide strip, whose labels were once 0.45 mm high).
      CHECK(e["height"].get<double>() >= 2.0);
      // The bend lines' colours, green up and blue down, as the SVG draws them.
      const bool up = text.rfind("UP", 0) == 0;
      CHECK(e["colour"] == dxf["layer_colours"][up ? "BEND_UP" : "BEND_DOWN"]);
    }
    CHECK(labels.size() == report["bends"].size());
    // No label covers another, or any bend line, whatever the number of bends.
    for (size_t i = 0; i < labels.size(); ++i) {
      for (size_t j = i + 1; j < labels.size(); ++j) {
        INFO(labels[i].dump() << "\n" << labels[j].dump());
        CHECK_FALSE(overlap(text_corners(labels[i]), text_corners(labels[j])));
      }
      for (const auto& e : dxf["entities"]) {
        if (e["type"] != "LINE" || (e["layer"] != "BEND_UP" && e["layer"] != "BEND_DOWN")) continue;
        const Eigen::Vector2d a(e["start"][0].get<double>(), e["start"][1].get<double>());
        const Eigen::Vector2d b(e["end"][0].get<double>(), e["end"][1].get<double>());
        INFO(labels[i].dump() << "\n" << e.dump());
        CHECK_FALSE(overlap(text_corners(labels[i]), {a, b, b, a}));
      }
    }
    if (part.stem().string().find("mightyzap") != std::string::npos) {
      for (const nlohmann::json& bend : report["bends"]) {
        CHECK(bend["shape"] == "sharp");  // inner radius 0 on whichever side
        CHECK(bend["inner_radius_mm"] == 0.0);
      }
    }
  }
}

TEST_CASE(
    "countersinks and counterbores: cut at their narrowest section on every side, marked on "
    "COUNTERSINK",
    "[sheet-metal][countersink][dxf]") {
  const nlohmann::json& e = expected().at("strip_countersunk.step");
  const fs::path part = test::samples_dir() / "strip_countersunk.step";
  for (const char* side : {"neutral", "inner", "outer"}) {
    INFO(side);
    const fs::path out = test::scratch_dir(std::string("countersunk-") + side);
    const nlohmann::json report = flatten_report(part, out, std::string("--notes --side ") + side);
    const nlohmann::json dxf = test::read_dxf(out / "strip_countersunk.dxf");
    INFO(report["countersinks"].dump(1) << "\n" << dxf.dump(1));
    CHECK(report["cut_list"]["holes"] == 2);
    REQUIRE(report["countersinks"].size() == e.at("countersinks").size());
    std::vector<Eigen::Vector2d> centres;
    for (const nlohmann::json& truth : e.at("countersinks")) {
      const double cut = truth.at("cut_diameter"), diameter = truth.at("diameter");
      const auto found = std::find_if(report["countersinks"].begin(), report["countersinks"].end(),
                                      [&](const nlohmann::json& c) {
                                        return c["cut_diameter_mm"].get<double>() == Approx(cut);
                                      });
      REQUIRE(found != report["countersinks"].end());
      CHECK((*found)["diameter_mm"].get<double>() == Approx(diameter).margin(1e-6));
      CHECK((*found)["side"] == truth.at("side"));
      CHECK((*found)["blank"] == 0);
      if (truth.at("angle_deg").get<double>() > 0) {
        CHECK((*found)["kind"] == "countersink");
        CHECK((*found)["angle_deg"].get<double>() == Approx(truth.at("angle_deg").get<double>()));
      } else {
        CHECK((*found)["kind"] == "counterbore");
        CHECK((*found)["angle_deg"].is_null());
      }
      // The hole cut is the narrowest section, the mark the width where it opens, about one
      // centre, the mark dashed so that no one cuts it.
      const auto circle_on = [&](const char* layer, double d) {
        return std::count_if(dxf["entities"].begin(), dxf["entities"].end(), [&](const auto& c) {
          return c["type"] == "CIRCLE" && c["layer"] == layer &&
                 std::abs(2.0 * c["radius"].template get<double>() - d) < 1e-4 &&
                 (point(c["centre"]) - point((*found)["centre_mm"])).norm() < 1e-4;
        });
      };
      CHECK(circle_on("HOLES", cut) == 1);
      CHECK(circle_on("COUNTERSINK", diameter) == 1);
      CHECK(circle_on("HOLES", diameter) == 0);
      centres.push_back(point((*found)["centre_mm"]));
    }
    CHECK(count_on(dxf, "CIRCLE", "COUNTERSINK") == 2);
    CHECK(count_on(dxf, "TEXT", "COUNTERSINK") == 2);
    CHECK(dxf["layer_linetypes"]["COUNTERSINK"] == "DASHEDTINY");  // a 76 mm blank
    const std::string key = side == std::string("neutral") ? "neutral_k0.5" : side;
    CHECK((centres[0] - centres[1]).norm() ==
          Approx(e.at("centre_distance").at(key).get<double>()).margin(kLength));
  }
}

TEST_CASE(
    "bend lines in every DXF variant: centre lines in CENTER, tangents, labels, layer presets",
    "[sheet-metal][bends][dxf]") {
  const fs::path out = test::scratch_dir("sheet-metal-bend-dxf");
  const fs::path hat = test::samples_dir() / "strip_hat.step";
  const auto hat_dxf = [&](const std::string& options) {
    const nlohmann::json report = flatten_report(hat, out, options);
    const nlohmann::json dxf = test::read_dxf(out / "strip_hat.dxf");
    INFO(options << "\n" << dxf.dump(1));
    CHECK(dxf["recover_errors"] == 0);
    CHECK(dxf["audit_errors"] == 0);
    CHECK(dxf["audit_fixes"] == 0);
    return std::pair(report, dxf);
  };
  for (const char* version : {"R2000", "R12"}) {
    for (const char* style : {"center", "tangent", "both", "none"}) {
      const std::string options =
          std::string("--dxf-version ") + version + " --bend-lines " + style;
      INFO(options);
      const auto [report, dxf] = hat_dxf(options);
      const bool centres = style == std::string("center") || style == std::string("both");
      const bool tangents = style == std::string("tangent") || style == std::string("both");
      int up = 0, down = 0;
      for (const auto& bend : report["bends"]) ++(bend["direction"] == "up" ? up : down);
      CHECK(count_on(dxf, "LINE", "BEND_UP") == (centres ? up : 0));
      CHECK(count_on(dxf, "LINE", "BEND_DOWN") == (centres ? down : 0));
      CHECK(count_on(dxf, std::string(version) == "R12" ? "POLYLINE" : "LWPOLYLINE",
                     "BEND_TANGENT") == (tangents ? 8 : 0));
      CHECK(count_on(dxf, "TEXT", "BEND_NOTES") == 0);  // labels come with --notes
      // The hat's blank is 141 mm long, so its linetypes' period is 4.7 mm: the names are those
      // of LibreCAD's built-in patterns nearest it (CENTERTINY's period is 8 mm, CENTER2's 25),
      // for it draws by name alone.
      CHECK(dxf["layer_linetypes"]["BEND_UP"] == "CENTERTINY");
      CHECK(dxf["layer_linetypes"]["BEND_TANGENT"] == "DASHEDTINY");
      CHECK(dxf["linetypes"]["CENTERTINY"].size() >= 4);  // a dash-dot pattern, not a solid line
      for (const auto& e : dxf["entities"]) {
        if (e["type"] == "LINE") CHECK(e["linetype"] == "CENTERTINY");
        CHECK(e["layer"] != "FACE_LINES");
      }
      // Each centre line is the report's line.
      for (const auto& bend : report["bends"]) {
        const std::string layer = bend["direction"] == "up" ? "BEND_UP" : "BEND_DOWN";
        const int matching = static_cast<int>(
            std::count_if(dxf["entities"].begin(), dxf["entities"].end(), [&](const auto& e) {
              return e["type"] == "LINE" && e["layer"] == layer &&
                     (point(e["start"]) - point(bend["line"][0])).norm() < 1e-6 &&
                     (point(e["end"]) - point(bend["line"][1])).norm() < 1e-6;
            }));
        CHECK(matching == (centres ? 1 : 0));
      }
    }
  }

  // Labels: one per bend, naming its direction, angle and radius, beside its line and inside the
  // blank.
  {
    const auto [report, dxf] = hat_dxf("--notes");
    const double length = report["blank"]["bbox_mm"][0], width = report["blank"]["bbox_mm"][1];
    REQUIRE(count_on(dxf, "TEXT", "BEND_NOTES") == 4);
    size_t i = 0;
    for (const auto& e : dxf["entities"]) {
      if (e["type"] != "TEXT" || e["layer"] != "BEND_NOTES") continue;
      const nlohmann::json& bend = report["bends"][i++];
      CHECK(e["text"] == std::string(bend["direction"] == "up" ? "UP" : "DOWN") + " 90\u00b0 R1.5");
      const Eigen::Vector2d at = point(e["at"]);
      const double h = e["height"];
      // The lines run along Y (to within the solver's microradians).
      const double off =
          std::abs(at.x() - 0.5 * (point(bend["line"][0]).x() + point(bend["line"][1]).x()));
      CHECK(std::abs(std::abs(e["rotation"].get<double>()) - 90.0) < 1e-3);
      const double half_bend =
          0.5 * bend["allowance_mm"].get<double>();  // beyond the tangent lines
      CHECK(off >= half_bend + 0.4 * h - 1e-5);
      CHECK(off <= half_bend + 1.4 * h + 1e-5);
      CHECK(at.y() - 0.65 * 11 * h / 2 >= 0.0);  // 11 characters along the line, inside the blank
      CHECK(at.y() + 0.65 * 11 * h / 2 <= width);
      CHECK(at.x() - h >= 0.0);
      CHECK(at.x() + h <= length);
    }
  }

  // Inventor's layer names, and a shop's own map with a colour.
  for (const char* version : {"R2000", "R12"}) {
    const auto [report, dxf] = hat_dxf(std::string("--bend-lines both --notes --dxf-version ") +
                                       version + " --layers inventor");
    const std::string polyline = std::string(version) == "R12" ? "POLYLINE" : "LWPOLYLINE";
    CHECK(count_on(dxf, polyline, "IV_OUTER_PROFILE") == 1);
    CHECK(count_on(dxf, "LINE", "IV_BEND") + count_on(dxf, "LINE", "IV_BEND_DOWN") == 4);
    CHECK(count_on(dxf, "LINE", "IV_BEND") == 2);
    CHECK(count_on(dxf, polyline, "IV_TANGENT") == 8);
    for (const char* blankflat_name : {"OUTLINE", "BEND_UP", "BEND_DOWN", "BEND_TANGENT"}) {
      CHECK(std::count(dxf["layers"].begin(), dxf["layers"].end(), blankflat_name) == 0);
    }
  }
  std::ofstream(out / "shop.json")
      << R"({"outline": "CUT", "bend_up": {"name": "BEND+", "color": 2}, "bend_down": "BEND-"})";
  {
    const auto [report, dxf] = hat_dxf("--layers " + test::quoted(out / "shop.json"));
    CHECK(count_on(dxf, "LWPOLYLINE", "CUT") == 1);
    CHECK(count_on(dxf, "LINE", "BEND+") == 2);
    CHECK(count_on(dxf, "LINE", "BEND-") == 2);
    CHECK(dxf["layer_colours"]["BEND+"] == 2);
    CHECK(dxf["layer_linetypes"]["BEND+"] == "CENTERTINY");
  }
  std::string output;
  for (const auto& [map, words] : std::vector<std::pair<std::string, std::string>>{
           {R"({"outlines": "CUT"})", "unknown role 'outlines'"},
           {R"({"outline": "A/B"})", "cannot be a DXF layer"},
           {R"({"outline": {"name": "CUT", "color": 300}})", "from 1 to 255"},
           {"[1, 2]", "must be a JSON object"},
           {"{", "not valid JSON"}}) {
    std::ofstream(out / "bad.json") << map;
    CHECK(test::run(test::quoted(test::blankflat_exe()) + " flatten " + test::quoted(hat) + " -o " +
                        test::quoted(out / "bad") + " --layers " + test::quoted(out / "bad.json"),
                    &output) == 2);
    CHECK_THAT(output, Contains(words));
    CHECK(!fs::exists(out / "bad"));
  }
}

TEST_CASE("cut list, centre marks and face lines: what the CAM and the estimator need",
          "[sheet-metal][bends]") {
  const fs::path out = test::scratch_dir("sheet-metal-cut-list");
  // The tray: 1.5 mm steel, two round 12 mm holes.
  const nlohmann::json tray =
      flatten_report(test::samples_dir() / "tray.step", out, "--density 7850 --center-marks");
  const nlohmann::json& cut = tray["cut_list"];
  const double area = tray["blank"]["area_mm2"];
  CHECK(cut["holes"] == 2);
  CHECK(cut["inner_cut_mm"].get<double>() == Approx(2 * M_PI * 12.0).epsilon(1e-6));
  CHECK(cut["outer_cut_mm"] == tray["blank"]["perimeter_mm"]);
  CHECK(cut["mass_kg"].get<double>() == Approx(area * 1.5 * 1e-9 * 7850).epsilon(1e-9));
  CHECK(tray["settings"]["thickness_source"] == "measured");
  CHECK(tray["settings"]["k_factor_source"] == "default");
  CHECK(tray["settings"]["side"] == "neutral");
  const nlohmann::json dxf = test::read_dxf(out / "tray.dxf");
  CHECK(count_on(dxf, "LINE", "CENTER_MARKS") == 4);
  for (const auto& circle : dxf["entities"]) {
    if (circle["type"] != "CIRCLE") continue;
    int through = 0;  // marks whose middle is the circle's centre
    for (const auto& e : dxf["entities"]) {
      if (e["layer"] == "CENTER_MARKS" &&
          ((point(e["start"]) + point(e["end"])) / 2 - point(circle["centre"])).norm() < 1e-9)
        ++through;
    }
    CHECK(through == 2);
  }
  // Without a density there is no mass, and a surface has no thickness to weigh.
  CHECK(
      flatten_report(test::samples_dir() / "tray.step", out, "")["cut_list"]["mass_kg"].is_null());

  // A channel of surfaces: its face boundaries are no bends, so they are drawn only when asked.
  const fs::path channel = test::samples_dir() / "u_channel_faces.step";
  nlohmann::json report = flatten_report(channel, out, "--density 7850");
  CHECK(report["bends"].empty());
  CHECK(report["cut_list"]["mass_kg"].is_null());
  CHECK(report["settings"]["thickness_source"] == "none");
  CHECK(count_on(test::read_dxf(out / "u_channel_faces.dxf"), "LWPOLYLINE", "FACE_LINES") == 0);
  report = flatten_report(channel, out, "--face-lines");
  CHECK(count_on(test::read_dxf(out / "u_channel_faces.dxf"), "LWPOLYLINE", "FACE_LINES") > 0);
}

namespace {

// tests/compare_flat.py on our blank and the vendor's DXF (both read with ezdxf).
nlohmann::json compare_with_vendor(const fs::path& ours, const fs::path& vendor) {
  std::string out;
  const int code =
      test::run(test::python() + " " +
                    test::quoted(test::samples_dir().parent_path() / "tests" / "compare_flat.py") +
                    " " + test::quoted(ours) + " " + test::quoted(vendor),
                &out);
  INFO(out);
  REQUIRE(code == 0);
  return nlohmann::json::parse(out);
}

}  // namespace

TEST_CASE("real sheet metal: the openamr brackets match the vendor's flat pattern to 0.01 mm",
          "[sheet-metal][real]") {
  const auto dir = sheet_metal_dir();
  if (!dir) return;
  // The vendor's K: the repository's README gives 0.47; the center bracket's DXF matches 0.40.
  for (const auto& [stem, k] : {std::pair{"openamr_mmp030001_wheel_bracket_outer", "0.47"},
                                {"openamr_mmp040001_center_bracket", "0.40"}}) {
    INFO(stem);
    const fs::path out = test::scratch_dir(std::string("vendor-") + stem);
    const nlohmann::json report =
        flatten_report(*dir / (std::string(stem) + ".step"), out, std::string("--k-factor ") + k);
    CHECK(report["sheet"]["thickness_mm"].get<double>() == Approx(2.0).margin(1e-6));
    CHECK(report["settings"]["holes"] == "kept");
    const nlohmann::json c = compare_with_vendor(out / (std::string(stem) + ".dxf"),
                                                 *dir / (std::string(stem) + ".flat.dxf"));
    INFO(c.dump());
    CHECK(c["outline_deviation"].get<double>() <= 0.01);
    CHECK(c["outline_area"][0].get<double>() ==
          Approx(c["outline_area"][1].get<double>()).margin(0.5));
    // Every bend drawn, each as long as the vendor's line.
    const auto& ours = c["bend_lines"][0];
    const auto& theirs = c["bend_lines"][1];
    REQUIRE(ours.size() == theirs.size());
    for (size_t i = 0; i < ours.size(); ++i)
      CHECK(ours[i].get<double>() == Approx(theirs[i].get<double>()).margin(0.01));
    for (const nlohmann::json& bend : report["bends"]) CHECK(!bend["line"].is_null());
    // Circle by circle, but for the vendor's Ø1.5 marks where the STEP has larger holes.
    for (const nlohmann::json& circle : c["circle_deviation"]) {
      INFO(circle.dump());
      if (circle[0].get<double>() == Approx(1.5)) continue;
      REQUIRE(!circle[1].is_null());
      CHECK(circle[1].get<double>() <= 0.01);
    }
  }
}

TEST_CASE("real sheet metal: the openamr panels develop with their holes open, every bend drawn",
          "[sheet-metal][real]") {
  const auto dir = sheet_metal_dir();
  if (!dir) return;
  for (const char* stem : {"openamr_mmp000002_back_panel", "openamr_mmp000001_front_panel"}) {
    INFO(stem);
    const fs::path out = test::scratch_dir(std::string("vendor-") + stem);
    // The filler used to bulge past a hole near a bend and cross the blank's outline.
    const nlohmann::json report =
        flatten_report(*dir / (std::string(stem) + ".step"), out, "--k-factor 0.47");
    CHECK(report["settings"]["holes"] == "kept");
    REQUIRE(report["bends"].size() == 4);
    for (const nlohmann::json& bend : report["bends"]) CHECK(!bend["line"].is_null());
    const nlohmann::json c = compare_with_vendor(out / (std::string(stem) + ".dxf"),
                                                 *dir / (std::string(stem) + ".flat.dxf"));
    INFO(c.dump());
    // The outline is the vendor's (417.693 x 197.893 mm), its four closed corners too: there
    // the bends' exact developments leave a slit 3.29 mm deep to the base's corner, which the
    // vendor cuts as the flange ends' lines meet.
    const auto& box = report["blank"]["bbox_mm"];
    CHECK(std::max(box[0].get<double>(), box[1].get<double>()) == Approx(417.6929).margin(0.01));
    CHECK(std::min(box[0].get<double>(), box[1].get<double>()) == Approx(197.8929).margin(0.01));
    CHECK(report["blank"]["closed_corners"] == 4);
    CHECK(c["outline_deviation"].get<double>() <= 0.01);
    // The bend lines run from flange end to flange end, as the vendor's (160.859 and 380.659).
    const auto& lines = c["bend_lines"];
    REQUIRE(lines[0].size() == lines[1].size());
    for (size_t i = 0; i < lines[0].size(); ++i)
      CHECK(lines[0][i].get<double>() == Approx(lines[1][i].get<double>()).margin(0.001));
    // Circle by circle: the front panel's countersunk holes are cut Ø3.4, as the vendor's.
    for (const nlohmann::json& circle : c["circle_deviation"]) {
      INFO(circle.dump());
      REQUIRE(!circle[1].is_null());
      CHECK(circle[1].get<double>() <= 0.01);
    }
    if (std::string(stem) == "openamr_mmp000001_front_panel") {
      REQUIRE(report["countersinks"].size() == 4);
      for (const nlohmann::json& csk : report["countersinks"]) {
        CHECK(csk["cut_diameter_mm"].get<double>() == Approx(3.4));
        CHECK(csk["diameter_mm"].get<double>() == Approx(6.6));
        CHECK(csk["angle_deg"].get<double>() == Approx(90.0));
        CHECK(csk["blank"] == 0);
      }
      // Asked for, the exact development keeps its slits.
      const fs::path exact = test::scratch_dir("vendor-exact-corners");
      const nlohmann::json slits = flatten_report(*dir / (std::string(stem) + ".step"), exact,
                                                  "--k-factor 0.47 --exact-corners");
      CHECK(slits["blank"]["closed_corners"] == 0);
      const nlohmann::json d = compare_with_vendor(exact / (std::string(stem) + ".dxf"),
                                                   *dir / (std::string(stem) + ".flat.dxf"));
      CHECK(d["outline_deviation"].get<double>() == Approx(3.2946).margin(0.001));
    }
  }
}

TEST_CASE(
    "real sheet metal: each body of an assembly picked whole develops as a solid, K 0.5 the "
    "mean of its sides, extruded holes too",
    "[sheet-metal][real]") {
  const auto dir = sheet_metal_dir();
  if (!dir) return;
  const fs::path part = *dir / "mightyzap_ir-mb05_assembly.step";
  // Body 1 carries four countersinks and four extruded holes, whose collars (tori and bores
  // standing out of the sheet) once made the blank a crushed disc at 1707 % rms strain.
  for (const char* faces : {"0-103", "104-299"}) {
    INFO(faces);
    const bool second = std::string(faces) == "104-299";
    std::map<std::string, nlohmann::json> box;
    for (const char* side : {"neutral", "inner", "outer"}) {
      INFO(side);
      const fs::path out = test::scratch_dir(std::string("mb05-") + side);
      const nlohmann::json report =
          flatten_report(part, out, std::string("--faces ") + faces + " --side " + side);
      CHECK(report["sheet"]["thickness_mm"].get<double>() == Approx(1.0).margin(1e-6));
      CHECK(report["distortion"]["strain_rms_percent"].get<double>() < 0.01);
      REQUIRE(report["bends"].size() == 5);
      for (const nlohmann::json& bend : report["bends"]) CHECK(!bend["line"].is_null());
      box[side] = report["blank"]["bbox_mm"];
      if (!second) continue;
      CHECK(report["countersinks"].size() == 4);
      int extruded = 0;
      for (const nlohmann::json& w : report["warnings"])
        extruded += w.get<std::string>().find("extruded hole") != std::string::npos;
      CHECK(extruded == 4);
      // Every hole is round: the countersinks cut Ø3.2, the extruded holes at their bore Ø1.7.
      CHECK(report["blank"]["inner_contours"] == 14);
      CHECK(report["blank"]["circles"] == 14);
    }
    for (int i = 0; i < 2; ++i) {
      CHECK(box["neutral"][i].get<double>() ==
            Approx(0.5 * (box["inner"][i].get<double>() + box["outer"][i].get<double>()))
                .margin(0.01));
    }
  }
}

TEST_CASE("real sheet metal: bosses, vents and formed features do not hide the thickness",
          "[sheet-metal][real]") {
  const auto dir = sheet_metal_dir();
  if (!dir) return;
  for (const auto& [stem, t] :
       {std::pair{"ender3_lcd_support", 2.0}, {"ender3_sheetmetal_enclosure_bottom", 0.8}}) {
    INFO(stem);
    // Every side develops: the standoffs (and the enclosure's bend end caps and the edge faces
    // at its outline's inner corners) meet the inner side at a concave foot, but are walls, not
    // part of that side. At K 0.5 the neutral blank is the mean of the inner and outer ones.
    // The standoffs are solid: every side has the same holes, none where they stand.
    std::map<std::string, nlohmann::json> box;
    std::set<int> holes;
    for (const char* side : {"neutral", "inner", "outer"}) {
      INFO(side);
      const fs::path out = test::scratch_dir(std::string("ender3-") + side);
      const nlohmann::json report =
          flatten_report(*dir / (std::string(stem) + ".step"), out, std::string("--side ") + side);
      CHECK(report["sheet"]["thickness_mm"].get<double>() == Approx(t).margin(1e-6));
      CHECK(report["distortion"]["strain_rms_percent"].get<double>() < 1.0);
      CHECK(report["bends"].size() == (t == 2.0 ? 1u : 3u));
      // Every bend is drawn. One of the enclosure's is trimmed short over the middle 93 mm of
      // its 111.5 by a cut-out: its line is drawn on the two tabs where it bends fully, the CAD
      // edges of 8.493 and 10 mm that the tabs meet it along.
      std::vector<double> pieces;
      for (const nlohmann::json& bend : report["bends"]) {
        REQUIRE(!bend["line"].is_null());
        if (bend["pieces"].size() < 2) continue;
        for (const nlohmann::json& piece : bend["pieces"]) {
          pieces.push_back(std::hypot(piece[1][0].get<double>() - piece[0][0].get<double>(),
                                      piece[1][1].get<double>() - piece[0][1].get<double>()));
        }
        CHECK(bend["length_mm"].get<double>() == Approx(18.493).margin(0.01));
      }
      std::sort(pieces.begin(), pieces.end());
      REQUIRE(pieces.size() == (t == 2.0 ? 0u : 2u));
      if (!pieces.empty()) {
        CHECK(pieces[0] == Approx(8.493).margin(0.01));
        CHECK(pieces[1] == Approx(10.0).margin(0.01));
      }
      // The enclosure's standoffs have bores: cut as the bores, they are no counterbores.
      CHECK(report["countersinks"].empty());
      box[side] = report["blank"]["bbox_mm"];
      holes.insert(report["blank"]["inner_contours"].get<int>());
    }
    CHECK(holes == std::set<int>{t == 2.0 ? 4 : 35});
    for (int i = 0; i < 2; ++i) {
      CHECK(box["neutral"][i].get<double>() ==
            Approx(0.5 * (box["inner"][i].get<double>() + box["outer"][i].get<double>()))
                .margin(0.01));
    }
  }
  // The LCD support's standoffs stand on the concave side of its one sharp 65 degree bend,
  // which makes that side the larger. The outer side is still the convex one: it develops, its
  // bend on its own radius (K 1), (1 - 0.5) t theta longer than the neutral blank.
  const fs::path lcd = *dir / "ender3_lcd_support.step";
  const nlohmann::json neutral = flatten_report(lcd, test::scratch_dir("ender3-neutral"), "");
  const nlohmann::json outer =
      flatten_report(lcd, test::scratch_dir("ender3-outer"), "--side outer");
  REQUIRE(outer["bends"].size() == 1);
  CHECK(outer["bends"][0]["k_factor"].get<double>() == 1.0);
  CHECK(outer["bends"][0]["angle_deg"].get<double>() == Approx(65.0).margin(1e-6));
  CHECK(outer["blank"]["bbox_mm"][0].get<double>() ==
        Approx(neutral["blank"]["bbox_mm"][0].get<double>() + 0.5 * 2.0 * 65.0 * M_PI / 180.0)
            .margin(0.01));
}

TEST_CASE("real sheet metal: every part of docs/real_parts.md's vendor table gives its row",
          "[sheet-metal][real]") {
  const auto dir = sheet_metal_dir();
  if (!dir) return;
  std::ifstream table(test::samples_dir().parent_path() / "docs" / "real_parts.md");
  REQUIRE(table);
  int rows = 0;
  for (std::string line; std::getline(table, line);) {
    // | file | options | thickness (mm) | blank (mm) | bends drawn / listed | time (s) | what |
    const std::vector<std::string> cells = test::table_cells(line);
    if (cells.size() != 7 || !fs::exists(*dir / cells[0])) continue;
    ++rows;
    INFO(line);
    std::string options = cells[1];
    std::erase(options, '`');
    const fs::path out = test::scratch_dir("vendor-table");
    const nlohmann::json report = flatten_report(*dir / cells[0], out, options);
    double thickness = 0.0, width = 0.0, height = 0.0;
    int drawn = 0, listed = 0;
    REQUIRE(std::sscanf(cells[2].c_str(), "%lf", &thickness) == 1);
    REQUIRE(std::sscanf(cells[3].c_str(), "%lf x %lf", &width, &height) == 2);
    REQUIRE(std::sscanf(cells[4].c_str(), "%d / %d", &drawn, &listed) == 2);
    CHECK(report["sheet"]["thickness_mm"].get<double>() == Approx(thickness).margin(1e-6));
    CHECK(report["blank"]["bbox_mm"][0].get<double>() == Approx(width).margin(0.006));
    CHECK(report["blank"]["bbox_mm"][1].get<double>() == Approx(height).margin(0.006));
    REQUIRE(report["bends"].size() == static_cast<size_t>(listed));
    CHECK(std::count_if(report["bends"].begin(), report["bends"].end(),
                        [](const nlohmann::json& b) { return !b["line"].is_null(); }) == drawn);
  }
  CHECK(rows == 8);  // the seven parts, the assembly's two sheet-metal bodies apart
}

TEST_CASE("sample: a bend cut short over the middle of its width is drawn on its two tabs",
          "[sheet-metal][bends]") {
  // The bend's centre line once had its middle off the blank, and was dropped with a warning.
  const nlohmann::json& e = expected().at("strip_notched_bend.step");
  const fs::path part = test::samples_dir() / "strip_notched_bend.step";
  for (const char* side : {"neutral", "inner", "outer"}) {
    INFO(side);
    const fs::path out = test::scratch_dir(std::string("notched-") + side);
    const nlohmann::json report = flatten_report(part, out, std::string("--side ") + side);
    REQUIRE(report["bends"].size() == 1);
    const nlohmann::json& bend = report["bends"][0];
    REQUIRE(bend["pieces"].size() == 2);
    for (size_t i = 0; i < 2; ++i) {
      const nlohmann::json& piece = bend["pieces"][i];
      CHECK(std::hypot(piece[1][0].get<double>() - piece[0][0].get<double>(),
                       piece[1][1].get<double>() - piece[0][1].get<double>()) ==
            Approx(e.at("bend_pieces")[i].get<double>()).margin(kLength));
    }
    CHECK(bend["length_mm"].get<double>() == Approx(20.0).margin(kLength));
    CHECK(report["warnings"].empty());
    if (std::string(side) == "neutral") {
      CHECK(report["blank"]["area_mm2"].get<double>() ==
            Approx(e.at("neutral_area_k0.5").get<double>()).epsilon(1e-6));
    }
    // The DXF draws both pieces on the bend's layer.
    CHECK(count_on(test::read_dxf(out / "strip_notched_bend.dxf"), "LINE", "BEND_UP") +
              count_on(test::read_dxf(out / "strip_notched_bend.dxf"), "LINE", "BEND_DOWN") ==
          2);
  }
}

TEST_CASE(
    "sample: an emboss is stretched into its foot or left out, the blank exact, its foot on "
    "FORMS",
    "[sheet-metal][forms][dxf]") {
  // The emboss's conical side was once listed as a bend of 360 degrees, and its excess area
  // pushed the whole blank out of size.
  const nlohmann::json& e = expected().at("strip_emboss.step");
  const fs::path part = test::samples_dir() / "strip_emboss.step";
  const double inner = e.at("inner_length"), outer = e.at("outer_length"), width = e.at("width");
  const Eigen::Vector2d centre = point(e.at("emboss_centre"));
  for (const char* forms : {"stretch", "outline"}) {
    const bool outline = std::string(forms) == "outline";
    // Left out, nothing of the blank strains; stretched into its foot, the feature gives way to
    // the flange round it, which keeps its size to about 1e-3 of the feature's strain.
    const double margin = outline ? kLength : 5e-3;
    for (const auto& [side, length] :
         {std::pair{"inner", inner}, {"outer", outer}, {"neutral", 0.5 * (inner + outer)}}) {
      INFO(forms << " " << side);
      const fs::path out = test::scratch_dir(std::string("emboss-") + forms + "-" + side);
      const nlohmann::json report =
          flatten_report(part, out, std::string("--notes --forms ") + forms + " --side " + side);
      INFO(report["warnings"].dump(1));
      CHECK(report["sheet"]["thickness_mm"].get<double>() ==
            Approx(e.at("thickness").get<double>()));
      CHECK(report["blank"]["bbox_mm"][0].get<double>() == Approx(length).margin(margin));
      CHECK(report["blank"]["bbox_mm"][1].get<double>() == Approx(width).margin(margin));
      CHECK(report["bends"].size() == 1);
      CHECK(report["cut_list"]["holes"] == 0);
      CHECK(report["cut_list"]["cutouts"] == 0);
      REQUIRE(report["forms"].size() == 1);
      const nlohmann::json& form = report["forms"][0];
      CHECK(form["blank"] == 0);
      CHECK(form["meshed"] == !outline);
      CHECK(form["direction"] == "up");  // towards the bend's inside, as the flange rises
      CHECK(form["height_mm"].get<double>() ==
            Approx(e.at("emboss_height").get<double>()).margin(1e-6));
      CHECK(form["label"] == "FORM UP H3.73");
      // Its foot, 40 from the first flange's end (the blank's either end) and in the middle.
      const double foot = e.at("emboss_foot_diameter");
      CHECK(form["size_mm"][0].get<double>() == Approx(foot).margin(margin));
      CHECK(form["size_mm"][1].get<double>() == Approx(foot).margin(margin));
      const Eigen::Vector2d at = point(form["centre_mm"]);
      CHECK(std::min(std::abs(at.x() - centre.x()), std::abs(at.x() - (length - centre.x()))) <
            margin);
      CHECK(at.y() == Approx(centre.y()).margin(margin));
      if (outline) {
        CHECK(report["distortion"]["strain_rms_percent"].get<double>() < 1e-4);
        CHECK(report["warnings"].empty());
      } else {
        REQUIRE(report["warnings"].size() == 1);
        CHECK_THAT(report["warnings"][0].get<std::string>(), Contains("formed features") &&
                                                                 Contains("near (40.0, 30.0,") &&
                                                                 Contains("--forms outline"));
      }
      // The DXF: no hole where the emboss stands, its foot dashed on FORMS with its label.
      const nlohmann::json dxf = test::read_dxf(out / "strip_emboss.dxf");
      CHECK(count_on(dxf, "CIRCLE", "HOLES") + count_on(dxf, "LWPOLYLINE", "HOLES") == 0);
      CHECK(count_on(dxf, "CIRCLE", "FORMS") + count_on(dxf, "LWPOLYLINE", "FORMS") +
                count_on(dxf, "ARC", "FORMS") >=
            1);
      CHECK(count_on(dxf, "TEXT", "FORMS") == 1);
      CHECK(dxf["layer_linetypes"]["FORMS"].get<std::string>().rfind("DASHED", 0) == 0);
    }
  }
}

TEST_CASE(
    "sample: a drawn tray corner is stretched, its straight bends and flanges keep their size",
    "[sheet-metal][forms]") {
  // The corner's torus and its flange round it could not lie flat, and strained the whole
  // blank: its straight bend lines came out 0.06 and 0.15 mm long.
  const nlohmann::json& e = expected().at("tray_round_corner.step");
  const fs::path part = test::samples_dir() / "tray_round_corner.step";
  const fs::path out = test::scratch_dir("tray-round-corner");
  const nlohmann::json report = flatten_report(part, out, "--k-factor 0.5");
  INFO(report["warnings"].dump(1));
  CHECK(report["sheet"]["thickness_mm"].get<double>() == Approx(e.at("thickness").get<double>()));
  CHECK(report["blank"]["bbox_mm"][0].get<double>() ==
        Approx(e.at("flat_box_k0.5")[0].get<double>()).margin(0.01));
  CHECK(report["blank"]["bbox_mm"][1].get<double>() ==
        Approx(e.at("flat_box_k0.5")[1].get<double>()).margin(0.01));
  REQUIRE(report["bends"].size() == 2);
  std::vector<double> lengths;
  for (const nlohmann::json& bend : report["bends"]) {
    CHECK(bend["inner_radius_mm"].get<double>() == Approx(2.0).margin(1e-6));
    lengths.push_back(bend["length_mm"].get<double>());
  }
  std::sort(lengths.begin(), lengths.end());
  CHECK(lengths[0] == Approx(e.at("bend_lengths")[0].get<double>()).margin(0.01));
  CHECK(lengths[1] == Approx(e.at("bend_lengths")[1].get<double>()).margin(0.01));
  // Flattening a flange drawn round a corner stretches it: the blank holds more than the
  // neutral layer's exact area, but not much more.
  const double neutral = e.at("neutral_area_k0.5"), area = report["blank"]["area_mm2"];
  CHECK(area > neutral);
  CHECK(area < 1.03 * neutral);
  // The warning names the corner's faces where they are, all within the rounded corner.
  REQUIRE(report["warnings"].size() == 1);
  const std::string warning = report["warnings"][0];
  CHECK_THAT(warning, Contains("formed features") && !Contains("--forms outline"));
  const Eigen::Vector2d corner = point(e.at("corner_centre"));
  int named = 0;
  for (size_t at = warning.find("near ("); at != std::string::npos;
       at = warning.find("near (", at + 1)) {
    double x = 0, y = 0;
    REQUIRE(std::sscanf(warning.c_str() + at, "near (%lf, %lf", &x, &y) == 2);
    CHECK(x >= corner.x());
    CHECK(y >= corner.y());
    ++named;
  }
  CHECK(named >= 1);
  CHECK(report["forms"].empty());
  // info tells the same: the straight bends' two sides are bends, the torus and the flange
  // round the corner on either side formed.
  int bends = 0, formed = 0;
  for (const CadFaceInfo& face : describe(part).faces) {
    bends += face.role == "bend";
    formed += face.role == "formed";
    if (face.surface == "torus") CHECK(face.role == "formed");
  }
  CHECK(bends == 4);
  CHECK(formed == 4);
}

TEST_CASE(
    "sample: holes near a bend develop where they belong, filled or open, the mesh fine or "
    "coarse",
    "[sheet-metal][holes]") {
  // On a coarse mesh, filling these holes once cost the blank: the filler crossed the blank's
  // contours (--max-edge 26), or its layout came out crushed, strained by 4948 % (--max-edge 30).
  const nlohmann::json& e = expected().at("strip_holes_near_bend.step");
  const fs::path part = test::samples_dir() / "strip_holes_near_bend.step";
  const double length = e.at("flat_length").at("k0.42"), width = e.at("width");
  const double from_edge = e.at("hole_from_edge"), diameter = e.at("hole_diameter");
  for (const auto& [holes, max_edge] :
       {std::pair{"keep", "0"}, {"fill", "0"}, {"fill", "26"}, {"fill", "30"}}) {
    INFO(holes << " --max-edge " << max_edge);
    const fs::path out = test::scratch_dir(std::string("holes-near-bend-") + holes + max_edge);
    const nlohmann::json report = flatten_report(
        part, out, std::string("--k-factor 0.42 --holes ") + holes + " --max-edge " + max_edge);
    INFO(report["warnings"].dump(1));
    CHECK(report["blank"]["bbox_mm"][0].get<double>() == Approx(width).margin(kLength));
    CHECK(report["blank"]["bbox_mm"][1].get<double>() == Approx(length).margin(kLength));
    CHECK(report["distortion"]["strain_rms_percent"].get<double>() < 1e-4);
    if (std::string(max_edge) != "0") {
      REQUIRE(report["warnings"].size() == 1);
      CHECK_THAT(report["warnings"][0].get<std::string>(),
                 Contains("developed with its holes open"));
    }
    // Five round holes across the width, each its centre 14 mm from the short flange's edge.
    const nlohmann::json dxf = test::read_dxf(out / "strip_holes_near_bend.dxf");
    std::vector<double> across;
    for (const nlohmann::json& c : dxf["entities"]) {
      if (c["type"] != "CIRCLE" || c["layer"] != "HOLES") continue;
      CHECK(2.0 * c["radius"].get<double>() == Approx(diameter).margin(kLength));
      const Eigen::Vector2d at = point(c["centre"]);
      CHECK(std::min(at.y(), length - at.y()) == Approx(from_edge).margin(kLength));
      across.push_back(at.x());
    }
    REQUIRE(across.size() == 5);
    std::sort(across.begin(), across.end());
    for (size_t i = 0; i < across.size(); ++i)
      CHECK(across[i] == Approx(40.0 + 80.0 * static_cast<double>(i)).margin(kLength));
  }
}

TEST_CASE("solids that are no sheet metal are left out and named, never the whole file's failure",
          "[sheet-metal][assembly]") {
  // Hardware beside the sheet metal once refused the whole file with its first screw.
  const nlohmann::json& e = expected().at("strip_and_hardware.step");
  const fs::path out = test::scratch_dir("strip-and-hardware");
  const nlohmann::json report =
      flatten_report(test::samples_dir() / "strip_and_hardware.step", out, "--k-factor 0.42");
  INFO(report["warnings"].dump(1));
  CHECK(report["sheet"]["thickness_mm"].get<double>() == Approx(e.at("thickness").get<double>()));
  CHECK(report["blank"]["bbox_mm"][0].get<double>() ==
        Approx(e.at("flat_length").at("k0.42").get<double>()).margin(kLength));
  CHECK(report["blank"]["bbox_mm"][1].get<double>() ==
        Approx(e.at("width").get<double>()).margin(kLength));
  CHECK(report["bends"].size() == 2);
  REQUIRE(report["warnings"].size() == 1);
  CHECK_THAT(report["warnings"][0].get<std::string>(), Contains("2 solids not sheet metal") &&
                                                           Contains("solid 1 (too thick") &&
                                                           Contains("solid 2 (its two largest"));
  // With no sheet among them, the file is refused, each solid with its reason.
  CHECK_THROWS_WITH(load_sheet(test::samples_dir() / "blocks.step"),
                    Contains("none of its 2 solids is a sheet of constant thickness") &&
                        Contains("solid 0 (too thick") && Contains("solid 1 (too thick"));
  CHECK_THROWS_WITH(load_sheet(test::samples_dir() / "block.step"),
                    Contains("solid 0 is not a sheet of constant thickness (too thick"));
  // --bodies picks bodies by info's index: the strip alone develops as it is, warned of nothing;
  // a body named that is no sheet, or none that exists, is refused.
  CadOptions strip = with_k(0.42);
  strip.bodies = {0};
  const Developed alone = develop(test::samples_dir() / "strip_and_hardware.step", strip);
  check_exact(alone, e.at("flat_length").at("k0.42").get<double>(), e.at("width").get<double>());
  CHECK(alone.part.warnings.empty());
  CadOptions cube;
  cube.bodies = {0, 1};
  CHECK_THROWS_WITH(
      load_sheet(test::samples_dir() / "strip_and_hardware.step", cube),
      Contains("body 1 is not a sheet of constant thickness") && Contains("--bodies names it"));
  CadOptions none;
  none.bodies = {3};
  CHECK_THROWS_WITH(load_sheet(test::samples_dir() / "strip_and_hardware.step", none),
                    Contains("there is no body 3; the file has bodies 0 to 2"));
}

TEST_CASE(
    "real sheet metal: every real part's blank keeps the figures it had before exact faces were "
    "meshed coarsely, to 0.001 mm",
    "[sheet-metal][real]") {
  const auto cad = test::cad_data_dir();
  if (!cad) return;
  // Outline area, perimeter, cut length, contours and circles, and every bend's length, angle
  // and inner radius, as the program gave them when every face was refined to 1/40 of the
  // part's size (tests/real_blank_figures.json says which commit).
  std::ifstream in(test::samples_dir().parent_path() / "tests" / "real_blank_figures.json");
  const nlohmann::json figures = nlohmann::json::parse(in)["parts"];
  REQUIRE(figures.size() >= 20);
  std::map<std::string, fs::path> folder_of;  // each file flattened once, into its own folder
  for (const auto& [key, before] : figures.items()) {
    INFO(key);
    const std::string file = key.substr(0, key.find(':'));
    const fs::path part = cad->parent_path() / file;
    auto [slot, first] = folder_of.try_emplace(file);
    if (first) {
      slot->second = test::scratch_dir("before-coarse-" + part.stem().string());
      flatten_into(part, slot->second, "");
    }
    const fs::path report_path =
        key.find(':') == std::string::npos
            ? slot->second / (part.stem().string() + ".json")
            : slot->second / part.stem() / (key.substr(key.find(':') + 1) + ".json");
    std::ifstream report_in(report_path);
    const nlohmann::json report = nlohmann::json::parse(report_in);
    const nlohmann::json& blank = report["blank"];
    const double perimeter = before["perimeter_mm"].get<double>();
    // An outline moved by 0.001 mm moves the area by its length times that.
    CHECK(blank["area_mm2"].get<double>() ==
          Approx(before["area_mm2"].get<double>()).margin(0.001 * perimeter));
    CHECK(blank["perimeter_mm"].get<double>() == Approx(perimeter).margin(0.001));
    CHECK(blank["cut_length_mm"].get<double>() ==
          Approx(before["cut_length_mm"].get<double>()).margin(0.001));
    for (const char* count : {"inner_contours", "outer_contours", "circles"})
      CHECK(blank[count] == before[count]);
    std::vector<std::array<double, 3>> bends;
    for (const nlohmann::json& bend : report["bends"]) {
      bends.push_back({bend["length_mm"].get<double>(), bend["angle_deg"].get<double>(),
                       bend["inner_radius_mm"].get<double>()});
    }
    // In the file's order: by length to the micrometre, then angle and radius.
    std::sort(bends.begin(), bends.end(), [](const auto& a, const auto& b) {
      return std::tuple(std::round(a[0] * 1e3), a[1], a[2]) <
             std::tuple(std::round(b[0] * 1e3), b[1], b[2]);
    });
    REQUIRE(bends.size() == before["bends"].size());
    for (size_t i = 0; i < bends.size(); ++i) {
      const nlohmann::json& was = before["bends"][i];
      CHECK(bends[i][0] == Approx(was[0].get<double>()).margin(0.001));
      CHECK(bends[i][1] == Approx(was[1].get<double>()).margin(1e-6));
      CHECK(bends[i][2] == Approx(was[2].get<double>()).margin(0.001));
    }
  }
}
