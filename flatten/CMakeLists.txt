add_library(flatten
  src/convex_layout.cpp
  src/elements.cpp
  src/flatten.cpp
  src/initial_graph.cpp
  src/lbfgs_release.cpp
  src/metrics.cpp
  src/newton_release.cpp
  src/rest.cpp
  src/sheet_system.cpp
)
add_library(blankflat::flatten ALIAS flatten)
set_target_properties(flatten PROPERTIES OUTPUT_NAME blankflat_flatten)
target_include_directories(flatten PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
find_package(Threads REQUIRED)
target_link_libraries(flatten PUBLIC blankflat::mesh PRIVATE blankflat::numerics Threads::Threads)
