add_library(numerics
  src/ordering.cpp
  src/spd_solver.cpp
)
add_library(blankflat::numerics ALIAS numerics)
set_target_properties(numerics PROPERTIES OUTPUT_NAME blankflat_numerics)
target_include_directories(numerics PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(numerics PUBLIC Eigen3::Eigen)
# CHOLMOD stays behind spd_solver.cpp: the header names no CHOLMOD type.
if(BLANKFLAT_HAVE_CHOLMOD)
  target_compile_definitions(numerics PRIVATE BLANKFLAT_HAVE_CHOLMOD=1)
  target_include_directories(numerics PRIVATE ${CHOLMOD_INCLUDE_DIR})
  target_link_libraries(numerics PRIVATE ${CHOLMOD_LIBRARY} ${SUITESPARSECONFIG_LIBRARY})
endif()
