#include "info_text.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>

namespace blankflat::app {

namespace {

constexpr size_t kAllEdgesUpTo = 200;

// The product tree: each product's instances (bodies), and what they are. Empty for a file
// without product structure.
std::string products_text(const CadInfo& info) {
  std::vector<const CadBodyInfo*> firsts;
  for (const CadBodyInfo& body : info.bodies) {
    if (!body.product.empty() && body.instance_of < 0) firsts.push_back(&body);
  }
  if (firsts.empty()) return {};
  std::string text = fmt::format("products ({}):\n", firsts.size());
  for (const CadBodyInfo* first : firsts) {
    std::vector<int> instances{first->index};
    for (const CadBodyInfo& body : info.bodies) {
      if (body.instance_of == first->index) instances.push_back(body.index);
    }
    text += fmt::format("  \"{}\" x{}: bod{} {}", first->product, instances.size(),
                        instances.size() == 1 ? "y" : "ies", fmt::join(instances, ", "));
    if (!first->material.empty()) text += ", " + first->material;
    text += first->sheet             ? fmt::format(", sheet metal {:.4g} mm", first->thickness)
            : first->kind == "solid" ? ", " + first->note
                                     : ", " + first->kind;
    text += '\n';
  }
  return text;
}

}  // namespace

std::string info_text(const CadInfo& info) {
  std::string text = fmt::format("{}: {} {}, written in {}; all figures in mm\n",
                                 info.file.string(), info.format, info.schema, info.file_unit);
  text += fmt::format("  size {:.3f} x {:.3f} x {:.3f} mm, {} {}, {} {} ({} free)\n",
                      info.bbox_max[0] - info.bbox_min[0], info.bbox_max[1] - info.bbox_min[1],
                      info.bbox_max[2] - info.bbox_min[2], info.faces.size(),
                      info.faces.size() == 1 ? "face" : "faces", info.edges.size(),
                      info.edges.size() == 1 ? "edge" : "edges", info.free_edges);
  if (info.failed_roots > 0) {
    text +=
        fmt::format("  {} of {} entities could not be translated\n", info.failed_roots, info.roots);
  }
  text += fmt::format("bodies ({}):\n", info.bodies.size());
  for (const CadBodyInfo& body : info.bodies) {
    text +=
        fmt::format("  #{:<3} {:<6} {:>4} faces {:>3} shells {:>5} free edges  area {:.2f} mm2{}",
                    body.index, body.kind, body.faces, body.shells, body.free_edges, body.area,
                    body.closed ? "  closed" : "");
    if (!body.product.empty()) text += fmt::format("  \"{}\"", body.product);
    if (body.instance_of >= 0) text += fmt::format("  (instance of #{})", body.instance_of);
    if (body.sheet) text += fmt::format("  sheet, thickness {:.4g} mm", body.thickness);
    if (!body.note.empty()) text += "  (" + body.note + ")";
    text += '\n';
  }
  text += products_text(info);
  text += fmt::format("faces ({}):\n", info.faces.size());
  for (const CadFaceInfo& face : info.faces) {
    text += fmt::format("  #{:<4} body {:<3} {:<10} area {:>14.3f} mm2  holes {}  {}", face.index,
                        face.body, face.surface, face.area, face.holes, face.role);
    if (face.role == "bend")
      text += fmt::format(" (side {}, inner radius {:.4g} mm)", face.side, face.radius_mm);
    if (face.role == "formed") text += fmt::format(" (side {})", face.side);
    for (size_t h = 0; h < face.hole_edges.size(); ++h) {
      text +=
          fmt::format("{}{}", h == 0 ? "  hole edges " : " | ", fmt::join(face.hole_edges[h], ","));
    }
    text += face.valid ? "\n" : "  INVALID\n";
  }
  // A large part's edges would drown the rest; the free ones are those a blank's outline and
  // --cut-edges are most often about.
  const bool all = info.edges.size() <= kAllEdgesUpTo;
  const auto free_count = std::count_if(info.edges.begin(), info.edges.end(),
                                        [](const CadEdgeInfo& e) { return e.free; });
  text += all ? fmt::format("edges ({}; the numbers --cut-edges takes):\n", info.edges.size())
              : fmt::format("free edges ({} of {}; the numbers --cut-edges takes):\n", free_count,
                            info.edges.size());
  int left_out = 0;
  for (const CadEdgeInfo& edge : info.edges) {
    if (!all && !edge.free) {
      ++left_out;
      continue;
    }
    const char* use = edge.free         ? "free"
                      : edge.seam       ? "seam"
                      : edge.degenerate ? "degenerate"
                                        : "shared";
    text += fmt::format("  #{:<4} {:<6} length {:>12.3f} mm  {:<10} faces {}\n", edge.index,
                        edge.curve, edge.length, use, fmt::join(edge.faces, ","));
  }
  if (left_out > 0)
    text += fmt::format("  ({} edges that are not free left out; --json lists all)\n", left_out);
  for (const std::string& warning : info.warnings) text += "warning: " + warning + '\n';
  return text;
}

}  // namespace blankflat::app
