blankflat_library(numerics
  src/lu_solver.cpp
  src/openmp_regions.cpp
  src/ordering.cpp
  src/sparse_loader.cpp
  src/spd_solver.cpp
)
find_package(Threads REQUIRED)
target_link_libraries(numerics PUBLIC Eigen3::Eigen PRIVATE blankflat::core Threads::Threads ${CMAKE_DL_LIBS})
# SuiteSparse (CHOLMOD, and UMFPACK with it) is a module loaded when a system needs it
# (src/sparse_module.hpp says why): neither the library nor the program links it.
if(BLANKFLAT_HAVE_CHOLMOD)
  find_library(UMFPACK_LIBRARY umfpack REQUIRED)
  add_library(numerics_sparse MODULE src/sparse_module.cpp)
  set_target_properties(numerics_sparse PROPERTIES OUTPUT_NAME blankflat_sparse)
  target_include_directories(numerics_sparse PRIVATE include ${CHOLMOD_INCLUDE_DIR})
  target_link_libraries(numerics_sparse PRIVATE Eigen3::Eigen blankflat::core
                        ${CHOLMOD_LIBRARY} ${UMFPACK_LIBRARY} ${SUITESPARSECONFIG_LIBRARY})
  add_dependencies(numerics numerics_sparse)
  target_compile_definitions(numerics PRIVATE
                             BLANKFLAT_SPARSE_MODULE="$<TARGET_FILE:numerics_sparse>")
endif()
