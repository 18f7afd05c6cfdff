#pragma once
// SVG pictures of blanks at true size: the cut contours, and a strain map of the flat mesh.

#include <Eigen/Core>
#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include "core/trimesh.hpp"
#include "export/bend_lines.hpp"
#include "export/blanks.hpp"
#include "flatten/metrics.hpp"

namespace blankflat {

struct SvgOptions {
  double margin = 1.0;     ///< mm of empty sheet around the blanks' bounding box
  std::string title;       ///< written as the SVG <title> when not empty
  DrawingContent content;  ///< bend lines and labels, face lines, centre marks
};

/// Writes the blanks with width and height in mm and a viewBox of the same numbers, so one
/// user unit is one millimetre and the picture prints and opens at true size. One <path> per
/// contour (arcs as SVG arcs, circles as two half arcs); outer contours, holes, bend lines
/// (dash-dotted centre lines, green up and blue down; dashed tangent lines), bend labels, face
/// lines and centre marks each in their own group and colour. Lines are thin in millimetres,
/// so every renderer draws them alike: a thousandth of the drawing's larger side, but 0.2 to
/// 1 mm (and at most a hundredth of that side).
void write_svg(std::ostream& out, const std::vector<Blank>& blanks, const SvgOptions& options = {});
/// The same, to `path` through write_file_atomically. Throws Error when it cannot be written.
void write_svg(const std::filesystem::path& path, const std::vector<Blank>& blanks,
               const SvgOptions& options = {});

enum class StrainQuantity {
  strain,    ///< max(|eps1|, |eps2|) per triangle, 0 .. top of scale
  thinning,  ///< eps1 + eps2 per triangle (> 0 thinner, < 0 thicker), -top .. top
};

/// The smallest top of an automatic strain colour scale, in percent: strains below it are no
/// concern in sheet forming, and an exact development's solver noise (1e-7 %) then shows as
/// no strain instead of as bands.
inline constexpr double kSmallestStrainScalePercent = 0.01;

/// The strain map's colours: the scale in this many equal bands of one colour each, odd so the
/// thinning scale's middle band (white) is centred on zero.
inline constexpr int kStrainColourBands = 31;

struct StrainMapOptions {
  StrainQuantity quantity = StrainQuantity::strain;
  double margin = 1.0;  ///< mm around the flat mesh
  /// Top of the colour scale in percent; 0 = automatic: the area-weighted 99th percentile of
  /// the triangles' |value| (99 % of the flat area is not above it, so a few wild slivers
  /// cannot turn the rest into one colour), but at least kSmallestStrainScalePercent.
  double scale_percent = 0.0;
  std::string title;
};

/// Writes the flat mesh (real triangles at `uv`, mm) filled by `distortion`'s per-triangle
/// strain in true size, with a colour legend in percent to its right. A triangle takes the
/// colour of its band: value / top of scale in kStrainColourBands equal steps (for thinning,
/// from -top to top), values beyond the scale the end bands; the legend marks such a clipped
/// end ("≥ 1.2 %") and names the largest (and for thinning the smallest) value. Where the flat
/// pattern folds over itself the higher band shows. Each band is one path of its triangles'
/// joint outline with corners on a 1 um grid, so big meshes stay small files (0.2 to 1.6 MB
/// for 60k triangles, smooth to noisy strain; 9 MB when every triangle was its own polygon).
/// Throws Error when uv or the strains do not match the mesh, or the file cannot be written.
void write_strain_svg(std::ostream& out, const TriMesh& mesh,
                      const Eigen::Matrix<double, Eigen::Dynamic, 2>& uv,
                      const Distortion& distortion, const StrainMapOptions& options = {});
void write_strain_svg(const std::filesystem::path& path, const TriMesh& mesh,
                      const Eigen::Matrix<double, Eigen::Dynamic, 2>& uv,
                      const Distortion& distortion, const StrainMapOptions& options = {});

}  // namespace blankflat
