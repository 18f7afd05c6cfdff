// Assemblies: every sheet-metal product of a file gets its own blank, named and counted, with
// the cut list's totals per thickness; the bodies that are no sheet metal are listed with their
// reasons. Ground truth: the analytic flat lengths samples/expected.json holds for each part.

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "support.hpp"

namespace fs = std::filesystem;
namespace test = blankflat::test;
using Catch::Matchers::Contains;
using nlohmann::json;

namespace {

json expected(const std::string& sample) {
  std::ifstream in(test::samples_dir() / "expected.json");
  return json::parse(in).at(sample);
}

json read_json(const fs::path& path) {
  std::ifstream in(path);
  INFO(path);
  REQUIRE(in);
  return json::parse(in);
}

// Runs `blankflat flatten` on `part` into `out`; returns the exit code, the output in `output`.
int flatten(const fs::path& part, const fs::path& out, const std::string& options,
            std::string* output) {
  return test::run(test::quoted(test::blankflat_exe()) + " flatten " + test::quoted(part) + " -o " +
                       test::quoted(out) + " " + options,
                   output);
}

std::vector<std::vector<std::string>> csv_rows(const fs::path& path) {
  std::ifstream in(path);
  REQUIRE(in);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells(1);
    bool quoted = false;
    for (const char c : line) {
      if (c == '"')
        quoted = !quoted;
      else if (c == ',' && !quoted)
        cells.emplace_back();
      else
        cells.back() += c;
    }
    rows.push_back(cells);
  }
  return rows;
}

// The rows of `kind` in a cut list, by column name.
std::vector<std::map<std::string, std::string>> cut_list(const fs::path& path,
                                                         const std::string& kind) {
  const auto rows = csv_rows(path);
  REQUIRE(!rows.empty());
  std::vector<std::map<std::string, std::string>> out;
  for (size_t r = 1; r < rows.size(); ++r) {
    REQUIRE(rows[r].size() == rows[0].size());
    if (rows[r][0] != kind) continue;
    std::map<std::string, std::string> row;
    for (size_t c = 0; c < rows[0].size(); ++c) row[rows[0][c]] = rows[r][c];
    out.push_back(row);
  }
  return out;
}

double number(const std::string& text) { return std::stod(text); }

// Flattens the sample `name` into a scratch folder of its own and returns that folder; the
// assembly's outputs are in its subfolder of the sample's stem.
fs::path flatten_sample(const std::string& name, const std::string& options) {
  const fs::path out = test::scratch_dir("assembly-" + fs::path(name).stem().string());
  std::string output;
  const int code = flatten(test::samples_dir() / name, out, options, &output);
  INFO(output);
  REQUIRE(code == 0);
  return out;
}

}  // namespace

