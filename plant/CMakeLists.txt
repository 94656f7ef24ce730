wb_library(wb_plant SOURCES rk4_integrator.cpp running_gear.cpp vehicle_params.cpp powertrain.cpp longitudinal_plant.cpp
           DEPS wb_core wb_driveline wb_road_profiles)
