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
# The information boundary as a wall, not a convention: core/truth_sample.hpp (and with it every
# plant and sensor header) refuses to compile in an estimator's source.
target_compile_definitions(wb_estimators PRIVATE WB_ESTIMATOR_SIDE)