TEST_CASE(
    "an assembly gets one blank per sheet-metal product, counted, each exact at its thickness, "
    "and the cut list's totals per thickness add up",
    "[assembly]") {
  const json truth = expected("assembly_brackets.step");
  constexpr double kDensity = 7850.0;  // kg/m^3
  const fs::path out =
      flatten_sample("assembly_brackets.step", "--k-factor 0.42 --html --density 7850");
  const fs::path folder = out / "assembly_brackets";
  CHECK_FALSE(fs::exists(out / "assembly_brackets.dxf"));  // no blank of the whole file
  const auto parts = cut_list(folder / "cutlist.csv", "part");
  REQUIRE(parts.size() == truth["parts"].size());
  std::map<double, double> area_of_thickness, mass_of_thickness;
  std::map<double, int> pieces_of_thickness;
  for (const json& part : truth["parts"]) {
    const std::string name = part["name"];
    INFO(name);
    const auto row = std::find_if(parts.begin(), parts.end(),
                                  [&](const auto& r) { return r.at("name") == name; });
    REQUIRE(row != parts.end());
    CHECK(row->at("status") == "ok");
    CHECK(std::stoi(row->at("quantity")) == part["quantity"].get<int>());
    CHECK(number(row->at("thickness_mm")) == Approx(part["thickness"].get<double>()).margin(1e-6));
    CHECK(row->at("material") == part["material"].get<std::string>());
    CHECK(std::stoi(row->at("holes")) == part["holes"].get<int>());
    // The part's own report and DXF: the blank is the analytic length by its width.
    const json report = read_json(folder / (name + ".json"));
    CHECK(report["part"]["quantity"] == part["quantity"]);
    CHECK(report["part"]["material"] == part["material"]);
    // The surface colour the file gives the product's solid, where it gives one.
    CHECK(report["part"]["colour"] == (part.contains("colour") ? part["colour"] : json(nullptr)));
    CHECK(report["sheet"]["thickness_mm"].get<double>() ==
          Approx(part["thickness"].get<double>()).margin(1e-6));
    const double length = part["flat_length"]["k0.42"].get<double>();
    const double width = part["width"].get<double>();
    const json& box = report["blank"]["bbox_mm"];
    CHECK(std::max(box[0].get<double>(), box[1].get<double>()) ==
          Approx(std::max(length, width)).margin(0.001));
    CHECK(std::min(box[0].get<double>(), box[1].get<double>()) ==
          Approx(std::min(length, width)).margin(0.001));
    // Read back by ezdxf: one closed outline, a closed loop per hole, a line per bend.
    const json dxf = test::read_dxf(folder / (name + ".dxf"));
    CHECK(dxf["audit_errors"] == 0);
    std::map<std::string, int> on_layer;
    for (const json& entity : dxf["entities"]) ++on_layer[entity["layer"].get<std::string>()];
    CHECK(on_layer["OUTLINE"] == 1);
    CHECK(on_layer["HOLES"] == part["holes"].get<int>());
    CHECK(fs::exists(folder / (name + ".svg")));
    CHECK(fs::exists(folder / (name + ".html")));
    const double area = report["blank"]["area_mm2"].get<double>();
    CHECK(number(row->at("area_mm2")) == Approx(area).epsilon(1e-5));
    const double t = part["thickness"].get<double>();
    // The mass of one piece: its blank's area times the thickness and the density.
    const double mass = area * t * 1e-9 * kDensity;
    CHECK(number(row->at("mass_kg")) == Approx(mass).epsilon(1e-5));
    area_of_thickness[t] += part["quantity"].get<int>() * area;
    mass_of_thickness[t] += part["quantity"].get<int>() * mass;
    pieces_of_thickness[t] += part["quantity"].get<int>();
  }
  const auto totals = cut_list(folder / "cutlist.csv", "total");
  REQUIRE(totals.size() == 2);
  for (const auto& total : totals) {
    const double t = number(total.at("thickness_mm"));
    INFO("t " << t);
    REQUIRE(area_of_thickness.count(t) == 1);
    CHECK(number(total.at("area_mm2")) == Approx(area_of_thickness[t]).epsilon(1e-5));
    CHECK(std::stoi(total.at("quantity")) == pieces_of_thickness[t]);
    CHECK(number(total.at("mass_kg")) == Approx(mass_of_thickness[t]).epsilon(1e-5));
  }
  // The motor and the standoff are listed with the reason each is no sheet.
  const auto skipped = cut_list(folder / "cutlist.csv", "skipped");
  REQUIRE(skipped.size() == 2);
  for (size_t i = 0; i < 2; ++i) {
    CHECK(skipped[i].at("name") == truth["skipped"][i].get<std::string>());
    CHECK_FALSE(skipped[i].at("note").empty());
  }
  const json assembly = read_json(folder / "cutlist.json");
  CHECK(assembly["assembly"]["parts"].size() == 3);
  CHECK(assembly["assembly"]["skipped"].size() == 2);
  CHECK(assembly["assembly"]["totals"].size() == 2);
  std::ifstream page(folder / "cutlist.html");
  std::stringstream html;
  html << page.rdbuf();
  for (const char* text : {"Angle_bracket.html", "Per thickness", "Motor", "too thick"})
    CHECK_THAT(html.str(), Contains(text));
}

