#include "app/info_text.hpp"

#include <fmt/format.h>

namespace blankflat::app {

std::string info_text(const CadInfo& info) {
  std::string text = fmt::format("{}: {} {}, written in {}; all figures in mm\n", info.file.string(), info.format,
                                 info.schema, info.file_unit);
  text += fmt::format("  size {:.3f} x {:.3f} x {:.3f} mm, {} faces, {} edges ({} free)\n",
                      info.bbox_max[0] - info.bbox_min[0], info.bbox_max[1] - info.bbox_min[1],
                      info.bbox_max[2] - info.bbox_min[2], info.faces.size(), info.edges, info.free_edges);
  if (info.failed_roots > 0) {
    text += fmt::format("  {} of {} entities could not be translated\n", info.failed_roots, info.roots);
  }
  text += fmt::format("bodies ({}):\n", info.bodies.size());
  for (const CadBodyInfo& body : info.bodies) {
    text += fmt::format("  #{:<3} {:<6} {:>4} faces {:>3} shells {:>5} free edges  area {:.2f} mm2{}", body.index,
                        body.kind, body.faces, body.shells, body.free_edges, body.area,
                        body.closed ? "  closed" : "");
    if (body.sheet) text += fmt::format("  sheet, thickness {:.4g} mm", body.thickness);
    if (!body.note.empty()) text += "  (" + body.note + ")";
    text += '\n';
  }
  text += fmt::format("faces ({}):\n", info.faces.size());
  for (const CadFaceInfo& face : info.faces) {
    text += fmt::format("  #{:<4} body {:<3} {:<10} area {:>14.3f} mm2  holes {}{}\n", face.index, face.body,
                        face.surface, face.area, face.holes, face.valid ? "" : "  INVALID");
  }
  for (const std::string& warning : info.warnings) text += "warning: " + warning + '\n';
  return text;
}

}  // namespace blankflat::app
