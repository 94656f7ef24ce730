wb_library(wb_road_profiles SOURCES road.cpp DEPS wb_core)
