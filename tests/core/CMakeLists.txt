add_executable(wb_core_tests
  error_test.cpp
  linear_table_test.cpp
  parameter_check_test.cpp
  random_stream_test.cpp
  staged_directory_test.cpp
  truth_sample_test.cpp
  text_excerpt_test.cpp
  units_test.cpp
  interrupt_test.cpp)
target_link_libraries(wb_core_tests PRIVATE wb_core Catch2::Catch2WithMain)
catch_discover_tests(wb_core_tests)
