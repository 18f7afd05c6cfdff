#pragma once
// Pictures of nested sheets: an SVG of one group's sheets, and the HTML page of a whole nest
// with its bill of sheets.

#include <Eigen/Core>
#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

namespace blankflat {

/// A blank as placed on a sheet: its outer ring first, then its holes (mm, sheet frame).
struct NestViewPart {
  std::vector<std::vector<Eigen::Vector2d>> rings;
  std::string name;
  Eigen::Vector2d label_at = Eigen::Vector2d::Zero();  ///< the name's centre
  double label_height = 0.0;                           ///< 0: no name drawn
};

struct NestViewSheet {
  std::string file;  ///< its DXF, relative to the page
  double length = 0.0, width = 0.0;
  double used_length = 0.0;  ///< up to the rightmost part
  double utilisation = 0.0;  ///< parts' area over the sheet's, 0..1
  std::vector<NestViewPart> parts;
};

/// One group of a nest: the blanks of one thickness and material.
struct NestViewGroup {
  std::string title;   ///< "2 mm DC04"
  std::string folder;  ///< where its sheets are, relative to the page
  std::vector<NestViewSheet> sheets;
  int copies = 0;           ///< copies placed
  int unplaced = 0;         ///< copies no sheet takes
  double part_area = 0.0;   ///< mm^2 placed
  double sheet_area = 0.0;  ///< mm^2 of the sheets used
};

/// The group's sheets one above the other, each its outline and its parts (filled, holes
/// open, named), captioned with its file and utilisation; at 1 mm per unit. Points nearer
/// than 1/2000 of the largest sheet to the previous one drawn are left out.
void write_nest_svg(std::ostream& out, const NestViewGroup& group);

/// The same to `path` through write_file_atomically. Throws Error when it cannot be written.
void write_nest_svg(const std::filesystem::path& path, const NestViewGroup& group);

/// A page: per group, the bill of sheets (count per size, copies, utilisation) and its sheets'
/// pictures, each linking its DXF; then the warnings. Self-contained.
void write_nest_page(std::ostream& out, const std::vector<NestViewGroup>& groups,
                     const std::vector<std::string>& warnings);

/// The same to `path` through write_file_atomically. Throws Error when it cannot be written.
void write_nest_page(const std::filesystem::path& path, const std::vector<NestViewGroup>& groups,
                     const std::vector<std::string>& warnings);

}  // namespace blankflat
