add_library(export
  contours.cpp
)
add_library(blankflat::export ALIAS export)
set_target_properties(export PROPERTIES OUTPUT_NAME blankflat_export)
target_link_libraries(export PUBLIC blankflat::mesh blankflat::flatten PRIVATE fmt::fmt nlohmann_json::nlohmann_json)
