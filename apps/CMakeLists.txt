add_executable(weighbridge weighbridge_main.cpp progress_printer.cpp)
target_link_libraries(weighbridge PRIVATE wb_montecarlo wb_scenarios CLI11::CLI11 fmt::fmt)
target_compile_definitions(weighbridge PRIVATE WB_SOURCE_LIBRARY_DIR="${PROJECT_SOURCE_DIR}/scenarios/library"
                                               WB_VERSION="${PROJECT_VERSION}")
