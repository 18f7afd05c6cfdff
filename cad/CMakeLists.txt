# STEP/IGES import with OpenCASCADE. The public headers (include/cad/) do not include
# OpenCASCADE, so users of this library compile without it. Internal: src/ holds the text
# pre-checks, the mesh operations and face refinement (CGAL's 2-D constrained Delaunay);
# src/occt/ everything that sees OpenCASCADE.
blankflat_library(cad
  src/file_check.cpp
  src/k_factor.cpp
  src/occt/occt_read.cpp
  src/occt/occt_products.cpp
  src/occt/occt_congruent.cpp
  src/occt/occt_model_check.cpp
  src/occt/occt_shapes.cpp
  src/occt/occt_weld.cpp
  src/occt/occt_sheet_solid.cpp
  src/occt/occt_countersinks.cpp
  src/welded_mesh_ops.cpp
  src/face_refine.cpp
  src/load_sheet.cpp
  src/load_parts.cpp
  src/describe.cpp
  src/isolated_read.cpp
)
target_include_directories(cad PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src/occt)
target_link_libraries(cad PUBLIC blankflat::mesh nlohmann_json::nlohmann_json PRIVATE CGAL::CGAL fmt::fmt
  TKSTEP TKSTEPBase TKSTEPAttr TKSTEP209 TKXSBase TKBRep TKTopAlgo TKMesh TKShHealing
  TKOffset TKBO TKPrim TKG3d TKG2d TKGeomBase TKGeomAlgo TKMath TKernel ${CMAKE_DL_LIBS})
target_include_directories(cad SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})

# The IGES reader, a module loaded only when an IGES file is read (src/occt/occt_iges.hpp says
# why). It shares the program's OpenCASCADE libraries and none of blankflat's code.
add_library(cad_iges MODULE src/occt/occt_iges.cpp)
set_target_properties(cad_iges PROPERTIES OUTPUT_NAME blankflat_iges)
target_link_libraries(cad_iges PRIVATE TKIGES TKXSBase TKernel)
target_include_directories(cad_iges SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
add_dependencies(cad cad_iges)
target_compile_definitions(cad PRIVATE BLANKFLAT_IGES_MODULE="$<TARGET_FILE:cad_iges>")
