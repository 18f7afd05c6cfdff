# Triangle meshes as files and as graphs: reading and writing (OBJ, OFF, STL, PLY), cleaning,
# topology.
blankflat_library(mesh
  src/clean.cpp
  src/file_kinds.cpp
  src/io.cpp
  src/io_obj.cpp
  src/io_off.cpp
  src/io_ply.cpp
  src/io_stl.cpp
  src/topology.cpp
)
target_link_libraries(mesh PUBLIC blankflat::core)
