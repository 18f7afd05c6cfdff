# Sheet preparation: a cleaned mesh into disk-like sheets a flattening can take (cracks
# stitched, holes filled with CGAL, seams cut).
blankflat_library(sheet
  src/holes.cpp
  src/seams.cpp
  src/sheet.cpp
  src/sheet_work.cpp
)
target_link_libraries(sheet PUBLIC blankflat::mesh PRIVATE CGAL::CGAL fmt::fmt)
# CGAL's hole fairing solves its sparse system with Eigen.
set_source_files_properties(src/holes.cpp PROPERTIES COMPILE_DEFINITIONS CGAL_EIGEN3_ENABLED)
