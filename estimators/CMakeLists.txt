wb_library(wb_estimators
  SOURCES
    nominal_vehicle.cpp
    low_pass_filter.cpp
    multi_forgetting_rls.cpp
    update_gate.cpp
    longitudinal_regression.cpp
    rls_mff.cpp
    estimator_registry.cpp
  DEPS wb_core Eigen3::Eigen)
