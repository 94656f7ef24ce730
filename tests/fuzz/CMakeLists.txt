# libFuzzer targets, one per parser (built with -DWB_FUZZ=ON and clang; scripts/test_sanitized.sh
# runs each for a bounded time from its committed seed corpus in tests/fuzz/corpus/<target>/).
function(wb_fuzz_target name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${name} PRIVATE WB_SOURCE_LIBRARY_DIR="${PROJECT_SOURCE_DIR}/scenarios/library")
endfunction()

wb_fuzz_target(fuzz_scenario wb_scenarios)
wb_fuzz_target(fuzz_vehicle wb_scenarios)
wb_fuzz_target(fuzz_study wb_montecarlo)
wb_fuzz_target(fuzz_drive_cycle wb_drivers)
wb_fuzz_target(fuzz_candump wb_can)
wb_fuzz_target(fuzz_asc wb_can)
wb_fuzz_target(fuzz_dbc wb_can)
wb_fuzz_target(fuzz_signal_map wb_scenarios)
wb_fuzz_target(fuzz_grade_reference wb_scenarios)
wb_fuzz_target(fuzz_elevation_csv wb_road_profiles)
