add_executable(blankflat
  main.cpp
  assembly.cpp
  batch.cpp
  batch_inputs.cpp
  batch_summary.cpp
  info_text.cpp
  part_options.cpp
  pipeline.cpp
  progress.cpp
  nest_command.cpp
  nest_inputs.cpp
  nest_run.cpp
)
target_link_libraries(blankflat PRIVATE blankflat::core blankflat::cad blankflat::mesh blankflat::sheet
  blankflat::flatten blankflat::forming
  blankflat::numerics blankflat::export blankflat::nest CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json)
# The version is the project's, written once in the top-level CMakeLists.txt.
target_compile_definitions(blankflat PRIVATE BLANKFLAT_VERSION="${PROJECT_VERSION}")
