add_executable(wb_estimators_tests
  truck_signal_simulator.cpp
  low_pass_filter_test.cpp
  multi_forgetting_rls_test.cpp
  update_gate_test.cpp
  longitudinal_regression_test.cpp
  rls_mff_test.cpp
  estimator_registry_test.cpp)
# wb_scenarios maps the shared test truck to its nominal vehicle, as a scenario does.
target_link_libraries(wb_estimators_tests PRIVATE wb_estimators wb_scenarios Catch2::Catch2WithMain)
catch_discover_tests(wb_estimators_tests)
