#pragma once
// The files a part's development is written to: the one table of them. Each row gives the
// suffix after the input's stem, what the part page calls it, and whether every developed part
// has it. The writing (app/pipeline.cpp), the part page's links, a batch's check that a part is
// complete and the clearing of stale files all read this table.

#include <array>
#include <string>

namespace blankflat {

/// The files a part page links to, as names relative to the page; empty when not written.
struct PartFiles {
  std::string dxf, svg, strain_svg, fld_svg, zones_svg, flat_obj, flat_ply, html, json;
};

struct PartOutput {
  std::string PartFiles::*file;  ///< where PartFiles keeps its name
  const char* suffix;            ///< after the input's stem
  const char* label;             ///< on the part page ("" for the page itself, never linked)
  bool always;                   ///< written for every part that develops
};

/// In the order the part page lists them; the report is written last.
inline const std::array<PartOutput, 9> kPartOutputs = {{
    {&PartFiles::dxf, ".dxf", "the drawing for cutting (DXF, mm)", true},
    {&PartFiles::svg, ".svg", "the drawing at true size (SVG)", true},
    {&PartFiles::strain_svg, ".strain.svg", "the strain map (SVG)", false},
    {&PartFiles::fld_svg, ".fld.svg", "the forming limit diagram (SVG)", false},
    {&PartFiles::zones_svg, ".zones.svg", "the part coloured by forming zone (SVG)", false},
    {&PartFiles::flat_obj, ".flat.obj", "the flat mesh (OBJ)", false},
    {&PartFiles::flat_ply, ".flat.ply", "the flat mesh with strains (PLY)", false},
    {&PartFiles::html, ".html", "", false},
    {&PartFiles::json, ".json", "the report (JSON)", true},
}};

/// The row of `file` (a member of PartFiles).
const PartOutput& part_output(std::string PartFiles::*file);

}  // namespace blankflat