TEST_CASE("info on an assembly shows its products, their instances and which are sheet metal",
          "[assembly][info]") {
  std::string text;
  REQUIRE(test::run(test::quoted(test::blankflat_exe()) + " info " +
                        test::quoted(test::samples_dir() / "assembly_brackets.step"),
                    &text) == 0);
  for (const char* line :
       {"products (5):", "\"Angle bracket\" x4: bodies 0, 1, 2, 3, S235JR, sheet metal 2 mm",
        "\"Channel\" x1: body 4, S235JR, sheet metal 2 mm",
        "\"Cover strip\" x1: body 5, DC01, sheet metal 1.5 mm", "\"Motor\" x1: body 6, not a sheet",
        "\"Standoff\" x1: body 7, not a sheet", "(instance of #0)"})
    CHECK_THAT(text, Contains(line));
  std::string json_text;
  REQUIRE(test::run(test::quoted(test::blankflat_exe()) + " info --json " +
                        test::quoted(test::samples_dir() / "assembly_brackets.step"),
                    &json_text) == 0);
  const json info = json::parse(json_text);
  CHECK(info["bodies"][3]["product"] == "Angle bracket");
  CHECK(info["bodies"][3]["instance_of"] == 0);
  CHECK(info["bodies"][5]["material"] == "DC01");
}

TEST_CASE(
    "an assembly: the same solid written twice is one part of quantity 2, a mirror image is "
    "another part",
    "[assembly]") {
  const json truth = expected("assembly_copies.step");
  const fs::path out = flatten_sample("assembly_copies.step", "--k-factor 0.42");
  const auto parts = cut_list(out / "assembly_copies" / "cutlist.csv", "part");
  REQUIRE(parts.size() == truth["parts"].size());
  for (size_t i = 0; i < parts.size(); ++i) {
    const json& part = truth["parts"][i];
    INFO(parts[i].at("name"));
    CHECK(std::stoi(parts[i].at("quantity")) == part["quantity"].get<int>());
    CHECK(number(parts[i].at("thickness_mm")) == Approx(part["thickness"].get<double>()));
    const double length = part["flat_length"]["k0.42"].get<double>();
    CHECK(number(parts[i].at("blank_w_mm")) == Approx(length).margin(0.001));
    CHECK(number(parts[i].at("blank_h_mm")) == Approx(part["width"].get<double>()).margin(0.001));
  }
}

TEST_CASE(
    "an assembly: products that share a name are kept apart, a product without a name is named "
    "after its body",
    "[assembly][bad-input]") {
  const fs::path out = test::scratch_dir("assembly-odd-names");
  // The writer names every product (its own name where none was given, taken as none); a
  // product with no name at all is made by emptying that one, in a file whose name has a space.
  std::ifstream in(test::samples_dir() / "assembly_odd_names.step");
  std::stringstream text;
  text << in.rdbuf();
  std::string step = text.str();
  const std::string generated = "'Open CASCADE STEP translator 7.6 3.3'";
  REQUIRE(step.find(generated) != std::string::npos);
  for (size_t at; (at = step.find(generated)) != std::string::npos;)
    step.replace(at, generated.size(), "''");
  const fs::path part = out / "odd names.step";
  std::ofstream(part) << step;
  std::string generated_run;
  REQUIRE(flatten(test::samples_dir() / "assembly_odd_names.step", out / "as written",
                  "--k-factor 0.42", &generated_run) == 0);
  CHECK(cut_list(out / "as written" / "assembly_odd_names" / "cutlist.csv", "part")[2].at("name") ==
        "body-2");
  std::string output;
  REQUIRE(flatten(part, out, "--k-factor 0.42", &output) == 0);
  const json truth = expected("assembly_odd_names.step")["flat_length"];
  const auto parts = cut_list(out / "odd names" / "cutlist.csv", "part");
  REQUIRE(parts.size() == 3);
  CHECK(parts[0].at("name") == "plate");
  CHECK(parts[1].at("name") == "plate-2");
  CHECK(parts[1].at("product") == "plate");
  CHECK(parts[2].at("name") == "body-2");
  CHECK(parts[2].at("product").empty());
  CHECK(number(parts[0].at("blank_w_mm")) == Approx(truth["plate"]["k0.42"]).margin(0.001));
  CHECK(number(parts[1].at("blank_w_mm")) == Approx(truth["other"]["k0.42"]).margin(0.001));
  CHECK(number(parts[2].at("blank_w_mm")) == Approx(truth["nameless"]["k0.42"]).margin(0.001));
  for (const char* name : {"plate", "plate-2", "body-2"})
    CHECK(fs::exists(out / "odd names" / (std::string(name) + ".dxf")));
}

