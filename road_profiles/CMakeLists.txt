wb_library(wb_road_profiles SOURCES road.cpp road_geometry.cpp surface.cpp DEPS wb_core)
