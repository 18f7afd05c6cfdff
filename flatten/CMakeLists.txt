add_library(flatten
  flatten.cpp
  metrics.cpp
  rest.cpp
)
add_library(blankflat::flatten ALIAS flatten)
set_target_properties(flatten PROPERTIES OUTPUT_NAME blankflat_flatten)
find_package(Threads REQUIRED)
target_link_libraries(flatten PUBLIC blankflat::mesh PRIVATE blankflat::numerics Threads::Threads)
