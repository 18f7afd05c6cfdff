add_library(export
  contour.cpp
  fit.cpp
  contours.cpp
  bend_lines.cpp
  layers.cpp
  orient.cpp
  dxf.cpp
  svg.cpp
  flat_mesh.cpp
  report.cpp
  html.cpp
)
add_library(blankflat::export ALIAS export)
set_target_properties(export PROPERTIES OUTPUT_NAME blankflat_export)
target_link_libraries(export PUBLIC blankflat::mesh blankflat::flatten nlohmann_json::nlohmann_json
                      PRIVATE CGAL::CGAL fmt::fmt)
