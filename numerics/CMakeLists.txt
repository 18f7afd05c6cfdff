blankflat_library(numerics
  src/ordering.cpp
  src/spd_solver.cpp
)
target_link_libraries(numerics PUBLIC Eigen3::Eigen)
# CHOLMOD stays behind spd_solver.cpp: the header names no CHOLMOD type.
if(BLANKFLAT_HAVE_CHOLMOD)
  target_compile_definitions(numerics PRIVATE BLANKFLAT_HAVE_CHOLMOD=1)
  target_include_directories(numerics PRIVATE ${CHOLMOD_INCLUDE_DIR})
  target_link_libraries(numerics PRIVATE ${CHOLMOD_LIBRARY} ${SUITESPARSECONFIG_LIBRARY})
endif()
