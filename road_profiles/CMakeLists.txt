wb_library(wb_road_profiles SOURCES road.cpp surface.cpp DEPS wb_core)