TEST_CASE("the option --bodies picks an assembly's products by name, and refuses a name it lacks",
          "[assembly][cli]") {
  const fs::path part = test::samples_dir() / "assembly_brackets.step";
  const fs::path out = test::scratch_dir("assembly-bodies");
  std::string output;
  // Two products (one by its file name, one by the name as the file gives it): their blanks.
  REQUIRE(flatten(part, out / "two", "--k-factor 0.42 --bodies \"Angle_bracket,cover strip\"",
                  &output) == 0);
  const auto parts = cut_list(out / "two" / "assembly_brackets" / "cutlist.csv", "part");
  REQUIRE(parts.size() == 2);
  CHECK(parts[0].at("name") == "Angle_bracket");
  CHECK(parts[0].at("quantity") == "4");
  CHECK(parts[1].at("name") == "Cover_strip");
  // One product of one instance: one part, in today's layout.
  REQUIRE(flatten(part, out / "one", "--k-factor 0.42 --bodies Channel", &output) == 0);
  const json report = read_json(out / "one" / "assembly_brackets.json");
  CHECK(report["part"]["product"] == "Channel");
  CHECK(report["part"]["quantity"] == 1);
  CHECK(flatten(part, out / "none", "--bodies Nope", &output) == 1);
  CHECK_THAT(output,
             Contains("there is no product named 'Nope'") &&
                 Contains("'Angle bracket', 'Channel', 'Cover strip', 'Motor', 'Standoff'"));
  CHECK(flatten(part, out / "motor", "--bodies Motor", &output) == 1);
  CHECK_THAT(output, Contains("body 6 is not a sheet of constant thickness"));
}

TEST_CASE(
    "an assembly: an instance placed mirrored is told, as OpenCASCADE reads it turned and its "
    "blank is its product's",
    "[assembly][bad-input]") {
  // The second angle bracket placed by a left-handed operator (axis3 = -(axis1 x axis2)).
  std::ifstream in(test::samples_dir() / "assembly_brackets.step");
  std::stringstream text;
  text << in.rdbuf();
  std::string step = text.str();
  const std::string marker = "ITEM_DEFINED_TRANSFORMATION('','',";
  const size_t first = step.find(marker);
  REQUIRE(first != std::string::npos);
  const size_t second = step.find(marker, first + 1);
  REQUIRE(second != std::string::npos);
  const size_t end = step.find(';', second);
  step.replace(second, end - second,
               "CARTESIAN_TRANSFORMATION_OPERATOR_3D('','','',#99001,#99002,#99003,1.,#99004)");
  step.insert(step.find("ENDSEC;", step.find("DATA;")),
              "#99001 = DIRECTION('',(1.,0.,0.));\n#99002 = DIRECTION('',(0.,1.,0.));\n"
              "#99003 = CARTESIAN_POINT('',(0.,150.,0.));\n#99004 = DIRECTION('',(0.,0.,-1.));\n");
  const fs::path out = test::scratch_dir("assembly-mirrored");
  const fs::path part = out / "mirrored.step";
  std::ofstream(part) << step;
  std::string output;
  REQUIRE(flatten(part, out, "--k-factor 0.42", &output) == 0);
  CHECK_THAT(output, Contains("1 placement of the file mirrors what they place") &&
                         Contains("develop the opposite hand from a part of its own"));
  const json report = read_json(out / "mirrored" / "cutlist.json");
  REQUIRE(report["warnings"].size() == 1);
  CHECK(report["assembly"]["parts"].size() == 3);  // nothing lost
}

