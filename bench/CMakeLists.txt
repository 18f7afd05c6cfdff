# Benchmark programs: they print figures; they are not tests.

add_executable(bench_mesh bench_mesh.cpp)
target_link_libraries(bench_mesh PRIVATE blankflat::mesh)

if(NOT TARGET CGAL::Eigen3_support)
  include(CGAL_Eigen3_support)
endif()
add_executable(bench_flatten bench_flatten.cpp)
target_link_libraries(bench_flatten PRIVATE blankflat::flatten blankflat::testing CGAL::CGAL
                      CGAL::Eigen3_support)

add_executable(bench_sheet bench_sheet.cpp)
target_link_libraries(bench_sheet PRIVATE blankflat::sheet blankflat::flatten blankflat::testing CGAL::CGAL)

add_executable(bench_export bench_export.cpp)
target_link_libraries(bench_export PRIVATE blankflat::export fmt::fmt)

add_executable(bench_cad bench_cad.cpp)
target_link_libraries(bench_cad PRIVATE blankflat::cad)
