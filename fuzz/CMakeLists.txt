# libFuzzer targets (clang only), configured by
#   scripts/configure-sanitize (build-asan/, with the sanitizer test suite)
# and run them with scripts/fuzz. The libraries they call are instrumented for coverage and
# built with AddressSanitizer and UndefinedBehaviorSanitizer; OpenCASCADE itself is not.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "BLANKFLAT_BUILD_FUZZERS needs clang++ (libFuzzer); set CXX=clang++")
endif()

set(BLANKFLAT_FUZZ_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer)
foreach(lib mesh cad numerics flatten export)
  target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link ${BLANKFLAT_FUZZ_SANITIZERS})
endforeach()

# blankflat_fuzzer(NAME SOURCE file LIBS ... [DEFINITIONS ...])
function(blankflat_fuzzer name)
  cmake_parse_arguments(F "" "SOURCE" "LIBS;DEFINITIONS" ${ARGN})
  add_executable(${name} ${F_SOURCE})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer ${BLANKFLAT_FUZZ_SANITIZERS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer ${BLANKFLAT_FUZZ_SANITIZERS})
  target_compile_definitions(${name} PRIVATE ${F_DEFINITIONS})
  target_link_libraries(${name} PRIVATE ${F_LIBS})
endfunction()

# The readers need only mesh I/O, cleaning and topology: built on their own, so the reader
# targets do not wait for CGAL's hole filling to compile.
add_library(fuzz_mesh_io STATIC ${PROJECT_SOURCE_DIR}/mesh/io.cpp ${PROJECT_SOURCE_DIR}/mesh/clean.cpp
            ${PROJECT_SOURCE_DIR}/mesh/topology.cpp ${PROJECT_SOURCE_DIR}/mesh/atomic_file.cpp)
target_include_directories(fuzz_mesh_io PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fuzz_mesh_io PUBLIC Eigen3::Eigen)
target_compile_options(fuzz_mesh_io PRIVATE -fsanitize=fuzzer-no-link ${BLANKFLAT_FUZZ_SANITIZERS})

# One reader target per format: the extension of the name the bytes are read under picks it.
foreach(format obj off stl ply)
  blankflat_fuzzer(fuzz_read_${format} SOURCE read_mesh_fuzzer.cpp LIBS fuzz_mesh_io
                   DEFINITIONS BLANKFLAT_FUZZ_EXTENSION=".${format}")
endforeach()
# STEP and IGES are recognised by content; the two targets differ by their seeds and name.
foreach(format step igs)
  blankflat_fuzzer(fuzz_cad_${format} SOURCE cad_fuzzer.cpp LIBS blankflat::cad
                   DEFINITIONS BLANKFLAT_FUZZ_EXTENSION=".${format}")
endforeach()
blankflat_fuzzer(fuzz_contours SOURCE contours_fuzzer.cpp LIBS blankflat::export)
blankflat_fuzzer(fuzz_flatten SOURCE flatten_fuzzer.cpp LIBS blankflat::flatten)