TEST_CASE("an assembly without sheet metal is refused in one line that names every body",
          "[assembly][bad-input]") {
  const fs::path out = test::scratch_dir("assembly-hardware");
  std::string plain;
  CHECK(flatten(test::samples_dir() / "assembly_hardware.step", out, "", &plain) == 1);
  CHECK_THAT(plain, Contains("none of its 2 solids is a sheet of constant thickness") &&
                        Contains("Motor") && Contains("Standoff") && Contains("too thick"));
  CHECK(std::count(plain.begin(), plain.end(), '\n') == 1);
  CHECK_FALSE(fs::exists(out / "assembly_hardware"));
  // A batch records it with its code.
  const fs::path batch = out / "batch";
  std::string output;
  CHECK(test::run(test::quoted(test::blankflat_exe()) + " -q batch " +
                      test::quoted(test::samples_dir() / "assembly_hardware.step") + " -o " +
                      test::quoted(batch),
                  &output) == 1);
  const json summary = read_json(batch / "summary.json");
  REQUIRE(summary["parts"].size() == 1);
  CHECK(summary["parts"][0]["code"] == "not-a-sheet");
}

TEST_CASE(
    "an assembly's outputs are kept from another file of the same stem, and a rerun leaves only "
    "its own parts' files",
    "[assembly][cli]") {
  const fs::path out = test::scratch_dir("assembly-same-stem");
  const fs::path assembly = out / "a.step";
  const fs::path other = out / "a.stp";
  fs::copy_file(test::samples_dir() / "assembly_brackets.step", assembly);
  fs::copy_file(test::samples_dir() / "bracket_z.step", other);
  std::string output;
  REQUIRE(flatten(assembly, out / "run", "", &output) == 0);
  CHECK(flatten(other, out / "run", "", &output) == 1);
  CHECK_THAT(output, Contains("already holds the blank of") && Contains("a.step"));
  CHECK(fs::exists(out / "run" / "a" / "Channel.dxf"));
  CHECK_FALSE(fs::exists(out / "run" / "a.dxf"));
  // A rerun with fewer parts (one product picked) leaves none of the others' files, and a user's
  // own file in the folder alone.
  std::ofstream(out / "run" / "a" / "notes.txt") << "mine";
  REQUIRE(flatten(assembly, out / "run", "--bodies Angle_bracket", &output) == 0);
  CHECK(fs::exists(out / "run" / "a" / "Angle_bracket.dxf"));
  CHECK_FALSE(fs::exists(out / "run" / "a" / "Channel.dxf"));
  CHECK_FALSE(fs::exists(out / "run" / "a" / "Channel.json"));
  CHECK(fs::exists(out / "run" / "a" / "notes.txt"));
  // One part of one instance: today's layout, the assembly's folder cleared of ours.
  REQUIRE(flatten(assembly, out / "run", "--bodies Channel", &output) == 0);
  CHECK(fs::exists(out / "run" / "a.dxf"));
  CHECK_FALSE(fs::exists(out / "run" / "a" / "cutlist.csv"));
  CHECK_FALSE(fs::exists(out / "run" / "a" / "Angle_bracket.dxf"));
}

TEST_CASE("an assembly: a surface beside the sheet-metal solids develops as a part of its own",
          "[assembly]") {
  const json truth = expected("assembly_with_surface.step");
  const fs::path out = flatten_sample("assembly_with_surface.step", "--k-factor 0.42");
  const auto parts = cut_list(out / "assembly_with_surface" / "cutlist.csv", "part");
  REQUIRE(parts.size() == 2);
  const json& strip = truth["parts"][0];
  CHECK(parts[0].at("name") == strip["name"].get<std::string>());
  CHECK(std::stoi(parts[0].at("quantity")) == 2);
  CHECK(number(parts[0].at("thickness_mm")) == Approx(1.5));
  CHECK(number(parts[0].at("blank_w_mm")) ==
        Approx(strip["flat_length"]["k0.42"].get<double>()).margin(0.001));
  const json& shield = truth["parts"][1];
  CHECK(parts[1].at("name") == "surfaces");
  CHECK(parts[1].at("thickness_mm").empty());  // a surface given no thickness has none
  CHECK(number(parts[1].at("blank_w_mm")) == Approx(shield["length"].get<double>()).margin(0.001));
  CHECK(number(parts[1].at("blank_h_mm")) == Approx(shield["width"].get<double>()).margin(0.001));
  // The totals count the thickness known, 1.5 mm, alone.
  const auto totals = cut_list(out / "assembly_with_surface" / "cutlist.csv", "total");
  REQUIRE(totals.size() == 1);
  CHECK(std::stoi(totals[0].at("quantity")) == 2);
}
