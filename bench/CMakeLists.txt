add_executable(wb_bench pipeline_bench.cpp)
target_link_libraries(wb_bench PRIVATE wb_scenarios benchmark::benchmark)
target_compile_definitions(wb_bench PRIVATE WB_SOURCE_LIBRARY_DIR="${PROJECT_SOURCE_DIR}/scenarios/library")
