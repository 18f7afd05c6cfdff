# STEP/IGES import with OpenCASCADE. Only the occt_*.cpp files (and their internal occt_*.hpp
# headers) see OpenCASCADE; face_refine.cpp alone uses CGAL (2D constrained Delaunay); the public headers (load_sheet.hpp, describe.hpp,
# isolated_read.hpp, file_check.hpp) do not, so users of this library compile without it.
add_library(cad
  file_check.cpp
  k_factor.cpp
  occt_read.cpp
  occt_model_check.cpp
  occt_shapes.cpp
  occt_weld.cpp
  occt_sheet_solid.cpp
  sheet_mesh_ops.cpp
  face_refine.cpp
  load_sheet.cpp
  describe.cpp
  isolated_read.cpp
)
add_library(blankflat::cad ALIAS cad)
set_target_properties(cad PROPERTIES OUTPUT_NAME blankflat_cad)
target_link_libraries(cad PUBLIC blankflat::mesh nlohmann_json::nlohmann_json PRIVATE CGAL::CGAL
  TKSTEP TKSTEPBase TKSTEPAttr TKSTEP209 TKIGES TKXSBase TKBRep TKTopAlgo TKMesh TKShHealing
  TKOffset TKBO TKPrim TKG3d TKG2d TKGeomBase TKGeomAlgo TKMath TKernel)
target_include_directories(cad SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
