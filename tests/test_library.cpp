// The library's main call, as the README shows it, against the analytic development.

#include <catch2/catch.hpp>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cad/load_sheet.hpp"
#include "export/blanks.hpp"
#include "export/orient.hpp"
#include "flatten/flatten.hpp"
#include "sheet/sheet.hpp"
#include "support.hpp"

using namespace blankflat;

namespace {

void check_bracket_z(double k) {
  std::ifstream in(test::samples_dir() / "expected.json");
  const nlohmann::json expected = nlohmann::json::parse(in)["bracket_z.step"];
  {
    INFO("k-factor " << k);
    CadOptions cad;
    cad.k_factor = {KFactorRule::Source::value, k, {}};
    const CadSheet part = load_sheet(test::samples_dir() / "bracket_z.step", cad);
    CHECK(part.thickness == Approx(expected["thickness"].get<double>()).margin(1e-6));
    const std::vector<Sheet> sheets = prepare_sheets(part.mesh);
    REQUIRE(sheets.size() == 1);
    FlattenOptions options;
    options.thickness = part.thickness;
    const FlatResult flat = flatten(sheets[0].mesh, options);
    CHECK(flat.converged);
    CHECK(flat.distortion.flipped_triangles == 0);
    const auto uv = orient_blanks(sheets[0].mesh, flat.uv);
    const std::vector<Blank> blanks = extract_blanks(sheets[0].mesh, uv);
    REQUIRE(blanks.size() == 1);
    const auto [low, high] = bounding_box(blanks[0].outer);
    const double flat_length = expected["flat_length"][k == 0.3 ? "k0.3" : "k0.5"].get<double>();
    CHECK(high.x() - low.x() == Approx(flat_length).margin(1e-3));
    CHECK(high.y() - low.y() == Approx(expected["width"].get<double>()).margin(1e-3));
    REQUIRE(blanks[0].holes.size() == 2);
    for (const Contour& hole : blanks[0].holes) {
      CHECK(hole.is_circle);
      CHECK(2 * hole.radius == Approx(expected["hole_diameter"].get<double>()).margin(0.01));
    }
  }
}

}  // namespace

TEST_CASE("the Z bracket develops to its analytic flat length with true holes", "[library]") {
  check_bracket_z(0.5);
}

TEST_CASE("the Z bracket at K-factor 0.3 develops to its analytic flat length", "[library]") {
  check_bracket_z(0.3);
}
