# Benchmark programs: they print figures; they are not tests.

add_executable(bench_mesh bench_mesh.cpp)
target_link_libraries(bench_mesh PRIVATE blankflat::mesh)

if(NOT TARGET CGAL::Eigen3_support)
  include(CGAL_Eigen3_support)
endif()
add_executable(bench_flatten bench_flatten.cpp)
target_link_libraries(bench_flatten PRIVATE blankflat::flatten blankflat::numerics blankflat::testing CGAL::CGAL
                      CGAL::Eigen3_support)

add_executable(bench_sheet bench_sheet.cpp)
target_link_libraries(bench_sheet PRIVATE blankflat::sheet blankflat::flatten blankflat::testing CGAL::CGAL)

add_executable(bench_export bench_export.cpp)
target_link_libraries(bench_export PRIVATE blankflat::export fmt::fmt)

add_executable(bench_cad bench_cad.cpp)
target_link_libraries(bench_cad PRIVATE blankflat::cad)

# Reads through the reader cad/ uses, against OpenCASCADE's plain STEP reader.
add_executable(bench_step_read bench_step_read.cpp)
target_include_directories(bench_step_read PRIVATE ${PROJECT_SOURCE_DIR}/cad/src ${PROJECT_SOURCE_DIR}/cad/src/occt)
target_include_directories(bench_step_read SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
target_link_libraries(bench_step_read PRIVATE blankflat::cad TKSTEP TKXSBase TKernel)

# The whole program, process start to outputs, as a user runs it.
add_executable(bench_process bench_process.cpp)
target_link_libraries(bench_process PRIVATE blankflat::mesh nlohmann_json::nlohmann_json)

# The nester on ESICUP strip-packing instances, beside sparrow's published medians.
add_executable(bench_nest bench_nest.cpp)
target_link_libraries(bench_nest PRIVATE blankflat::nest nlohmann_json::nlohmann_json)

# libnest2d (header-only, libnest2d-dev) on the same instances, the baseline.
find_path(LIBNEST2D_INCLUDE_DIR libnest2d/libnest2d.hpp)
find_library(NLOPT_LIBRARY nlopt)
if(LIBNEST2D_INCLUDE_DIR AND NLOPT_LIBRARY)
  find_package(Threads REQUIRED)
  add_executable(bench_nest_libnest2d bench_nest_libnest2d.cpp)
  # libnest2d 5.0's Radians comparisons are ambiguous under C++20's rewritten operators.
  set_target_properties(bench_nest_libnest2d PROPERTIES CXX_STANDARD 17)
  target_include_directories(bench_nest_libnest2d SYSTEM PRIVATE ${LIBNEST2D_INCLUDE_DIR}
                             ${POLYCLIPPING_INCLUDE_DIR}/polyclipping)
  target_link_libraries(bench_nest_libnest2d PRIVATE blankflat::nest polyclipping::polyclipping
                        ${NLOPT_LIBRARY} nlohmann_json::nlohmann_json Threads::Threads)
endif()
