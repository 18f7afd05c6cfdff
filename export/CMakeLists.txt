# From a flat pattern to files. src/geometry/: contours, arc fitting, orientation, bend lines,
# the drawing model; src/writers/: DXF, SVG, flat mesh, JSON report, HTML pages, DXF layer
# presets; src/readers/: DXF.
blankflat_library(export
  src/geometry/contour.cpp
  src/geometry/fit.cpp
  src/geometry/blanks.cpp
  src/geometry/blank_check.cpp
  src/geometry/bend_lines.cpp
  src/geometry/bend_labels.cpp
  src/geometry/bend_corners.cpp
  src/geometry/countersinks.cpp
  src/geometry/forms.cpp
  src/geometry/orient.cpp
  src/geometry/drawing.cpp
  src/geometry/cut_loops.cpp
  src/geometry/sketch.cpp
  src/writers/layers.cpp
  src/writers/dxf.cpp
  src/writers/dxf_tables.cpp
  src/writers/blank_drawing.cpp
  src/writers/fld.cpp
  src/writers/svg.cpp
  src/writers/strain_svg.cpp
  src/writers/flat_mesh.cpp
  src/writers/report.cpp
  src/writers/cut_list.cpp
  src/writers/html_text.cpp
  src/writers/part_page.cpp
  src/writers/part_outputs.cpp
  src/writers/batch_index.cpp
  src/readers/dxf_read.cpp
  src/readers/dxf_groups.cpp
  src/writers/nest_view.cpp
)
target_link_libraries(export PUBLIC blankflat::mesh blankflat::flatten blankflat::forming nlohmann_json::nlohmann_json
                      PRIVATE CGAL::CGAL fmt::fmt)
