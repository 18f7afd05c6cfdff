blankflat_library(flatten
  src/convex_layout.cpp
  src/elements.cpp
  src/flatten.cpp
  src/initial_graph.cpp
  src/lbfgs_release.cpp
  src/metrics.cpp
  src/newton_release.cpp
  src/onestep.cpp
  src/element_mesh.cpp
)
find_package(Threads REQUIRED)
target_link_libraries(flatten PUBLIC blankflat::mesh blankflat::forming PRIVATE blankflat::numerics Threads::Threads)
