#include "cad/load_parts.hpp"

#include <TopoDS.hxx>
#include <algorithm>
#include <cctype>
#include <chrono>
#include <set>

#include "occt_congruent.hpp"
#include "occt_shapes.hpp"
#include "sheet_of_shape.hpp"

namespace blankflat {

namespace fs = std::filesystem;
using namespace cad_detail;

namespace {

// The instances of one part: bodies of one product (or congruent), placed alike or mirrored.
struct Group {
  std::vector<int> bodies;
  int product = -1;  // in ReadShape::products
  int place = 0;     // among the product's solids
  bool mirrored = false;
};

// A placement that turns the solid inside out (a mirror): its linear part's determinant is
// negative, whether OpenCASCADE keeps the sign in the scale or in the matrix.
bool mirrored(const TopoDS_Shape& solid) {
  return solid.Location().Transformation().VectorialPart().Determinant() < 0.0;
}

std::vector<Group> group_solids(const ReadShape& read, const std::vector<Body>& bodies,
                                const std::vector<int>& chosen, double tolerance) {
  std::vector<Group> groups;
  for (const int b : chosen) {
    const TopoDS_Shape& solid = bodies[static_cast<size_t>(b)].shape;
    if (bodies[static_cast<size_t>(b)].kind != "solid") continue;
    const auto [product, place] = read.products.find(solid);
    const auto same = std::find_if(groups.begin(), groups.end(), [&](const Group& g) {
      const TopoDS_Shape& first = bodies[static_cast<size_t>(g.bodies.front())].shape;
      return first.TShape() == solid.TShape() && g.mirrored == mirrored(solid);
    });
    if (same != groups.end()) {
      same->bodies.push_back(b);
      continue;
    }
    groups.push_back({{b}, product, place, mirrored(solid)});
  }
  // The same solid written twice, not as two instances of one product, is still one part; two
  // products the file names apart are two parts, however alike.
  const auto name_of = [&](const Group& g) {
    return g.product < 0 ? std::string() : read.products.products[g.product].name;
  };
  for (size_t i = 0; i < groups.size(); ++i) {
    for (size_t j = groups.size(); j-- > i + 1;) {
      Group& a = groups[i];
      const Group& b = groups[j];
      if (a.mirrored != b.mirrored) continue;
      if (!name_of(a).empty() && !name_of(b).empty() && name_of(a) != name_of(b)) continue;
      if (!congruent(bodies[static_cast<size_t>(a.bodies.front())].shape,
                     bodies[static_cast<size_t>(b.bodies.front())].shape, tolerance))
        continue;
      a.bodies.insert(a.bodies.end(), b.bodies.begin(), b.bodies.end());
      groups.erase(groups.begin() + static_cast<std::ptrdiff_t>(j));
    }
  }
  return groups;
}

std::string lower(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

// Names each part as CadPart::name says.
class Names {
 public:
  std::string take(std::string name) {
    std::string unique = name;
    for (int k = 2; taken_.count(lower(unique)) > 0; ++k) unique = name + "-" + std::to_string(k);
    taken_.insert(lower(unique));
    return unique;
  }

 private:
  std::set<std::string> taken_{"cutlist"};  // the assembly's own files are named so
};

std::string base_name(const ReadShape& read, const Group& group) {
  std::string name;
  if (group.product >= 0) {
    const Product& product = read.products.products[static_cast<size_t>(group.product)];
    name = safe_name(product.name);
    if (!name.empty() && product.solids > 1) name += "-" + std::to_string(group.place + 1);
  }
  if (name.empty()) name = "body-" + std::to_string(group.bodies.front());
  return group.mirrored ? name + "-mirrored" : name;
}

CadPart part_of(const ReadShape& read, const Group& group, const std::string& name) {
  CadPart part;
  part.name = name;
  part.bodies = group.bodies;
  part.quantity = static_cast<int>(group.bodies.size());
  part.mirrored = group.mirrored;
  if (group.product >= 0) {
    const Product& product = read.products.products[static_cast<size_t>(group.product)];
    part.product = product.name;
    part.material = product.material;
    part.colour = product.colour;
  }
  return part;
}

// Develops `part` from the bodies `options` picks; a part that fails is told, the others go on.
void develop(CadPart& part, const ReadShape& read, const fs::path& path, const CadOptions& options,
             const AnalysedSolids& analysed) {
  const auto started = std::chrono::steady_clock::now();
  try {
    part.sheet = sheet_of_shape(read, path, options, analysed);
  } catch (const Error& e) {
    part.error = e.what();
    part.error_code = e.code();
  }
  part.sheet.tessellate_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
}

}  // namespace

std::string cad_detail::safe_name(const std::string& text) {
  std::string safe;
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    safe += std::isalnum(u) || c == '-' || c == '_' || c == '.' ? c : '_';
  }
  safe.erase(0, safe.find_first_not_of('.'));  // no hidden files
  return safe;
}

CadOptions cad_detail::with_named_bodies(const ReadShape& read, const std::string& name,
                                         const CadOptions& options) {
  if (options.products.empty()) return options;
  CadOptions out = options;
  out.products.clear();
  const std::vector<Body> bodies = bodies_of(read.shape);
  for (const std::string& wanted : options.products) {
    bool found = false;
    for (size_t b = 0; b < bodies.size(); ++b) {
      const int product = read.products.find(bodies[b].shape).first;
      if (product < 0) continue;
      const std::string& named = read.products.products[static_cast<size_t>(product)].name;
      if (lower(named) != lower(wanted) && lower(safe_name(named)) != lower(wanted)) continue;
      out.bodies.push_back(static_cast<int>(b));
      found = true;
    }
    if (found) continue;
    std::set<std::string> names;
    for (const Product& product : read.products.products) {
      if (!product.name.empty()) names.insert("'" + product.name + "'");
    }
    std::string list;
    for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
    throw Error(name + ": there is no product named '" + wanted + "'; " +
                    (list.empty() ? std::string("the file names no products")
                                  : "the file's products are " + list) +
                    " (see blankflat info)",
                ErrorCode::bad_option);
  }
  return out;
}

CadParts load_parts(const fs::path& path, const CadOptions& given) {
  OcctSession session(given.verbose);
  const ReadFile file = read_file(path, given);
  const ReadShape& read = file.read;
  const CadOptions& options = file.options;
  CadParts out;
  out.read_seconds = file.seconds;
  out.warnings = file_warnings(read);
  const std::vector<Body> bodies =
      guarded(path, "sorting the bodies", [&] { return bodies_of(read.shape); });
  check_bodies(path.string(), options, static_cast<int>(bodies.size()));
  std::vector<int> chosen = options.bodies;
  if (chosen.empty()) {
    for (size_t b = 0; b < bodies.size(); ++b) chosen.push_back(static_cast<int>(b));
  }
  std::sort(chosen.begin(), chosen.end());
  chosen.erase(std::unique(chosen.begin(), chosen.end()), chosen.end());

  AnalysedSolids analysed;
  const auto single = [&](const std::string& product) {
    CadPart part;
    part.name = path.stem().string();
    part.product = product;
    part.bodies = chosen;
    develop(part, read, path, options, analysed);
    if (!part.error.empty()) throw Error(part.error, part.error_code);
    part.sheet.read_seconds = out.read_seconds;
    out.parts.push_back(std::move(part));
    return out;
  };
  if (!options.faces.empty()) return single("");

  std::vector<Group> groups;
  guarded(path, "sorting the bodies", [&] {
    groups = group_solids(read, bodies, chosen, options.sewing_tolerance);
    for (const Group& group : groups) {
      const int first = group.bodies.front();
      analysed[first] = analyse_sheet_solid(bodies[static_cast<size_t>(first)].shape);
    }
  });
  Names names;
  std::vector<const Group*> sheets;
  int sheet_instances = 0;
  for (const Group& group : groups) {
    const SheetSolid& analysis = analysed[group.bodies.front()];
    if (analysis.sheet) {
      sheets.push_back(&group);
      sheet_instances += static_cast<int>(group.bodies.size());
      continue;
    }
    if (!options.bodies.empty())
      refuse_named_body(path.string(), group.bodies.front(), analysis.note);
    const std::string product =
        group.product < 0 ? std::string()
                          : read.products.products[static_cast<size_t>(group.product)].name;
    out.skipped.push_back(
        {names.take(base_name(read, group)), product, group.bodies, analysis.note});
  }
  if (sheet_instances <= 1) {
    // One blank of everything chosen, as load_sheet() gives it (it refuses a named non-sheet).
    const std::string product =
        sheets.empty() || sheets.front()->product < 0
            ? std::string()
            : read.products.products[static_cast<size_t>(sheets.front()->product)].name;
    return single(product);
  }
  out.assembly = true;
  for (const Group* group : sheets) {
    CadPart part = part_of(read, *group, names.take(base_name(read, *group)));
    CadOptions own = options;
    own.bodies = {group->bodies.front()};
    develop(part, read, path, own, analysed);
    part.sheet.read_seconds = out.read_seconds;
    out.parts.push_back(std::move(part));
  }
  CadOptions surfaces = options;
  surfaces.bodies.clear();
  for (const int b : chosen) {
    if (bodies[static_cast<size_t>(b)].kind != "solid") surfaces.bodies.push_back(b);
  }
  if (!surfaces.bodies.empty()) {
    CadPart part;
    part.name = names.take("surfaces");
    part.bodies = surfaces.bodies;
    develop(part, read, path, surfaces, analysed);
    part.sheet.read_seconds = out.read_seconds;
    out.parts.push_back(std::move(part));
  }
  return out;
}

}  // namespace blankflat
