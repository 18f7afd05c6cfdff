# Reference meshes (analytic shapes, meshed sheets), the CGAL flatteners the benchmarks compare
# against, and the decoding of fuzz input: shared by tests/, bench/ and fuzz/ so they do not
# include each other's files. Header-only.
add_library(testing INTERFACE)
add_library(blankflat::testing ALIAS testing)
target_include_directories(testing INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(testing INTERFACE blankflat::core blankflat::flatten CGAL::CGAL)
