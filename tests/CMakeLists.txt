find_package(Catch2 2 REQUIRED)
include(Catch)

# Debian's python3 has ezdxf; the python3 first on PATH may not.
find_program(BLANKFLAT_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT BLANKFLAT_PYTHON)
  find_program(BLANKFLAT_PYTHON python3 REQUIRED)
endif()

add_library(test_support STATIC catch_main.cpp support.cpp)
if(BLANKFLAT_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # Catch2's main compiles std::regex; at -O1 with the sanitizers GCC 12 reports
  # std::function members of libstdc++'s regex automaton as maybe uninitialized.
  set_source_files_properties(catch_main.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
endif()
# The tests decode rsvg-convert's and chromium's PNGs with zlib to look at their pixels.
find_package(ZLIB REQUIRED)
target_link_libraries(test_support PUBLIC Catch2::Catch2 blankflat::mesh nlohmann_json::nlohmann_json
                      PRIVATE ZLIB::ZLIB)
target_include_directories(test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(test_support PRIVATE
  BLANKFLAT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  BLANKFLAT_CAD_DATA_DIR="${BLANKFLAT_CAD_DATA_DIR}"
  BLANKFLAT_CRASH_DATA_DIR="${BLANKFLAT_CRASH_DATA_DIR}"
  BLANKFLAT_NESTING_DATA_DIR="${BLANKFLAT_NESTING_DATA_DIR}"
  BLANKFLAT_PYTHON="${BLANKFLAT_PYTHON}")

# blankflat_test(NAME SOURCES ... LIBS ...): one Catch2 program, each case its own CTest test.
# A ';' in a test's name splits it into CTest tests that run nothing and pass: refuse it.
function(blankflat_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  foreach(source IN LISTS T_SOURCES)
    # The name may be written as several literals over several lines.
    file(READ ${source} text)
    string(REGEX MATCH "TEST_CASE\\([ \n]*(\"[^\"]*\"[ \n]*)*\"[^\"]*;[^\"]*\"" split_name "${text}")
    if(split_name)
      message(FATAL_ERROR "${source}: a test name holds ';', which CTest splits: ${split_name}")
    endif()
  endforeach()
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE test_support ${T_LIBS})
  catch_discover_tests(${name} PROPERTIES ENVIRONMENT "BLANKFLAT_EXE=${PROJECT_BINARY_DIR}/app/blankflat")
endfunction()


blankflat_test(test_mesh_topology SOURCES test_mesh_topology.cpp LIBS blankflat::mesh blankflat::testing)

if(NOT TARGET CGAL::Eigen3_support)
  include(CGAL_Eigen3_support)
endif()
blankflat_test(test_flatten SOURCES test_flatten.cpp LIBS blankflat::flatten blankflat::testing CGAL::CGAL CGAL::Eigen3_support)
blankflat_test(test_mesh_io SOURCES test_mesh_io.cpp LIBS blankflat::mesh blankflat::testing)
blankflat_test(test_child_process SOURCES test_child_process.cpp LIBS blankflat::core)
blankflat_test(test_mesh_clean SOURCES test_mesh_clean.cpp LIBS blankflat::mesh blankflat::testing)
blankflat_test(test_sheet SOURCES test_sheet.cpp LIBS blankflat::cad blankflat::sheet blankflat::flatten
  blankflat::testing CGAL::CGAL)
blankflat_test(test_export SOURCES test_export.cpp test_export_files.cpp test_export_e2e.cpp LIBS blankflat::export CGAL::CGAL)
blankflat_test(test_cli SOURCES test_cli.cpp LIBS nlohmann_json::nlohmann_json)
add_dependencies(test_cli blankflat)
blankflat_test(test_bad_input SOURCES test_bad_input.cpp LIBS blankflat::cad blankflat::sheet blankflat::export
  blankflat::testing   nlohmann_json::nlohmann_json)
add_dependencies(test_bad_input blankflat)
blankflat_test(test_cad SOURCES test_cad.cpp LIBS blankflat::cad blankflat::sheet nlohmann_json::nlohmann_json)
# White-box tests of face refinement and the text pre-checks, which are internal to cad.
target_include_directories(test_cad PRIVATE ${PROJECT_SOURCE_DIR}/cad/src)
blankflat_test(test_sheet_metal SOURCES test_sheet_metal.cpp LIBS blankflat::cad blankflat::sheet blankflat::export
  nlohmann_json::nlohmann_json)
add_dependencies(test_sheet_metal blankflat)
blankflat_test(test_library SOURCES test_library.cpp LIBS blankflat::cad blankflat::sheet blankflat::export
  nlohmann_json::nlohmann_json)
blankflat_test(test_dxf_read SOURCES test_dxf_read.cpp LIBS blankflat::cad blankflat::sheet blankflat::export
  nlohmann_json::nlohmann_json)
blankflat_test(test_html SOURCES test_html.cpp LIBS blankflat::export nlohmann_json::nlohmann_json)
add_dependencies(test_html blankflat)
blankflat_test(test_assembly SOURCES test_assembly.cpp LIBS nlohmann_json::nlohmann_json)
add_dependencies(test_assembly blankflat)
blankflat_test(test_forming SOURCES test_forming.cpp LIBS blankflat::forming)
blankflat_test(test_nest SOURCES test_nest.cpp LIBS blankflat::nest)
blankflat_test(test_onestep SOURCES test_onestep.cpp LIBS blankflat::flatten blankflat::testing CGAL::CGAL)
blankflat_test(test_nest_cli SOURCES test_nest_cli.cpp LIBS nlohmann_json::nlohmann_json fmt::fmt)
add_dependencies(test_nest_cli blankflat)
blankflat_test(test_numerics SOURCES test_numerics.cpp LIBS blankflat::numerics)
if(BLANKFLAT_HAVE_CHOLMOD)
  # Which backend SpdSolver(want_cholmod = true) gets: the test of its trap policy needs it.
  target_compile_definitions(test_numerics PRIVATE BLANKFLAT_HAVE_CHOLMOD=1)
endif()
blankflat_test(test_core_keys SOURCES test_core_keys.cpp LIBS blankflat::core)

# The layering rules (tests/check_layering.py): each target's folder, and the links it was given,
# as CMake holds them once every target is defined; the checker reads them back.
set(layering_links "")
foreach(target_and_folder core:core forming:forming mesh:mesh sheet:sheet numerics:numerics
        flatten:flatten cad:cad export:export nest:nest testing:testing blankflat:app)
  string(REPLACE ":" ";" pair ${target_and_folder})
  list(GET pair 0 target)
  list(GET pair 1 folder)
  get_target_property(links ${target} LINK_LIBRARIES)
  get_target_property(interface ${target} INTERFACE_LINK_LIBRARIES)
  string(APPEND layering_links "${target}\t${folder}\t${links}\t${interface}\n")
endforeach()
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/layering_links.txt "${layering_links}")
add_test(NAME "layering: each library includes only what it links and OpenCASCADE stays in cad/src"
         COMMAND ${BLANKFLAT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_layering.py
                 ${CMAKE_CURRENT_BINARY_DIR}/layering_links.txt ${PROJECT_SOURCE_DIR})
add_test(NAME "layering: the checker finds an unlinked library and CGAL and OpenCASCADE out of place"
         COMMAND ${BLANKFLAT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_layering.py --self-test)
# The command line's part options, compiled from app/ for their fingerprint's test.
blankflat_test(test_part_options SOURCES test_part_options.cpp ${PROJECT_SOURCE_DIR}/app/part_options.cpp
  LIBS blankflat::cad blankflat::sheet blankflat::flatten blankflat::export blankflat::forming
  CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json)
target_include_directories(test_part_options PRIVATE ${PROJECT_SOURCE_DIR}/app)
