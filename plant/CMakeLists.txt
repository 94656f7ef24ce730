wb_library(wb_plant SOURCES rk4_integrator.cpp running_gear.cpp vehicle_params.cpp powertrain.cpp longitudinal_plant.cpp
           multibody_plant.cpp make_plant.cpp
           DEPS wb_core wb_driveline wb_road_profiles)
# Simbody only behind the multibody plant's sources (its headers stay out of the rest).
target_link_libraries(wb_plant PRIVATE SimTKsimbody Eigen3::Eigen)
# Debian's Simbody 3.7 is built without NDEBUG, and its State has debug-only members: a source that
# includes its headers must see them the same way, whatever the build type (else the layouts differ
# and Simbody crashes in realizeTopology). Eigen's own checks stay off there.
set_source_files_properties(multibody_plant.cpp PROPERTIES COMPILE_OPTIONS "-UNDEBUG;-DEIGEN_NO_DEBUG")
