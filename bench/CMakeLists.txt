# Benchmark programs: they print figures; they are not tests.

add_executable(bench_mesh bench_mesh.cpp)
target_link_libraries(bench_mesh PRIVATE blankflat::mesh)
