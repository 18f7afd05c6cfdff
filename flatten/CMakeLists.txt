add_library(flatten
  flatten.cpp
  metrics.cpp
  rest.cpp
)
add_library(blankflat::flatten ALIAS flatten)
set_target_properties(flatten PROPERTIES OUTPUT_NAME blankflat_flatten)
find_package(Threads REQUIRED)
target_link_libraries(flatten PUBLIC blankflat::mesh PRIVATE Threads::Threads)
target_include_directories(flatten PUBLIC ${PROJECT_SOURCE_DIR})
if(BLANKFLAT_HAVE_CHOLMOD)
  target_compile_definitions(flatten PRIVATE BLANKFLAT_HAVE_CHOLMOD=1)
  target_include_directories(flatten PRIVATE ${CHOLMOD_INCLUDE_DIR})
  target_link_libraries(flatten PRIVATE ${CHOLMOD_LIBRARY} ${SUITESPARSECONFIG_LIBRARY})
endif()
