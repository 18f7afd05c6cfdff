# libFuzzer targets (clang only), configured by
#   scripts/configure-sanitize (build-asan/, with the sanitizer test suite)
# and run them with scripts/fuzz. The libraries they call are instrumented for coverage and
# built with AddressSanitizer and UndefinedBehaviorSanitizer; OpenCASCADE itself is not.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "BLANKFLAT_BUILD_FUZZERS needs clang++ (libFuzzer); set CXX=clang++")
endif()

set(BLANKFLAT_FUZZ_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer)
foreach(lib core mesh sheet cad cad_iges numerics numerics_sparse flatten export)
  if(TARGET ${lib})  # numerics_sparse only where SuiteSparse was found
    target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link ${BLANKFLAT_FUZZ_SANITIZERS})
  endif()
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

# One reader target per format: the extension of the name the bytes are read under picks it.
foreach(format obj off stl ply)
  blankflat_fuzzer(fuzz_read_${format} SOURCE read_mesh_fuzzer.cpp LIBS blankflat::mesh
                   DEFINITIONS BLANKFLAT_FUZZ_EXTENSION=".${format}")
endforeach()
# STEP and IGES are recognised by content; the two targets differ by their seeds and name.
foreach(format step igs)
  blankflat_fuzzer(fuzz_cad_${format} SOURCE cad_fuzzer.cpp LIBS blankflat::cad blankflat::sheet
                   DEFINITIONS BLANKFLAT_FUZZ_EXTENSION=".${format}")
endforeach()
blankflat_fuzzer(fuzz_read_dxf SOURCE read_dxf_fuzzer.cpp LIBS blankflat::export)
blankflat_fuzzer(fuzz_contours SOURCE contours_fuzzer.cpp LIBS blankflat::export blankflat::testing)
blankflat_fuzzer(fuzz_flatten SOURCE flatten_fuzzer.cpp LIBS blankflat::flatten blankflat::testing)
