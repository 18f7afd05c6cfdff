#include "export/cut_list.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <ostream>

#include "core/atomic_file.hpp"
#include "core/csv.hpp"

namespace blankflat {

namespace {

std::string cell(const std::optional<double>& value) {
  return value ? fmt::format("{:.6g}", *value) : std::string();
}

std::string cell(const std::optional<int>& value) {
  return value ? std::to_string(*value) : std::string();
}

}  // namespace

std::vector<ThicknessTotal> thickness_totals(const CutList& list) {
  constexpr double kSameThickness = 1e-3;  // mm
  std::vector<ThicknessTotal> totals;
  std::vector<bool> all_weighed;
  for (const CutListPart& part : list.parts) {
    if (part.status != "ok" || !part.thickness_mm || *part.thickness_mm <= 0.0) continue;
    auto it = std::find_if(totals.begin(), totals.end(), [&](const ThicknessTotal& t) {
      return std::abs(t.thickness_mm - *part.thickness_mm) <= kSameThickness;
    });
    if (it == totals.end()) {
      totals.push_back({*part.thickness_mm, 0, 0.0, 0.0});
      all_weighed.push_back(true);
      it = totals.end() - 1;
    }
    const size_t at = static_cast<size_t>(it - totals.begin());
    it->pieces += part.quantity;
    it->area_mm2 += part.quantity * part.area_mm2.value_or(0.0);
    if (part.mass_kg)
      *it->mass_kg += part.quantity * *part.mass_kg;
    else
      all_weighed[at] = false;
  }
  for (size_t i = 0; i < totals.size(); ++i) {
    if (!all_weighed[i]) totals[i].mass_kg.reset();
  }
  std::sort(totals.begin(), totals.end(), [](const ThicknessTotal& a, const ThicknessTotal& b) {
    return a.thickness_mm < b.thickness_mm;
  });
  return totals;
}

void write_cut_list_csv(const std::filesystem::path& path, const CutList& list) {
  write_file_atomically(path, [&](std::ostream& out) {
    out << "kind,name,product,quantity,thickness_mm,material,blank_w_mm,blank_h_mm,area_mm2,"
           "cut_length_mm,holes,bends,mass_kg,status,note\n";
    for (const CutListPart& p : list.parts) {
      out << "part," << csv_field(p.name) << ',' << csv_field(p.product) << ',' << p.quantity << ','
          << cell(p.thickness_mm) << ',' << csv_field(p.material) << ',' << cell(p.width_mm) << ','
          << cell(p.height_mm) << ',' << cell(p.area_mm2) << ',' << cell(p.cut_length_mm) << ','
          << cell(p.holes) << ',' << cell(p.bends) << ',' << cell(p.mass_kg) << ',' << p.status
          << ',' << csv_field(p.note) << '\n';
    }
    for (const ThicknessTotal& t : thickness_totals(list)) {
      out << "total," << csv_field(fmt::format("{:.6g} mm", t.thickness_mm)) << ",," << t.pieces
          << ',' << cell(std::optional<double>(t.thickness_mm)) << ",,,,"
          << cell(std::optional<double>(t.area_mm2)) << ",,,," << cell(t.mass_kg) << ",,\n";
    }
    for (const CutListSkipped& s : list.skipped) {
      out << "skipped," << csv_field(s.name) << ',' << csv_field(s.product) << ',' << s.quantity
          << ",,,,,,,,,,skipped," << csv_field(s.reason) << '\n';
    }
  });
}

}  // namespace blankflat
