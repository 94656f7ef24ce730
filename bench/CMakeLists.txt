add_executable(wb_bench pipeline_bench.cpp)
target_link_libraries(wb_bench PRIVATE wb_scenarios benchmark::benchmark)
target_compile_definitions(wb_bench PRIVATE WB_SOURCE_LIBRARY_DIR="${PROJECT_SOURCE_DIR}/scenarios/library"
                                           WB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The integrator choice of the longitudinal plant, measured (plant/rk4_integrator.hpp).
add_executable(wb_integrator_bench integrator_bench.cpp)
target_link_libraries(wb_integrator_bench PRIVATE wb_plant benchmark::benchmark SUNDIALS::cvode SUNDIALS::arkode
                      SUNDIALS::nvecserial SUNDIALS::sunnonlinsolfixedpoint)
