add_library(cad
  read.cpp
)
add_library(blankflat::cad ALIAS cad)
set_target_properties(cad PROPERTIES OUTPUT_NAME blankflat_cad)
target_link_libraries(cad PUBLIC blankflat::mesh PRIVATE
  TKSTEP TKIGES TKXSBase TKBRep TKTopAlgo TKMesh TKShHealing TKOffset TKBO TKPrim TKG3d TKG2d
  TKGeomBase TKGeomAlgo TKMath TKernel)
target_include_directories(cad SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
