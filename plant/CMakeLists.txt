wb_library(wb_plant SOURCES cvode_integrator.cpp vehicle_params.cpp longitudinal_plant.cpp
           DEPS wb_core wb_driveline wb_road_profiles SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunnonlinsolfixedpoint)
