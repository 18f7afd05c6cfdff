add_library(mesh
  atomic_file.cpp
  child_process.cpp
  clean.cpp
  io.cpp
  topology.cpp
  holes.cpp
  seams.cpp
  sheet.cpp
  sheet_work.cpp
)
add_library(blankflat::mesh ALIAS mesh)
set_target_properties(mesh PROPERTIES OUTPUT_NAME blankflat_mesh)
target_include_directories(mesh PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mesh PUBLIC Eigen3::Eigen PRIVATE CGAL::CGAL fmt::fmt)
# CGAL's hole fairing solves its sparse system with Eigen.
set_source_files_properties(holes.cpp PROPERTIES COMPILE_DEFINITIONS CGAL_EIGEN3_ENABLED)
