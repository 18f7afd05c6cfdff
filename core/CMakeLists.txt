# The pieces every stage shares: Error with its ErrorCode, TriMesh and its tags, finiteness
# checks, rest shapes through the face charts, atomic files, child processes, union-find, edge
# keys, 2-D geometry and tolerances.
blankflat_library(core
  src/atomic_file.cpp
  src/child_process.cpp
  src/trimesh.cpp
  src/rest_shape.cpp
)
target_link_libraries(core PUBLIC Eigen3::Eigen)
